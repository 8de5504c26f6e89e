// The transfer-function panel's state: the editor, what it last exchanged with the session, and
// the panel's own settings (histogram, selected point, file path, preset).
#pragma once

#include <cstdint>
#include <string>

#include <glm/vec2.hpp>

#include "vvrt/ui/model/tf_editor.h"

namespace vvrt::ui {

struct TfPanelState {
  TransferFunctionEditor editor;
  // The editor revision last sent to the session and the session's TF revision last taken in:
  // an edit on either side crosses over once (TeachingUi::beginPanels / endPanels).
  std::uint64_t pushedRevision = 0, seenSessionRevision = 0;
  HistogramOptions histogram;
  int selectedPoint = -1;
  std::string path = "transfer_function.json";
  std::string preset;  // empty: the dataset's own, looked up when the panel first draws
  bool dragging = false;
  // Where the press fell relative to the dragged point (density, alpha): the point keeps that
  // offset from the cursor, so a click that selects a point does not also move it.
  glm::vec2 grabOffset{0.0f};
};

}  // namespace vvrt::ui
