// The parts of the CPU tracer compiled once, for the build's baseline instruction set:
// construction, the empty-space set-up, and the public calls, each handed to the copy of the
// march (tracer.cpp) for this tracer's SimdPath.
#include <chrono>
#include <limits>
#include <string>

#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/tracer_march.h"

namespace vvrt {

const char* toString(Compositing c) {
  switch (c) {
    case Compositing::Accumulate: return "accumulate";
    case Compositing::Average: return "average";
    case Compositing::Maximum: return "maximum";
    case Compositing::First: return "first";
  }
  return "?";
}

bool parseCompositing(const std::string& text, Compositing& out) {
  if (text == "accumulate") out = Compositing::Accumulate;
  else if (text == "average") out = Compositing::Average;
  else if (text == "maximum") out = Compositing::Maximum;
  else if (text == "first") out = Compositing::First;
  else return false;
  return true;
}

Tracer::Tracer(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings,
               const ModelTransform& model)
    : volume_(volume), table_(tf.table()), settings_(settings) {
  settings.validate();
  model.validate();
  VVRT_CHECK(volume.voxelCount() > 0, "tracer needs a volume with voxels");
  model_ = model.matrix();
  inverseModel_ = glm::inverse(model_);
  modelTransform_ = model;
  for (std::size_t j = 0; j < table_.size(); ++j) tableAlphas_[j] = table_[j].w;
  useSimdPath(defaultSimdPath());
}

void Tracer::useSimdPath(SimdPath path) {
  const MarchPath* march = simdPathSupported(path) ? marchPathFor(path) : nullptr;
  if (!march) throw InputError(std::string("SIMD path ") + toString(path) + " is not available on this CPU or build");
  path_ = march;
}

SimdPath Tracer::simdPath() const { return path_->id; }

void Tracer::setMacroCells(std::shared_ptr<const MacroCellGrid> cells) {
  std::lock_guard<std::mutex> lock(cellsMutex_);
  cells_ = std::move(cells);
  emptyFlags_.clear();
}

bool Tracer::prepareSkipping(double& prepareMs) const {
  prepareMs = 0;
  if (!settings_.skipEmptySpace || settings_.compositing != Compositing::Accumulate) return false;
  std::lock_guard<std::mutex> lock(cellsMutex_);
  if (emptyFlags_.empty()) {
    const auto start = std::chrono::steady_clock::now();
    if (!cells_) cells_ = std::make_shared<const MacroCellGrid>(volume_);
    emptyFlags_ = cells_->emptyRadii(cells_->emptyFlags(table_));
    prepareMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  return true;
}

RayRecord Tracer::trace(glm::vec3 origin, glm::vec3 direction, float tGeometry, glm::vec3 behind, NearCut near) const {
  return (this->*path_->trace)(origin, direction, tGeometry, behind, near);
}

RayValue<float> Tracer::cast(glm::vec3 origin, glm::vec3 direction, float tGeometry, NearCut near) const {
  return (this->*path_->cast)(origin, direction, tGeometry, near);
}

RayValue<double> Tracer::castDouble(glm::dvec3 origin, glm::dvec3 direction, double tGeometry, NearCut near) const {
  return (this->*path_->castDouble)(origin, direction, tGeometry, near);
}

Image Tracer::render(const Camera& camera, int width, int height, const ImageRenderOptions& options,
                     RenderStats* stats) const {
  Image image = (this->*path_->render)(camera, width, height, options, stats);
  if (stats) stats->simdPath = path_->id;
  return image;
}

void Tracer::pixelRay(const Camera& camera, int width, int height, int px, int py, glm::vec3& origin,
                      glm::vec3& direction) {
  origin = camera.eye;
  direction = CameraFrame(camera).pixelDirection(float(px), float(py), width, height);
}

RayRecord Tracer::tracePixel(const Camera& camera, int width, int height, int px, int py) const {
  glm::vec3 o, d;
  pixelRay(camera, width, height, px, py, o, d);
  return trace(o, d, std::numeric_limits<float>::infinity(), glm::vec3(-1.0f),
               NearCut{camera.nearCut, CameraFrame(camera).F});
}

std::vector<RayRecord> Tracer::traceScreen(const Camera& camera, int width, int height) const {
  camera.validate();
  std::vector<RayRecord> records;
  records.reserve(std::size_t(width) * std::size_t(height));
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px) records.push_back(tracePixel(camera, width, height, px, py));
  return records;
}

}  // namespace vvrt
