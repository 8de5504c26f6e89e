// Builtin volumes (procedural.h): analytic test signals and shapes, sampled at voxel centres of the
// world box (RENDERING.md §1) and quantised to their stored type. Owns the generators and their
// parameters; does not own storage or the density map (volume.h).
//
// Every generator evaluates a density in [0,1] at the world position of a voxel centre. Hard
// edges get a smooth profile a few voxels wide (edgeStep), so isosurfaces and their gradients stay
// smooth at any resolution. Work is split over z-slices on std::thread; results do not depend on
// the split.
#include "vvrt/raycast/procedural.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <system_error>
#include <thread>

#include "vvrt/raycast/error.h"

namespace vvrt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPhi = 1.61803398874989484820;  // the golden ratio (1 + √5)/2

// Voxel-centre positions in the world box (RENDERING.md §1, spacing 1): the box is centred at
// the origin with its largest side 1. Written as (2i + 1 − n)/(2·max n) so that mirrored voxels
// i and n−1−i get exactly opposite coordinates and symmetric shapes stay symmetric bit for bit.
struct Grid {
  glm::ivec3 n;
  double maxN;
  double voxel;  // δ, the world size of a voxel

  explicit Grid(glm::ivec3 dims)
      : n(dims), maxN(double(std::max(dims.x, std::max(dims.y, dims.z)))), voxel(1.0 / maxN) {}
  double coord(int axis, int i) const { return (2.0 * i + 1.0 - n[axis]) / (2.0 * maxN); }
  glm::dvec3 centre(int x, int y, int z) const { return {coord(0, x), coord(1, y), coord(2, z)}; }
};

// Edge profile of every hard-edged shape: the fraction "inside" at signed distance s voxels
// from the surface (s > 0 outside), a smoothstep over kEdgeWidth voxels. A box filter one voxel
// wide (a linear ramp) antialiases too, but trilinear reconstruction of so steep a ramp turns
// central-difference normals into visible contour rings; three voxels (a 10–90 % rise over 1.8)
// render clean. Compact, so solid parts keep their exact value and empty space stays exactly 0.
constexpr double kEdgeWidth = 3.0;

