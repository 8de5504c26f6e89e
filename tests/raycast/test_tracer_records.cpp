// ctest-labels: unit
// The per-ray records of the virtual screen (traceScreen / tracePixel) against the image render
// and against RENDERING.md §2–§7 recomputed here from the records' own fields: a pixel's table
// ends in the colour render() gives that pixel, and every row follows the sample placement,
// reconstruction, TF lookup, opacity correction and compositing rules.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/method_cases.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

// A smooth float field with structure at several scales: two blobs and a gentle ramp.
Volume recordVolume() {
  const glm::ivec3 dims(20, 18, 22);
  return test::fieldVolume(dims, [dims](int x, int y, int z) {
    const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / glm::dvec3(dims);
    const glm::dvec3 a = p - glm::dvec3(0.4, 0.45, 0.5), b = p - glm::dvec3(0.68, 0.6, 0.35);
    return 0.9 * std::exp(-glm::dot(a, a) / 0.03) + 0.7 * std::exp(-glm::dot(b, b) / 0.01) + 0.1 * p.x;
  });
}

TransferFunction recordTF() {
  return TransferFunction({ControlPoint{0.0f, {0.0f, 0.0f, 0.0f, 0.0f}}, ControlPoint{0.3f, {0.2f, 0.4f, 0.9f, 0.05f}},
                           ControlPoint{0.6f, {1.0f, 0.7f, 0.2f, 0.35f}}, ControlPoint{0.6f, {0.9f, 0.2f, 0.1f, 0.5f}},
                           ControlPoint{1.0f, {1.0f, 1.0f, 1.0f, 0.8f}}});
}

const Camera kCamera{glm::vec3(0.9f, 0.7f, 1.3f), glm::vec3(0.02f, -0.03f, 0.0f), glm::vec3(0, 1, 0), 40.0f};

struct Variant {
  std::string name;
  RenderSettings settings;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  RenderSettings base;
  base.opacityCutoff = 0.6f;
  base.isoValue = 0.45f;
  base.background = glm::vec3(0.1f, 0.5f, 0.8f);
  for (RenderSettings s : test::everyMethodUnlitAndLit(base)) {
    for (const bool ert : {false, true}) {
      s.stepVoxels = ert ? 0.7f : 1.3f;
      s.earlyTermination = ert;
      v.push_back(
          {std::string(toString(s.compositing)) + (s.earlyTermination ? ", ERT 0.6" : "") + (s.lighting ? ", lit" : ""),
           s});
    }
  }
  return v;
}

// §2 trilinear reconstruction, independently, in double.
double trilinear(const Volume& v, glm::dvec3 g) {
  const glm::ivec3 n = v.dims();
  const glm::dvec3 base = glm::floor(g), w = g - base;
  const glm::ivec3 i0(base);
  const glm::ivec3 lo = glm::clamp(i0, glm::ivec3(0), n - 1), hi = glm::clamp(i0 + 1, glm::ivec3(0), n - 1);
  auto at = [&](int x, int y, int z) { return double(v.density(x, y, z)); };
  const double c00 = glm::mix(at(lo.x, lo.y, lo.z), at(hi.x, lo.y, lo.z), w.x);
  const double c10 = glm::mix(at(lo.x, hi.y, lo.z), at(hi.x, hi.y, lo.z), w.x);
  const double c01 = glm::mix(at(lo.x, lo.y, hi.z), at(hi.x, lo.y, hi.z), w.x);
  const double c11 = glm::mix(at(lo.x, hi.y, hi.z), at(hi.x, hi.y, hi.z), w.x);
  return glm::mix(glm::mix(c00, c10, w.y), glm::mix(c01, c11, w.y), w.z);
}

// §5 lookup: linear interpolation of the table at d·1023.
glm::dvec4 tableLookup(const TransferFunction::Table& table, double d) {
  const double x = std::clamp(d, 0.0, 1.0) * 1023.0;
  const int j0 = int(std::floor(x)), j1 = std::min(j0 + 1, 1023);
  return glm::mix(glm::dvec4(table[std::size_t(j0)]), glm::dvec4(table[std::size_t(j1)]), x - std::floor(x));
}

