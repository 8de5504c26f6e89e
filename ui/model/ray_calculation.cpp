// The ray calculation view: formulas and words per method, the table from the tracer's record,
// and the trilinear breakdown of one sample recomputed with the shared core.
#include "vvrt/ui/model/ray_calculation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "vvrt/raycast/image.h"
#include "vvrt/raycast/march_params.h"
#include "vvrt/raycast/raycast_kernel.h"
#include "vvrt/raycast/reconstruction.h"

namespace vvrt::ui {

namespace {

std::string num(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string vec(glm::vec3 v, int decimals = 3) {
  std::string out = "(";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::string
  out += num(v.x, decimals);
  out += ", ";
  out += num(v.y, decimals);
  out += ", ";
  out += num(v.z, decimals);
  out += ")";
  return out;
}

std::string join(const std::vector<std::string>& lines, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) out += (i ? sep : "") + lines[i];
  return out;
}

// The step Δ and voxel size δ the tracer marched with: the same parameters as it builds them.
MarchParamsOf<float> marchedWith(const RenderSettings& s, const Volume& volume, const ModelTransform& model) {
  return marchParams<MarchParamsOf<float>>(s, VolumeShape::of(volume), model);
}

}  // namespace

const char* toString(RayEnd end) {
  switch (end) {
    case RayEnd::MissedVolume: return "missed the volume";
    case RayEnd::NoSamples: return "no samples";
    case RayEnd::ClippedAway: return "clipped away";
    case RayEnd::LeftVolume: return "left the volume";
    case RayEnd::EarlyTermination: return "early ray termination";
    case RayEnd::FirstHit: return "first hit";
    case RayEnd::SampleCap: return "sample cap";
  }
  return "?";
}

RayEnd rayEnd(const RayRecord& record, Compositing method) {
  if (!record.hitBox) return RayEnd::MissedVolume;
  if (record.samples.empty()) return record.clipped ? RayEnd::ClippedAway : RayEnd::NoSamples;
  if (record.terminatedAt >= 0 && method == Compositing::Accumulate) return RayEnd::EarlyTermination;
  if (record.terminatedAt >= 0 && method == Compositing::First) return RayEnd::FirstHit;
  return record.capped ? RayEnd::SampleCap : RayEnd::LeftVolume;
}

float tracerVoxelDensity(const Volume& volume, int x, int y, int z) {
  const std::size_t i = volume.index(x, y, z);
  switch (volume.dtype()) {
    // uint8: the tracer's table holds float(v)/255 (correctly rounded; Volume::density multiplies
    // by 1/255, which differs in the last bit for some v).
    case DType::UInt8: return float(volume.as<std::uint8_t>()[i]) / 255.0f;
    case DType::UInt16: return float(volume.as<std::uint16_t>()[i]) * (1.0f / 65535.0f);
    case DType::Int16:
      return std::clamp(float(volume.as<std::int16_t>()[i]) * volume.densityScale() + volume.densityOffset(), 0.0f,
                        1.0f);
    case DType::Float32: break;
  }
  return std::clamp(volume.as<float>()[i] * volume.densityScale() + volume.densityOffset(), 0.0f, 1.0f);
}

CompositingFormula compositingFormula(const RenderSettings& s) {
  CompositingFormula f;
  f.method = s.compositing;
  const FormulaSymbol symB{"B", "B", "the background colour behind the volume"};
  const FormulaSymbol symP{"P", "P", "the final pixel colour"};
  const FormulaSymbol symC{"C", "C", "the colour composited so far (premultiplied by opacity)"};
  const FormulaSymbol symO{"O", "O", "the opacity composited so far (0: see-through, 1: opaque)"};
  const FormulaSymbol symd{"d", "d", "the sample's density, interpolated trilinearly from the 8 voxels around it"};
  const std::string lightLine = "c = c_TF·(ka + kd·|N·L|) + ks·|N·H|^p";
  const std::string lightPlain = "c = c_TF*(ka + kd*|N.L|) + ks*|N.H|^p";
  const FormulaSymbol symLight{
      "N, L, H", "N, L, H",
      "surface normal (from the density gradient), direction to the light, half vector; ka = " + num(s.ambient, 2) +
          ", kd = " + num(s.diffuse, 2) + ", ks = " + num(s.specular, 2) + ", p = " + num(s.shininess, 0)};
  switch (s.compositing) {
    case Compositing::Accumulate: {
      f.name = "Accumulate";
      f.summary =
          "Front to back: each sample adds its colour, weighted by its opacity and by how much light still "
          "gets through the samples in front of it.";
      f.prettyLines.push_back("(c, o) = TF(d)");
      f.plainLines.push_back("(c, o) = TF(d)");
      if (s.lighting) {
        f.prettyLines.push_back(lightLine);
        f.plainLines.push_back(lightPlain);
      }
      if (s.opacityCorrection) {
        f.prettyLines.push_back("α = 1 − (1 − o)^(ℓ/δ)");
        f.plainLines.push_back("alpha = 1 - (1 - o)^(l/delta)");
      } else {
        f.prettyLines.push_back("α = o");
        f.plainLines.push_back("alpha = o");
      }
      f.prettyLines.push_back("C ← C + (1 − O)·α·c");
      f.plainLines.push_back("C <- C + (1 - O)*alpha*c");
      f.prettyLines.push_back("O ← O + (1 − O)·α");
      f.plainLines.push_back("O <- O + (1 - O)*alpha");
      f.symbols.push_back(symd);
      f.symbols.push_back({"c", "c",
                           s.lighting ? "the sample's colour from the transfer function, then lit"
                                      : "the sample's colour from the transfer function"});
      f.symbols.push_back({"o", "o", "the transfer function's opacity: how much a slab one voxel thick absorbs"});
      if (s.opacityCorrection) {
        f.symbols.push_back({"α", "alpha", "the sample's opacity, corrected for the segment it stands for"});
        f.symbols.push_back({"ℓ", "l", "the length of the sample's segment (the step, shorter for the last one)"});
        f.symbols.push_back({"δ", "delta", "the size of one voxel, so ℓ/δ is the segment length in voxels"});
      } else {
        f.symbols.push_back({"α", "alpha", "the sample's opacity: o itself (per-sample mode, no correction)"});
      }
      if (s.lighting) f.symbols.push_back(symLight);
      f.symbols.push_back(symC);
      f.symbols.push_back(symO);
      f.symbols.push_back({"1 − O", "1 - O", "the transparency left: how much of this sample still reaches the eye"});
      break;
    }
    case Compositing::Maximum: {
      f.name = "Maximum";
      f.summary =
          "Maximum intensity projection: the ray keeps the highest density it meets, and only that density "
          "is coloured.";
      f.prettyLines = {"d_max ← max(d_max, d)", "(c, o) = TF(d_max)", "C = o·c", "O = o"};
      f.plainLines = {"d_max <- max(d_max, d)", "(c, o) = TF(d_max)", "C = o*c", "O = o"};
      f.symbols = {symd,
                   {"d_max", "d_max", "the highest density of the samples so far"},
                   {"c", "c", "the colour the transfer function gives d_max"},
                   {"o", "o", "the opacity the transfer function gives d_max"},
                   symC,
                   symO};
      break;
    }
    case Compositing::Average: {
      f.name = "Average";
      f.summary = "The ray averages the densities of all its samples (zeros included), and colours the average.";
      f.prettyLines = {"d̄ = (d₀ + d₁ + … + d_(N−1)) / N", "(c, o) = TF(d̄)", "C = o·c", "O = o"};
      f.plainLines = {"d_avg = (d_0 + d_1 + ... + d_(N-1)) / N", "(c, o) = TF(d_avg)", "C = o*c", "O = o"};
      f.symbols = {symd,
                   {"d̄", "d_avg", "the mean density of the samples (the table shows the mean so far)"},
                   {"N", "N", "the number of samples on the ray"},
                   {"c", "c", "the colour the transfer function gives the mean density"},
                   {"o", "o", "the opacity the transfer function gives the mean density"},
                   symC,
                   symO};
      break;
    }
    case Compositing::First: {
      f.name = "First hit";
      f.summary =
          "The ray stops at the first place where the density reaches the density matching value v: an "
          "iso-surface.";
      f.prettyLines = {"first k with d_(k−1) < v ≤ d_k (or d₀ ≥ v)",
                       "t_hit = t_(k−1) + (v − d_(k−1)) / (d_k − d_(k−1)) · (t_k − t_(k−1))", "c = TF(v).rgb"};
      f.plainLines = {"first k with d_(k-1) < v <= d_k (or d_0 >= v)",
                      "t_hit = t_(k-1) + (v - d_(k-1)) / (d_k - d_(k-1)) * (t_k - t_(k-1))", "c = TF(v).rgb"};
      if (s.lighting) {
        f.prettyLines.push_back(lightLine + " (at the hit point)");
        f.plainLines.push_back(lightPlain + " (at the hit point)");
      }
      f.prettyLines.push_back("C = c, O = 1 (no crossing: C = 0, O = 0)");
      f.plainLines.push_back("C = c, O = 1 (no crossing: C = 0, O = 0)");
      f.symbols = {symd,
                   {"v", "v", "the density matching value, here " + num(s.isoValue, 3)},
                   {"k", "k", "the index of the first sample at or above v"},
                   {"t_hit", "t_hit", "where the surface is, interpolated between the two samples' positions"},
                   {"c", "c", "the surface colour: the transfer function's colour at v"}};
      if (s.lighting) f.symbols.push_back(symLight);
      f.symbols.push_back(symC);
      f.symbols.push_back(symO);
      break;
    }
  }
  f.prettyLines.push_back("P = C + (1 − O)·B");
  f.plainLines.push_back("P = C + (1 - O)*B");
  f.symbols.push_back(symB);
  f.symbols.push_back(symP);
  f.pretty = join(f.prettyLines, "; ");
  f.plain = join(f.plainLines, "; ");
  return f;
}

std::string terminationRule(const RenderSettings& s) {
  std::string rule;
  switch (s.compositing) {
    case Compositing::Accumulate:
      if (s.earlyTermination) {
        rule = "stops after the first sample with O ≥ " + num(s.opacityCutoff, 2) +
               " (early ray termination on), otherwise where it leaves the volume";
      } else {
        rule = "runs through the whole volume (early ray termination off; with it on, the ray would stop once O ≥ " +
               num(s.opacityCutoff, 2) + ")";
      }
      break;
    case Compositing::Average:
    case Compositing::Maximum:
      rule = std::string("uses every sample until it leaves the volume (") +
             (s.compositing == Compositing::Average ? "Average" : "Maximum") +
             " needs all of them, so early ray termination does not apply)";
      break;
    case Compositing::First:
      rule = "stops at the first sample whose density reaches v = " + num(s.isoValue, 3) +
             " (d_(k−1) < v ≤ d_k); without a crossing it leaves the volume and the pixel shows the background";
      break;
  }
  return rule + "; at most " + std::to_string(s.maxSegments) + " samples per ray";
}

RayCalculation buildRayCalculation(const RayRecord& record, const RenderSettings& s, const Volume& volume,
                                   const ModelTransform& model, glm::ivec2 pixel) {
  RayCalculation rc;
  rc.pixel = pixel;
  rc.formula = compositingFormula(s);
  rc.terminationRule = terminationRule(s);
  rc.hitVolume = record.hitBox;
  rc.t0 = record.t0;
  rc.t1 = record.t1;
  rc.segments = record.segments;
  const MarchParamsOf<float> P = marchedWith(s, volume, model);
  rc.voxelSize = P.dt0;
  rc.stepWorld = P.dt;
  if (record.capped && record.segments > 0) rc.stepWorld = (record.t1 - record.t0) / float(record.segments);
  rc.C = record.C;
  rc.O = record.A;
  rc.pixelColor = record.pixel;
  // The record's pixel is C + (1 − A)·B; B is the background unless geometry stood behind.
  rc.background = s.background;
  rc.rgb8 = {toByte(record.pixel.x), toByte(record.pixel.y), toByte(record.pixel.z)};
  rc.tHit = record.tHit;

  if (s.compositing == Compositing::Accumulate) {
    const float stepVoxels = rc.stepWorld / rc.voxelSize;
    if (s.opacityCorrection) {
      const float example = 1.0f - std::pow(1.0f - 0.3f, stepVoxels);
      rc.opacityCorrection =
          "α = 1 − (1 − o)^(ℓ/δ): o is the opacity of a slab one voxel thick (δ = " + num(rc.voxelSize, 5) +
          "); a full segment is ℓ/δ = " + num(stepVoxels, 3) + " voxels, so o = 0.300 gives α = " + num(example, 3);
    } else {
      rc.opacityCorrection = "per-sample mode: α = o whatever the step (" + num(stepVoxels, 3) +
                             " voxels), so the image changes with the step";
    }
  } else {
    rc.opacityCorrection = rc.formula.name +
                           " does not use opacity correction: o is the transfer function's "
                           "opacity as it is";
  }

  const std::size_t n = record.samples.size();
  rc.rows.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const SampleRecord& sr = record.samples[k];
    RayCalculationRow row;
    row.index = int(k);
    row.t = sr.t;
    row.position = sr.position;
    row.voxelCoord = sr.voxelCoord;
    row.segmentLength = sr.segmentLength;
    row.segmentVoxels = sr.segmentLength / rc.voxelSize;
    row.density = sr.density;
    row.tfColor = glm::vec3(sr.tfColor);
    row.color = sr.shadedColor;
    row.opacity = sr.tfColor.w;
    row.alpha = sr.alpha;
    row.C = sr.C;
    row.O = sr.A;
    row.contributes = s.compositing == Compositing::Accumulate && sr.alpha > 0.0f;
    rc.rows.push_back(row);
  }

