// The state of the panels in controls_panel.cpp: the dataset section's volume loader (which the
// scene file tab shares), the scene file tab, and the virtual camera tab.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"
#include "vvrt/ui/background_task.h"

namespace vvrt::ui {

struct LoadedVolume {
  std::shared_ptr<Volume> volume;
};

// One worker loads a dataset or a scene file's volume; the previous volume stays until it is done.
struct DatasetPanelState {
  BackgroundTask<LoadedVolume> task;
  VolumeSource pendingSource;
  std::optional<Scene> pendingScene;  // a scene file waiting for its volume
  std::string path;                   // the "Open file..." path field
  bool showBrowser = false;
};

struct SceneFilePanelState {
  std::string path = "vvrt_scene.json";
};

struct CameraPanelState {
  std::uint64_t flights = 0;  // "Fly to the virtual camera" presses (the tutorial counts them)
};

}  // namespace vvrt::ui