void checkRecord(const RayRecord& r, const Volume& v, const Tracer& tracer, const std::string& what) {
  SCOPED_TRACE(what);
  const RenderSettings& s = tracer.settings();
  const double delta = double(v.voxelSize());
  const double dt = double(s.stepVoxels) * delta;
  const glm::dvec3 e(v.worldExtent());
  const glm::dvec3 n(v.dims());
  EXPECT_NEAR(glm::length(r.direction), 1.0f, 1e-6);
  if (!r.hitBox) {
    EXPECT_TRUE(r.samples.empty());
    EXPECT_EQ(r.pixel, s.background);
    return;
  }
  EXPECT_LT(glm::length(r.entry - (r.origin + r.direction * r.t0)), 1e-5f);
  EXPECT_LT(glm::length(r.exit - (r.origin + r.direction * r.t1)), 1e-5f);
  EXPECT_NEAR(double(r.segments), std::ceil((double(r.t1) - double(r.t0)) / dt), 1.0);
  ASSERT_FALSE(r.samples.empty());
  // The pixel's table ends in the ray's result.
  EXPECT_EQ(r.samples.back().C, r.C);
  EXPECT_EQ(r.samples.back().A, r.A);
  EXPECT_EQ(r.pixel, r.C + s.background * (1.0f - r.A));

  double lengthSum = 0;
  glm::dvec3 C(0.0);
  double A = 0;
  int firstOverCutoff = -1, firstCrossing = -1;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const SampleRecord& x = r.samples[k];
    const std::string row = "sample " + std::to_string(k);
    // §4 placement: segment k starts at t0 + kΔ and is sampled at its midpoint.
    const double start = double(r.t0) + double(k) * dt;
    EXPECT_NEAR(double(x.t), start + 0.5 * double(x.segmentLength), 2e-6) << row;
    if (k + 1 < std::size_t(r.segments)) {
      EXPECT_NEAR(double(x.segmentLength), dt, 1e-6) << row;
    }
    if (k > 0) {
      EXPECT_GT(x.t, r.samples[k - 1].t) << row;
    }
    lengthSum += double(x.segmentLength);
    EXPECT_LT(glm::length(glm::dvec3(x.position) - glm::dvec3(r.origin + r.direction * x.t)), 2e-6) << row;
    // §2: voxel coordinate and density from the position.
    const glm::dvec3 g = (glm::dvec3(x.position) + e * 0.5) / e * n - 0.5;
    EXPECT_LT(test::maxAbs(g, glm::dvec3(x.voxelCoord)), 1e-4) << row;
    EXPECT_NEAR(double(x.density), trilinear(v, glm::dvec3(x.voxelCoord)), 1e-5) << row;
    // §5: the TF through the table.
    const glm::dvec4 tf = tableLookup(tracer.table(), double(x.density));
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(double(x.tfColor[c]), tf[c], 1e-6) << row << " channel " << c;
    }
    if (s.compositing == Compositing::Accumulate) {
      // §5 opacity correction, §6 front-to-back compositing from the recorded values.
      const double a = double(x.tfColor.w);
      const double alpha =
          a <= 0 || x.segmentLength <= 0 ? 0.0 : 1.0 - std::pow(1.0 - a, double(x.segmentLength) / delta);
      EXPECT_NEAR(double(x.alpha), alpha, 2e-6) << row;
      if (!s.lighting) {
        EXPECT_EQ(x.shadedColor, glm::vec3(x.tfColor)) << row;
      }
      C += (1.0 - A) * double(x.alpha) * glm::dvec3(x.shadedColor);
      A += (1.0 - A) * double(x.alpha);
      EXPECT_LT(test::maxAbs(C, glm::dvec3(x.C)), 1e-5) << row;
      EXPECT_NEAR(double(x.A), A, 1e-5) << row;
      if (firstOverCutoff < 0 && x.A >= s.opacityCutoff) firstOverCutoff = int(k);
    }
    if (s.compositing == Compositing::First && firstCrossing < 0) {
      const float v0 = k == 0 ? -1.0f : r.samples[k - 1].density;
      if (k == 0 ? x.density >= s.isoValue : (v0 < s.isoValue && s.isoValue <= x.density)) firstCrossing = int(k);
    }
  }
  const bool ranToEnd = r.terminatedAt < 0;
  if (ranToEnd) {
    EXPECT_EQ(int(r.samples.size()), r.segments);
    EXPECT_NEAR(lengthSum, double(r.t1) - double(r.t0), 1e-5);
  } else {
    EXPECT_EQ(int(r.samples.size()), r.terminatedAt + 1);
  }
  if (s.compositing == Compositing::Accumulate) {
    // Early termination stops after the first sample with A ≥ cutoff, and only then.
    EXPECT_EQ(r.terminatedAt, s.earlyTermination ? firstOverCutoff : -1);
  }
  if (s.compositing == Compositing::Average || s.compositing == Compositing::Maximum) {
    EXPECT_EQ(r.terminatedAt, -1);
    double sum = 0, mx = 0;
    for (const SampleRecord& x : r.samples) {
      sum += double(x.density);
      mx = std::max(mx, double(x.density));
    }
    const double chosen = s.compositing == Compositing::Average ? sum / double(r.samples.size()) : mx;
    const glm::dvec4 tf = tableLookup(tracer.table(), chosen);
    EXPECT_LT(test::maxAbs(glm::dvec3(r.C), glm::dvec3(tf) * tf.w), 1e-5);
    EXPECT_NEAR(double(r.A), tf.w, 1e-5);
  }
  if (s.compositing == Compositing::First) {
    EXPECT_EQ(r.terminatedAt, firstCrossing);
    EXPECT_EQ(r.surfaceHit, firstCrossing >= 0);
    if (firstCrossing > 0) {
      const SampleRecord& p = r.samples[std::size_t(firstCrossing - 1)];
      const SampleRecord& q = r.samples[std::size_t(firstCrossing)];
      const double f = (double(s.isoValue) - double(p.density)) / (double(q.density) - double(p.density));
      EXPECT_NEAR(double(r.tHit), double(p.t) + f * (double(q.t) - double(p.t)), 1e-5);
      EXPECT_GE(r.tHit, p.t - 1e-6f);
      EXPECT_LE(r.tHit, q.t + 1e-6f);
    } else if (firstCrossing == 0) {
      EXPECT_EQ(r.tHit, r.samples[0].t);
    }
    if (r.surfaceHit) {
      EXPECT_EQ(r.A, 1.0f);
      if (!s.lighting) {
        EXPECT_LT(test::maxAbs(glm::dvec3(r.C), glm::dvec3(tableLookup(tracer.table(), s.isoValue))), 1e-6);
      }
    } else {
      EXPECT_EQ(r.A, 0.0f);
      EXPECT_EQ(r.pixel, s.background);
    }
  }
}

