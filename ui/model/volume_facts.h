// What the Open file browser shows about the file or folder in its path field before it is
// loaded (docs/ui.md): the header's facts (format, dims, type, spacing, orientation, series
// description) as short lines, from inspectVolume. GL-free and ImGui-free, so it is tested as
// a model.
#pragma once

#include <string>
#include <vector>

#include "vvrt/raycast/volume_io.h"

namespace vvrt::ui {

// "6 x 5 x 4 voxels, uint16, 12 bits stored", "spacing 0.5 x 0.75 x 2.5", "axes point L, P, S
// (RAS, from dicom)", ...; a DICOM folder of several series with none chosen gives only the
// count (the panel lists the series to pick from).
std::vector<std::string> volumeFacts(const VolumeFileInfo& info);

// The anatomical direction a RAS unit vector points along ("L", "A", "S", or "oblique").
std::string rasDirection(const glm::vec3& axis);

// One series of a DICOM folder as a line: "CT \"abdomen\", 240 slices of 512x512".
std::string seriesLine(const VolumeFileInfo::Series& series);

}  // namespace vvrt::ui
