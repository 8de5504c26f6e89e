// The Ray caster tab's state: its dataset section's volume loader (the scene file tab loads its
// volume through it too) and the "Open file..." list.
#pragma once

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

}  // namespace vvrt::ui
