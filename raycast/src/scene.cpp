// Scene files: strict JSON in (unknown fields and wrong types name the field), JSON out.
#include "vvrt/raycast/scene.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "json_input.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt {

using nlohmann::json;

namespace {

// The scene's reader: the shared strict one (json_input.h) with floats, vectors and integer
// triples.
class ObjectReader : public json_input::ObjectReader {
 public:
  ObjectReader(const json& object, std::string where, std::string path)
      : json_input::ObjectReader(object, std::move(where), std::move(path), "the scene") {}

  void number(const std::string& key, float& out) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_number()) fail(field(key), "must be a number");
    out = v.get<float>();
    if (!std::isfinite(out)) fail(field(key), "must be a finite number within float range (about ±3.4e38)");
  }
  // A number in [lo, hi] (docs/limits.md); the range is in the message.
  void number(const std::string& key, float& out, float lo, float hi) {
    if (!has(key)) return;
    number(key, out);
    if (!(out >= lo && out <= hi))
      fail(field(key), "must be from " + text(lo) + " to " + text(hi) + ", got " + text(out));
  }
  static std::string text(float v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", double(v));
    return buffer;
  }
  // N numbers, each finite and of magnitude at most `maxMagnitude`.
  template <int N>
  void vector(const std::string& key, glm::vec<N, float>& out, float maxMagnitude = 3.4e38f) {
    if (!has(key)) return;
    const json& v = at(key);
    const std::string shape = "must be an array of " + std::to_string(N) + " numbers";
    if (!v.is_array() || v.size() != std::size_t(N)) fail(field(key), shape);
    for (int i = 0; i < N; ++i) {
      if (!v[std::size_t(i)].is_number()) fail(field(key), shape);
      out[i] = v[std::size_t(i)].get<float>();
      if (!std::isfinite(out[i]) || std::fabs(out[i]) > maxMagnitude) {
        fail(field(key), "must hold finite numbers of magnitude at most " + text(maxMagnitude));
      }
    }
  }
  // 3 integers, each in [lo, hi].
  void integers(const std::string& key, glm::ivec3& out, int lo, int hi) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_array() || v.size() != 3) fail(field(key), "must be an array of 3 integers");
    for (std::size_t i = 0; i < 3; ++i)
      out[int(i)] = checkedInteger(v[i], field(key) + "[" + std::to_string(i) + "]", lo, hi);
  }
  ObjectReader object(const std::string& key) { return ObjectReader(at(key), where(), field(key)); }
};

using json_input::resolvePath;

