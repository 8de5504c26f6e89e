// glTF meshes (mesh_asset.h) and their Embree scene (mesh_scene.h), RENDERING.md §10: the same
// triangles from .gltf (external buffer or data: URI) and .glb, node transforms composed, face
// normals where a file has none, the texture filtered as GL_LINEAR, the scene's placement and
// colour override, the scene-file field, and bad files refused with the file and the problem
// named. The mesh scene hits analytic boxes at their analytic distances and lights them by §7.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/raycast/gltf_export.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/mesh_scene.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/tests/support/gltf_files.h"
#include "vvrt/tests/support/gltf_validator.h"
#include "vvrt/tests/support/test_output.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;
using test::GltfFile;
using test::GltfNode;
using test::GltfPrimitive;

fs::path dir() {
  const fs::path d = test::outputDir("raycast") / "meshes";
  fs::create_directories(d);
  return d;
}

GltfFile sphereAndBox() {
  GltfFile f;
  f.meshes.push_back({test::uvSphere(glm::vec3(0.0f), 0.3f, 16, 8)});
  GltfPrimitive box = test::flatBox(glm::vec3(-0.1f), glm::vec3(0.1f));
  box.baseColour = glm::vec4(0.2f, 0.6f, 0.9f, 1.0f);
  f.meshes.push_back({box});
  GltfNode a, b;
  a.mesh = 0;
  b.mesh = 1;
  b.translation = glm::vec3(0.5f, 0.0f, 0.0f);
  f.nodes = {a, b};
  return f;
}

void expectSameTriangles(const MeshAsset& a, const MeshAsset& b) {
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (std::size_t p = 0; p < a.parts.size(); ++p) {
    ASSERT_EQ(a.parts[p].positions.size(), b.parts[p].positions.size());
    ASSERT_EQ(a.parts[p].indices, b.parts[p].indices);
    for (std::size_t i = 0; i < a.parts[p].positions.size(); ++i) {
      EXPECT_EQ(a.parts[p].positions[i], b.parts[p].positions[i]);
      EXPECT_EQ(a.parts[p].normals[i], b.parts[p].normals[i]);
    }
    EXPECT_EQ(a.parts[p].baseColour, b.parts[p].baseColour);
  }
}

TEST(MeshAsset, GltfExternalDataUriAndGlbGiveTheSameTriangles) {
  const GltfFile f = sphereAndBox();
  const fs::path d = dir();
  f.writeGltf((d / "pair.gltf").string(), true);
  f.writeGltf((d / "pair_inline.gltf").string(), false);
  f.writeGlb((d / "pair.glb").string());
  const MeshAsset ext = loadMeshAsset((d / "pair.gltf").string());
  const MeshAsset inl = loadMeshAsset((d / "pair_inline.gltf").string());
  const MeshAsset glb = loadMeshAsset((d / "pair.glb").string());
  EXPECT_EQ(ext.triangleCount(), 16u * 8u * 2u + 12u);
  expectSameTriangles(ext, inl);
  expectSameTriangles(ext, glb);
  // The box was moved by its node and coloured by its material.
  EXPECT_NEAR(ext.parts[1].positions[0].x, 0.4f, 1e-6f);
  EXPECT_NEAR(ext.parts[1].baseColour.y, 0.6f, 1e-6f);
  EXPECT_NEAR(ext.boundsMax().x, 0.6f, 1e-6f);
  EXPECT_NEAR(ext.boundsMin().x, -0.3f, 1e-6f);
}

