// The Ray caster tab's state: its dataset section's volume loader (the scene file tab loads its
// volume through it too) and the "Open file..." list.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/volume.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/ui/background_task.h"

namespace vvrt::ui {

struct LoadedVolume {
  std::shared_ptr<Volume> volume;
  // A scene file's meshes, read on the same worker, each in its file's own space (their
  // placements are the pending scene's meshes, in the same order).
  std::vector<MeshAsset> meshFiles;
};

// One worker loads a dataset or a scene file's volume; the previous volume stays until it is done.
struct DatasetPanelState {
  BackgroundTask<LoadedVolume> task;
  VolumeSource pendingSource;
  std::optional<Scene> pendingScene;  // a scene file waiting for its volume
  std::string path;                   // the "Open file..." path field
  bool showBrowser = false;
  // The header of what the path field names, read on its own worker before anything loads
  // (inspectVolume: a DICOM folder's headers take a moment).
  BackgroundTask<VolumeFileInfo> inspect;
  std::string inspectedPath;    // what `facts` (or `factsError`) describe, with `series`
  std::string inspectedSeries;  // the series asked for when it was read
  std::optional<VolumeFileInfo> facts;
  std::string factsError;
  std::string series;                 // the DICOM series picked in the list (its UID), for the path's folder
  bool keepTransferFunction = false;  // a frame change: the same data, the learner's TF stays
  int frameSlider = 0;                // the Frame slider's value while it is dragged
  bool frameDragging = false;
};

}  // namespace vvrt::ui