TEST(TracerRecords, ScreenTablesEndInTheRenderedPixel) {
  const Volume v = recordVolume();
  const TransferFunction tf = recordTF();
  const int W = 7, H = 5;
  for (const Variant& variant : variants()) {
    const Tracer tracer(v, tf, variant.settings);
    ImageRenderOptions options;
    options.threads = 2;
    options.tileSize = 3;
    const Image image = tracer.render(kCamera, W, H, options);
    const std::vector<std::uint8_t> rgb = toRgb8(image);
    const std::vector<RayRecord> records = tracer.traceScreen(kCamera, W, H);
    ASSERT_EQ(records.size(), std::size_t(W * H));
    int hits = 0;
    for (int py = 0; py < H; ++py) {
      for (int px = 0; px < W; ++px) {
        const std::string what = variant.name + ", pixel " + std::to_string(px) + "," + std::to_string(py);
        const RayRecord& r = records[std::size_t(py * W + px)];
        const glm::vec3 P = image.at(px, py);
        for (int c = 0; c < 3; ++c) {
          EXPECT_EQ(toByte(r.pixel[c]), rgb[std::size_t(3 * (py * W + px) + c)]) << what << " channel " << c;
          EXPECT_LT(std::abs(r.pixel[c] - P[c]), 1e-6f)
              << what << " channel " << c << ": record " << r.pixel[c] << ", render " << P[c];
        }
        // The single-pixel trace is the same ray.
        const RayRecord one = tracer.tracePixel(kCamera, W, H, px, py);
        EXPECT_EQ(one.pixel, r.pixel) << what;
        EXPECT_EQ(one.samples.size(), r.samples.size()) << what;
        checkRecord(r, v, tracer, what);
        hits += r.hitBox ? 1 : 0;
      }
    }
    EXPECT_GT(hits, W * H / 2) << variant.name;
  }
}