TEST(MeshAsset, NodeTransformsComposeParentFirstAndMatricesCount) {
  GltfFile f;
  GltfPrimitive tri;
  tri.positions = {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)};
  f.meshes.push_back({tri});
  GltfNode parent, child, viaMatrix;
  parent.translation = glm::vec3(10, 0, 0);
  parent.scale = glm::vec3(2.0f);
  parent.children = {1};
  child.mesh = 0;
  child.rotation = glm::vec4(0.0f, 0.0f, std::sin(glm::radians(45.0f)), std::cos(glm::radians(45.0f)));  // 90° about z
  viaMatrix.mesh = 0;
  viaMatrix.matrix = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -5));
  f.nodes = {parent, child, viaMatrix};
  f.sceneRoots = {0, 2};
  const fs::path path = dir() / "hierarchy.glb";
  f.writeGlb(path.string());
  const MeshAsset a = loadMeshAsset(path.string());
  ASSERT_EQ(a.parts.size(), 2u);
  // world = T(10,0,0)·S(2)·Rz(90°): (1,0,0) → (0,1,0)·2 + (10,0,0).
  EXPECT_NEAR(glm::length(a.parts[0].positions[0] - glm::vec3(10, 2, 0)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(a.parts[0].positions[1] - glm::vec3(8, 0, 0)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(a.parts[0].positions[2] - glm::vec3(10, 0, 2)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(a.parts[1].positions[2] - glm::vec3(0, 0, -4)), 0.0f, 1e-6f);
}

TEST(MeshAsset, AFileWithoutNormalsGetsFaceNormals) {
  GltfFile f;
  f.meshes.push_back({test::flatBox(glm::vec3(-1.0f), glm::vec3(1.0f))});
  f.nodes = {GltfNode{0, {}, {}, {}, {}, {}}};
  const fs::path path = dir() / "box.gltf";
  f.writeGltf(path.string());
  const MeshAsset a = loadMeshAsset(path.string());
  ASSERT_EQ(a.parts.size(), 1u);
  const MeshPart& p = a.parts[0];
  ASSERT_EQ(p.positions.size(), 36u) << "each triangle has vertices of its own";
  for (std::size_t t = 0; t < 12; ++t) {
    const glm::vec3 e1 = p.positions[3 * t + 1] - p.positions[3 * t], e2 = p.positions[3 * t + 2] - p.positions[3 * t];
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 n = p.normals[3 * t + std::size_t(k)];
      EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
      EXPECT_NEAR(glm::dot(n, e1), 0.0f, 1e-6f);
      EXPECT_NEAR(glm::dot(n, e2), 0.0f, 1e-6f);
      // The box's faces are axis aligned: one component ±1.
      EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1.0f, 1e-6f);
    }
  }
}

// glTF allows image/jpeg beside image/png; stb decodes both (quality 100 keeps a flat colour
// within a few levels).
TEST(MeshAsset, JpegTextureIsRead) {
  GltfFile f;
  GltfPrimitive tri;
  tri.positions = {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)};
  tri.uvs = {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1)};
  tri.texture = 0;
  f.meshes.push_back({tri});
  std::vector<std::uint8_t> rgba;
  for (int i = 0; i < 8 * 8; ++i) rgba.insert(rgba.end(), {200, 60, 30, 255});
  f.textures.push_back({8, 8, rgba, 10497, true});
  f.nodes = {GltfNode{0, {}, {}, {}, {}, {}}};
  const fs::path path = dir() / "textured_jpeg.glb";
  f.writeGlb(path.string());
  const MeshAsset a = loadMeshAsset(path.string());
  ASSERT_EQ(a.textures.size(), 1u);
  const glm::vec4 c = a.textures[0].sample(glm::vec2(0.5f));
  EXPECT_NEAR(c.x * 255.0f, 200.0f, 4.0f);
  EXPECT_NEAR(c.y * 255.0f, 60.0f, 4.0f);
  EXPECT_NEAR(c.z * 255.0f, 30.0f, 4.0f);
  EXPECT_EQ(c.w, 1.0f);
}

