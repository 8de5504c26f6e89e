// The sphere occlusion culling (sphere_culling.h has the bounds and why they are conservative).
#include "vvrt/engine/render/sphere_culling.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace vvrt::engine {
namespace {

constexpr int kCellPixels = 2;  // a cell is kCellPixels² pixels
constexpr int kTileCells = 4;   // a tile is kTileCells² cells

// An inclusive index range [x0, x1] × [y0, y1] of a grid; empty when x0 > x1 or y0 > y1.
struct GridRange {
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;
  bool empty() const { return x0 > x1 || y0 > y1; }
  GridRange tiles() const { return {x0 / kTileCells, x1 / kTileCells, y0 / kTileCells, y1 / kTileCells}; }
};

// The cells of a cellsX × cellsY grid that a pixel rectangle centre ± extent touches.
GridRange cellsTouching(float x, float y, float extentX, float extentY, int cellsX, int cellsY) {
  const auto first = [](float lo) { return std::max(0, int(std::floor(lo / float(kCellPixels)))); };
  const auto last = [](float hi, int count) { return std::min(count - 1, int(std::floor(hi / float(kCellPixels)))); };
  return {first(x - extentX), last(x + extentX, cellsX), first(y - extentY), last(y + extentY, cellsY)};
}

// The one hide test, for cells and tiles alike: every entry of `range` in a grid `width` wide
// hides everything beyond a distance nearer than `front`.
bool allHideFrom(const std::vector<float>& grid, int width, GridRange range, float front) {
  for (int y = range.y0; y <= range.y1; ++y) {
    const float* row = &grid[std::size_t(y) * std::size_t(width)];
    for (int x = range.x0; x <= range.x1; ++x) {
      if (!(row[x] < front)) return false;
    }
  }
  return true;
}

}  // namespace

SphereCulling::Frame SphereCulling::frameOf(const View& view) {
  Frame fr;
  fr.width = std::max(view.viewport.z, 1);
  fr.height = std::max(view.viewport.w, 1);
  const glm::mat4& P = view.projection;
  fr.perspective = P[2][3] != 0.0f;
  fr.fx = 0.5f * float(fr.width) * std::abs(P[0][0]);
  fr.fy = 0.5f * float(fr.height) * std::abs(P[1][1]);
  fr.f = std::min(fr.fx, fr.fy);
  // Near and far planes and the depth buffer's step (24 bits; NDC step 2^-23) from the
  // projection; perspective: the step at distance d is depthStep · d².
  if (fr.perspective) {
    fr.nearPlane = P[3][2] / (P[2][2] - 1.0f);
    fr.farPlane = P[3][2] / (P[2][2] + 1.0f);
    fr.depthStep = std::ldexp(1.0f, -23) / std::abs(P[3][2]);
  } else {
    fr.nearPlane = (1.0f + P[3][2]) / P[2][2];
    fr.farPlane = (P[3][2] - 1.0f) / P[2][2];
    fr.depthStep = std::ldexp(1.0f, -23) / std::abs(P[2][2]);
  }
  fr.usable = std::isfinite(fr.nearPlane) && std::isfinite(fr.farPlane) && fr.farPlane > fr.nearPlane && fr.f > 0.0f &&
              (!fr.perspective || fr.nearPlane > 0.0f);
  fr.cellsX = (fr.width + kCellPixels - 1) / kCellPixels;
  fr.cellsY = (fr.height + kCellPixels - 1) / kCellPixels;
  fr.tilesX = (fr.cellsX + kTileCells - 1) / kTileCells;
  fr.tilesY = (fr.cellsY + kTileCells - 1) / kTileCells;
  return fr;
}

void SphereCulling::cull(const std::vector<SphereInstance>& in, const View& view, std::vector<SphereInstance>& out) {
  const Frame frame = frameOf(view);
  if (!frame.usable) {
    out.insert(out.end(), in.begin(), in.end());
    return;
  }
  project(in, view, frame);
  sortFrontToBack();
  testAndHide(in, frame);
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (keep_[i]) out.push_back(in[i]);
  }
}

// 1. Each sphere kept (near the near or far plane, or NaN), dropped (off-screen) or a candidate.
void SphereCulling::project(const std::vector<SphereInstance>& in, const View& view, Frame fr) {
  const float W = float(fr.width), H = float(fr.height);
  keep_.assign(in.size(), 1);
  candidates_.clear();
  nearest_ = INFINITY;
  farthest_ = 0.0f;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const SphereInstance& sp = in[i];
    const glm::vec4 C = view.view * glm::vec4(sp.centre, 1.0f);
    const float depth = -C.z, r = sp.radius;
    if (!(r > 0.0f) || !(depth - r > 1.01f * fr.nearPlane) || !(depth + r < 0.99f * fr.farPlane)) continue;
    const glm::vec4 clip = view.projection * C;
    const float x = (clip.x / clip.w * 0.5f + 0.5f) * W, y = (clip.y / clip.w * 0.5f + 0.5f) * H;
    float ex = fr.fx * r + 1.0f, ey = fr.fy * r + 1.0f, distance = depth;
    if (fr.perspective) {
      ex = fr.fx * r * (1.0f + std::abs(C.x) / depth) / (depth - r) + 1.0f;
      ey = fr.fy * r * (1.0f + std::abs(C.y) / depth) / (depth - r) + 1.0f;
      distance = glm::length(glm::vec3(C));
    }
    if (!(x + ex >= 0.0f && x - ex <= W && y + ey >= 0.0f && y - ey <= H)) {
      if (!std::isnan(x) && !std::isnan(y)) keep_[i] = 0;  // off-screen (NaN positions are kept)
      continue;
    }
    candidates_.push_back({distance, x, y, ex, ey, std::uint32_t(i)});
    nearest_ = std::min(nearest_, distance);
    farthest_ = std::max(farthest_, distance);
  }
}

