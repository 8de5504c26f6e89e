// libFuzzer target for the glTF loader (meshAssetFromMemory: tinygltf's parser, the GLB
// container, our accessor, index and node checks, image decoding). Besides "loads or throws
// MeshError", it checks what the renderers rely on in every accepted mesh: each index names a
// vertex, every vertex has a unit normal and a finite position, uvs are per vertex or absent, a
// texture index names a texture with pixels. External files are refused (a fuzzed URI must not
// read the disk) and the limits are small so one input cannot take much memory.
// tinygltf itself (Debian's shared library) is not instrumented, so coverage steers by our code.
// A reproducer goes to tests/data/corpus/gltf/ as NAME.gltf or NAME.glb.
// In CI's smoke run (scripts/fuzz_smoke.sh). stb_image's one report here, memcpy(NULL, src, 0) on
// a zero-length PNG chunk (stb_image.h, stbi__getn; it copies nothing), is stb's: the fuzz build
// turns UBSan's nonnull-attribute check off for stb's implementation file alone
// (raycast/src/stb_image_impl.cpp, tests/fuzz/CMakeLists.txt).
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "vvrt/raycast/mesh_asset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vvrt::MeshLimits limits;
  limits.fileBytes = std::size_t(1) << 20;
  limits.triangles = std::size_t(1) << 16;
  limits.textureSide = 256;
  limits.textureBytes = std::size_t(4) << 20;
  limits.nodeInstances = 256;
  limits.externalFiles = false;
  vvrt::MeshAsset asset;
  try {
    asset = vvrt::meshAssetFromMemory(data, size, "fuzz.gltf", "", limits);
  } catch (const vvrt::MeshError&) {
    return 0;  // expected for bad input
  }
  for (const vvrt::MeshPart& p : asset.parts) {
    if (p.normals.size() != p.positions.size()) std::abort();
    if (!p.uvs.empty() && p.uvs.size() != p.positions.size()) std::abort();
    if (p.indices.size() % 3 != 0) std::abort();
    for (std::uint32_t i : p.indices)
      if (i >= p.positions.size()) std::abort();
    for (const glm::vec3& v : p.positions)
      if (!std::isfinite(v.x + v.y + v.z)) std::abort();
    for (const glm::vec3& n : p.normals)
      if (!(std::fabs(glm::length(n) - 1.0f) < 1e-3f)) std::abort();
    if (p.texture >= 0 &&
        (std::size_t(p.texture) >= asset.textures.size() || asset.textures[std::size_t(p.texture)].rgba.empty()))
      std::abort();
  }
  if (asset.triangleCount() > limits.triangles) std::abort();
  return 0;
}
