#include "vvrt/app/commands/scene_flags.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <vector>

#include "vvrt/app/commands/asset_dir.h"
#include "vvrt/app/commands/commands.h"
#include "vvrt/raycast/error.h"

namespace vvrt::cli {

namespace {
std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.push_back("");
  return parts;
}

float parseFloat(const std::string& s, const std::string& flag, const std::string& text) {
  const auto bad = [&](const std::string& why) { return UsageError(flag + ": '" + text + "': " + why); };
  if (s.empty() || std::isspace(static_cast<unsigned char>(s.front()))) throw bad("'" + s + "' is not a number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || std::isnan(v)) throw bad("'" + s + "' is not a number");
  if (!std::isfinite(v) || std::fabs(v) > double(std::numeric_limits<float>::max())) {
    throw bad("'" + s + "' is beyond the float range (about ±3.4e38)");
  }
  if (v != 0.0 && std::fabs(v) < double(std::numeric_limits<float>::min())) {
    throw bad("'" + s + "' is too small for a float (below 1.2e-38; write 0 for zero)");
  }
  return float(v);
}

int parseInt(const std::string& s, const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != s.size() || v < -2147483647L || v > 2147483647L) {
    throw UsageError(flag + ": '" + text + "' is not a list of integers");
  }
  return int(v);
}

// Positions beyond kMaxCoordinate make the camera's arithmetic overflow (the view direction's
// length squared is infinite) and would be misreported as "up is parallel".
glm::vec3 parsePosition(const std::string& text, const std::string& flag) {
  const glm::vec3 v = parseVec3(text, flag);
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(v[i]) > kMaxCoordinate) {
      throw UsageError(flag + ": '" + text + "': each coordinate must be within ±1e6 (docs/limits.md)");
    }
  }
  return v;
}

// CLI11 check: a flag given with an empty value is a mistake, not "not given".
const CLI::Validator kNonEmpty(
    [](std::string& value) { return value.empty() ? std::string("must not be empty") : std::string(); }, "NONEMPTY");

}  // namespace

glm::vec3 parseVec3(const std::string& text, const std::string& flag) {
  const auto parts = split(text, ',');
  if (parts.size() != 3) throw UsageError(flag + ": expected X,Y,Z, got '" + text + "'");
  return {parseFloat(parts[0], flag, text), parseFloat(parts[1], flag, text), parseFloat(parts[2], flag, text)};
}

glm::ivec3 parseIVec3(const std::string& text, const std::string& flag) {
  auto parts = split(text, ',');
  if (parts.size() != 3) parts = split(text, 'x');
  if (parts.size() != 3) throw UsageError(flag + ": expected X,Y,Z, got '" + text + "'");
  return {parseInt(parts[0], flag, text), parseInt(parts[1], flag, text), parseInt(parts[2], flag, text)};
}

namespace {
// "NX,NY,NZ,C": a non-zero normal and an offset, each within ±1e6 like positions.
ClipPlane parseClipPlane(const std::string& text) {
  const std::string flag = "--clip-plane";
  const auto parts = split(text, ',');
  if (parts.size() != 4) throw UsageError(flag + ": expected NX,NY,NZ,C, got '" + text + "'");
  float v[4];
  for (std::size_t i = 0; i < 4; ++i) {
    v[i] = parseFloat(parts[i], flag, text);
    if (std::fabs(v[i]) > kMaxCoordinate) {
      throw UsageError(flag + ": '" + text + "': each number must be within ±1e6 (docs/limits.md)");
    }
  }
  if (v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) {
    throw UsageError(flag + ": '" + text + "': the normal NX,NY,NZ is zero (it must give a direction)");
  }
  return ClipPlane{glm::vec3(v[0], v[1], v[2]), v[3]};
}

// "MINX,MINY,MINZ,MAXX,MAXY,MAXZ", min below max on every axis.
ClipBox parseClipBox(const std::string& text) {
  const std::string flag = "--clip-box";
  const auto parts = split(text, ',');
  if (parts.size() != 6) throw UsageError(flag + ": expected MINX,MINY,MINZ,MAXX,MAXY,MAXZ, got '" + text + "'");
  float v[6];
  for (std::size_t i = 0; i < 6; ++i) {
    v[i] = parseFloat(parts[i], flag, text);
    if (std::fabs(v[i]) > kMaxCoordinate) {
      throw UsageError(flag + ": '" + text + "': each coordinate must be within ±1e6 (docs/limits.md)");
    }
  }
  ClipBox box;
  box.min = glm::vec3(v[0], v[1], v[2]);
  box.max = glm::vec3(v[3], v[4], v[5]);
  if (!(box.min.x < box.max.x && box.min.y < box.max.y && box.min.z < box.max.z)) {
    throw UsageError(flag + ": '" + text + "': each MIN must be below its MAX (an inverted or flat box keeps nothing)");
  }
  return box;
}
}  // namespace