TEST(MeshAsset, TextureIsReadAndFilteredAsGlLinear) {
  GltfFile f;
  GltfPrimitive quad;
  quad.positions = {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)};
  quad.uvs = {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1)};
  quad.texture = 0;
  f.meshes.push_back({quad});
  f.textures.push_back({2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255}, 10497});
  f.nodes = {GltfNode{0, {}, {}, {}, {}, {}}};
  const fs::path path = dir() / "textured.glb";
  f.writeGlb(path.string());
  const MeshAsset a = loadMeshAsset(path.string());
  ASSERT_EQ(a.textures.size(), 1u);
  ASSERT_EQ(a.parts[0].texture, 0);
  const MeshTexture& t = a.textures[0];
  ASSERT_EQ(t.width, 2);
  // Texel centres give the texel (row 0 first: uv (0.25, 0.25) is the first, red).
  EXPECT_EQ(t.sample(glm::vec2(0.25f, 0.25f)), glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(t.sample(glm::vec2(0.75f, 0.25f)), glm::vec4(0, 1, 0, 1));
  EXPECT_EQ(t.sample(glm::vec2(0.25f, 0.75f)), glm::vec4(0, 0, 1, 1));
  // The middle averages all four; repeat at u = 0 averages the first and last columns.
  EXPECT_NEAR(glm::length(t.sample(glm::vec2(0.5f)) - glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(t.sample(glm::vec2(0.0f, 0.25f)) - glm::vec4(0.5f, 0.5f, 0.0f, 1.0f)), 0.0f, 1e-6f);
  MeshTexture clamped = t;
  clamped.wrapS = TextureWrap::ClampToEdge;
  EXPECT_EQ(clamped.sample(glm::vec2(0.0f, 0.25f)), glm::vec4(1, 0, 0, 1));
  MeshTexture mirrored = t;
  mirrored.wrapS = TextureWrap::MirroredRepeat;
  EXPECT_EQ(mirrored.sample(glm::vec2(-0.25f, 0.25f)), glm::vec4(1, 0, 0, 1));  // the first column mirrored
  EXPECT_EQ(mirrored.sample(glm::vec2(1.25f, 0.25f)), glm::vec4(0, 1, 0, 1));
}

TEST(MeshAsset, PlacementMovesTurnsScalesAndOverridesTheColour) {
  const fs::path path = dir() / "place.glb";
  sphereAndBox().writeGlb(path.string());
  ModelTransform m;
  m.translation = glm::vec3(0, 0, 1);
  m.rotationDegrees = glm::vec3(0, 90, 0);
  m.scale = 2.0f;
  const MeshAsset placed = placeMesh(loadMeshAsset(path.string()), m, glm::vec3(0.9f, 0.1f, 0.1f));
  // The box's centre (0.5, 0, 0): scaled to (1, 0, 0), turned 90° about y to (0, 0, −1), moved to (0, 0, 0).
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const glm::vec3& v : placed.parts[1].positions) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  EXPECT_NEAR(glm::length((lo + hi) * 0.5f), 0.0f, 1e-5f);
  EXPECT_NEAR(hi.x - lo.x, 0.4f, 1e-5f);
  for (const MeshPart& p : placed.parts) {
    EXPECT_EQ(p.baseColour, glm::vec4(0.9f, 0.1f, 0.1f, 1.0f));
    EXPECT_EQ(p.texture, -1);
    for (const glm::vec3& n : p.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  }
}

TEST(MeshAsset, SceneFilesListMeshesStrictlyAndWriteThemBack) {
  const std::string text = R"({"meshes": [{"file": "a.glb", "transform": {"translate": [0, 1, 0], "scale": 0.5},
                                           "colour": [1, 0.5, 0]}, {"file": "/abs/b.gltf"}]})";
  const Scene s = sceneFromJson(text, "s.json", "/base");
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].file, "/base/a.glb");
  EXPECT_EQ(s.meshes[0].transform.translation, glm::vec3(0, 1, 0));
  EXPECT_EQ(s.meshes[0].transform.scale, 0.5f);
  EXPECT_EQ(*s.meshes[0].colour, glm::vec3(1, 0.5f, 0));
  EXPECT_EQ(s.meshes[1].file, "/abs/b.gltf");
  EXPECT_FALSE(s.meshes[1].colour);
  const Scene again = sceneFromJson(sceneToJson(s), "again.json");
  EXPECT_EQ(again.meshes, s.meshes);
  auto refused = [](const std::string& json, const std::string& words) {
    try {
      sceneFromJson(json, "s.json");
      ADD_FAILURE() << "accepted " << json;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused(R"({"meshes": {"file": "a.glb"}})", "field 'meshes' must be an array");
  refused(R"({"meshes": [{"transform": {}}]})", "field 'meshes[0].file' is missing");
  refused(R"({"meshes": [{"file": "a.glb", "colur": [1, 0, 0]}]})", "field 'meshes[0].colur' is not a known field");
  refused(R"({"meshes": [{"file": "a.glb", "colour": [2, 0, 0]}]})",
          "meshes[0].colour' must hold three numbers in [0, 1]");
  refused(R"({"meshes": [{"file": "a.glb", "transform": {"scale": 0}}]})", "meshes[0].transform.scale");
}

// ---- bad files ----------------------------------------------------------------------------

std::string loadError(const fs::path& path, const MeshLimits& limits = {}) {
  try {
    loadMeshAsset(path.string(), limits);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST(MeshAsset, BadFilesAreRefusedNamingTheFileAndTheProblem) {
  const fs::path d = dir();
  GltfFile f = sphereAndBox();
  std::vector<std::uint8_t> bin;
  const nlohmann::json good = f.json(bin);
  auto withBuffer = [&](nlohmann::json j) {
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + GltfFile::base64(bin);
    return j.dump();
  };
  struct Case {
    std::string name, text, words;
  };
  std::vector<Case> cases;
  {
    nlohmann::json j = good;
    j["meshes"][1]["primitives"][0]["indices"] = 0;  // the sphere's positions as indices: floats
    cases.push_back({"float_indices", withBuffer(j), "indices must be unsigned integers"});
  }
  {
    nlohmann::json j = good;
    j["accessors"][0]["count"] = 100000;
    cases.push_back({"long_accessor", withBuffer(j), "runs past the end of its buffer view"});
  }
  {
    nlohmann::json j = good;
    j["meshes"][0]["primitives"][0]["attributes"].erase("POSITION");
    cases.push_back({"no_position", withBuffer(j), "mesh 0 primitive 0 has no POSITION attribute"});
  }
  {
    nlohmann::json j = good;
    j["nodes"][0]["children"] = {0};
    cases.push_back({"cycle", withBuffer(j), "(or a node is its own ancestor)"});
  }
  {
    nlohmann::json j = good;
    j["nodes"][0]["scale"] = {0, 1, 1};
    cases.push_back({"zero_scale", withBuffer(j), "singular transform"});
  }
  cases.push_back({"not_json", "this is not glTF", "cannot read it as glTF 2.0 (.gltf)"});
  cases.push_back({"truncated_glb", std::string("glTF\x02\0\0\0\xff\0\0\0", 12), "cannot read it as glTF 2.0 (.glb)"});
  {
    nlohmann::json j = good;
    j["buffers"][0]["uri"] = "missing.bin";
    cases.push_back({"missing_bin", j.dump(), "missing.bin"});
  }
  {
    nlohmann::json j = good;
    j["scenes"][0]["nodes"] = nlohmann::json::array();
    cases.push_back({"empty", withBuffer(j), "holds no triangles"});
  }
  {
    nlohmann::json j = good;
    j["scenes"][0]["nodes"] = {7};
    cases.push_back({"missing_node", withBuffer(j), "node 7 does not exist"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path path = d / ("bad_" + c.name + ".gltf");
    writeText(path, c.text);
    const std::string error = loadError(path);
    EXPECT_NE(error.find(path.string()), std::string::npos) << error;
    EXPECT_NE(error.find(c.words), std::string::npos) << error;
  }
  // Limits: triangles, texture size, file size, external files.
  const fs::path glb = d / "limits.glb";
  f.textures.push_back({64, 64, std::vector<std::uint8_t>(64 * 64 * 4, 128), 10497});
  f.meshes[0][0].texture = 0;
  f.writeGlb(glb.string());
  MeshLimits few;
  few.triangles = 100;
  EXPECT_NE(loadError(glb, few).find("more than the limit of 100 triangles"), std::string::npos) << loadError(glb, few);
  MeshLimits small;
  small.textureSide = 32;
  EXPECT_NE(loadError(glb, small).find("image 0 is 64x64, outside the limit of 1..32 a side"), std::string::npos)
      << loadError(glb, small);
  MeshLimits tiny;
  tiny.fileBytes = 1000;
  EXPECT_NE(loadError(glb, tiny).find("more than the limit of 1000"), std::string::npos) << loadError(glb, tiny);
  const fs::path external = d / "external.gltf";
  sphereAndBox().writeGltf(external.string(), true);
  MeshLimits closed;
  closed.externalFiles = false;
  EXPECT_NE(loadError(external, closed).find("which this load does not allow"), std::string::npos)
      << loadError(external, closed);
  EXPECT_NE(loadError(d / "no_such.glb").find("no such mesh file"), std::string::npos);
}

// The fuzz target's corpus (tests/data/corpus/gltf, tests/fuzz/make_gltf_corpus.py): the seeds
// load, the hostile files are refused as MeshError, nothing else escapes.
TEST(MeshAsset, EveryCorpusFileLoadsOrIsRefused) {
  const fs::path corpus = fs::path(VVRT_TEST_DATA) / "corpus" / "gltf";
  std::size_t seeds = 0, refused = 0;
  for (const auto& entry : fs::directory_iterator(corpus)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    MeshLimits limits;
    limits.externalFiles = false;
    const std::string name = entry.path().filename().string();
    try {
      const MeshAsset a = meshAssetFromMemory(bytes.data(), bytes.size(), name, "", limits);
      EXPECT_GT(a.triangleCount(), 0u) << name;
      EXPECT_EQ(name.rfind("seed_", 0), 0u) << name << " was expected to be refused";
      ++seeds;
    } catch (const MeshError& e) {
      EXPECT_NE(name.rfind("seed_", 0), 0u) << name << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(name + ": ", 0), 0u) << e.what();
      ++refused;
    }
  }
  EXPECT_GE(seeds, 4u);
  EXPECT_GE(refused, 4u);
}

// The glTF writer (gltf_export.h): what it writes reads back through our own loader with the
// shapes, places and colours it was given, instanced (EXT_mesh_gpu_instancing, which the loader
// expands) and baked alike, and passes the Khronos validator.
GltfExport exampleExport(bool instancing) {
  GltfExportOptions o;
  o.instancing = instancing;
  GltfExport out(o);
  std::vector<GltfTrs> samples(3);
  for (int i = 0; i < 3; ++i) {
    samples[std::size_t(i)].translation = glm::vec3(float(i), 0.0f, 0.0f);
    samples[std::size_t(i)].scale = glm::vec3(0.1f);
  }
  out.addInstances("samples", GltfShape::Sphere, samples, glm::vec4(1.0f, 0.5f, 0.0f, 1.0f), true);
  GltfTrs ray;  // the unit cylinder's +Z turned onto +Y, 2 long
  ray.rotation = glm::quat(glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(0.0f, 1.0f, 0.0f));
  ray.scale = glm::vec3(0.01f, 0.01f, 2.0f);
  out.addInstances("ray", GltfShape::Cylinder, {ray}, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f), true);
  out.addTriangles("pixel", {{0, 0, -1}, {1, 0, -1}, {1, 1, -1}, {0, 1, -1}}, {}, {0, 1, 2, 0, 2, 3},
                   glm::vec4(0.0f, 0.0f, 1.0f, 0.8f), false);
  out.addLines("edges", {{0, 0, 0}, {0, 0, 3}}, glm::vec4(1.0f));
  out.addCamera("virtual camera", {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30.0f, 1.0f);
  return out;
}

std::size_t unitTriangles(GltfShape shape) {
  GltfExport one;
  one.addInstances("one", shape, {GltfTrs{}}, glm::vec4(1.0f), true);
  return one.counts().triangles;
}

TEST(GltfExport, InstancedAndBakedFilesReadBackWithTheirShapesPlacesAndColours) {
  const std::size_t sphere = unitTriangles(GltfShape::Sphere), cylinder = unitTriangles(GltfShape::Cylinder);
  ASSERT_GT(sphere, 100u);
  ASSERT_GT(cylinder, 10u);
  std::size_t instancedBytes = 0, bakedBytes = 0;
  for (bool instancing : {true, false}) {
    SCOPED_TRACE(instancing ? "instanced" : "baked");
    const GltfExport out = exampleExport(instancing);
    const GltfExportCounts n = out.counts();
    EXPECT_EQ(n.instances, 4u);
    EXPECT_EQ(n.instancedNodes, instancing ? 1u : 0u);  // one sphere family; the single ray needs none
    EXPECT_EQ(n.lineSegments, 1u);
    EXPECT_EQ(n.cameras, 1u);
    EXPECT_EQ(n.materials, 4u);
    EXPECT_EQ(n.triangles, (instancing ? sphere : 3 * sphere) + cylinder + 2);
    (instancing ? instancedBytes : bakedBytes) = n.bufferBytes;
    const std::string glb = out.glb();
    const MeshAsset back =
        meshAssetFromMemory(reinterpret_cast<const std::uint8_t*>(glb.data()), glb.size(), "export.glb", "");
    // Lines are no surface: the loader keeps the triangles, every instance placed.
    EXPECT_EQ(back.triangleCount(), 3 * sphere + cylinder + 2);
    EXPECT_NEAR(back.boundsMin().x, -0.1f, 1e-5f);
    EXPECT_NEAR(back.boundsMax().x, 2.1f, 1e-5f);
    EXPECT_NEAR(back.boundsMax().y, 2.0f, 1e-5f);  // the ray's far end: rotation and scale applied
    EXPECT_NEAR(back.boundsMin().z, -1.0f, 1e-5f);
    // Colours are stored linear (glTF's), alpha as given; the loader reads the factors as stored.
    const glm::vec4 orange(1.0f, GltfExport::linearFromDisplay(128.0f / 255.0f), 0.0f, 1.0f);
    std::size_t orangeTriangles = 0, pixelTriangles = 0;
    for (const MeshPart& p : back.parts) {
      if (glm::length(p.baseColour - orange) < 1e-6f) orangeTriangles += p.triangleCount();
      if (glm::length(p.baseColour - glm::vec4(0.0f, 0.0f, 1.0f, 204.0f / 255.0f)) < 1e-6f)
        pixelTriangles += p.triangleCount();
    }
    EXPECT_EQ(orangeTriangles, 3 * sphere);
    EXPECT_EQ(pixelTriangles, 2u);
    const fs::path path = dir() / (instancing ? "export_instanced.glb" : "export_baked.glb");
    out.write(path.string());
    if (!instancing) continue;  // the baked layout is validated by the CLI's export test (one node start each)
    const test::GltfValidation v = test::validateGltf(path.string());
    if (!v.ran) {
      std::cout << "[  SKIPPED ] the glTF-Validator part: " << v.report << "\n";
      continue;
    }
    EXPECT_EQ(v.exitCode, 0) << v.report;
    EXPECT_NE(v.report.find(" 0 errors, 0 warnings"), std::string::npos) << v.report;
  }
  EXPECT_LT(instancedBytes, bakedBytes);
}

// The validator check can fail: a file naming a mesh it lacks is an error for it.
TEST(GltfExport, TheValidatorReportsABrokenFileAsAnError) {
  const fs::path bad = dir() / "validator_bad.gltf";
  std::ofstream(bad) << R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 5}]})";
  const test::GltfValidation v = test::validateGltf(bad.string());
  if (!v.ran) GTEST_SKIP() << v.report;
  EXPECT_EQ(v.exitCode, 1) << v.report;
  EXPECT_NE(v.report.find("1 errors"), std::string::npos) << v.report;
}

