// The state of the panels in ray_panels.cpp: the preview's pixel selection and the ray
// calculation panel's table (cached per trace and pixel), selected row and its highlight in the
// 3D view.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include <glm/glm.hpp>

#include "vvrt/ui/model/ray_calculation.h"

namespace vvrt::ui {

// The ray table's columns (k, t, d, c, o, α, C, O), each as wide as its widest number in the
// current font, and the whole table's width: the layout gives the right column that much.
inline constexpr int kRayTableColumns = 8;
std::array<float, kRayTableColumns> rayTableColumnWidths();
float rayTableWidth();

struct RayPanelState {
  int selectedRow = -1;
  std::optional<RayCalculation> calculation;
  std::uint64_t calculationKey = ~0ull;  // the session's trace count it was built from
  glm::ivec2 calculationPixel{-1};
  // Super-sampled screens: which of the selected pixel's k² rays the table shows (0..k²−1).
  int subRay = 0;
  int calculationSubRay = -1;
  // The voxel grid along the selected ray (engine/scene/voxel_grid.h) and what it drew.
  bool showVoxelGrid = true;
  int gridCells = 0;
  bool gridTruncated = false;
  std::size_t highlightSpheres = 0, highlightEdges = 0;  // what this UI appended to extraGeometry
  std::uint64_t pixelSelections = 0, sampleSelections = 0;
  bool showEmptyLeadIn = false;  // the table's folded empty samples before the first that matters
};

}  // namespace vvrt::ui
