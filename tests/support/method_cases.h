// The case matrix the golden tests and the tracer's tests sweep: every compositing method
// (RENDERING.md §6), each unlit and lit (§7). One list, so that "every method, lit and unlit"
// means the same cases in the same order in every test (a case's index is the same case in
// each) and a method added to the enum is added to all of them here.
#pragma once

#include <vector>

#include "vvrt/raycast/render_settings.h"

namespace vvrt::test {

// `base` with each method, unlit then lit: eight cases, the method changing slowest.
inline std::vector<RenderSettings> everyMethodUnlitAndLit(const RenderSettings& base = {}) {
  std::vector<RenderSettings> out;
  for (const Compositing method :
       {Compositing::Accumulate, Compositing::Average, Compositing::Maximum, Compositing::First}) {
    for (const bool lighting : {false, true}) {
      RenderSettings s = base;
      s.compositing = method;
      s.lighting = lighting;
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace vvrt::test
