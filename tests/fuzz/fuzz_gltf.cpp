// libFuzzer target for the glTF loader (meshAssetFromMemory: tinygltf's parser, the GLB
// container, our accessor, index and node checks, image decoding). Besides "loads or throws
// MeshError", it checks what the renderers rely on in every accepted mesh: each index names a
// vertex, every vertex has a unit normal and a finite position, uvs are per vertex or absent, a
// texture index names a texture with pixels. External files are refused (a fuzzed URI must not
// read the disk) and the limits are small so one input cannot take much memory.
// tinygltf itself (Debian's shared library) is not instrumented, so coverage steers by our code.
// A reproducer goes to tests/data/corpus/gltf/ as NAME.gltf or NAME.glb.
// Not yet in scripts/fuzz_smoke.sh: within ~50,000 executions it reaches a UBSan report inside
// Debian's stb_image (memcpy to a null buffer of length 0 while parsing a malformed PNG chunk,
// stb_image.h:1663), which is stb's, not ours; the CI run would fail on it. Run it by hand.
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