TEST(TracerRecords, EarlyTerminationAndFirstHitHappenInThisScene) {
  // Guards the scene above: without terminations and hits, the consistency checks would be idle.
  const Volume v = recordVolume();
  int terminated = 0, surfaceHits = 0, surfaceMisses = 0;
  for (const Variant& variant : variants()) {
    const Tracer tracer(v, recordTF(), variant.settings);
    for (const RayRecord& r : tracer.traceScreen(kCamera, 7, 5)) {
      if (variant.settings.compositing == Compositing::Accumulate && r.terminatedAt >= 0) ++terminated;
      if (variant.settings.compositing == Compositing::First) (r.surfaceHit ? surfaceHits : surfaceMisses) += r.hitBox;
    }
  }
  EXPECT_GT(terminated, 0);
  EXPECT_GT(surfaceHits, 0);
  EXPECT_GT(surfaceMisses, 0);
}

TEST(TracerRecords, RecordsDoNotChangeTheResult) {
  // trace (with records) and cast (without) give the same result for the same ray (to float
  // rounding: the record-free march may group its arithmetic differently).
  const Volume v = recordVolume();
  for (const Variant& variant : variants()) {
    const Tracer tracer(v, recordTF(), variant.settings);
    for (int py = 0; py < 5; ++py) {
      for (int px = 0; px < 7; ++px) {
        glm::vec3 o, d;
        Tracer::pixelRay(kCamera, 7, 5, px, py, o, d);
        const RayRecord r = tracer.trace(o, d);
        const RayValue<float> c = tracer.cast(o, d);
        EXPECT_LT(test::maxAbs(glm::dvec3(r.C), glm::dvec3(c.C)), 1e-6) << variant.name << " pixel " << px << "," << py;
        EXPECT_NEAR(r.A, c.A, 1e-6) << variant.name << " pixel " << px << "," << py;
        EXPECT_EQ(r.segments, c.segments) << variant.name;
        EXPECT_EQ(int(r.samples.size()), c.samplesTaken) << variant.name;
      }
    }
  }
}

TEST(TracerRecords, RenderIsIndependentOfThreadsAndTiles) {
  const Volume v = recordVolume();
  const Tracer tracer(v, recordTF(), variants()[2].settings);
  ImageRenderOptions one;
  one.threads = 1;
  const Image reference = tracer.render(kCamera, 19, 13, one);
  for (const int threads : {2, 3}) {
    for (const int tile : {1, 5, 64}) {
      ImageRenderOptions o;
      o.threads = threads;
      o.tileSize = tile;
      const Image image = tracer.render(kCamera, 19, 13, o);
      EXPECT_EQ(compareImages(image, reference).maxAbs, 0.0) << threads << " threads, tile " << tile;
    }
  }
}

TEST(TracerRecords, RaysMarchedSideBySideGiveEachRaysOwnPixel) {
  // render() marches a tile's rays several at a time, interleaved in each thread (the unlit
  // Accumulate march, RaycastKernel::marchRays): with tiles of one ray each (nothing
  // interleaved) as the reference, tiles of fewer rays than are marched at once and of more (the
  // marches that end give their place to the next rays) give every pixel bit for bit, and the
  // same samples; the pixels are cast()'s for their rays (one ray, no skipping, to the rounding
  // of cast's own normalisation of the direction: a few ulps, also where lit, which marches one ray
  // at a time in both).
  const Volume v = recordVolume();
  const int W = 19, H = 13;
  int tested = 0;
  for (const Variant& variant : variants()) {
    const Tracer tracer(v, recordTF(), variant.settings);
    ImageRenderOptions single;
    single.threads = 1;
    single.tileSize = 1;
    RenderStats singleStats;
    const Image reference = tracer.render(kCamera, W, H, single, &singleStats);
    for (int py = 0; py < H; ++py) {
      for (int px = 0; px < W; ++px) {
        glm::vec3 o, d;
        Tracer::pixelRay(kCamera, W, H, px, py, o, d);
        const glm::vec3 cast = tracer.cast(o, d).pixel;
        EXPECT_LT(test::maxAbs(glm::dvec3(reference.at(px, py)), glm::dvec3(cast)), 1e-5)
            << variant.name << ", pixel " << px << "," << py;
      }
    }
    for (const int tile : {2, 3, 64}) {
      ImageRenderOptions options;
      options.threads = 2;
      options.tileSize = tile;
      RenderStats stats;
      const Image image = tracer.render(kCamera, W, H, options, &stats);
      EXPECT_EQ(compareImages(image, reference).maxAbs, 0.0) << variant.name << ", tile " << tile;
      EXPECT_EQ(stats.samples, singleStats.samples) << variant.name << ", tile " << tile;
      ++tested;
    }
  }
  EXPECT_EQ(tested, int(variants().size()) * 3);
}

