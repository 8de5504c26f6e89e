// The teaching scene as a glTF file (issue 14 item 6): what the scene view draws — the volume's
// box, the virtual camera and its frustum, the screen's pixels in their colours, the rays, the
// samples, the grid — and the scene's meshes, handed to the glTF writer (raycast/gltf_export.h)
// so a student can open the scene in any glTF viewer. The volume itself is not in the file (a
// glTF viewer has no volume renderer): its box is drawn translucent grey, as with the preview off.
// Plain CPU code: no GL.
#pragma once

#include <string>
#include <vector>

#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/teaching_session.h"
#include "vvrt/raycast/gltf_export.h"
#include "vvrt/raycast/mesh_asset.h"

namespace vvrt::engine {

// Adds a teaching scene's geometry list to `out`: spheres (samples) and cylinders (rays) as
// instanced unit shapes, one family per colour; boxes and quads (the camera body, the screen's
// pixels) baked into triangles, one primitive per colour; box edges, the frustum and the grid as
// line lists; then the meshes as they are placed.
void addTeachingScene(const GeometryList& geometry, const std::vector<MeshAsset>& meshes, GltfExport& out);

// The same written to `path` (temporary file, then renamed); returns what was written.
GltfExportCounts exportTeachingScene(const GeometryList& geometry, const std::vector<MeshAsset>& meshes,
                                     const GltfExportOptions& options, const std::string& path);

// The session's teaching scene as `options` show it, less the live preview (a glTF viewer has no
// volume: the box is drawn instead) and with every ray grown in full, with the virtual camera and
// the observer camera (`observer`, or the scene's) as glTF cameras, written to `path`. `gltf.up`
// is taken from the session.
GltfExportCounts exportTeachingSession(TeachingSession& session, const std::vector<MeshAsset>& meshes,
                                       TeachingSceneOptions options, GltfExportOptions gltf, const std::string& path,
                                       const Camera* observer = nullptr);

}  // namespace vvrt::engine
