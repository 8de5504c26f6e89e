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

void Tracer::setGradientTable(std::shared_ptr<const GradientTable> table) {
  VVRT_CHECK(!table || table->bytes() == GradientTable::bytesFor(volume_.dims()),
             "a shared gradient table must be built from this tracer's volume");
  std::lock_guard<std::mutex> lock(gradientsMutex_);
  gradients_ = std::move(table);
}

bool Tracer::readsGradientTable() const {
  return settings_.lighting &&
         (settings_.compositing == Compositing::Accumulate || settings_.compositing == Compositing::First) &&
         GradientTable::suits(volume_);
}

const GradientTable* Tracer::gradientTable(double* buildMs) const {
  if (buildMs) *buildMs = 0;
  if (!readsGradientTable()) return nullptr;
  std::lock_guard<std::mutex> lock(gradientsMutex_);
  if (!gradients_) {
    gradients_ = std::make_shared<const GradientTable>(volume_);
    if (buildMs) *buildMs = gradients_->buildMs();
  }
  return gradients_.get();
}

void Tracer::setVoxelBricks(std::shared_ptr<const VoxelBricks> bricks) {
  VVRT_CHECK(!bricks || bricks->dims() == volume_.dims(),
             "a shared voxel copy must be built from this tracer's volume");
  std::lock_guard<std::mutex> lock(bricksMutex_);
  bricks_ = std::move(bricks);
}

const VoxelBricks* Tracer::voxelBricks(double* buildMs) const {
  if (buildMs) *buildMs = 0;
  if (!VoxelBricks::suits(volume_)) return nullptr;
  std::lock_guard<std::mutex> lock(bricksMutex_);
  if (!bricks_) {
    bricks_ = std::make_shared<const VoxelBricks>(volume_);
    if (buildMs) *buildMs = bricks_->buildMs();
  }
  return bricks_.get();
}

bool Tracer::hasVoxelBricks() const {
  std::lock_guard<std::mutex> lock(bricksMutex_);
  return bricks_ != nullptr;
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

void Tracer::subPixelRay(const Camera& camera, int width, int height, int px, int py, int supersample, int sub,
                         glm::vec3& origin, glm::vec3& direction) {
  if (supersample == 1) {
    pixelRay(camera, width, height, px, py, origin, direction);
    return;
  }
  // The core's pinholeDirection adds the half pixel of the centre ray; the sub-ray's offset
  // replaces it.
  const int i = sub % supersample, j = sub / supersample;
  origin = camera.eye;
  direction = CameraFrame(camera).pixelDirection(float(px) + subPixelOffset(supersample, i) - 0.5f,
                                                 float(py) + subPixelOffset(supersample, j) - 0.5f, width, height);
}

RayRecord Tracer::tracePixel(const Camera& camera, int width, int height, int px, int py) const {
  return traceSubPixel(camera, width, height, px, py, 1, 0);
}

RayRecord Tracer::traceSubPixel(const Camera& camera, int width, int height, int px, int py, int supersample,
                                int sub) const {
  VVRT_CHECK(supersample >= 1 && supersample <= 3 && sub >= 0 && sub < superSampleCount(supersample),
             "super-sampling is 1..3 and its sub-ray 0..k²-1");
  glm::vec3 o, d;
  subPixelRay(camera, width, height, px, py, supersample, sub, o, d);
  return trace(o, d, std::numeric_limits<float>::infinity(), glm::vec3(-1.0f),
               NearCut{camera.nearCut, CameraFrame(camera).F});
}

std::vector<RayRecord> Tracer::traceScreen(const Camera& camera, int width, int height, int supersample) const {
  camera.validate();
  const int n = superSampleCount(supersample);
  std::vector<RayRecord> records;
  records.reserve(std::size_t(width) * std::size_t(height) * std::size_t(n));
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px)
      for (int sub = 0; sub < n; ++sub)
        records.push_back(traceSubPixel(camera, width, height, px, py, supersample, sub));
  return records;
}

int RayRecord::skippedSamples() const {
  int n = 0;
  for (const SkippedInterval& s : skipped) n += s.to - s.from;
  return n;
}

glm::vec3 superSampledPixel(const std::vector<RayRecord>& rays, std::size_t first, int supersample) {
  const int n = superSampleCount(supersample);
  VVRT_CHECK(n >= 1 && first + std::size_t(n) <= rays.size(), "superSampledPixel: a pixel past the records");
  if (n == 1) return rays[first].pixel;
  glm::vec3 sum(0.0f);
  for (int s = 0; s < n; ++s) sum += rays[first + std::size_t(s)].pixel;
  return sum / float(n);
}

}  // namespace vvrt