// 2. Roughly front to back: a counting sort on distance.
void SphereCulling::sortFrontToBack() {
  const std::size_t n = candidates_.size();
  const std::size_t buckets = std::clamp<std::size_t>(n / 4, 1, 4096);
  const float scale = farthest_ > nearest_ ? float(buckets - 1) / (farthest_ - nearest_) : 0.0f;
  const auto bucketOf = [&](float d) { return std::min(buckets - 1, std::size_t((d - nearest_) * scale)); };
  bucketStart_.assign(buckets + 1, 0);
  for (const Candidate& c : candidates_) ++bucketStart_[bucketOf(c.distance) + 1];
  for (std::size_t b = 0; b < buckets; ++b) bucketStart_[b + 1] += bucketStart_[b];
  sorted_.resize(n);
  for (const Candidate& c : candidates_) sorted_[bucketStart_[bucketOf(c.distance)]++] = c;
}

// 3. In that order: a sphere hidden by the nearer ones is dropped, a visible one hides.
void SphereCulling::testAndHide(const std::vector<SphereInstance>& in, Frame fr) {
  cells_.assign(std::size_t(fr.cellsX) * std::size_t(fr.cellsY), INFINITY);
  tiles_.assign(std::size_t(fr.tilesX) * std::size_t(fr.tilesY), INFINITY);
  for (const Candidate& c : sorted_) {
    const float r = in[c.index].radius;
    const float depthStep = fr.perspective ? fr.depthStep * c.distance * c.distance : fr.depthStep;
    const float front = c.distance - r - (0.02f * r + 4.0f * depthStep);
    const GridRange bounds = cellsTouching(c.x, c.y, c.extentX, c.extentY, fr.cellsX, fr.cellsY);
    if (bounds.empty()) continue;  // no pixel of the viewport: kept, hides nothing
    // Hidden when every cell it touches (its tiles first, which decide most) hides from nearer.
    if (allHideFrom(tiles_, fr.tilesX, bounds.tiles(), front) || allHideFrom(cells_, fr.cellsX, bounds, front)) {
      keep_[c.index] = 0;
    } else {
      hideBehind(c, r, fr);
    }
  }
}

void SphereCulling::hideBehind(const Candidate& c, float r, Frame fr) {
  const float inner = fr.perspective ? fr.f * r / c.distance : fr.f * r;  // pixels
  const float toRho2 = fr.perspective ? (c.distance / fr.f) * (c.distance / fr.f) : 1.0f / (fr.f * fr.f);
  const float sphereFront = c.distance - r;  // no cell can get below this from this sphere
  const GridRange cells = cellsTouching(c.x, c.y, inner, inner, fr.cellsX, fr.cellsY);
  bool lowered = false;
  for (int cy = cells.y0; cy <= cells.y1; ++cy) {
    // The cell's pixel centre farthest from the sphere's projected centre, per axis.
    const float py0 = float(cy * kCellPixels) + 0.5f, py1 = float(std::min((cy + 1) * kCellPixels, fr.height)) - 0.5f;
    const float dy = std::max(std::abs(py0 - c.y), std::abs(py1 - c.y));
    float* row = &cells_[std::size_t(cy) * std::size_t(fr.cellsX)];
    for (int cx = cells.x0; cx <= cells.x1; ++cx) {
      if (row[cx] <= sphereFront) continue;  // already hidden from nearer than this sphere could
      const float px0 = float(cx * kCellPixels) + 0.5f, px1 = float(std::min((cx + 1) * kCellPixels, fr.width)) - 0.5f;
      const float dx = std::max(std::abs(px0 - c.x), std::abs(px1 - c.x));
      const float rho2 = (dx * dx + dy * dy) * toRho2;
      if (rho2 >= r * r) continue;
      const float hides = c.distance - std::sqrt(r * r - rho2);
      if (hides < row[cx]) {
        row[cx] = hides;
        lowered = true;
      }
    }
  }
  if (!lowered) return;
  // The tiles those cells lie in: their largest cell again.
  const GridRange tiles = cells.tiles();
  for (int ty = tiles.y0; ty <= tiles.y1; ++ty) {
    for (int tx = tiles.x0; tx <= tiles.x1; ++tx) {
      float largest = 0.0f;
      const int cx1 = std::min(fr.cellsX, (tx + 1) * kTileCells), cy1 = std::min(fr.cellsY, (ty + 1) * kTileCells);
      for (int cy = ty * kTileCells; cy < cy1; ++cy) {
        const float* row = &cells_[std::size_t(cy) * std::size_t(fr.cellsX)];
        for (int cx = tx * kTileCells; cx < cx1; ++cx) largest = std::max(largest, row[cx]);
      }
      tiles_[std::size_t(ty) * std::size_t(fr.tilesX) + std::size_t(tx)] = largest;
    }
  }
}

}  // namespace vvrt::engine
