// An OpenXR struct with its type tag set and every other member zero, the state a struct is in
// before a call reads or fills it. The spec's own idiom, `XrFoo foo{XR_TYPE_FOO};`, means the same,
// but GCC's -Wextra reports every member it leaves implicit (-Wmissing-field-initializers, ~260
// lines in one test); value-initialising first and setting the tag says it without a suppression.
// The tag is given rather than derived from T so that a test can hand a call a wrong one.
#pragma once

#include <openxr/openxr.h>

namespace vvrt::test {

template <class T>
T xrStruct(XrStructureType type) {
  T s{};
  s.type = type;
  return s;
}

}  // namespace vvrt::test