json vec(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

void readCamera(ObjectReader r, Camera& c) {
  r.vector("eye", c.eye, kMaxCoordinate);
  r.vector("target", c.target, kMaxCoordinate);
  r.vector("up", c.up, kMaxCoordinate);
  r.number("fov", c.fovDegrees);
  r.number("near", c.nearCut, 0.0f, kMaxCoordinate);
  r.finish();
}

json cameraJson(const Camera& c) {
  json j{{"eye", vec(c.eye)}, {"target", vec(c.target)}, {"up", vec(c.up)}, {"fov", c.fovDegrees}};
  if (c.nearCut > 0.0f) j["near"] = c.nearCut;  // written when set: scenes without one stay as they were
  return j;
}

// "clip": {"planes": [[nx, ny, nz, c], ...], "box": {"min": [...], "max": [...], "rotate_degrees": [...]}}
void readClip(ObjectReader r, RenderSettings& rs) {
  if (r.has("planes")) {
    const json& planes = r.at("planes");
    const std::string field = r.field("planes");
    const std::string shape = "must be an array of planes [nx, ny, nz, c] (keeping nx·x + ny·y + nz·z <= c)";
    if (!planes.is_array()) r.fail(field, shape);
    if (planes.size() > std::size_t(kMaxClipPlanes)) {
      r.fail(field, "holds " + std::to_string(planes.size()) + " planes; at most " + std::to_string(kMaxClipPlanes));
    }
    rs.clipPlanes.clear();
    for (std::size_t i = 0; i < planes.size(); ++i) {
      const std::string name = field + "[" + std::to_string(i) + "]";
      const json& p = planes[i];
      if (!p.is_array() || p.size() != 4) r.fail(name, shape);
      float v[4] = {};
      for (std::size_t k = 0; k < 4; ++k) {
        if (!p[k].is_number()) r.fail(name, shape);
        v[k] = p[k].get<float>();
        if (!std::isfinite(v[k]) || std::fabs(v[k]) > kMaxCoordinate) {
          r.fail(name, "must hold finite numbers of magnitude at most " + ObjectReader::text(kMaxCoordinate));
        }
      }
      if (v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) r.fail(name, "has a zero normal (it must give a direction)");
      rs.clipPlanes.push_back(ClipPlane{glm::vec3(v[0], v[1], v[2]), v[3]});
    }
  }
  if (r.has("box")) {
    ObjectReader b = r.object("box");
    ClipBox box;
    const bool complete = b.has("min") && b.has("max");
    b.vector("min", box.min, kMaxCoordinate);
    b.vector("max", box.max, kMaxCoordinate);
    b.vector("rotate_degrees", box.rotationDegrees, kMaxCoordinate);
    b.finish();
    if (!complete) b.fail(r.field("box"), "needs both 'min' and 'max'");
    if (!(box.min.x < box.max.x && box.min.y < box.max.y && box.min.z < box.max.z)) {
      b.fail(b.field("max"), "must be above min on every axis (an inverted or flat box keeps nothing)");
    }
    rs.clipBox = box;
  }
  r.finish();
}

json clipJson(const RenderSettings& rs) {
  json planes = json::array();
  for (const ClipPlane& p : rs.clipPlanes) planes.push_back({p.normal.x, p.normal.y, p.normal.z, p.offset});
  json j{{"planes", planes}};
  if (rs.clipBox) {
    j["box"] = {{"min", vec(rs.clipBox->min)},
                {"max", vec(rs.clipBox->max)},
                {"rotate_degrees", vec(rs.clipBox->rotationDegrees)}};
  }
  return j;
}

}  // namespace

void VirtualScreen::validate() const {
  if (width < 1 || height < 1 || width > kMaxVirtualScreenPixels || height > kMaxVirtualScreenPixels) {
    throw SceneError("virtual screen: pixels must be 1..64 each way, got " + std::to_string(width) + "x" +
                     std::to_string(height));
  }
  if (!(screenDistance > 0.0f) || !std::isfinite(screenDistance))
    throw SceneError("virtual screen: distance must be positive");
  if (supersample < 1 || supersample > kMaxSupersample)
    throw SceneError("virtual screen: supersample must be 1..3 (k×k rays per pixel), got " +
                     std::to_string(supersample));
  if (width * height * supersample * supersample > kMaxVirtualScreenRays) {
    throw SceneError("virtual screen: " + std::to_string(width) + "x" + std::to_string(height) + " pixels at " +
                     std::to_string(supersample) + "x" + std::to_string(supersample) + " rays each are more than " +
                     std::to_string(kMaxVirtualScreenRays) + " rays (64x64 at supersample 1, 32x32 at 2, 21x21 at 3)");
  }
  camera.validate();
}

void Scene::validate() const {
  render.validate();
  camera.validate();
  model.validate();
  virtualScreen.validate();
  if (imageSize.x < 1 || imageSize.y < 1 || imageSize.x > kMaxImageSide || imageSize.y > kMaxImageSide) {
    throw SceneError("image size must be between 1x1 and 16384x16384");
  }
}

