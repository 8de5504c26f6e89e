// raycast_core.glsl — the one source of the raycasting math (RENDERING.md §2–§7).
//
// Compiled twice: as GLSL by the live raycaster (after raycast_prelude.glsl), and as C++ as the
// body of the class template vvrt::RaycastKernel<Real, ...> (raycast_kernel.h), for float and for
// double. Owns: ray–box intersection, sample placement, trilinear reconstruction, the TF lookup,
// opacity correction, gradients and shading, the four compositing methods and the final pixel.
// Does not own: where rays come from (camera or fragment), how a voxel or a TF entry is fetched
// (the hooks below), or what is done with per-sample records.
//
// Rules that keep it valid in both languages: pure value functions returning structs (no out
// parameters), no swizzles, no recursion, float literals with `f`, and any literal that meets a
// vector wrapped as real(...) (glm will not mix float and double in one vector expression).
//
// Hooks each side supplies:
//   real voxelDensity(ivec3 i)   density of voxel i, i already clamped to the grid (§1)
//   Corners voxelCorners(ivec3 lo, ivec3 hi)   the 8 densities at {lo,hi}.x × {lo,hi}.y × {lo,hi}.z
//   CornerBatch voxelCornersBatch(CornerIndices I)   voxelCorners for each of a batch of samples
//   TableAlphas tfAlphaBatch(TableIndices T)   tfEntry(j).w at each T.j0[j] and T.j1[j]
//   vec4 tfEntry(int j)          entry j of the 1024-entry TF table (§5)
//   void recordSample(int k, SampleRecord s)   per-sample record (no-op unless RECORD_SAMPLES)
//   int emptyRadius(ivec3 c)     0 when macro cell c may hold a voxel the TF makes visible; r ≥ 1
//                                when every cell within Chebyshev distance r − 1 of c holds none
//                                (1: c alone is empty) — skipping
//   bool RECORD_SAMPLES          constant: are records wanted?

// Compositing methods (RENDERING.md §6).
#define VVRT_ACCUMULATE 0
#define VVRT_AVERAGE 1
#define VVRT_MAXIMUM 2
#define VVRT_FIRST 3
// Entries in the TF lookup table (§5).
#define VVRT_TF_SIZE 1024
// A finite stand-in for infinity: GLSL has no portable infinity literal, and finite values keep
// 0·∞ from ever appearing in the slab test.
#define VVRT_BIG 1e30f
// Samples per batch of the march (§4 order is kept; see marchRay).
#ifndef VVRT_BATCH
#define VVRT_BATCH 8
#endif

// Everything the march needs, in box space (the volume's own frame: box = [boxMin, boxMax] =
// [−e/2, +e/2]). Ray parameters t are world distances along the world ray: the box-space ray
// direction is M⁻¹·D, not normalised, so box-space point = origin + t·dir.
struct MarchParams {
  vec3 boxMin;
  vec3 boxMax;
  ivec3 dims;          // n
  real dt;             // Δ = step·δ, world units
  real dt0;            // Δ0 = δ, the thickness the TF alpha is given for (world units)
  int method;          // VVRT_ACCUMULATE ... VVRT_FIRST
  bool earlyTermination;
  real cutoff;         // stop after the first sample with A ≥ cutoff (Accumulate)
  real isoValue;       // density matching value v (First)
  bool lighting;
  bool opacityCorrection;
  int maxSegments;     // per-ray cap on N (§4)
  real ka;
  real kd;
  real ks;
  real shininess;
  bool pointLight;     // false: headlight (L = V = −D)
  vec3 lightPosition;  // box space, when pointLight
  // Empty-space skipping (Accumulate only): macro cells of cellSize³ voxels; emptyCell(c) says
  // every sample inside cell c has TF alpha 0. Skipping such samples changes no result.
  bool skipEmpty;
  int cellSize;
  ivec3 cellDims;
  // Jitter anchored to the volume: each ray's sample grid starts a fraction j ∈ [0,1) of Δ into
  // the chord, j a hash of the voxel the ray enters (jitterFraction), so both eyes and both
  // paths see the same pattern. Off: the grid starts at t0 (RENDERING.md §4).
  bool jitter;
};

