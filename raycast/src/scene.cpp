// Scene files: strict JSON in (unknown fields and wrong types name the field), JSON out.
#include "vvrt/raycast/scene.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"

namespace vvrt {

using nlohmann::json;

namespace {

// Reads one JSON object, field by field, and complains about the fields nobody read.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string where, std::string path)
      : object_(object), where_(std::move(where)), path_(std::move(path)) {
    if (!object_.is_object()) fail(path_.empty() ? "the scene" : path_, "must be an object");
  }

  bool has(const std::string& key) { seen_.insert(key); return object_.contains(key) && !object_[key].is_null(); }
  const json& at(const std::string& key) { seen_.insert(key); return object_[key]; }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  void number(const std::string& key, float& out) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_number()) fail(field(key), "must be a number");
    out = v.get<float>();
    if (!std::isfinite(out)) fail(field(key), "must be finite");
  }
  void integer(const std::string& key, int& out) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_number_integer()) fail(field(key), "must be an integer");
    out = v.get<int>();
  }
  void boolean(const std::string& key, bool& out) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_boolean()) fail(field(key), "must be true or false");
    out = v.get<bool>();
  }
  void string(const std::string& key, std::string& out) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_string()) fail(field(key), "must be a string");
    out = v.get<std::string>();
  }
  template <int N, class T>
  void vector(const std::string& key, glm::vec<N, T>& out) {
    if (!has(key)) return;
    const json& v = at(key);
    if (!v.is_array() || v.size() != std::size_t(N)) fail(field(key), "must be an array of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i) {
      if (std::is_integral_v<T> ? !v[std::size_t(i)].is_number_integer() : !v[std::size_t(i)].is_number()) {
        fail(field(key), std::string("must be an array of ") + std::to_string(N) + (std::is_integral_v<T> ? " integers" : " numbers"));
      }
      out[i] = v[std::size_t(i)].get<T>();
      if constexpr (!std::is_integral_v<T>) {
        if (!std::isfinite(out[i])) fail(field(key), "must hold finite numbers");
      }
    }
  }
  ObjectReader object(const std::string& key) { return ObjectReader(at(key), where_, field(key)); }

  // Call when done: any field not read is unknown.
  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (!seen_.count(it.key())) fail(field(it.key()), "is not a known field");
    }
  }
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw SceneError(where_ + ": field '" + field + "' " + what);
  }

 private:
  const json& object_;
  std::string where_;
  std::string path_;
  std::set<std::string> seen_;
};

std::string resolvePath(const std::string& p, const std::string& baseDir) {
  if (p.rfind("builtin:", 0) == 0 || p.rfind("preset:", 0) == 0 || baseDir.empty()) return p;
  std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(baseDir) / path).lexically_normal().string();
}

json vec(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

void readCamera(ObjectReader r, Camera& c) {
  r.vector("eye", c.eye);
  r.vector("target", c.target);
  r.vector("up", c.up);
  r.number("fov", c.fovDegrees);
  r.finish();
}

json cameraJson(const Camera& c) {
  return json{{"eye", vec(c.eye)}, {"target", vec(c.target)}, {"up", vec(c.up)}, {"fov", c.fovDegrees}};
}

}  // namespace

