// The scene file tab's state: the file it saves to and loads from.
#pragma once

#include <string>

namespace vvrt::ui {

struct SceneFilePanelState {
  std::string path = "vvrt_scene.json";
};

}  // namespace vvrt::ui