double edgeStep(double s) {
  const double t = std::clamp(0.5 - s / kEdgeWidth, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Fraction inside [lo, hi] of a point at c (world units), edge profile over voxels of size w.
double intervalCoverage(double c, double w, double lo, double hi) {
  return std::clamp(edgeStep((c - hi) / w) - edgeStep((c - lo) / w), 0.0, 1.0);
}

// Runs sliceFn(z, densities) for every z-slice, then stores the densities (clamped to [0,1]) in
// the volume's type, rounded to nearest as Volume::setDensity does. Slices are handed out to up
// to hardware_concurrency threads; each slice is computed by one thread, so the result is the
// same for any thread count. An exception in sliceFn is rethrown here after all threads end.
using SliceFn = std::function<void(int z, std::vector<double>& slice)>;

void fillSlices(Volume& volume, const SliceFn& sliceFn) {
  const glm::ivec3 n = volume.dims();
  const std::size_t sliceSize = std::size_t(n.x) * std::size_t(n.y);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned threadCount = std::min({hw, 16u, unsigned(n.z)});
  // Buffers are allocated here, so an allocation failure throws in the caller's thread.
  std::vector<std::vector<double>> buffers(threadCount, std::vector<double>(sliceSize, 0.0));
  const DType type = volume.dtype();
  std::byte* const data = volume.data();
  const glm::vec2 range = volume.valueRange();
  std::atomic<int> nextSlice{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(threadCount);

  auto worker = [&](unsigned t) {
    std::vector<double>& slice = buffers[t];
    for (int z = nextSlice++; z < n.z && !failed; z = nextSlice++) {
      std::fill(slice.begin(), slice.end(), 0.0);
      try {
        sliceFn(z, slice);
      } catch (...) {
        errors[t] = std::current_exception();
        failed = true;
        return;
      }
      const std::size_t base = std::size_t(z) * sliceSize;
      for (std::size_t i = 0; i < sliceSize; ++i) {
        const double d = std::clamp(slice[i], 0.0, 1.0);
        switch (type) {
          case DType::UInt8:
            reinterpret_cast<std::uint8_t*>(data)[base + i] = static_cast<std::uint8_t>(std::lround(d * 255.0));
            break;
          case DType::UInt16:
            reinterpret_cast<std::uint16_t*>(data)[base + i] = static_cast<std::uint16_t>(std::lround(d * 65535.0));
            break;
          case DType::Int16:
            reinterpret_cast<std::int16_t*>(data)[base + i] =
                static_cast<std::int16_t>(std::clamp(std::lround(range.x + d * (range.y - range.x)), -32768L, 32767L));
            break;
          case DType::Float32:
            reinterpret_cast<float*>(data)[base + i] = static_cast<float>(range.x + d * (range.y - range.x));
            break;
        }
      }
    }
  };

  std::vector<std::thread> threads;
  try {
    for (unsigned t = 1; t < threadCount; ++t) threads.emplace_back(worker, t);
  } catch (const std::system_error&) {
    // No more threads to be had: the ones started and this one share the remaining slices.
  }
  worker(0);
  for (std::thread& thread : threads) thread.join();
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
}

// ---- marschner-lobb ---------------------------------------------------------------------------
// Marschner & Lobb 1994, on [-1,1]^3 (the world box scaled by 2):
//   ρ(x,y,z) = (1 − sin(πz/2) + α(1 + ρr(√(x²+y²)))) / (2(1 + α)),  ρr(r) = cos(2π fM cos(πr/2)).
// Stored as float32 so the signal is not quantised; the function lies in [0,1], which is set as
// the value range so density = stored value.
void generateMarschnerLobb(Volume& volume) {
  constexpr double fM = 6.0, alpha = 0.25;
  const Grid grid(volume.dims());
  volume.setValueRange(0.0f, 1.0f);
  fillSlices(volume, [&](int z, std::vector<double>& slice) {
    const double mz = 2.0 * grid.coord(2, z);
    const double zTerm = 1.0 - std::sin(kPi * mz / 2.0);
    std::size_t i = 0;
    for (int y = 0; y < grid.n.y; ++y) {
      const double my = 2.0 * grid.coord(1, y);
      for (int x = 0; x < grid.n.x; ++x, ++i) {
        const double mx = 2.0 * grid.coord(0, x);
        const double r = std::sqrt(mx * mx + my * my);
        const double rhoR = std::cos(2.0 * kPi * fM * std::cos(kPi * r / 2.0));
        slice[i] = (zTerm + alpha * (1.0 + rhoR)) / (2.0 * (1.0 + alpha));
      }
    }
  });
}

// ---- sphere, shells ---------------------------------------------------------------------------
// Radial shells: density `value` for lo ≤ r ≤ hi (world units), edges smoothed by edgeStep.
struct Shell {
  double lo, hi, value;
};

void generateRadial(Volume& volume, const std::vector<Shell>& shells) {
  const Grid grid(volume.dims());
  fillSlices(volume, [&](int z, std::vector<double>& slice) {
    std::size_t i = 0;
    for (int y = 0; y < grid.n.y; ++y) {
      for (int x = 0; x < grid.n.x; ++x, ++i) {
        const double r = glm::length(grid.centre(x, y, z));
        double d = 0.0;
        for (const Shell& shell : shells) d += shell.value * intervalCoverage(r, grid.voxel, shell.lo, shell.hi);
        slice[i] = d;
      }
    }
  });
}

// ---- buckyball --------------------------------------------------------------------------------
// C60: a Gaussian electron-density blob per atom at the truncated-icosahedron vertices, plus a
// fainter Gaussian tube along each of the 90 bonds that fades towards its atoms (weight 4t(1−t)
// along the bond), so the atoms stay the only maxima and a mid-range isovalue shows the rings.
// The cage's circumradius is 0.36 of the box: atoms end (the 4σ cutoff) inside the faces.
constexpr double kBuckyRadius = 0.36;    // world units
constexpr double kAtomSigma = 0.20;      // × edge length
constexpr double kBondSigma = 0.12;      // × edge length
constexpr double kBondAmplitude = 0.30;  // relative to an atom's peak
constexpr double kCutoffSigmas = 4.0;    // exp(−8) < 1/10 of a uint8 step: beyond it, 0

void generateBuckyball(Volume& volume) {
  const Grid grid(volume.dims());
  const std::vector<glm::dvec3> vertices = truncatedIcosahedronVertices();
  const std::vector<std::pair<int, int>> edges = truncatedIcosahedronEdges(vertices);
  const double scale = kBuckyRadius / glm::length(vertices[0]);
  const double edge = 2.0 * scale;
  // A voxel's box filter has variance δ²/12 per axis: adding it keeps small grids from aliasing.
  const double boxVariance = grid.voxel * grid.voxel / 12.0;
  const double atomVar = (kAtomSigma * edge) * (kAtomSigma * edge) + boxVariance;
  const double bondVar = (kBondSigma * edge) * (kBondSigma * edge) + boxVariance;
  const double atomCut = kCutoffSigmas * std::sqrt(atomVar);
  const double bondCut = kCutoffSigmas * std::sqrt(bondVar);

  struct Bond {
    glm::dvec3 a, ab;
    double invLength2;
    glm::dvec3 lo, hi;  // bounding box grown by the cutoff
  };
  std::vector<glm::dvec3> atoms;
  for (const glm::dvec3& v : vertices) atoms.push_back(v * scale);
  std::vector<Bond> bonds;
  for (const auto& [i, j] : edges) {
    const glm::dvec3 a = atoms[std::size_t(i)], b = atoms[std::size_t(j)];
    bonds.push_back({a, b - a, 1.0 / glm::dot(b - a, b - a), glm::min(a, b) - bondCut, glm::max(a, b) + bondCut});
  }

  auto atomTerm = [&](const glm::dvec3& p, const glm::dvec3& atom) {
    const glm::dvec3 d = p - atom;
    return std::exp(-glm::dot(d, d) / (2.0 * atomVar));
  };
  auto bondTerm = [&](const glm::dvec3& p, const Bond& bond) {
    const double t = std::clamp(glm::dot(p - bond.a, bond.ab) * bond.invLength2, 0.0, 1.0);
    const glm::dvec3 d = p - (bond.a + t * bond.ab);
    return kBondAmplitude * 4.0 * t * (1.0 - t) * std::exp(-glm::dot(d, d) / (2.0 * bondVar));
  };
  // All atoms are alike by symmetry: normalise so an atom's centre has density 1.
  double peak = 0.0;
  for (const glm::dvec3& atom : atoms) peak += atomTerm(atoms[0], atom);
  for (const Bond& bond : bonds) peak += bondTerm(atoms[0], bond);
  const double invPeak = 1.0 / peak;

  fillSlices(volume, [&](int z, std::vector<double>& slice) {
    // Cull to what reaches this slice, then this row: a voxel sees a handful of terms.
    const double pz = grid.coord(2, z);
    std::vector<glm::dvec3> sliceAtoms;
    for (const glm::dvec3& a : atoms)
      if (std::abs(a.z - pz) <= atomCut) sliceAtoms.push_back(a);
    std::vector<const Bond*> sliceBonds;
    for (const Bond& b : bonds)
      if (pz >= b.lo.z && pz <= b.hi.z) sliceBonds.push_back(&b);
    std::vector<glm::dvec3> rowAtoms;
    std::vector<const Bond*> rowBonds;
    std::size_t i = 0;
    for (int y = 0; y < grid.n.y; ++y) {
      const double py = grid.coord(1, y);
      rowAtoms.clear();
      rowBonds.clear();
      for (const glm::dvec3& a : sliceAtoms)
        if (std::abs(a.y - py) <= atomCut) rowAtoms.push_back(a);
      for (const Bond* b : sliceBonds)
        if (py >= b->lo.y && py <= b->hi.y) rowBonds.push_back(b);
      for (int x = 0; x < grid.n.x; ++x, ++i) {
        const glm::dvec3 p(grid.coord(0, x), py, pz);
        double d = 0.0;
        for (const glm::dvec3& a : rowAtoms)
          if (std::abs(a.x - p.x) <= atomCut) d += atomTerm(p, a);
        for (const Bond* b : rowBonds)
          if (p.x >= b->lo.x && p.x <= b->hi.x) d += bondTerm(p, *b);
        slice[i] = d * invPeak;
      }
    }
  });
}

// ---- head-phantom -----------------------------------------------------------------------------
// The 3-D Shepp–Logan head phantom: the 2-D ellipses of Shepp & Logan (1974) given a third axis
// and z centres, with the higher-contrast "modified" intensities of Toft (1996, pp. 199–200), as
// tabulated in Schabel's phantom3d, except that the ventricles keep the textbook ±18° tilt about
// z (phantom3d adds a second Euler angle of 10°). On [-1,1]^3 (the world box scaled by 2); z is
// the head's vertical axis, so z-slices are the familiar axial picture with +y to the front.
// Values add where ellipsoids overlap: skull 1, brain 0.2, ventricles 0, small features 0.3–0.4,
// all in [0,1] already.
struct Ellipsoid {
  double value;
  glm::dvec3 axes, centre;
  double rotationDeg;  // about z, counter-clockwise
};

const Ellipsoid kSheppLogan[] = {
    {1.0, {0.6900, 0.920, 0.810}, {0.00, 0.0000, 0.00}, 0.0},     // skull
    {-0.8, {0.6624, 0.874, 0.780}, {0.00, -0.0184, 0.00}, 0.0},   // brain
    {-0.2, {0.1100, 0.310, 0.220}, {0.22, 0.0000, 0.00}, -18.0},  // ventricle (+x)
    {-0.2, {0.1600, 0.410, 0.280}, {-0.22, 0.0000, 0.00}, 18.0},  // ventricle (−x)
    {0.1, {0.2100, 0.250, 0.410}, {0.00, 0.3500, -0.15}, 0.0},
    {0.1, {0.0460, 0.046, 0.050}, {0.00, 0.1000, 0.25}, 0.0},
    {0.1, {0.0460, 0.046, 0.050}, {0.00, -0.1000, 0.25}, 0.0},
    {0.1, {0.0460, 0.023, 0.050}, {-0.08, -0.6050, 0.00}, 0.0},
    {0.1, {0.0230, 0.023, 0.020}, {0.00, -0.6060, 0.00}, 0.0},
    {0.1, {0.0230, 0.046, 0.020}, {0.06, -0.6050, 0.00}, 0.0},
};
constexpr std::size_t kBrainEllipsoid = 1;
// Smooth tissue shading inside the brain, a few percent of the local value: real scans are
// never flat. A function of x², y and z² only, so the left–right and top–bottom symmetry of
// the skull and brain survives exactly.
constexpr double kTissueVariation = 0.05;

void generateHeadPhantom(Volume& volume) {
  const Grid grid(volume.dims());
  const double voxel = 2.0 * grid.voxel;  // in phantom units
  // f/|∇f| underestimates the distance away from the surface, so cull well past the profile.
  const double margin = 2.0 * kEdgeWidth * voxel;

  struct Prepared {
    double value, cosR, sinR;
    glm::dvec3 invAxes2, centre, lo, hi;  // lo/hi: bounding box grown past the edge profile
  };
  std::vector<Prepared> ellipsoids;
  for (const Ellipsoid& e : kSheppLogan) {
    const double angle = e.rotationDeg * kPi / 180.0;
    const double c = e.rotationDeg == 0.0 ? 1.0 : std::cos(angle);
    const double s = e.rotationDeg == 0.0 ? 0.0 : std::sin(angle);
    const glm::dvec3 half(std::hypot(c * e.axes.x, s * e.axes.y), std::hypot(s * e.axes.x, c * e.axes.y), e.axes.z);
    ellipsoids.push_back(
        {e.value, c, s, 1.0 / (e.axes * e.axes), e.centre, e.centre - half - margin, e.centre + half + margin});
  }

  fillSlices(volume, [&](int z, std::vector<double>& slice) {
    const double pz = 2.0 * grid.coord(2, z);
    std::size_t i = 0;
    for (int y = 0; y < grid.n.y; ++y) {
      const double py = 2.0 * grid.coord(1, y);
      for (int x = 0; x < grid.n.x; ++x, ++i) {
        const glm::dvec3 p(2.0 * grid.coord(0, x), py, pz);
        double d = 0.0, brain = 0.0;
        for (std::size_t k = 0; k < ellipsoids.size(); ++k) {
          const Prepared& e = ellipsoids[k];
          if (glm::any(glm::lessThan(p, e.lo)) || glm::any(glm::greaterThan(p, e.hi))) continue;
          // Local (rotated) coordinates u, implicit f = Σ u²/a² − 1, and its world gradient;
          // f/|∇f| approximates the signed distance to the surface near it.
          const glm::dvec3 q = p - e.centre;
          const glm::dvec3 u(e.cosR * q.x + e.sinR * q.y, -e.sinR * q.x + e.cosR * q.y, q.z);
          const double f = glm::dot(u * u, e.invAxes2) - 1.0;
          const glm::dvec3 gu = 2.0 * u * e.invAxes2;
          const double gradient = glm::length(gu);  // a rotation keeps the length
          const double coverage = gradient > 1e-12 ? edgeStep(f / gradient / voxel) : (f < 0.0 ? 1.0 : 0.0);
          d += e.value * coverage;
          if (k == kBrainEllipsoid) brain = coverage;
        }
        if (brain > 0.0) {
          const double x2 = p.x * p.x, z2 = p.z * p.z;
          const double g =
              0.5 * std::cos(11.0 * x2 + 4.0 * p.y) * std::cos(9.0 * z2) + 0.5 * std::cos(5.0 * (x2 + z2) - 3.0 * p.y);
          d *= 1.0 + kTissueVariation * g * brain;
        }
        slice[i] = d;
      }
    }
  });
}

// ---- the table --------------------------------------------------------------------------------
struct Builtin {
  BuiltinInfo info;
  DType type;
  std::function<void(Volume&)> generate;
};

const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> table = {
      {{"marschner-lobb",
        "Marschner-Lobb test signal (fM = 6, alpha = 0.25) on [-1,1]^3, float32, for reconstruction-filter studies",
        glm::ivec3(64)},
       DType::Float32,
       generateMarschnerLobb},
      {{"sphere", "solid sphere of density 1, radius 0.4 of the box, smooth antialiased edge, uint8", glm::ivec3(64)},
       DType::UInt8,
       [](Volume& v) {
         generateRadial(v, {{-1.0, 0.4, 1.0}});
       }},
      {{"shells", "three concentric spherical shells of density 0.3 (outer), 0.6 and 0.9 (inner), uint8",
        glm::ivec3(64)},
       DType::UInt8,
       [](Volume& v) {
         generateRadial(v, {{0.36, 0.44, 0.3}, {0.22, 0.30, 0.6}, {0.08, 0.16, 0.9}});
       }},
      {{"buckyball", "C60 buckminsterfullerene: 60 Gaussian atoms with fainter bonds along the 90 edges, uint8",
        glm::ivec3(64)},
       DType::UInt8,
       generateBuckyball},
      {{"head-phantom", "3-D Shepp-Logan head phantom (Kak & Slaney ellipsoids, modified contrast), uint16",
        glm::ivec3(128)},
       DType::UInt16,
       generateHeadPhantom},
  };
  return table;
}

}  // namespace

const std::vector<BuiltinInfo>& builtinVolumes() {
  static const std::vector<BuiltinInfo> infos = [] {
    std::vector<BuiltinInfo> out;
    for (const Builtin& b : builtins()) out.push_back(b.info);
    return out;
  }();
  return infos;
}

Volume makeBuiltinVolume(const std::string& requested, glm::ivec3 dims) {
  const std::string prefix = "builtin:";
  const std::string name = requested.rfind(prefix, 0) == 0 ? requested.substr(prefix.size()) : requested;
  for (const Builtin& b : builtins()) {
    if (b.info.name != name) continue;
    for (int i = 0; i < 3; ++i)
      if (dims[i] == 0) dims[i] = b.info.defaultDims[i];
    Volume volume(dims, b.type);  // throws VolumeError for negative or too large dims
    volume.name = "builtin:" + name;
    b.generate(volume);
    volume.computeHistogram();
    return volume;
  }
  std::string known;
  for (const Builtin& b : builtins()) known += (known.empty() ? "" : ", ") + b.info.name;
  throw InputError("unknown builtin volume '" + requested + "'; known builtins: " + known);
}

std::vector<glm::dvec3> truncatedIcosahedronVertices() {
  // One representative per family; every sign choice on the nonzero entries, and the three
  // cyclic (= even) permutations of the coordinates.
  const glm::dvec3 families[] = {
      {0.0, 1.0, 3.0 * kPhi},
      {1.0, 2.0 + kPhi, 2.0 * kPhi},
      {kPhi, 2.0, kPhi * kPhi * kPhi},
  };
  std::vector<glm::dvec3> vertices;
  for (const glm::dvec3& f : families) {
    for (int signs = 0; signs < 8; ++signs) {
      glm::dvec3 v = f;
      bool duplicate = false;
      for (int i = 0; i < 3; ++i) {
        if (signs & (1 << i)) {
          if (v[i] == 0.0) duplicate = true;  // −0 is 0: that sign choice was already made
          v[i] = -v[i];
        }
      }
      if (duplicate) continue;
      vertices.push_back(v);
      vertices.push_back({v.y, v.z, v.x});
      vertices.push_back({v.z, v.x, v.y});
    }
  }
  return vertices;
}

std::vector<std::pair<int, int>> truncatedIcosahedronEdges(const std::vector<glm::dvec3>& vertices) {
  std::vector<std::pair<int, int>> edges;
  const int n = int(vertices.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (std::abs(glm::distance(vertices[std::size_t(i)], vertices[std::size_t(j)]) - 2.0) < 1e-6)
        edges.emplace_back(i, j);
  return edges;
}

}  // namespace vvrt