void VirtualScreen::validate() const {
  if (width < 1 || height < 1 || width > 64 || height > 64) {
    throw SceneError("virtual screen: pixels must be 1..64 each way, got " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(screenDistance > 0.0f) || !std::isfinite(screenDistance)) throw SceneError("virtual screen: distance must be positive");
  camera.validate();
}

void Scene::validate() const {
  render.validate();
  camera.validate();
  model.validate();
  virtualScreen.validate();
  if (imageSize.x < 1 || imageSize.y < 1 || imageSize.x > 16384 || imageSize.y > 16384) {
    throw SceneError("image size must be between 1x1 and 16384x16384");
  }
}

Scene sceneFromJson(const std::string& text, const std::string& where, const std::string& baseDir) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw SceneError(where + ": not valid JSON (" + e.what() + ")");
  }
  Scene s;
  ObjectReader r(root, where, "");
  int version = 1;
  r.integer("version", version);
  if (version != 1) r.fail("version", "must be 1 (this build reads scene format 1)");

  if (r.has("volume")) {
    ObjectReader v = r.object("volume");
    v.string("source", s.volume.source);
    s.volume.source = resolvePath(s.volume.source, baseDir);
    if (v.has("dims")) {
      glm::ivec3 d(0);
      v.vector("dims", d);
      if (d.x < 1 || d.y < 1 || d.z < 1) v.fail(v.field("dims"), "must be positive");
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
    v.finish();
  }

  if (r.has("transfer_function")) {
    ObjectReader t = r.object("transfer_function");
    const std::string field = t.field("");
    int forms = 0;
    if (t.has("preset")) {
      std::string name;
      t.string("preset", name);
      s.transferFunction = TransferFunction::preset(name);
      ++forms;
    }
    if (t.has("file")) {
      std::string file;
      t.string("file", file);
      s.transferFunction = TransferFunction::fromFile(resolvePath(file, baseDir));
      ++forms;
    }
    if (t.has("points")) {
      s.transferFunction = TransferFunction::fromJson(json{{"points", t.at("points")}}.dump(), where + " (transfer_function)");
      ++forms;
    }
    if (forms != 1) t.fail("transfer_function", "must have exactly one of 'points', 'preset' or 'file'");
    t.finish();
  }

  if (r.has("render")) {
    ObjectReader g = r.object("render");
    RenderSettings& rs = s.render;
    if (g.has("compositing")) {
      std::string c;
      g.string("compositing", c);
      if (!parseCompositing(c, rs.compositing)) g.fail(g.field("compositing"), "must be accumulate, average, maximum or first");
    }
    g.number("step", rs.stepVoxels);
    g.boolean("early_termination", rs.earlyTermination);
    g.number("cutoff", rs.opacityCutoff);
    g.number("iso", rs.isoValue);
    g.boolean("lighting", rs.lighting);
    g.boolean("opacity_correction", rs.opacityCorrection);
    g.vector("background", rs.background);
    g.number("ambient", rs.ambient);
    g.number("diffuse", rs.diffuse);
    g.number("specular", rs.specular);
    g.number("shininess", rs.shininess);
    if (g.has("point_light")) {
      glm::vec3 p(0.0f);
      g.vector("point_light", p);
      rs.pointLight = p;
    }
    g.integer("max_segments", rs.maxSegments);
    g.boolean("skip_empty_space", rs.skipEmptySpace);
    g.boolean("jitter", rs.jitter);
    g.finish();
  }

  if (r.has("camera")) readCamera(r.object("camera"), s.camera);

  if (r.has("image")) {
    ObjectReader im = r.object("image");
    im.integer("width", s.imageSize.x);
    im.integer("height", s.imageSize.y);
    im.finish();
  }

  if (r.has("model")) {
    ObjectReader m = r.object("model");
    m.vector("translate", s.model.translation);
    m.vector("rotate_degrees", s.model.rotationDegrees);
    m.number("scale", s.model.scale);
    m.finish();
  }

  if (r.has("virtual_screen")) {
    ObjectReader vs = r.object("virtual_screen");
    vs.integer("width", s.virtualScreen.width);
    vs.integer("height", s.virtualScreen.height);
    vs.number("distance", s.virtualScreen.screenDistance);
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open the scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string base = std::filesystem::path(path).parent_path().string();
  return sceneFromJson(ss.str(), path, base.empty() ? "." : base);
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
  j["camera"] = cameraJson(s.camera);
  j["image"] = {{"width", s.imageSize.x}, {"height", s.imageSize.y}};
  j["model"] = {{"translate", vec(s.model.translation)}, {"rotate_degrees", vec(s.model.rotationDegrees)}, {"scale", s.model.scale}};
  j["virtual_screen"] = {{"width", s.virtualScreen.width},
                         {"height", s.virtualScreen.height},
                         {"distance", s.virtualScreen.screenDistance},
                         {"camera", cameraJson(s.virtualScreen.camera)}};
  return j.dump(2) + "\n";
}

void saveScene(const std::string& path, const Scene& scene) { writeFileAtomic(path, sceneToJson(scene)); }

Volume loadSceneVolume(const VolumeSource& source, const VolumeLoadOptions& options) {
  if (source.source.rfind("builtin:", 0) == 0) {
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
