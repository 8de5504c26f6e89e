// The virtual camera tab's state: what the tutorial counts of it (the camera, its screen and the
// volume's placement live in the session).
#pragma once

#include <cstdint>

namespace vvrt::ui {

struct CameraPanelState {
  std::uint64_t flights = 0;  // "Fly to the virtual camera" presses
};

}  // namespace vvrt::ui
