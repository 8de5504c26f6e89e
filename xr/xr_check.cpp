// Result names and the checked-call error (xr_check.h).
#include "vvrt/xr/xr_check.h"

#include <cstring>

#include <openxr/openxr_reflection.h>

namespace vvrt::xr {

std::string resultName(XrResult result) {
  switch (result) {
#define VVRT_XR_RESULT_CASE(name, value) \
  case name: return #name;
    XR_LIST_ENUM_XrResult(VVRT_XR_RESULT_CASE)
#undef VVRT_XR_RESULT_CASE
            default : return "XrResult(" +
                      std::to_string(int(result)) + ")";
  }
}

XrCallError::XrCallError(XrResult result, std::string call, std::string where)
    : std::runtime_error(call + " failed: " + resultName(result) + " (" + where + ")"), result_(result),
      call_(std::move(call)), where_(std::move(where)) {}

std::string XrCallError::shortText() const { return call_ + ": " + resultName(result_); }

namespace {
// "xrCreateSession(instance, &info, &s)" -> "xrCreateSession".
std::string functionName(const char* call) {
  const char* paren = std::strchr(call, '(');
  return paren ? std::string(call, std::size_t(paren - call)) : std::string(call);
}
// "/work/main/xr/headset.cpp" -> "xr/headset.cpp".
std::string shortFile(const char* file) {
  const std::string f(file);
  const std::size_t at = f.rfind("/xr/");
  return at == std::string::npos ? f : f.substr(at + 1);
}
}  // namespace

XrResult checkXr(XrResult result, const char* call, const char* file, int line) {
  if (XR_FAILED(result)) throw XrCallError(result, functionName(call), shortFile(file) + ":" + std::to_string(line));
  return result;
}

bool isLoss(XrResult result) {
  return result == XR_ERROR_SESSION_LOST || result == XR_ERROR_INSTANCE_LOST || result == XR_ERROR_RUNTIME_FAILURE;
}

}  // namespace vvrt::xr