glm::ivec2 parseSize(const std::string& text, const std::string& flag) {
  const auto parts = split(text, 'x');
  if (parts.size() != 2) throw UsageError(flag + ": expected WxH, got '" + text + "'");
  const glm::ivec2 s(parseInt(parts[0], flag, text), parseInt(parts[1], flag, text));
  if (s.x < 1 || s.y < 1) throw UsageError(flag + ": sizes must be positive, got '" + text + "'");
  return s;
}

bool parseOnOff(const std::string& text, const std::string& flag) {
  if (text == "on" || text == "true" || text == "1") return true;
  if (text == "off" || text == "false" || text == "0") return false;
  throw UsageError(flag + ": expected on or off, got '" + text + "'");
}

void addSceneFlags(CLI::App& c, SceneFlags& f, const std::string& cameraHelp) {
  c.add_option("--scene", f.scene, "scene file (JSON, docs/scene-format.md); the flags below override it")
      ->check(kNonEmpty);
  c.add_option("--volume", f.volume,
               "volume file (.raw, .nrrd, .nhdr, .nii, .nii.gz, .tif), a folder of DICOM or numbered TIFF slices (or "
               "a .dcm file in it), or builtin:NAME")
      ->check(kNonEmpty);
  c.add_option("--dims", f.dims, "raw volume dimensions X,Y,Z (or the size of a builtin)")->check(kNonEmpty);
  c.add_option("--dtype", f.dtype, "raw voxel type: uint8, uint16, int16, float32")->check(kNonEmpty);
  c.add_option("--endian", f.endian, "raw byte order: little or big")->check(kNonEmpty);
  c.add_option("--spacing", f.spacing, "voxel spacing SX,SY,SZ")->check(kNonEmpty);
  c.add_option("--frame", f.frame, "which volume of a 4-D file (NIfTI time series, 4-D NRRD), 0 first");
  c.add_option("--series", f.series, "which DICOM series of a folder that holds several (its Series Instance UID)")
      ->check(kNonEmpty);
  c.add_option("--tf", f.tf, "transfer function: FILE.json ({\"points\": [[d,r,g,b,a],...]}) or preset:NAME")
      ->check(kNonEmpty);
  c.add_option("--compositing", f.compositing, "accumulate, average, maximum or first")->check(kNonEmpty);
  c.add_option("--step", f.step, "distance between samples, in voxels");
  c.add_option("--ert", f.ert, "early ray termination: on or off")->check(kNonEmpty);
  c.add_option("--cutoff", f.cutoff, "opacity cutoff for early termination, in [0,1]");
  c.add_option("--iso", f.iso, "density matching value for first-hit, in [0,1]");
  c.add_option("--lighting", f.lighting, "Blinn-Phong headlight: on or off")->check(kNonEmpty);
  c.add_option("--opacity-correction", f.opacityCorrection, "on, or off for the per-sample teaching mode")
      ->check(kNonEmpty);
  c.add_option("--jitter", f.jitter, "sample grid offset per entry voxel (same in both eyes): on or off")
      ->check(kNonEmpty);
  c.add_option("--skip-empty", f.skipEmpty,
               "empty-space skipping (Accumulate): on (the default) or off; the image is the same bit for bit");
  c.add_option("--eye", f.eye, cameraHelp + " position X,Y,Z")->check(kNonEmpty);
  c.add_option("--target", f.target, cameraHelp + " target X,Y,Z")->check(kNonEmpty);
  c.add_option("--up", f.up, cameraHelp + " up hint X,Y,Z")->check(kNonEmpty);
  c.add_option("--fov", f.fov, cameraHelp + " vertical field of view, degrees");
  c.add_option("--near", f.nearCut,
               cameraHelp + " near cut: rays start N (world units) along the view axis, 0 (default) at the eye");
  c.add_option("--clip-plane", f.clipPlanes,
               "clip plane NX,NY,NZ,C: keep world points with NX*x + NY*y + NZ*z <= C; repeatable, at most " +
                   std::to_string(kMaxClipPlanes) + " (replaces the scene's planes; 'none' removes them)")
      ->allow_extra_args(false)
      ->check(kNonEmpty);
  c.add_option("--clip-box", f.clipBox,
               "clip box MINX,MINY,MINZ,MAXX,MAXY,MAXZ: keep the world-space box (axis aligned; 'none' removes "
               "the scene's)")
      ->check(kNonEmpty);
  c.add_option("--mesh", f.meshes,
               "glTF 2.0 mesh (.gltf or .glb) placed in world space as the file places it; repeatable, added to "
               "the scene's meshes (docs/scene-format.md)")
      ->allow_extra_args(false)
      ->check(kNonEmpty);
  c.add_option("--supersample", f.supersample,
               "k x k rays per pixel, 1 to 3 (RENDERING.md 3): the virtual screen's (window, trace) and the CPU "
               "image's; the pixel is their mean");
  c.add_option("--size", f.size, "image size WxH")->check(kNonEmpty);
  c.add_option("--background", f.background, "background colour R,G,B in [0,1]")->check(kNonEmpty);
  c.add_flag("--allow-data-outside", f.allowDataOutside,
             "let a detached NRRD header name a data file outside its own folder (refused by default)");
}