TEST(GltfExport, BakingPastTheBufferLimitIsRefusedWithAMessage) {
  GltfExportOptions o;
  o.instancing = false;
  o.maxBufferBytes = 1 << 20;
  GltfExport out(o);
  const std::vector<GltfTrs> many(2000);
  try {
    out.addInstances("samples", GltfShape::Sphere, many, glm::vec4(1.0f), true);
    FAIL() << "2000 baked spheres fit 1 MiB";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit of 1 MiB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("instancing on"), std::string::npos) << e.what();
  }
  GltfExport instanced;  // the same as instances: 40 bytes each
  instanced.addInstances("samples", GltfShape::Sphere, many, glm::vec4(1.0f), true);
  EXPECT_LT(instanced.counts().bufferBytes, std::size_t(1) << 20);
}

TEST(GltfExport, TexturedMeshesKeepTheirTextureAndFactorsAsRead) {
  GltfFile f;
  GltfPrimitive quad;
  quad.positions = {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)};
  quad.uvs = {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1)};
  quad.texture = 0;
  quad.baseColour = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  f.meshes.push_back({quad});
  f.textures.push_back({2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255}, 33071});
  f.nodes = {GltfNode{0, {}, {}, {}, {}, {}}};
  const fs::path path = dir() / "textured_for_export.glb";
  f.writeGlb(path.string());
  const MeshAsset a = loadMeshAsset(path.string());
  GltfExport out;
  out.addMesh(a, "textured");
  const std::string glb = out.glb();
  const MeshAsset b = meshAssetFromMemory(reinterpret_cast<const std::uint8_t*>(glb.data()), glb.size(), "export", "");
  expectSameTriangles(a, b);
  ASSERT_EQ(b.textures.size(), 1u);
  EXPECT_EQ(b.textures[0].rgba, a.textures[0].rgba);
  EXPECT_EQ(b.textures[0].wrapS, TextureWrap::ClampToEdge);
  ASSERT_EQ(b.parts[0].uvs.size(), 3u);
  EXPECT_EQ(b.parts[0].uvs[1], glm::vec2(1, 0));
}

