// Checked OpenXR calls (STYLE.md, errors at the boundaries; hello_xr's CHECK_XRCMD): every xr*
// call of the project goes through VVRT_XR, which throws XrCallError on a failure code with
// the call's name, the result's name and file:line, e.g.
//   "xrCreateSession failed: XR_ERROR_GRAPHICS_REQUIREMENTS_CALL_MISSING (xr/headset.cpp:212)".
// Success codes (XR_SESSION_LOSS_PENDING, XR_FRAME_DISCARDED, XR_EVENT_UNAVAILABLE, ...) are
// returned for the caller to act on. Result names come from openxr_reflection.h, so they work
// without an instance (xrResultToString needs one; xrCreateInstance's failure has none).
#pragma once

#include <stdexcept>
#include <string>

#include <openxr/openxr.h>

namespace vvrt::xr {

// "XR_ERROR_RUNTIME_UNAVAILABLE"; "XrResult(-1234)" for a code this header does not know.
std::string resultName(XrResult result);

class XrCallError : public std::runtime_error {
 public:
  XrCallError(XrResult result, std::string call, std::string where);
  XrResult result() const { return result_; }
  const std::string& call() const { return call_; }    // "xrCreateSession"
  const std::string& where() const { return where_; }  // "xr/headset.cpp:212"
  // "xrCreateSession: XR_ERROR_..." (no location: for one-line user messages).
  std::string shortText() const;

 private:
  XrResult result_;
  std::string call_, where_;
};

// Throws XrCallError when XR_FAILED(result); returns the result otherwise. `call` is the call's
// text (its function name is kept), `file` is shortened to the part from "xr/" on.
XrResult checkXr(XrResult result, const char* call, const char* file, int line);

// True for the results that mean the session or instance is gone (not a bug of ours).
bool isLoss(XrResult result);

}  // namespace vvrt::xr

#define VVRT_XR(call) ::vvrt::xr::checkXr((call), #call, __FILE__, __LINE__)