// One sample as the teaching view shows it (§4–§6): where, how long, what it contributed, and the
// composited state after it.
struct SampleRecord {
  real t;              // world distance of the segment midpoint from the ray origin
  vec3 position;       // box space
  real segmentLength;  // ℓ_k, world units
  real density;        // d_k
  vec4 tfColor;        // TF(d_k): c_k (rgb, unshaded) and a
  vec3 shadedColor;    // c_k after lighting (= rgb when lighting is off)
  real alpha;          // α_k after opacity correction
  vec3 C;              // composited colour after this sample (premultiplied)
  real A;              // composited opacity after this sample
};

struct RayResult {
  vec3 C;              // premultiplied colour
  real A;              // opacity
  bool hitBox;         // the ray met the box (before any geometry cut)
  real t0;             // entry distance (≥ 0)
  real t1;             // exit distance, after the geometry cut
  int segments;        // N
  int samplesTaken;    // samples evaluated (< N after early termination or skipped empty space)
  int terminatedAt;    // sample after which the ray stopped (Accumulate: A ≥ cutoff; First: the
                       // hit), −1 when it ran through all N samples
  bool capped;         // N was limited by maxSegments (the step was widened for this ray)
  bool surfaceHit;     // First: a crossing was found
  real tHit;           // First: refined hit distance
};

// The 8 voxels around a sample (§2): cXYZ is the voxel at (X ? hi : lo) per axis.
struct Corners {
  real c000;
  real c100;
  real c010;
  real c110;
  real c001;
  real c101;
  real c011;
  real c111;
};

// The march's batched fetches (see marchRay): the corner indices of VVRT_BATCH samples, and the
// 8 densities of each, as voxelCorners(ivec3(loX[j], loY[j], loZ[j]), ivec3(hiX[j], ...)) gives
// them. Indices are clamped to the grid; hi = lo or lo + 1 per axis.
struct CornerIndices {
  int loX[VVRT_BATCH];
  int loY[VVRT_BATCH];
  int loZ[VVRT_BATCH];
  int hiX[VVRT_BATCH];
  int hiY[VVRT_BATCH];
  int hiZ[VVRT_BATCH];
};

struct CornerBatch {
  real c000[VVRT_BATCH];
  real c100[VVRT_BATCH];
  real c010[VVRT_BATCH];
  real c110[VVRT_BATCH];
  real c001[VVRT_BATCH];
  real c101[VVRT_BATCH];
  real c011[VVRT_BATCH];
  real c111[VVRT_BATCH];
};

// The two TF table entries a lookup reads (§5), for a batch of densities, and their alphas.
struct TableIndices {
  int j0[VVRT_BATCH];
  int j1[VVRT_BATCH];
};

struct TableAlphas {
  real a0[VVRT_BATCH];
  real a1[VVRT_BATCH];
};

#ifdef VVRT_GLSL
#ifdef VVRT_FILTERED_VOLUME
real filteredDensity(vec3 g);  // hardware trilinear at continuous voxel coordinate g
#endif
real voxelDensity(ivec3 i);
Corners voxelCorners(ivec3 lo, ivec3 hi);
CornerBatch voxelCornersBatch(CornerIndices I);
TableAlphas tfAlphaBatch(TableIndices T);
vec4 tfEntry(int j);
void recordSample(int k, SampleRecord s);
int emptyRadius(ivec3 c);
#endif

// ---------------------------------------------------------------------------------------------
// §3 Camera: the direction of pixel (px, py) of a W×H pinhole image (py = 0 the top row).
vec3 pinholeDirection(real px, real py, real width, real height, real tanHalfFov, vec3 right,
                      vec3 up, vec3 forward) {
  real x = (real(2.0f) * (px + real(0.5f)) / width - real(1.0f)) * tanHalfFov * width / height;
  real y = (real(1.0f) - real(2.0f) * (py + real(0.5f)) / height) * tanHalfFov;
  return normalize(right * x + up * y + forward);
}