TEST(TracerRecords, TilesBesideTheBoxAreTheirBackground) {
  // render() gives a tile whose rays all miss the box (its rectangle outside the box's outline
  // in the image plane) its pixels' backgrounds without marching them: every pixel is still its
  // traced ray's, the background exactly where that ray misses the box, for tiles of 1, 4 and 7
  // pixels beside every side of the outline (the box, seen from a corner, is a hexagon in the
  // middle of the image, and each of its rays has some alpha: its densities are ≥ 0.1·x). The
  // records' march rounds a few ulps differently (as in the test above).
  const Volume v = recordVolume();
  const Camera camera{glm::vec3(1.35f, 1.1f, 1.55f), glm::vec3(0.05f, -0.02f, 0.03f), glm::vec3(0, 1, 0), 40.0f};
  const int W = 41, H = 29;
  for (const Variant& variant : variants()) {
    const Tracer tracer(v, recordTF(), variant.settings);
    const std::vector<RayRecord> records = tracer.traceScreen(camera, W, H);
    int misses = 0, hits = 0;
    for (const RayRecord& r : records) (r.hitBox ? hits : misses) += 1;
    EXPECT_GT(misses, W * H / 4) << variant.name;
    EXPECT_GT(hits, W * H / 4) << variant.name;
    for (const int tile : {1, 4, 7}) {
      ImageRenderOptions options;
      options.threads = 2;
      options.tileSize = tile;
      const Image image = tracer.render(camera, W, H, options);
      for (int py = 0; py < H; ++py) {
        for (int px = 0; px < W; ++px) {
          const RayRecord& r = records[std::size_t(py * W + px)];
          const glm::vec3 P = image.at(px, py);
          const std::string what = variant.name + ", tile " + std::to_string(tile) + ", pixel " + std::to_string(px) +
                                   "," + std::to_string(py);
          if (!r.hitBox) {
            EXPECT_EQ(P, variant.settings.background) << what;
            continue;
          }
          // (A First ray may hit no iso-surface.)
          if (variant.settings.compositing != Compositing::First) {
            EXPECT_NE(r.pixel, variant.settings.background) << what;
          }
          for (int c = 0; c < 3; ++c) EXPECT_LT(std::abs(r.pixel[c] - P[c]), 1e-5f) << what << " channel " << c;
        }
      }
    }
  }
}

TEST(TracerRecords, GeometryLayerMatchesTheTracedCut) {
  // §4 hybrid scenes: render() with per-pixel geometry equals trace() with the same cut and colour.
  const Volume v = recordVolume();
  const int W = 7, H = 5;
  std::vector<float> distance(std::size_t(W * H));
  std::vector<glm::vec3> color(std::size_t(W * H));
  for (int i = 0; i < W * H; ++i) {
    distance[std::size_t(i)] = i % 3 == 0 ? std::numeric_limits<float>::infinity() : 1.2f + 0.02f * float(i);
    color[std::size_t(i)] = glm::vec3(0.9f, 0.1f * float(i % 7), 0.3f);
  }
  for (const Variant& variant : variants()) {
    const Tracer tracer(v, recordTF(), variant.settings);
    ImageRenderOptions o;
    o.geometry.distance = distance.data();
    o.geometry.color = color.data();
    const Image image = tracer.render(kCamera, W, H, o);
    for (int py = 0; py < H; ++py) {
      for (int px = 0; px < W; ++px) {
        const std::size_t i = std::size_t(py * W + px);
        glm::vec3 orig, d;
        Tracer::pixelRay(kCamera, W, H, px, py, orig, d);
        const bool geometry = std::isfinite(distance[i]);
        const RayRecord r = tracer.trace(orig, d, distance[i], geometry ? color[i] : glm::vec3(-1.0f));
        EXPECT_LT(test::maxAbs(glm::dvec3(r.pixel), glm::dvec3(image.at(px, py))), 1e-6)
            << variant.name << " pixel " << px << "," << py;
        if (geometry && r.hitBox) {
          EXPECT_LE(r.t1, distance[i]) << variant.name;
        }
      }
    }
  }
}