  // Empty-space skipping: what the image render leaves out of this ray (the rows stay, the
  // records hold every sample).
  for (const SkippedInterval& skip : record.skipped) {
    for (int k = std::max(skip.from, 0); k < skip.to && std::size_t(k) < n; ++k) rc.rows[std::size_t(k)].skipped = true;
  }
  rc.skippedSamples = record.skippedSamples();
  rc.skippedIntervals = int(record.skipped.size());
  if (record.skipping) {
    const auto counted = [](int count, const char* noun) {
      return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
    };
    rc.skippingText = "skipped: " + counted(rc.skippedSamples, "sample") + " in " +
                      counted(rc.skippedIntervals, "interval") + " of empty space (green in the table)";
  } else if (!s.skipEmptySpace) {
    rc.skippingText = "skipped: none, empty-space skipping is off";
  } else {
    rc.skippingText = "skipped: none, empty-space skipping works with Accumulate only";
  }

  // Why and where the ray ended.
  rc.end = rayEnd(record, s.compositing);
  if (rc.end == RayEnd::MissedVolume) {
    rc.endReason = "the ray misses the volume: no samples, the pixel shows the background";
  } else if (rc.end == RayEnd::NoSamples) {
    rc.endReason = "opaque geometry (or the near cut) stands in front of the volume on this ray: no samples";
  } else if (rc.end == RayEnd::ClippedAway) {
    rc.endReason =
        "the clip planes and clip box keep no part of this ray inside the volume: no samples, the pixel "
        "shows the background";
  } else if (rc.end == RayEnd::EarlyTermination) {
    rc.terminationRow = record.terminatedAt;
    const auto& last = rc.rows[std::size_t(rc.terminationRow)];
    const int skipped = record.segments - (record.terminatedAt + 1);
    rc.endReason = "after sample " + std::to_string(record.terminatedAt) + " the opacity O = " + num(last.O, 4) +
                   " ≥ cutoff " + num(s.opacityCutoff, 2) + ": early ray termination stops the ray; " +
                   std::to_string(skipped) + " of its " + std::to_string(record.segments) +
                   " samples are never computed";
  } else if (rc.end == RayEnd::FirstHit) {
    const int k = record.terminatedAt;
    rc.terminationRow = k;
    const auto& hit = rc.rows[std::size_t(k)];
    if (k == 0) {
      rc.endReason = "sample 0 already has d = " + num(hit.density, 4) + " ≥ v = " + num(s.isoValue, 3) +
                     ": the surface is hit at its position, t = " + num(record.tHit, 4);
    } else {
      const auto& before = rc.rows[std::size_t(k - 1)];
      rc.endReason = "d_" + std::to_string(k - 1) + " = " + num(before.density, 4) + " < v = " + num(s.isoValue, 3) +
                     " ≤ d_" + std::to_string(k) + " = " + num(hit.density, 4) +
                     ": the surface is hit at t = " + num(record.tHit, 4) + " (interpolated between samples " +
                     std::to_string(k - 1) + " and " + std::to_string(k) + ")";
    }
  } else {
    rc.terminationRow = int(n) - 1;
    std::string how;
    if (record.capped) {
      how = "the ray needed more than " + std::to_string(s.maxSegments) + " samples at this step, so its " +
            std::to_string(record.segments) + " samples were spread wider (Δ = " + num(rc.stepWorld, 5) +
            " instead of " + num(P.dt, 5) + "); ";
    }
    how += "all " + std::to_string(record.segments) + " samples taken, the ray leaves the " +
           (record.clipped ? "clipped region" : "volume") + " at t1 = " + num(record.t1, 4);
    if (record.clipped) how += " (clipping cut its interval to [" + num(record.t0, 4) + ", " + num(record.t1, 4) + "])";
    if (s.compositing == Compositing::Average) {
      // The mean as the core sums it: in float, in sample order, divided by N.
      float sum = 0.0f;
      for (const auto& r : rc.rows) sum = sum + r.density;
      how += "; d̄ = " + num(sum / float(record.segments), 4) + " is coloured";
    } else if (s.compositing == Compositing::Maximum) {
      float dMax = 0.0f;
      for (const auto& r : rc.rows) dMax = std::max(dMax, r.density);
      how += "; d_max = " + num(dMax, 4) + " is coloured";
    } else if (s.compositing == Compositing::First) {
      how += "; no sample reached v = " + num(s.isoValue, 3) + ", so the pixel shows the background";
    }
    rc.endReason = how;
  }
  if (rc.terminationRow >= 0) rc.rows[std::size_t(rc.terminationRow)].terminates = true;