// §3 Ray–box slab test. Returns (t0, t1) with t0 = max(t_near, 0); no hit when t1 ≤ t0.
// A zero direction component is an infinite slab when the origin lies within it (on a plane
// counts as within) and a miss otherwise — never 0·∞.
vec2 intersectBox(vec3 origin, vec3 dir, vec3 boxMin, vec3 boxMax) {
  real tNear = -VVRT_BIG;
  real tFar = VVRT_BIG;
  for (int i = 0; i < 3; ++i) {
    if (dir[i] == real(0.0f)) {
      if (origin[i] < boxMin[i] || origin[i] > boxMax[i]) return vec2(real(0.0f), real(-1.0f));
    } else {
      real ta = (boxMin[i] - origin[i]) / dir[i];
      real tb = (boxMax[i] - origin[i]) / dir[i];
      tNear = max(tNear, min(ta, tb));
      tFar = min(tFar, max(ta, tb));
    }
  }
  return vec2(max(tNear, real(0.0f)), tFar);
}

// ---------------------------------------------------------------------------------------------
// Linear interpolation a + (b − a)·w: one operation fewer than mix()'s a·(1 − w) + b·w, and
// exact at a = b. Used for every interpolation of the model (trilinear weights, the TF table).
real lerp(real a, real b, real w) { return a + (b - a) * w; }
vec4 lerp(vec4 a, vec4 b, real w) { return a + (b - a) * w; }

// ---------------------------------------------------------------------------------------------
// §2 Reconstruction: box-space point → continuous voxel coordinate g (cell-centred).
vec3 voxelCoordinate(vec3 p, MarchParams P) {
  vec3 u = (p - P.boxMin) / (P.boxMax - P.boxMin);
  return u * vec3(P.dims) - vec3(real(0.5f));
}

// Trilinear interpolation at voxel coordinate g, indices clamped to [0, n−1] (GL_LINEAR +
// GL_CLAMP_TO_EDGE). The 8 fetches and float weights are the "exact path" of §8. In three steps
// (the cell, the fetch, the blend) so that the march can run each step over a batch of samples.
struct TrilinearCell {
  ivec3 lo;
  ivec3 hi;
  vec3 w;
};

TrilinearCell trilinearCell(vec3 g, ivec3 n) {
  vec3 base = floor(g);
  ivec3 i0 = ivec3(base);
  TrilinearCell t;
  t.w = g - base;
  t.lo = clamp(i0, ivec3(0), n - ivec3(1));
  t.hi = clamp(i0 + ivec3(1), ivec3(0), n - ivec3(1));
  return t;
}

real trilinearBlend(Corners c, vec3 w) {
  real c00 = lerp(c.c000, c.c100, w.x);
  real c10 = lerp(c.c010, c.c110, w.x);
  real c01 = lerp(c.c001, c.c101, w.x);
  real c11 = lerp(c.c011, c.c111, w.x);
  return lerp(lerp(c00, c10, w.y), lerp(c01, c11, w.y), w.z);
}

real trilinear(vec3 g, ivec3 n) {
  TrilinearCell t = trilinearCell(g, n);
  return trilinearBlend(voxelCorners(t.lo, t.hi), t.w);
}

real sampleVolume(vec3 p, MarchParams P) {
  return trilinear(voxelCoordinate(p, P), P.dims);
}

// ---------------------------------------------------------------------------------------------
// §5 Transfer function: the 1024-entry table read with linear interpolation at d·1023. The
// entries and the weight of the lookup at d:
struct TableLookup {
  int j0;
  int j1;
  real w;
};

TableLookup tableLookup(real d) {
  real x = clamp(d, real(0.0f), real(1.0f)) * real(VVRT_TF_SIZE - 1);
  real base = floor(x);
  TableLookup L;
  L.j0 = int(base);
  L.j1 = min(L.j0 + 1, VVRT_TF_SIZE - 1);
  L.w = x - base;
  return L;
}

vec4 transferFunction(real d) {
  TableLookup L = tableLookup(d);
  return lerp(tfEntry(L.j0), tfEntry(L.j1), L.w);
}

// The alpha of transferFunction(d) from its two entries' alphas, bit for bit the same value: lets
// a sample whose alpha is 0 skip the colour lookup.
real transferAlpha(real a0, real a1, TableLookup L) {
  return lerp(a0, a1, L.w);
}