TEST(TracerRecords, PixelRayFollowsThePinholeFormula) {
  // §3 in double: F, R = F × up, U = R × F, x = (2(px+0.5)/W − 1)·t·W/H, y = (1 − 2(py+0.5)/H)·t.
  const Camera cams[] = {kCamera, Camera{},
                         Camera{glm::vec3(0, 0, -3), glm::vec3(0.1f, 0.2f, 0), glm::vec3(1, 1, 0), 75.0f}};
  for (const Camera& cam : cams) {
    const int W = 9, H = 4;
    const glm::dvec3 F = glm::normalize(glm::dvec3(cam.target) - glm::dvec3(cam.eye));
    const glm::dvec3 R = glm::normalize(glm::cross(F, glm::dvec3(cam.up)));
    const glm::dvec3 U = glm::cross(R, F);
    const double t = std::tan(glm::radians(double(cam.fovDegrees)) / 2);
    for (int py = 0; py < H; ++py) {
      for (int px = 0; px < W; ++px) {
        const double x = (2.0 * (px + 0.5) / W - 1.0) * t * W / H, y = (1.0 - 2.0 * (py + 0.5) / H) * t;
        const glm::dvec3 expected = glm::normalize(x * R + y * U + F);
        glm::vec3 o, d;
        Tracer::pixelRay(cam, W, H, px, py, o, d);
        EXPECT_EQ(o, cam.eye);
        EXPECT_LT(test::maxAbs(glm::dvec3(d), expected), 1e-6) << px << "," << py;
      }
    }
  }
  // Row 0 is the top: its rays point more along U than the bottom row's.
  glm::vec3 o, top, bottom;
  Tracer::pixelRay(kCamera, 3, 3, 1, 0, o, top);
  Tracer::pixelRay(kCamera, 3, 3, 1, 2, o, bottom);
  EXPECT_GT(top.y, bottom.y);
}