// The assets the project makes (scripts/make_mesh_assets.py, committed with its output) load
// through the same path as --mesh, with the shapes the script promises.
TEST(MeshAsset, TheBundledAssetsLoadAreWhatTheScriptWritesAndPassTheValidator) {
  const fs::path assets = fs::path(VVRT_SOURCE_DIR) / "assets" / "meshes";
  const MeshAsset plinth = loadMeshAsset((assets / "plinth.glb").string());
  EXPECT_NEAR(plinth.boundsMax().y, 0.9f, 1e-6f);
  EXPECT_NEAR(plinth.boundsMin().y, 0.0f, 1e-6f);
  EXPECT_NEAR(plinth.boundsMax().x - plinth.boundsMin().x, 0.6f, 1e-6f);
  EXPECT_EQ(plinth.triangleCount(), 20u);
  const MeshAsset floor = loadMeshAsset((assets / "floor.glb").string());
  EXPECT_NEAR(floor.boundsMax().x - floor.boundsMin().x, 6.0f, 1e-6f);
  EXPECT_EQ(floor.boundsMax().y, 0.0f);
  ASSERT_EQ(floor.textures.size(), 1u);
  EXPECT_EQ(floor.parts[0].texture, 0);
  const MeshAsset controller = loadMeshAsset((assets / "controller.glb").string());
  EXPECT_EQ(controller.parts.size(), 2u);
  EXPECT_LT(glm::length(controller.boundsMax() - controller.boundsMin()), 0.25f);
  // The committed files are the script's output, byte for byte.
  if (std::system("python3 --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "python3 is not installed";
  const fs::path fresh = dir() / "assets";
  const std::string command = "python3 " + (fs::path(VVRT_SOURCE_DIR) / "scripts" / "make_mesh_assets.py").string() +
                              " " + fresh.string() + " >/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* name : {"plinth.glb", "floor.glb", "controller.glb"}) {
    std::ifstream a(assets / name, std::ios::binary), b(fresh / name, std::ios::binary);
    const std::string committed((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
    const std::string written((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    EXPECT_EQ(committed, written) << name << " differs from what scripts/make_mesh_assets.py writes";
  }
  // And they are valid glTF for the Khronos validator (all three in one node start).
  std::vector<std::string> files;
  for (const char* name : {"plinth.glb", "floor.glb", "controller.glb"}) files.push_back((assets / name).string());
  const test::GltfValidation v = test::validateGltf(files);
  if (!v.ran) GTEST_SKIP() << v.report;
  EXPECT_EQ(v.exitCode, 0) << v.report;
  std::size_t clean = 0;
  for (std::size_t at = 0; (at = v.report.find(": 0 errors, 0 warnings", at)) != std::string::npos; ++at) ++clean;
  EXPECT_EQ(clean, 3u) << v.report;
}

// ---- the Embree scene -------------------------------------------------------------------------

TEST(MeshScene, HitsBoxesAtTheirDistanceAndLightsThemByBlinnPhong) {
  GltfFile f;
  GltfPrimitive box = test::flatBox(glm::vec3(-0.25f), glm::vec3(0.25f));
  box.baseColour = glm::vec4(0.8f, 0.4f, 0.2f, 1.0f);
  f.meshes.push_back({box});
  f.nodes = {GltfNode{0, {}, {}, {}, {}, {}}};
  const fs::path path = dir() / "scene_box.glb";
  f.writeGlb(path.string());
  std::vector<MeshAsset> meshes{loadMeshAsset(path.string())};
  const MeshScene scene(meshes);
  EXPECT_EQ(scene.triangleCount(), 12u);
  // Head on from +z: t = 2 − 0.25, normal along the ray: G = c·(ka + kd) + ks.
  const MeshHit h = scene.intersect(glm::vec3(0.05f, 0.03f, 2.0f), glm::vec3(0, 0, -1));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t, 1.75f, 1e-6f);
  RenderSettings s;
  const glm::vec3 G = scene.colourAt(h, glm::vec3(0.05f, 0.03f, 2.0f), glm::vec3(0, 0, -1), s);
  EXPECT_NEAR(glm::length(G - (glm::vec3(0.8f, 0.4f, 0.2f) * (s.ambient + s.diffuse) + glm::vec3(s.specular))), 0.0f,
              1e-6f);
  // From inside: the back face of the far side (two-sided), t = 0.25.
  const MeshHit inside = scene.intersect(glm::vec3(0.0f), glm::vec3(1, 0, 0));
  ASSERT_TRUE(inside.hit);
  EXPECT_NEAR(inside.t, 0.25f, 1e-6f);
  // tMin beyond the box: nothing.
  EXPECT_FALSE(scene.intersect(glm::vec3(0, 0, 2), glm::vec3(0, 0, -1), 3.0f).hit);
  // A point light off to the side dims the face by |N·L|.
  s.pointLight = glm::vec3(2.0f, 0.03f, 0.25f);
  const glm::vec3 side = scene.colourAt(h, glm::vec3(0.05f, 0.03f, 2.0f), glm::vec3(0, 0, -1), s);
  EXPECT_LT(side.x, G.x - 0.3f);

  // The layer: a pixel's distance is the analytic one along its ray.
  Camera camera;
  camera.eye = glm::vec3(0.0f, 0.0f, 2.0f);
  camera.target = glm::vec3(0.0f);
  camera.fovDegrees = 30.0f;
  const MeshLayer layer = scene.layer(camera, 32, 32, RenderSettings{}, 2);
  std::size_t expectedHits = 0;
  for (int py = 0; py < 32; ++py) {
    for (int px = 0; px < 32; ++px) {
      glm::vec3 o, D;
      Tracer::pixelRay(camera, 32, 32, px, py, o, D);
      const float t = (2.0f - 0.25f) / -D.z;  // the front face z = 0.25
      const glm::vec3 p = o + D * t;
      const std::size_t i = std::size_t(py) * 32 + std::size_t(px);
      if (std::abs(p.x) < 0.2499f && std::abs(p.y) < 0.2499f) {
        ++expectedHits;
        EXPECT_NEAR(layer.distance[i], t, 1e-5f);
      } else if (std::abs(p.x) > 0.2501f || std::abs(p.y) > 0.2501f) {
        EXPECT_TRUE(std::isinf(layer.distance[i]));
      }
    }
  }
  EXPECT_GT(expectedHits, 50u);
  EXPECT_NEAR(double(layer.hits), double(expectedHits), 8.0);
  // With a near cut past the front face the rays hit the back face instead.
  camera.nearCut = 2.0f;
  const MeshLayer cut = scene.layer(camera, 32, 32, RenderSettings{}, 1);
  EXPECT_NEAR(cut.distance[16 * 32 + 16], 2.25f, 1e-3f);
}

}  // namespace
}  // namespace vvrt