// §5 Opacity correction: α = 1 − (1 − a)^(ℓ/Δ0), given the exponent ℓ/Δ0. A zero-length
// segment absorbs nothing; the branches also keep pow() away from 0^0 (undefined in GLSL).
real correctedAlpha(real a, real exponent, MarchParams P) {
  if (!P.opacityCorrection) return a;
  // (1 − a)^1 = 1 − a exactly: a step of one voxel needs no pow() (and no rounding of 1−(1−a)),
  // and no branch on a (a is in [0,1]; the clamp is the two cases below).
  if (exponent == real(1.0f)) return clamp(a, real(0.0f), real(1.0f));
  if (a <= real(0.0f) || exponent <= real(0.0f)) return real(0.0f);
  if (a >= real(1.0f)) return real(1.0f);
  return real(1.0f) - pow(real(1.0f) - a, exponent);
}

// ---------------------------------------------------------------------------------------------
// §7 Gradient by central differences of the reconstructed field, one voxel either side, halved,
// in density per voxel (the 1e−6 threshold is applied to this).
vec3 gradientPerVoxel(vec3 p, MarchParams P) {
  vec3 g = voxelCoordinate(p, P);
  real gx = trilinear(g + vec3(real(1.0f), real(0.0f), real(0.0f)), P.dims) -
            trilinear(g - vec3(real(1.0f), real(0.0f), real(0.0f)), P.dims);
  real gy = trilinear(g + vec3(real(0.0f), real(1.0f), real(0.0f)), P.dims) -
            trilinear(g - vec3(real(0.0f), real(1.0f), real(0.0f)), P.dims);
  real gz = trilinear(g + vec3(real(0.0f), real(0.0f), real(1.0f)), P.dims) -
            trilinear(g - vec3(real(0.0f), real(0.0f), real(1.0f)), P.dims);
  return vec3(gx, gy, gz) * real(0.5f);
}

// §7 Two-sided Blinn–Phong with a white light; c' is not clamped.
vec3 shade(vec3 c, vec3 p, vec3 viewDir, MarchParams P) {
  vec3 gv = gradientPerVoxel(p, P);
  if (length(gv) < real(1e-6f)) return c;
  // Per voxel → per world unit: divide by the voxel's size along each axis (box units; a uniform
  // model scale changes only the length, which normalisation removes).
  vec3 voxelExtent = (P.boxMax - P.boxMin) / vec3(P.dims);
  vec3 N = -normalize(gv / voxelExtent);
  vec3 V = -viewDir;
  vec3 L = V;
  if (P.pointLight) L = normalize(P.lightPosition - p);
  vec3 H = normalize(L + V);
  real diffuse = abs(dot(N, L));
  real specular = pow(abs(dot(N, H)), P.shininess);
  return c * (P.ka + P.kd * diffuse) + vec3(P.ks * specular);
}

// ---------------------------------------------------------------------------------------------
// Jitter (§4 with the grid offset): j ∈ [0,1) for entry voxel v = floor(g_entry), an integer hash
// in unsigned arithmetic with wrap-around (the same bits in C++ and GLSL), its top 24 bits scaled
// by 2^−24 (exact in float and double).
real jitterFraction(ivec3 v) {
  uint h = uint(v.x) * 73856093u ^ uint(v.y) * 19349663u ^ uint(v.z) * 83492791u;
  h = h ^ (h >> 16u);
  h = h * 0x7feb352du;
  h = h ^ (h >> 15u);
  h = h * 0x846ca68bu;
  h = h ^ (h >> 16u);
  return real(h >> 8u) * real(5.9604644775390625e-8f);
}