TEST(TracerRecords, EmptySpaceSkippingLeavesTheImageBitForBit) {
  // render() skips macro cells the TF leaves invisible (Accumulate); records and cast() never do.
  // The image must not change by a bit, wherever the rays start and however the box is placed,
  // and on this sparse scene skipping must actually skip (fewer samples taken).
  // Faint noise below the threshold TF's edge, hard-edged boxes whose faces sit two voxels past a
  // macro-cell boundary (8 voxels) or three before one, so a skip that runs past a cell's promise
  // shows; 2×2×2 blocks just above the edge (within 3 table entries), so a lookup footprint that
  // is too narrow shows; a single bright voxel and a small smooth blob.
  const glm::ivec3 dims(40, 24, 56);
  struct Box {
    glm::ivec3 lo, hi;
    double density;
  };
  const Box boxes[] = {{{18, 10, 26}, {20, 12, 28}, 0.9},  {{34, 2, 42}, {36, 4, 44}, 0.9},
                       {{10, 18, 10}, {12, 21, 12}, 0.9},  {{11, 3, 43}, {13, 5, 45}, 0.9},
                       {{26, 17, 34}, {26, 17, 34}, 0.9},  {{30, 18, 12}, {31, 19, 13}, 0.2515},
                       {{5, 12, 30}, {6, 13, 31}, 0.2515}, {{22, 9, 50}, {23, 10, 51}, 0.2515}};
  std::uint32_t state = 77u;
  const Volume v = test::fieldVolume(
      dims,
      [&](int x, int y, int z) {
        state = state * 1664525u + 1013904223u;
        const double noise = 0.2 * double(state >> 8) / double(1u << 24);
        for (const Box& b : boxes) {
          if (glm::all(glm::greaterThanEqual(glm::ivec3(x, y, z), b.lo)) &&
              glm::all(glm::lessThanEqual(glm::ivec3(x, y, z), b.hi))) {
            return b.density;
          }
        }
        const glm::dvec3 q(x - 30.0, y - 6.0, z - 9.5);
        return std::max(noise, 0.8 * std::exp(-glm::dot(q, q) / 6.0));
      },
      glm::vec3(1.0f, 1.3f, 0.9f));
  const TransferFunction band({ControlPoint{0.0f, {0, 0, 0, 0}}, ControlPoint{0.3f, {0, 0, 0, 0}},
                               ControlPoint{0.31f, {1.0f, 0.5f, 0.2f, 0.4f}}, ControlPoint{0.32f, {0, 0, 0, 0}},
                               ControlPoint{0.7f, {0, 0, 0, 0}}, ControlPoint{1.0f, {0.9f, 0.9f, 1.0f, 0.9f}}});
  const TransferFunction threshold({ControlPoint{0.0f, {0, 0, 0, 0}}, ControlPoint{0.2505f, {0, 0, 0, 0}},
                                    ControlPoint{0.2505f, {0.3f, 0.6f, 1.0f, 0.05f}},
                                    ControlPoint{1.0f, {1, 1, 1, 0.7f}}});
  const Camera cameras[] = {
      Camera{},
      Camera{glm::vec3(-0.2f, 0.1f, 0.3f), glm::vec3(0.3f, -0.1f, -0.4f), glm::vec3(0, 1, 0), 80.0f},  // inside
      Camera{glm::vec3(0.05f, 2.5f, 0.02f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 25.0f},               // along -y
      Camera{glm::vec3(3.0f, 0.0f, 0.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 22.0f},                 // along -x
      Camera{glm::vec3(-1.7f, -1.2f, -1.5f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 30.0f},
      Camera{glm::vec3(-2.6f, 0.05f, 0.1f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 24.0f},  // along +x
      Camera{glm::vec3(0.1f, -2.6f, 0.05f), glm::vec3(0.0f), glm::vec3(0, 0, 1), 24.0f},  // along +y
      Camera{glm::vec3(0.02f, 0.1f, -2.6f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 24.0f},  // along +z
  };
  ModelTransform moved;
  moved.rotationDegrees = glm::vec3(15.0f, -40.0f, 5.0f);
  moved.translation = glm::vec3(0.1f, 0.0f, -0.05f);
  moved.scale = 0.8f;
  std::uint64_t samplesOn = 0, samplesOff = 0;
  for (const TransferFunction* tf : {&band, &threshold}) {
    for (const ModelTransform& model : {ModelTransform{}, moved}) {
      for (const float step : {0.25f, 1.0f, 3.3f}) {
        for (int flags = 0; flags < 4; ++flags) {
          RenderSettings s = test::settingsFor(Compositing::Accumulate, step);
          s.lighting = flags & 1;
          s.earlyTermination = flags & 2;
          s.opacityCutoff = 0.5f;
          RenderSettings off = s;
          off.skipEmptySpace = false;
          s.skipEmptySpace = true;
          const Tracer skipping(v, *tf, s, model), plain(v, *tf, off, model);
          for (std::size_t c = 0; c < std::size(cameras); ++c) {
            RenderStats on, without;
            const Image a = skipping.render(cameras[c], 40, 30, {}, &on);
            const Image b = plain.render(cameras[c], 40, 30, {}, &without);
            EXPECT_TRUE(on.skippedEmptySpace);
            EXPECT_FALSE(without.skippedEmptySpace);
            samplesOn += on.samples;
            samplesOff += without.samples;
            const ImageError err = compareImages(a, b);
            EXPECT_EQ(err.maxAbs, 0.0) << "camera " << c << ", step " << step << ", lighting " << s.lighting << ", ERT "
                                       << s.earlyTermination << ", moved " << (model.scale != 1.0f) << ", TF "
                                       << (tf == &band ? "band" : "threshold");
          }
        }
      }
    }
  }
  std::printf("[ measured ] empty-space skipping took %.1f%% of the samples\n",
              100.0 * double(samplesOn) / double(samplesOff));
  EXPECT_LT(samplesOn, samplesOff);
}

TEST(TracerRecords, SkippedIntervalsAreWhatTheImageRenderSkips) {
  // A ray's `skipped` lists the samples render() leaves out of that ray as empty space: the
  // render's sample count is, ray for ray, the records' samples up to the termination less the
  // skipped ones; each skipped sample is one the TF leaves invisible; the intervals come in ray
  // order without overlap, inside the chord, their cells around the samples they cover.
  const glm::ivec3 dims(36, 28, 40);
  const Volume v = test::fieldVolume(dims, [](int x, int y, int z) {
    const glm::dvec3 a(x - 12.0, y - 14.0, z - 25.0), b(x - 26.0, y - 10.0, z - 12.0);
    return 0.9 * std::exp(-glm::dot(a, a) / 10.0) + 0.7 * std::exp(-glm::dot(b, b) / 4.0);
  });
  const TransferFunction tf({ControlPoint{0.0f, {0, 0, 0, 0}}, ControlPoint{0.3f, {0, 0, 0, 0}},
                             ControlPoint{0.5f, {1.0f, 0.6f, 0.2f, 0.3f}}, ControlPoint{1.0f, {1, 1, 1, 0.9f}}});
  const Camera camera{glm::vec3(1.1f, 0.6f, 1.6f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 38.0f};
  const int W = 24, H = 18;
  int skippingRays = 0;
  for (const float step : {1.0f, 0.45f, 2.7f}) {
    for (const bool ert : {false, true}) {
      RenderSettings s = test::settingsFor(Compositing::Accumulate, step);
      s.earlyTermination = ert;
      s.opacityCutoff = 0.6f;
      s.skipEmptySpace = true;
      const Tracer tracer(v, tf, s);
      RenderStats stats;
      tracer.render(camera, W, H, {}, &stats);
      const std::vector<RayRecord> rays = tracer.traceScreen(camera, W, H);
      std::uint64_t expected = 0;
      for (const RayRecord& r : rays) {
        EXPECT_TRUE(r.skipping);
        const int marched = r.terminatedAt >= 0 ? r.terminatedAt + 1 : r.segments;
        expected += std::uint64_t(marched - r.skippedSamples());
        skippingRays += r.skipped.empty() ? 0 : 1;
        int previous = 0;
        for (const SkippedInterval& k : r.skipped) {
          ASSERT_LE(previous, k.from);
          ASSERT_LT(k.from, k.to);
          ASSERT_LE(k.to, marched);
          previous = k.to;
          EXPECT_LE(r.t0 - 1e-5f, k.t0);
          EXPECT_LT(k.t0, k.t1);
          EXPECT_LE(k.t1, r.t1 + 1e-5f);
          EXPECT_TRUE(glm::all(glm::lessThanEqual(k.cellLow, k.cellHigh)));
          for (int j = k.from; j < k.to; ++j) {
            const SampleRecord& sample = r.samples[std::size_t(j)];
            EXPECT_EQ(sample.tfColor.w, 0.0f) << "skipped sample " << j << " is visible";
            // Its voxel coordinate lies in the cells (cell c covers g + ½ ∈ [4c, 4c + 4)), widened by
            // the half voxel the step keeps to spare.
            const glm::vec3 cell = (sample.voxelCoord + 0.5f) / float(MacroCellGrid::kCellSize);
            EXPECT_TRUE(glm::all(glm::greaterThanEqual(cell, glm::vec3(k.cellLow) - 0.13f)) &&
                        glm::all(glm::lessThan(cell, glm::vec3(k.cellHigh + 1) + 0.13f)))
                << "sample " << j << " outside its skipped cells";
          }
        }
      }
      EXPECT_EQ(expected, stats.samples) << "step " << step << ", ERT " << ert;
    }
  }
  EXPECT_GT(skippingRays, 100);
  // Off, or another method: nothing is said to be skipped.
  RenderSettings off = test::settingsFor(Compositing::Accumulate, 1.0f);
  off.skipEmptySpace = false;
  const RayRecord none = Tracer(v, tf, off).tracePixel(camera, W, H, W / 2, H / 2);
  EXPECT_FALSE(none.skipping);
  EXPECT_TRUE(none.skipped.empty());
  RenderSettings maximum = test::settingsFor(Compositing::Maximum, 1.0f);
  EXPECT_FALSE(Tracer(v, tf, maximum).tracePixel(camera, W, H, W / 2, H / 2).skipping);
}

}  // namespace
}  // namespace vvrt