  const glm::vec3 behind = (1.0f - record.A) * rc.background;
  rc.resultText = "P = C + (1 − O)·B = " + vec(record.C) + " + (1 − " + num(record.A, 3) + ")·" + vec(rc.background) +
                  " = " + vec(record.C + behind) + " → RGB " + std::to_string(rc.rgb8[0]) + ", " +
                  std::to_string(rc.rgb8[1]) + ", " + std::to_string(rc.rgb8[2]);
  // The empty lead-in (outside the body the rays first cross air or background).
  const auto empty = [&](const RayCalculationRow& r) {
    return r.density == 0.0f || (s.compositing == Compositing::Accumulate && r.alpha == 0.0f);
  };
  const int foldable = rc.terminationRow >= 0 ? rc.terminationRow : int(rc.rows.size()) - 1;
  int lead = 0;
  while (lead < foldable && empty(rc.rows[std::size_t(lead)])) ++lead;
  rc.leadingEmptyRows = lead >= 2 ? lead : 0;
  return rc;
}

TrilinearBreakdown trilinearBreakdown(const RayRecord& record, int row, const RenderSettings&, const Volume& volume,
                                      const ModelTransform&) {
  if (row < 0 || std::size_t(row) >= record.samples.size()) {
    throw std::out_of_range("trilinearBreakdown: row " + std::to_string(row) + " is not in a ray of " +
                            std::to_string(record.samples.size()) + " samples");
  }
  // The voxel coordinate the march reconstructed this sample at, as the core recorded it, and
  // the core's cell and weights there: nothing of the march is re-derived here.
  const glm::vec3 g = record.samples[std::size_t(row)].voxelCoord;
  const TrilinearWeights cell = trilinearCellOf(g, volume.dims());

  TrilinearBreakdown b;
  b.row = row;
  b.voxelCoord = g;
  b.base = glm::ivec3(glm::floor(g));
  b.fraction = cell.w;
  std::array<float, 8> values{};
  for (int i = 0; i < 8; ++i) {
    const bool ux = (i & 1) != 0, uy = (i & 2) != 0, uz = (i & 4) != 0;
    values[std::size_t(i)] =
        tracerVoxelDensity(volume, ux ? cell.hi.x : cell.lo.x, uy ? cell.hi.y : cell.lo.y, uz ? cell.hi.z : cell.lo.z);
  }
  double weightSum = 0, weighted = 0;
  b.text = "d = ";
  for (int i = 0; i < 8; ++i) {
    const bool ux = (i & 1) != 0, uy = (i & 2) != 0, uz = (i & 4) != 0;
    TrilinearCorner& corner = b.corners[std::size_t(i)];
    corner.voxel = glm::ivec3(ux ? cell.hi.x : cell.lo.x, uy ? cell.hi.y : cell.lo.y, uz ? cell.hi.z : cell.lo.z);
    corner.value = values[std::size_t(i)];
    corner.weight =
        (ux ? cell.w.x : 1.0f - cell.w.x) * (uy ? cell.w.y : 1.0f - cell.w.y) * (uz ? cell.w.z : 1.0f - cell.w.z);
    weightSum += double(corner.weight);
    weighted += double(corner.weight) * double(corner.value);
    b.text += (i ? " + " : "") + num(corner.weight, 3) + "·" + num(corner.value, 3);
  }
  b.weightSum = float(weightSum);
  b.weightedSum = float(weighted);
  b.reconstructed = trilinearBlendOf(values, cell.w);
  b.recordedDensity = record.samples[std::size_t(row)].density;
  b.matchesRecord = std::abs(b.reconstructed - b.recordedDensity) <= 1e-6f;
  b.text += " = " + num(b.weightedSum, 4);
  return b;
}

}  // namespace vvrt::ui