// ---------------------------------------------------------------------------------------------
// Empty-space skipping, a 3D DDA over macro cells in voxel coordinates. A cell c covers
// g + ½ ∈ [c·B, (c+1)·B) (g = u·n − ½ the continuous voxel coordinate, u the texture
// coordinate); an empty cell promises alpha 0 for every sample with g ∈ [c·B − 2, (c+1)·B + 1)
// per axis (the builder widens the cell by the voxels trilinear reconstruction reads there).
// emptyRadius(c) = r ≥ 1 makes the same promise for the cube of cells c ± (r − 1), so the step
// leaves that cube (one cell when r = 1, or when c is not empty: then `next` is where to look
// again). Sample k (at local distance mid, coordinate g) lies in cell c; `next` is the first
// sample that may leave the cube widened by half a voxel, so every sample in [k, next) is inside
// the promise with half a voxel to spare for rounding. next ≥ k + 1, ≤ N.
struct CellStep {
  bool empty;
  int next;
};

CellStep macroCellStep(int k, real mid, vec3 g, vec3 gPerT, vec3 gPerTInverse, real dtInverse,
                       real cellInverse, real shift, int N, MarchParams P) {
  ivec3 cell = clamp(ivec3(floor((g + vec3(real(0.5f))) * cellInverse)), ivec3(0), P.cellDims - ivec3(1));
  CellStep s;
  int radius = emptyRadius(cell);
  s.empty = radius > 0;
  ivec3 reach = ivec3(max(radius - 1, 0));
  vec3 cellLow = vec3((cell - reach) * P.cellSize) - vec3(real(1.0f));
  vec3 cellHigh = vec3((cell + reach + ivec3(1)) * P.cellSize);
  real tExit = VVRT_BIG;
  for (int i = 0; i < 3; ++i) {
    if (gPerT[i] > real(0.0f)) tExit = min(tExit, (cellHigh[i] - g[i]) * gPerTInverse[i]);
    if (gPerT[i] < real(0.0f)) tExit = min(tExit, (cellLow[i] - g[i]) * gPerTInverse[i]);
  }
  // Sample j ≥ 1 sits at (j + ½)·Δ − shift (the jitter's grid offset, 0 without it; sample 0 and
  // the last, partial ones, sit no later): the first at or beyond the exit is
  // ceil((exit + shift)/Δ − ½).
  real next = ceil((mid + tExit + shift) * dtInverse - real(0.5f));
  s.next = int(clamp(next, real(k + 1), real(N)));
  return s;
}