Scene buildScene(const SceneFlags& f, bool flagsMoveVirtualCamera) {
  Scene s = f.scene.empty() ? defaultScene(assetDir()) : loadScene(f.scene);
  if (!f.volume.empty()) {
    VolumeSource fresh;
    fresh.source = f.volume;
    if (f.volume.rfind("builtin:", 0) != 0) {
      // A file given on the command line is relative to the working directory.
      fresh.source = std::filesystem::path(f.volume).lexically_normal().string();
    }
    s.volume = fresh;
  }
  const bool builtin = s.volume.source.rfind("builtin:", 0) == 0;
  if (!f.dims.empty()) {
    const glm::ivec3 d = parseIVec3(f.dims, "--dims");
    if (d.x < 1 || d.y < 1 || d.z < 1 || d.x > kMaxVolumeSide || d.y > kMaxVolumeSide || d.z > kMaxVolumeSide) {
      throw UsageError("--dims: each dimension must be from 1 to " + std::to_string(kMaxVolumeSide) + ", got '" +
                       f.dims + "'");
    }
    if (builtin) s.volume.builtinDims = d;
    else s.volume.hints.dims = d;
  }
  if (!f.dtype.empty()) {
    DType t;
    if (!parseDType(f.dtype, t))
      throw UsageError("--dtype: expected uint8, uint16, int16 or float32, got '" + f.dtype + "'");
    s.volume.hints.dtype = t;
  }
  if (!f.endian.empty()) {
    if (f.endian != "little" && f.endian != "big")
      throw UsageError("--endian: expected little or big, got '" + f.endian + "'");
    s.volume.hints.bigEndian = f.endian == "big";
  }
  if (!f.spacing.empty()) {
    const glm::vec3 sp = parseVec3(f.spacing, "--spacing");
    if (!(sp.x > 0 && sp.y > 0 && sp.z > 0)) throw UsageError("--spacing: must be positive, got '" + f.spacing + "'");
    s.volume.hints.spacing = sp;
  }
  if (f.frame) {
    if (*f.frame < 0 || *f.frame > kMaxVolumeFrame)
      throw UsageError("--frame: must be 0 (the first volume) or more, got " + std::to_string(*f.frame));
    if (builtin) throw UsageError("--frame: a builtin volume has a single frame");
    s.volume.hints.frame = *f.frame;
  }
  if (!f.series.empty()) {
    if (builtin) throw UsageError("--series: a builtin volume is no DICOM series");
    s.volume.hints.series = f.series;
  }
  if (!f.tf.empty()) {
    s.transferFunction =
        f.tf.rfind("preset:", 0) == 0 ? TransferFunction::preset(f.tf.substr(7)) : TransferFunction::fromFile(f.tf);
  }
  RenderSettings& r = s.render;
  if (!f.compositing.empty() && !parseCompositing(f.compositing, r.compositing)) {
    throw UsageError("--compositing: expected accumulate, average, maximum or first, got '" + f.compositing + "'");
  }
  if (f.step) {
    if (!(*f.step > 0.0f) || !std::isfinite(*f.step))
      throw UsageError("--step: must be a positive number of voxels, got " + std::to_string(*f.step));
    r.stepVoxels = *f.step;
  }
  if (!f.ert.empty()) r.earlyTermination = parseOnOff(f.ert, "--ert");
  if (f.cutoff) {
    if (!(*f.cutoff >= 0.0f && *f.cutoff <= 1.0f))
      throw UsageError("--cutoff: must be in [0,1], got " + std::to_string(*f.cutoff));
    r.opacityCutoff = *f.cutoff;
  }
  if (f.iso) {
    if (!(*f.iso >= 0.0f && *f.iso <= 1.0f)) throw UsageError("--iso: must be in [0,1], got " + std::to_string(*f.iso));
    r.isoValue = *f.iso;
  }
  if (!f.lighting.empty()) r.lighting = parseOnOff(f.lighting, "--lighting");
  if (!f.opacityCorrection.empty()) r.opacityCorrection = parseOnOff(f.opacityCorrection, "--opacity-correction");
  if (!f.jitter.empty()) r.jitter = parseOnOff(f.jitter, "--jitter");
  if (!f.skipEmpty.empty()) r.skipEmptySpace = parseOnOff(f.skipEmpty, "--skip-empty");
  if (!f.background.empty()) {
    r.background = parseVec3(f.background, "--background");
    for (int i = 0; i < 3; ++i) {
      if (r.background[i] < 0.0f || r.background[i] > 1.0f)
        throw UsageError("--background: each channel must be in [0,1], got '" + f.background + "'");
    }
  }
  Camera& cam = flagsMoveVirtualCamera ? s.virtualScreen.camera : s.camera;
  if (!f.eye.empty()) cam.eye = parsePosition(f.eye, "--eye");
  if (!f.target.empty()) cam.target = parsePosition(f.target, "--target");
  if (!f.up.empty()) cam.up = parsePosition(f.up, "--up");
  if (f.fov) {
    if (!(*f.fov > 0.0f && *f.fov < 180.0f))
      throw UsageError("--fov: must be in (0, 180) degrees, got " + std::to_string(*f.fov));
    cam.fovDegrees = *f.fov;
  }
  if (f.nearCut) {
    if (!(*f.nearCut >= 0.0f && *f.nearCut <= kMaxCoordinate))
      throw UsageError("--near: must be a distance from 0 to 1e6, got " + std::to_string(*f.nearCut));
    cam.nearCut = *f.nearCut;
  }
  if (!f.clipPlanes.empty()) {
    r.clipPlanes.clear();
    const bool none = f.clipPlanes.size() == 1 && f.clipPlanes[0] == "none";
    if (!none) {
      if (f.clipPlanes.size() > std::size_t(kMaxClipPlanes)) {
        throw UsageError("--clip-plane: given " + std::to_string(f.clipPlanes.size()) + " times; at most " +
                         std::to_string(kMaxClipPlanes) + " planes");
      }
      for (const std::string& text : f.clipPlanes) r.clipPlanes.push_back(parseClipPlane(text));
    }
  }
  if (!f.clipBox.empty()) {
    if (f.clipBox == "none") r.clipBox.reset();
    else r.clipBox = parseClipBox(f.clipBox);
  }
  if (s.meshes.size() + f.meshes.size() > std::size_t(kMaxSceneMeshes))
    throw UsageError("--mesh: the scene would hold more than " + std::to_string(kMaxSceneMeshes) + " meshes");
  for (const std::string& file : f.meshes) {
    MeshPlacement m;
    m.file = std::filesystem::path(file).lexically_normal().string();  // relative to the working directory
    s.meshes.push_back(m);
  }
  if (!f.size.empty()) s.imageSize = parseSize(f.size, "--size");
  if (f.supersample) {
    if (*f.supersample < 1 || *f.supersample > kMaxSupersample)
      throw UsageError("--supersample: must be 1, 2 or 3 (k x k rays per pixel), got " +
                       std::to_string(*f.supersample));
    s.virtualScreen.supersample = *f.supersample;
    try {
      s.virtualScreen.validate();
    } catch (const SceneError& e) {
      throw UsageError(std::string("--supersample: ") + e.what());
    }
  }
  // Camera problems that only show in combination (eye == target, up along the view) name the
  // flags that set them.
  try {
    cam.validate();
  } catch (const SceneError& e) {
    throw UsageError(std::string("--eye/--target/--up/--fov: ") + e.what());
  }
  s.validate();
  return s;
}

}  // namespace vvrt::cli

namespace vvrt::cli {

Volume loadFlagVolume(const Scene& scene, const SceneFlags& flags) {
  VolumeLoadOptions options;
  options.allowDataOutsideHeaderFolder = flags.allowDataOutside;
  Volume volume = loadSceneVolume(scene.volume, options);
  if (volume.frameCount > 1 && !scene.volume.hints.frame) {
    std::cerr << "vvrt: " << volume.name << " holds " << volume.frameCount << " volumes (4-D); showing volume 0 ("
              << "--frame N, or volume.frame in a scene, picks another)\n";
  }
  if (volume.sanitizedVoxels > 0) {
    std::cerr << "vvrt: " << volume.name << ": " << volume.sanitizedVoxels << " NaN/Inf voxels set to density 0\n";
  }
  if (volume.densityScale() == 0.0f) {
    // A constant volume, or one whose range is too narrow for float (1e-40): every density is 0
    // and the image shows only the background. Said, so that a blank image is not a mystery.
    const glm::vec2 r = volume.valueRange();
    std::cerr << "vvrt: " << volume.name << ": the values span [" << r.x << ", " << r.y
              << "], too narrow a range to map to densities: every density is 0 (give volume.range to map it)\n";
  }
  return volume;
}

}  // namespace vvrt::cli
