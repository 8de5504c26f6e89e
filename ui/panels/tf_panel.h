// The transfer-function panel's state: the editor, what it last exchanged with the session, and
// the panel's own settings (histogram, selected point, file path, preset).
#pragma once

#include <cstdint>
#include <string>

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
};

}  // namespace vvrt::ui