// ---------------------------------------------------------------------------------------------
// §4 + §6: march one ray through the box. origin and dir are in box space (dir = M⁻¹·D, so t is
// a world distance); viewDir is the normalised box-space direction (for shading); tGeometry
// cuts the ray at opaque geometry (VVRT_BIG when there is none).
RayResult marchRay(vec3 origin, vec3 dir, vec3 viewDir, real tGeometry, MarchParams P) {
  RayResult R;
  R.C = vec3(real(0.0f));
  R.A = real(0.0f);
  R.segments = 0;
  R.samplesTaken = 0;
  R.terminatedAt = -1;
  R.capped = false;
  R.surfaceHit = false;
  R.tHit = real(0.0f);

  vec2 span = intersectBox(origin, dir, P.boxMin, P.boxMax);
  R.hitBox = span.y > span.x;
  R.t0 = span.x;
  R.t1 = min(span.y, tGeometry);
  if (!(R.t1 > R.t0)) return R;

  // §4 Segments: N = ceil((t1 − t0)/Δ), capped; a capped ray keeps covering the whole chord with
  // a wider step (reported through R.capped). Positions are taken from the entry point so a far
  // camera loses no precision along the ray.
  real len = R.t1 - R.t0;
  real dt = P.dt;
  vec3 entry = origin + dir * R.t0;
  // The voxel coordinate is affine along the ray: g(t) = gEntry + gPerT·t (no divide per sample).
  vec3 gEntry = voxelCoordinate(entry, P);
  // Jitter: segment k covers [max(kΔ − shift, 0), min((k+1)Δ − shift, len)] with
  // shift = (1 − j)·Δ when j > 0, so the first segment is [0, jΔ] (partial) and the full ones
  // start at jΔ; N = ceil((len + shift)/Δ). shift = 0 is the plain grid. A capped ray is not
  // jittered.
  real shift = real(0.0f);
  if (P.jitter) {
    real j = jitterFraction(ivec3(floor(gEntry)));
    if (j > real(0.0f)) shift = (real(1.0f) - j) * dt;
  }
  real segmentsF = ceil((len + shift) / dt);
  if (segmentsF > real(P.maxSegments)) {
    segmentsF = real(P.maxSegments);
    dt = len / segmentsF;
    shift = real(0.0f);
    R.capped = true;
  }
  int N = max(int(segmentsF), 1);
  R.segments = N;
  vec3 gPerT = dir / (P.boxMax - P.boxMin) * vec3(P.dims);
  // Every segment but the last has length Δ exactly, so its correction exponent is Δ/Δ0.
  real fullExponent = dt / P.dt0;

  real densitySum = real(0.0f);
  real densityMax = real(0.0f);
  real previousDensity = real(0.0f);
  real previousMid = real(0.0f);

  // The running state lives in locals (not in R) so the C++ compiler can keep it in registers.
  vec3 C = vec3(real(0.0f));
  real A = real(0.0f);
  int taken = 0;
  // Skipping: the macro cell of a sample is looked up once per cell the ray crosses (checkAt is
  // the first sample that may be in another cell), and only after a sample that contributed
  // nothing (so dense regions pay nothing for it); never when records are wanted (they show
  // every sample).
  bool trySkip = P.skipEmpty && P.method == VVRT_ACCUMULATE && !RECORD_SAMPLES;
  bool lastWasEmpty = true;
  int checkAt = 0;
  vec3 gPerTInverse = vec3(real(0.0f));
  for (int i = 0; i < 3; ++i) {
    if (gPerT[i] != real(0.0f)) gPerTInverse[i] = real(1.0f) / gPerT[i];
  }
  real dtInverse = real(1.0f) / dt;
  real cellInverse = real(1.0f) / real(max(P.cellSize, 1));
  bool accumulate = P.method == VVRT_ACCUMULATE;
  // Samples are taken in batches of VVRT_BATCH consecutive segments: first the positions,
  // densities and TF alphas of the whole batch, in fixed-count loops with independent iterations
  // (the C++ compiler runs the arithmetic ones in SIMD lanes, and the voxel and table loads of
  // the batch overlap), then the compositing of the batch in order, sample by sample, exactly as
  // one sample at a time would (early termination stops at the same sample; the rest of the
  // batch is dropped). Indices past the last segment repeat it and are never composited. Empty
  // space is looked up at batch starts, after a batch that ended on an empty sample.
  int k0 = 0;
  while (k0 < N) {
    if (trySkip && lastWasEmpty && k0 >= checkAt) {
      real start0 = real(k0) * dt - shift;
      real mid0 = real(0.5f) * (max(start0, real(0.0f)) + min(start0 + dt, len));
      CellStep cs = macroCellStep(k0, mid0, gEntry + gPerT * mid0, gPerT, gPerTInverse, dtInverse,
                                  cellInverse, shift, N, P);
      if (cs.empty) {
        k0 = cs.next;
        continue;
      }
      checkAt = cs.next;
    }
    // One sample per batch (the GPU): a constant count, so the compositing loop below folds away
    // and the march is a single loop (llvmpipe runs every iteration of a nested loop in lockstep
    // across its lanes, with the bookkeeping of both loops).
    int count = VVRT_BATCH == 1 ? 1 : min(VVRT_BATCH, N - k0);

    // Phase 1: sample placement (§4), reconstruction (§2) and the TF alpha (§5), each step a
    // loop over the batch (the arithmetic steps run in SIMD lanes on the CPU).
    real mids[VVRT_BATCH];
    real densities[VVRT_BATCH];
    real tfAlphas[VVRT_BATCH];
#ifdef VVRT_FILTERED_VOLUME
    // The hardware-filtered fast path (RENDERING.md §8, GPU only): one filtered texture read per
    // sample instead of 8 fetches. Its deviation from the exact path is measured by the golden
    // tests and reported; the exact path below is what the agreement rule applies to.
    for (int j = 0; j < VVRT_BATCH; ++j) {
      int k = min(k0 + j, N - 1);
      real start = real(k) * dt - shift;
      real mid = real(0.5f) * (max(start, real(0.0f)) + min(start + dt, len));
      mids[j] = mid;
      densities[j] = filteredDensity(gEntry + gPerT * mid);
    }
#else
    CornerIndices I;
    real wX[VVRT_BATCH], wY[VVRT_BATCH], wZ[VVRT_BATCH];
    for (int j = 0; j < VVRT_BATCH; ++j) {
      int k = min(k0 + j, N - 1);
      real start = real(k) * dt - shift;
      real mid = real(0.5f) * (max(start, real(0.0f)) + min(start + dt, len));
      TrilinearCell t = trilinearCell(gEntry + gPerT * mid, P.dims);
      mids[j] = mid;
      I.loX[j] = t.lo.x;
      I.loY[j] = t.lo.y;
      I.loZ[j] = t.lo.z;
      I.hiX[j] = t.hi.x;
      I.hiY[j] = t.hi.y;
      I.hiZ[j] = t.hi.z;
      wX[j] = t.w.x;
      wY[j] = t.w.y;
      wZ[j] = t.w.z;
    }
    // One hook call fetches the batch's 8 × VVRT_BATCH voxels (the CPU computes the offsets and
    // gathers them in SIMD lanes).
    CornerBatch cb = voxelCornersBatch(I);
    for (int j = 0; j < VVRT_BATCH; ++j) {
      Corners c;
      c.c000 = cb.c000[j];
      c.c100 = cb.c100[j];
      c.c010 = cb.c010[j];
      c.c110 = cb.c110[j];
      c.c001 = cb.c001[j];
      c.c101 = cb.c101[j];
      c.c011 = cb.c011[j];
      c.c111 = cb.c111[j];
      densities[j] = trilinearBlend(c, vec3(wX[j], wY[j], wZ[j]));
    }
#endif
    // The TF alphas (§5): the table positions, one batched fetch of the two entries' alphas,
    // then the interpolation.
    TableIndices T;
    real tableW[VVRT_BATCH];
    for (int j = 0; j < VVRT_BATCH; ++j) {
      TableLookup L = tableLookup(densities[j]);
      T.j0[j] = L.j0;
      T.j1[j] = L.j1;
      tableW[j] = L.w;
    }
    TableAlphas ta = tfAlphaBatch(T);
    for (int j = 0; j < VVRT_BATCH; ++j) {
      TableLookup L;
      L.j0 = T.j0[j];
      L.j1 = T.j1[j];
      L.w = tableW[j];
      tfAlphas[j] = transferAlpha(ta.a0[j], ta.a1[j], L);
    }
    real alphaMax = real(0.0f);
    for (int j = 0; j < VVRT_BATCH; ++j) alphaMax = max(alphaMax, tfAlphas[j]);

    // A batch whose TF alphas are all 0 (so every α_k = 0) leaves C and A exactly as they are.
    // Not for a batch of one: phase 2 handles that sample the same way, and on llvmpipe (which
    // executes both sides of a branch) the shortcut would only be paid for twice.
    if (VVRT_BATCH > 1 && accumulate && !RECORD_SAMPLES && !(alphaMax > real(0.0f))) {
      lastWasEmpty = true;
      // A cannot have grown: only the batch's first sample can meet a cutoff of 0.
      if (P.earlyTermination && A >= P.cutoff) {
        taken = taken + 1;
        R.terminatedAt = k0;
        break;
      }
      taken = taken + count;
      k0 = k0 + VVRT_BATCH;
      continue;
    }

    // Phase 2: compositing (§5 opacity correction, §6), in sample order.
    bool stop = false;
    for (int j = 0; j < count; ++j) {
      int k = k0 + j;
      real start = real(k) * dt - shift;
      real mid = mids[j];
      real d = densities[j];
      vec3 p = entry + dir * mid;
      bool last = k + 1 == N;
      // The jittered grid's first segment [0, jΔ] is partial too (never with shift = 0).
      bool partial = last || (k == 0 && shift > real(0.0f));
      real segmentLength = last ? max(len - max(start, real(0.0f)), real(0.0f)) : (partial ? start + dt : dt);
      taken = taken + 1;

      SampleRecord S;
      S.t = R.t0 + mid;
      S.position = p;
      S.segmentLength = segmentLength;
      S.density = d;
      S.tfColor = vec4(real(0.0f));
      S.alpha = real(0.0f);

      if (accumulate) {
        // A TF alpha of 0 gives α = 0 (corrected or not): no colour, no gradient work.
        real alpha = real(0.0f);
        if (tfAlphas[j] > real(0.0f) || RECORD_SAMPLES) {
          alpha = correctedAlpha(tfAlphas[j], partial ? segmentLength / P.dt0 : fullExponent, P);
        }
        lastWasEmpty = alpha <= real(0.0f);
        if (!lastWasEmpty || RECORD_SAMPLES) {
          // transferFunction(d), from the table positions phase 1 found for d.
          vec4 tf = lerp(tfEntry(T.j0[j]), tfEntry(T.j1[j]), tableW[j]);
          vec3 c = vec3(tf.x, tf.y, tf.z);
          if (P.lighting && alpha > real(0.0f)) c = shade(c, p, viewDir, P);
          C = C + c * ((real(1.0f) - A) * alpha);
          A = A + (real(1.0f) - A) * alpha;
          S.tfColor = tf;
          S.shadedColor = c;
        }
        S.alpha = alpha;
        stop = P.earlyTermination && A >= P.cutoff;
      } else if (P.method == VVRT_AVERAGE || P.method == VVRT_MAXIMUM) {
        densitySum = densitySum + d;
        densityMax = max(densityMax, d);
        if (RECORD_SAMPLES) {
          // The running result, as the teaching table shows it after each sample.
          real dRunning = P.method == VVRT_AVERAGE ? densitySum / real(k + 1) : densityMax;
          vec4 tfRunning = transferFunction(dRunning);
          S.tfColor = transferFunction(d);
          S.shadedColor = vec3(S.tfColor.x, S.tfColor.y, S.tfColor.z);
          S.alpha = S.tfColor.w;
          C = vec3(tfRunning.x, tfRunning.y, tfRunning.z) * tfRunning.w;
          A = tfRunning.w;
        }
      } else {
        // First: density matching with linear refinement between sample midpoints (§6).
        if (RECORD_SAMPLES) {
          S.tfColor = transferFunction(d);
          S.shadedColor = vec3(S.tfColor.x, S.tfColor.y, S.tfColor.z);
          S.alpha = S.tfColor.w;
        }
        bool crossed = (k == 0) ? (d >= P.isoValue) : (previousDensity < P.isoValue && P.isoValue <= d);
        if (crossed) {
          real tLocal = mid;
          if (k > 0) {
            real f = (P.isoValue - previousDensity) / (d - previousDensity);
            tLocal = previousMid + f * (mid - previousMid);
          }
          vec3 hitPoint = entry + dir * tLocal;
          vec4 tfIso = transferFunction(P.isoValue);
          vec3 c = vec3(tfIso.x, tfIso.y, tfIso.z);
          if (P.lighting) c = shade(c, hitPoint, viewDir, P);
          C = c;
          A = real(1.0f);
          R.surfaceHit = true;
          R.tHit = R.t0 + tLocal;
          stop = true;
        }
        previousDensity = d;
        previousMid = mid;
      }

      if (RECORD_SAMPLES) {
        S.C = C;
        S.A = A;
        recordSample(k, S);
      }
      if (stop) {
        R.terminatedAt = k;
        break;
      }
    }
    if (stop) break;
    k0 = k0 + VVRT_BATCH;
  }

  R.C = C;
  R.A = A;
  R.samplesTaken = taken;
  // Average and Maximum are decided by all N samples (§6).
  if (P.method == VVRT_AVERAGE || P.method == VVRT_MAXIMUM) {
    real dFinal = P.method == VVRT_AVERAGE ? densitySum / real(N) : densityMax;
    vec4 tf = transferFunction(dFinal);
    R.C = vec3(tf.x, tf.y, tf.z) * tf.w;
    R.A = tf.w;
  }
  return R;
}

// §7 The final pixel: P = C + (1 − A)·B, B the background or the geometry colour behind.
vec3 finalPixel(RayResult R, vec3 behind) {
  return R.C + behind * (real(1.0f) - R.A);
}
