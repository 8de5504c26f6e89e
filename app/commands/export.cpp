// `vvrt export --gltf FILE.glb`: the teaching scene (the volume's box, the virtual camera and its
// frustum, the screen's pixels, the rays, the samples, the meshes) as a glTF 2.0 binary that any
// glTF viewer opens (engine/scene/scene_export.h; docs/cli.md).
#include <iostream>
#include <memory>

#include "vvrt/app/commands/commands.h"
#include "vvrt/app/commands/scene_flags.h"
#include "vvrt/app/commands/terminal_text.h"
#include "vvrt/engine/scene/scene_export.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/output_file.h"

namespace vvrt::cli {

namespace {
struct ExportFlags {
  SceneFlags scene;
  std::string gltf;
  std::string screen;
  std::string instancing = "on";
  bool hideMissed = false;
};
}  // namespace

void addExportCommand(CLI::App& app, Action& action) {
  auto flags = std::make_shared<ExportFlags>();
  CLI::App* c = app.add_subcommand("export",
                                   "write the teaching scene (box, cameras, screen, rays, samples, meshes) "
                                   "as a glTF 2.0 file");
  addSceneFlags(*c, flags->scene, "virtual camera");
  c->add_option("--gltf", flags->gltf, "output .glb file (glTF 2.0 binary)")->required();
  c->add_option("--virtual-screen", flags->screen, "virtual screen pixels WxH (1..64 each)");
  c->add_option("--instancing", flags->instancing,
                "on: samples and rays as EXT_mesh_gpu_instancing (small; the viewer must support it), off: baked "
                "triangles every glTF viewer draws");
  c->add_flag("--hide-missed-rays", flags->hideMissed, "leave out the rays that miss the volume");
  c->callback([flags, &action] {
    action = [flags]() -> int {
      const ExportFlags& f = *flags;
      const bool instancing = parseOnOff(f.instancing, "--instancing");
      if (f.gltf.empty()) throw UsageError("--gltf: must not be empty");
      Scene scene = buildScene(f.scene, /*flagsMoveVirtualCamera=*/true);
      if (!f.screen.empty()) {
        const glm::ivec2 s = parseSize(f.screen, "--virtual-screen");
        scene.virtualScreen.width = s.x;
        scene.virtualScreen.height = s.y;
        try {
          scene.virtualScreen.validate();
        } catch (const SceneError& e) {
          throw UsageError(std::string("--virtual-screen: ") + e.what());
        }
      }
      checkOutputPath(f.gltf, "--gltf");
      auto volume = std::make_shared<const Volume>(loadFlagVolume(scene, f.scene));
      // The observer's camera, for the viewer's camera list, frames the scene as --view scene does.
      scene.camera = engine::observerCameraFor(scene, *volume);
      const auto meshes = std::make_shared<const std::vector<MeshAsset>>(loadSceneMeshes(scene.meshes));
      engine::TeachingSession session(scene, volume);
      session.setMeshes(meshes);
      engine::TeachingSceneOptions options;
      options.hideMissedRays = f.hideMissed;
      GltfExportOptions gltf;
      gltf.instancing = instancing;
      const GltfExportCounts n = engine::exportTeachingSession(session, *meshes, options, gltf, f.gltf);
      std::cout << "vvrt: wrote " << terminalSafe(f.gltf) << " (" << n.instances << " samples and ray pieces"
                << (instancing ? " in " + std::to_string(n.instancedNodes) + " instanced nodes" : std::string(" baked"))
                << ", " << n.triangles << " triangles, " << n.lineSegments << " line segments, " << meshes->size()
                << " meshes, " << n.materials << " materials, " << (n.bufferBytes + 1023) / 1024 << " KiB of data)\n";
      return 0;
    };
  });
}

}  // namespace vvrt::cli