Scene sceneFromJson(const std::string& text, const std::string& where, const std::string& baseDir) {
  const json root = json_input::parse(text, where);
  Scene s;
  ObjectReader r(root, where, "");
  if (r.has("version") && !(r.at("version").is_number_integer() && r.at("version") == 1)) {
    r.fail("version", "must be 1 (this build reads scene format 1), got " + r.at("version").dump());
  }

  if (r.has("volume")) {
    ObjectReader v = r.object("volume");
    v.string("source", s.volume.source);
    s.volume.source = resolvePath(s.volume.source, baseDir);
    if (v.has("dims")) {
      glm::ivec3 d(0);
      v.integers("dims", d, 1, kMaxVolumeSide);
      if (s.volume.source.rfind("builtin:", 0) == 0) s.volume.builtinDims = d;
      else s.volume.hints.dims = d;
    }
    if (v.has("dtype")) {
      std::string t;
      v.string("dtype", t);
      DType dt;
      if (!parseDType(t, dt)) v.fail(v.field("dtype"), "must be uint8, uint16, int16 or float32");
      s.volume.hints.dtype = dt;
    }
    if (v.has("endian")) {
      std::string e;
      v.string("endian", e);
      if (e != "little" && e != "big") v.fail(v.field("endian"), "must be \"little\" or \"big\"");
      s.volume.hints.bigEndian = e == "big";
    }
    if (v.has("spacing")) {
      glm::vec3 sp(1.0f);
      v.vector("spacing", sp);
      if (!(sp.x > 0 && sp.y > 0 && sp.z > 0)) v.fail(v.field("spacing"), "must be positive");
      s.volume.hints.spacing = sp;
    }
    if (v.has("range")) {
      glm::vec2 range(0.0f);
      v.vector("range", range);
      s.volume.hints.valueRange = range;
    }
    if (v.has("series")) {
      // Which DICOM series of a folder (its Series Instance UID); checked when it is loaded.
      std::string uid;
      v.string("series", uid);
      if (uid.empty()) v.fail(v.field("series"), "must be a Series Instance UID, not empty");
      s.volume.hints.series = uid;
    }
    if (v.has("frame")) {
      // Which volume of a 4-D file; checked against the file when it is loaded.
      int frame = 0;
      v.integer("frame", frame, 0, kMaxVolumeFrame);
      s.volume.hints.frame = frame;
    }
    v.finish();
  }

  if (r.has("transfer_function")) {
    ObjectReader t = r.object("transfer_function");
    // The form is decided before anything is loaded, so two forms are reported as such rather
    // than as a problem with the file one of them names.
    const int forms = int(t.has("preset")) + int(t.has("file")) + int(t.has("points"));
    if (forms != 1) t.fail("transfer_function", "must have exactly one of 'points', 'preset' or 'file'");
    t.finish();
    if (t.has("preset")) {
      std::string name;
      t.string("preset", name);
      s.transferFunction = TransferFunction::preset(name);
    } else if (t.has("file")) {
      std::string file;
      t.string("file", file);
      s.transferFunction = TransferFunction::fromFile(resolvePath(file, baseDir));
    } else {
      // The depth was bounded by json_input::parse, so dumping the value again is safe.
      s.transferFunction =
          TransferFunction::fromJson(json{{"points", t.at("points")}}.dump(), where + " (transfer_function)");
    }
  }

  if (r.has("render")) {
    ObjectReader g = r.object("render");
    RenderSettings& rs = s.render;
    if (g.has("compositing")) {
      std::string c;
      g.string("compositing", c);
      if (!parseCompositing(c, rs.compositing))
        g.fail(g.field("compositing"), "must be accumulate, average, maximum or first");
    }
    g.number("step", rs.stepVoxels, 1e-30f, 3.4e38f);
    g.boolean("early_termination", rs.earlyTermination);
    g.number("cutoff", rs.opacityCutoff, 0.0f, 1.0f);
    g.number("iso", rs.isoValue, 0.0f, 1.0f);
    g.boolean("lighting", rs.lighting);
    g.boolean("opacity_correction", rs.opacityCorrection);
    g.vector("background", rs.background);
    // Bounded so that colour × coefficient sums stay far from float overflow (a NaN pixel).
    g.number("ambient", rs.ambient, 0.0f, kMaxLightCoefficient);
    g.number("diffuse", rs.diffuse, 0.0f, kMaxLightCoefficient);
    g.number("specular", rs.specular, 0.0f, kMaxLightCoefficient);
    g.number("shininess", rs.shininess, 1e-3f, kMaxShininess);
    if (g.has("point_light")) {
      glm::vec3 p(0.0f);
      g.vector("point_light", p, kMaxCoordinate);
      rs.pointLight = p;
    }
    g.integer("max_segments", rs.maxSegments, 1, kMaxSegmentsLimit);
    g.boolean("skip_empty_space", rs.skipEmptySpace);
    g.boolean("jitter", rs.jitter);
    g.finish();
  }

  if (r.has("clip")) readClip(r.object("clip"), s.render);

  if (r.has("camera")) readCamera(r.object("camera"), s.camera);

  if (r.has("up")) {
    // "+z" / "-y" (an axis) or [x, y, z] (any non-zero world direction; up_axis.h).
    const json& u = r.at("up");
    static const char* kAxes[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    bool found = false;
    if (u.is_string()) {
      for (int i = 0; i < 6; ++i) {
        if (u.get<std::string>() != kAxes[i]) continue;
        glm::vec3 v(0.0f);
        v[i / 2] = i % 2 ? -1.0f : 1.0f;
        s.up = v;
        found = true;
      }
      if (!found)
        r.fail("up", "must be one of \"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\" or [x, y, z], got " + u.dump());
    } else {
      glm::vec3 v(0.0f);
      r.vector("up", v, kMaxCoordinate);
      if (!(glm::length(v) > 1e-6f)) r.fail("up", "must not be the zero vector");
      s.up = glm::normalize(v);
    }
  }

  if (r.has("image")) {
    ObjectReader im = r.object("image");
    im.integer("width", s.imageSize.x, 1, kMaxImageSide);
    im.integer("height", s.imageSize.y, 1, kMaxImageSide);
    im.finish();
  }

  if (r.has("model")) {
    ObjectReader m = r.object("model");
    m.vector("translate", s.model.translation, kMaxCoordinate);
    m.vector("rotate_degrees", s.model.rotationDegrees, kMaxCoordinate);
    m.number("scale", s.model.scale, 1e-6f, 1e6f);
    m.finish();
  }

  if (r.has("meshes")) {
    const json& list = r.at("meshes");
    const std::string field = r.field("meshes");
    if (!list.is_array())
      r.fail(field, "must be an array of meshes {\"file\": ..., \"transform\": {...}, \"colour\": [r, g, b]}");
    if (list.size() > std::size_t(kMaxSceneMeshes)) {
      r.fail(field, "holds " + std::to_string(list.size()) + " meshes; at most " + std::to_string(kMaxSceneMeshes));
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      ObjectReader m(list[i], where, field + "[" + std::to_string(i) + "]");
      MeshPlacement mesh;
      if (!m.has("file")) m.fail(m.field("file"), "is missing (the glTF file, .gltf or .glb)");
      m.string("file", mesh.file);
      if (mesh.file.empty()) m.fail(m.field("file"), "must not be empty");
      mesh.file = resolvePath(mesh.file, baseDir);
      if (m.has("transform")) {
        ObjectReader t = m.object("transform");
        t.vector("translate", mesh.transform.translation, kMaxCoordinate);
        t.vector("rotate_degrees", mesh.transform.rotationDegrees, kMaxCoordinate);
        t.number("scale", mesh.transform.scale, 1e-6f, 1e6f);
        t.finish();
      }
      if (m.has("colour")) {
        glm::vec3 c(1.0f);
        m.vector("colour", c);
        if (!(c.x >= 0.0f && c.y >= 0.0f && c.z >= 0.0f && c.x <= 1.0f && c.y <= 1.0f && c.z <= 1.0f))
          m.fail(m.field("colour"), "must hold three numbers in [0, 1]");
        mesh.colour = c;
      }
      m.finish();
      s.meshes.push_back(mesh);
    }
  }

  if (r.has("virtual_screen")) {
    ObjectReader vs = r.object("virtual_screen");
    vs.integer("width", s.virtualScreen.width, 1, kMaxVirtualScreenPixels);
    vs.integer("height", s.virtualScreen.height, 1, kMaxVirtualScreenPixels);
    vs.number("distance", s.virtualScreen.screenDistance, 1e-6f, kMaxCoordinate);
    vs.integer("supersample", s.virtualScreen.supersample, 1, kMaxSupersample);
    if (vs.has("camera")) readCamera(vs.object("camera"), s.virtualScreen.camera);
    vs.finish();
  }
  r.finish();

  try {
    s.validate();
  } catch (const SceneError& e) {
    throw SceneError(where + ": " + e.what());
  }
  return s;
}

Scene loadScene(const std::string& path) {
  const std::string text = json_input::readFile(path, "scene file");
  const std::string base = std::filesystem::path(path).parent_path().string();
  return sceneFromJson(text, path, base.empty() ? "." : base);
}

std::string sceneToJson(const Scene& s) {
  json j;
  j["version"] = 1;
  json v{{"source", s.volume.source}};
  if (s.volume.builtinDims.x > 0) v["dims"] = {s.volume.builtinDims.x, s.volume.builtinDims.y, s.volume.builtinDims.z};
  const auto& h = s.volume.hints;
  if (h.dims) v["dims"] = {h.dims->x, h.dims->y, h.dims->z};
  if (h.dtype) v["dtype"] = toString(*h.dtype);
  if (h.bigEndian) v["endian"] = *h.bigEndian ? "big" : "little";
  if (h.spacing) v["spacing"] = vec(*h.spacing);
  if (h.valueRange) v["range"] = {h.valueRange->x, h.valueRange->y};
  if (h.frame) v["frame"] = *h.frame;
  if (h.series) v["series"] = *h.series;
  j["volume"] = v;
  j["transfer_function"] = json::parse(s.transferFunction.toJson());
  const RenderSettings& rs = s.render;
  json g{{"compositing", toString(rs.compositing)},
         {"step", rs.stepVoxels},
         {"early_termination", rs.earlyTermination},
         {"cutoff", rs.opacityCutoff},
         {"iso", rs.isoValue},
         {"lighting", rs.lighting},
         {"opacity_correction", rs.opacityCorrection},
         {"background", vec(rs.background)},
         {"ambient", rs.ambient},
         {"diffuse", rs.diffuse},
         {"specular", rs.specular},
         {"shininess", rs.shininess},
         {"max_segments", rs.maxSegments},
         {"skip_empty_space", rs.skipEmptySpace},
         {"jitter", rs.jitter}};
  if (rs.pointLight) g["point_light"] = vec(*rs.pointLight);
  j["render"] = g;
  // Written when there is clipping: scenes without it stay as they were.
  if (!rs.clipPlanes.empty() || rs.clipBox) j["clip"] = clipJson(rs);
  j["camera"] = cameraJson(s.camera);
  if (s.up) j["up"] = vec(*s.up);  // written when set: without it the volume decides
  j["image"] = {{"width", s.imageSize.x}, {"height", s.imageSize.y}};
  j["model"] = {{"translate", vec(s.model.translation)},
                {"rotate_degrees", vec(s.model.rotationDegrees)},
                {"scale", s.model.scale}};
  j["virtual_screen"] = {{"width", s.virtualScreen.width},
                         {"height", s.virtualScreen.height},
                         {"distance", s.virtualScreen.screenDistance},
                         {"supersample", s.virtualScreen.supersample},
                         {"camera", cameraJson(s.virtualScreen.camera)}};
  // Written when there are meshes: scenes without them stay as they were.
  if (!s.meshes.empty()) {
    json meshes = json::array();
    for (const MeshPlacement& m : s.meshes) {
      json e{{"file", m.file},
             {"transform",
              {{"translate", vec(m.transform.translation)},
               {"rotate_degrees", vec(m.transform.rotationDegrees)},
               {"scale", m.transform.scale}}}};
      if (m.colour) e["colour"] = vec(*m.colour);
      meshes.push_back(e);
    }
    j["meshes"] = meshes;
  }
  return j.dump(2) + "\n";
}

void saveScene(const std::string& path, const Scene& scene) { writeFileAtomic(path, sceneToJson(scene)); }

Volume loadSceneVolume(const VolumeSource& source, const VolumeLoadOptions& options) {
  if (source.source.rfind("builtin:", 0) == 0) {
    if (source.hints.frame && *source.hints.frame != 0) {
      throw VolumeError(source.source + ": volume.frame " + std::to_string(*source.hints.frame) +
                        " is out of range: a builtin volume has only volume 0");
    }
    Volume v = makeBuiltinVolume(source.source.substr(8), source.builtinDims);
    if (source.hints.spacing) v.setSpacing(*source.hints.spacing);
    return v;
  }
  VolumeLoadOptions o = options;
  o.hints = source.hints;
  return loadVolume(source.source, o);
}

Scene defaultScene(const std::string& assetDir) {
  const std::string bundled = assetDir + "/scenes/default.json";
  if (std::filesystem::exists(bundled)) return loadScene(bundled);
  Scene s;
  s.volume.source = "builtin:buckyball";
  s.transferFunction = TransferFunction::preset("bucky");
  return s;
}

}  // namespace vvrt
