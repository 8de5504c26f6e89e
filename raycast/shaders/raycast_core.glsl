// raycast_core.glsl — the raycasting model of RENDERING.md, one small function per step.
//
// Read it top to bottom: the ray and its entry into the box (§3), clipping (§9), the voxel
// coordinate and the trilinear reconstruction (§2), the segments and their samples (§4), the transfer function and
// opacity correction (§5), lighting (§7), one compositing step per method (§6), termination, the
// final pixel (§7); then empty-space skipping, the batch of samples, and marchRay, which only
// drives those steps along a ray.
//
// Compiled twice: as GLSL by the live raycaster (after raycast_prelude.glsl), and as C++ as the
// body of the class template vvrt::RaycastKernel<Real, ...> (raycast_kernel.h), for float and for
// double. Does not own: where rays come from (camera or fragment), how a voxel or a TF entry is
// fetched (the hooks below), or what is done with per-sample records.
//
// Rules that keep it valid in both languages: pure value functions returning structs (no out
// parameters; a struct a step only reads is IN_REF(T): T in GLSL, const T& in C++, where a copy
// per sample costs), no swizzles, no recursion, float literals with `f`, and any literal that
// meets a vector wrapped as real(...) (glm will not mix float and double in one vector expression).
// Rules that keep both paths' images as they are: every step keeps its floating-point operations
// in the order written here (the C++ side is compiled without FMA contraction).
//
// Hooks each side supplies:
//   Corners voxelCorners(ivec3 lo, ivec3 hi)   the 8 densities at {lo,hi}.x × {lo,hi}.y × {lo,hi}.z,
//                                              indices already clamped to the grid (§1)
//   CornerBatch voxelCornersBatch(CornerIndices I)   voxelCorners for each of a batch of samples
//   real filteredDensity(vec3 g)   only with VVRT_FILTERED_VOLUME (GPU): hardware trilinear at g
//   vec4 filteredGradientDensity(vec3 g)   only with VVRT_FILTERED_GRADIENT (GPU, lit hardware
//                                path): §7's gradient per voxel (xyz) and the density (w) at g,
//                                one hardware-filtered read of a texture of central differences
//   vec4 voxelLine(ivec3 i)     only with VVRT_LINE_GRADIENT (GPU, lit exact path, uint8): the
//                                densities of voxels c(i.x − 1), c(i.x), c(i.x + 1), c(i.x + 2) of
//                                row (i.y, i.z) (c: §1's clamp), for i.x ∈ [−1, n.x − 1]
//   TableAlphas tfAlphaBatch(TableIndices T)   tfEntry(j).w at each T.j0[j] and T.j1[j]
//   vec4 tfEntry(int j)          entry j of the 1024-entry TF table (§5)
//   void recordSample(int k, SampleRecord s)   per-sample record (no-op unless RECORD_SAMPLES)
//   bool hasDifferenceTable()    C++ only: does the voxel source hold a table of central
//                                differences (then sampleGradient reads it instead of six reads)
//   DifferenceCorners voxelDifferences(ivec3 lo)   C++ only: the table's 8 entries lo + {0,1}³
//   DifferenceBatch voxelDifferencesBatch(DifferenceIndices I)   the same for a batch
//   int emptyRadius(ivec3 c)     0 when macro cell c may hold a voxel the TF makes visible; r ≥ 1
//                                when every cell within Chebyshev distance r − 1 of c holds none
//                                (1: c alone is empty) — skipping
//   void recordSkip(int from, int to, ivec3 cellLow, ivec3 cellHigh)   the march skipped samples
//                                [from, to) inside the cells cellLow..cellHigh (no-op unless the
//                                teaching view asks what was skipped)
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
// Clip planes a scene may hold (§9; VTK's limit).
#define VVRT_MAX_CLIP_PLANES 6
// The C++ kernel defines VVRT_INLINE as a forced inline for the batch helpers the march calls
// several times per batch; GLSL inlines every function anyway.
#ifndef VVRT_INLINE
#define VVRT_INLINE
#endif
// Samples per batch of the march (§4 order is kept; see sampleBatch and marchRay).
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
  // Near cut (§3): rays start no nearer than n along the view axis, t0 ≥ n/(D·F). 0: no cut
  // (the headless renders unless told; a live view may set its near plane).
  real nearCut;
  // Clipping (§9), in box space. Plane i < clipPlaneCount keeps the points p with
  // dot(n_i, p) ≤ c_i, clipPlanes[i] = (n_i, c_i). The clip box (when clipBox) keeps the points
  // whose box-local coordinate q = (dot(clipBoxRow0, p), dot(clipBoxRow1, p),
  // dot(clipBoxRow2, p)) + clipBoxOffset lies within ±clipBoxHalf.
  int clipPlaneCount;
  vec4 clipPlanes[VVRT_MAX_CLIP_PLANES];
  bool clipBox;
  vec3 clipBoxRow0;
  vec3 clipBoxRow1;
  vec3 clipBoxRow2;
  vec3 clipBoxOffset;
  vec3 clipBoxHalf;
};

// A ray in box space: point = origin + t·dir with t a world distance (dir = M⁻¹·D, not
// normalised); viewDir = normalize(dir), the direction shading sees.
struct Ray {
  vec3 origin;
  vec3 dir;
  vec3 viewDir;
  real cosine;     // D·F: the world direction against the camera's view axis (for the near cut)
  real tGeometry;  // opaque geometry at this distance cuts the ray (§4); VVRT_BIG: none
};

// One sample as the teaching view shows it (§4–§6): where, how long, what it contributed, and the
// composited state after it.
struct SampleRecord {
  real t;              // world distance of the segment midpoint from the ray origin
  vec3 position;       // box space
  vec3 voxelCoord;     // g, the continuous voxel coordinate the density was reconstructed at (§2)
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
  bool hitBox;         // the ray met the box (before any geometry cut or clipping)
  bool clipped;        // clipping (§9) shortened or removed the marched interval
  real t0;             // entry distance (≥ 0), after the near cut and clipping
  real t1;             // exit distance, after the geometry cut and clipping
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

#ifndef VVRT_GLSL
// A batch's cells before the clamp, floor(g) per axis (cellTrilinear, where the source reads its
// corners by cell: voxelCellBatch gives the corners of trilinearCell(g, n) from them).
struct CellIndices {
  int x[VVRT_BATCH];
  int y[VVRT_BATCH];
  int z[VVRT_BATCH];
};
#endif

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
real filteredDensity(vec3 g);
#endif
#ifdef VVRT_FILTERED_GRADIENT
vec4 filteredGradientDensity(vec3 g);
#endif
#ifdef VVRT_LINE_GRADIENT
vec4 voxelLine(ivec3 i);
#endif
Corners voxelCorners(ivec3 lo, ivec3 hi);
CornerBatch voxelCornersBatch(CornerIndices I);
TableAlphas tfAlphaBatch(TableIndices T);
vec4 tfEntry(int j);
void recordSample(int k, SampleRecord s);
int emptyRadius(ivec3 c);
void recordSkip(int from, int to, ivec3 cellLow, ivec3 cellHigh);
#endif

// =============================================================================================
// §3 Camera and rays
// =============================================================================================

// The direction of pixel (px, py) of a W×H pinhole image (py = 0 the top row), in the camera
// basis R, U, F: D = normalize(x·R + y·U + F). In three parts, so that an image's tracer takes
// each column's x and each row's y once (the same values: x depends on px alone, y on py).
real pinholeX(real px, real width, real height, real tanHalfFov) {
  return (real(2.0f) * (px + real(0.5f)) / width - real(1.0f)) * tanHalfFov * width / height;
}

real pinholeY(real py, real height, real tanHalfFov) {
  return (real(1.0f) - real(2.0f) * (py + real(0.5f)) / height) * tanHalfFov;
}

vec3 pinholeDirectionAt(real x, real y, vec3 right, vec3 up, vec3 forward) {
  return normalize(right * x + up * y + forward);
}

vec3 pinholeDirection(real px, real py, real width, real height, real tanHalfFov, vec3 right,
                      vec3 up, vec3 forward) {
  return pinholeDirectionAt(pinholeX(px, width, height, tanHalfFov), pinholeY(py, height, tanHalfFov), right,
                            up, forward);
}

// A box-space ray from origin along dir (M⁻¹·D), D·F = cosine, cut at tGeometry.
Ray boxRay(vec3 origin, vec3 dir, real cosine, real tGeometry) {
  Ray ray;
  ray.origin = origin;
  ray.dir = dir;
  ray.viewDir = normalize(dir);
  ray.cosine = cosine;
  ray.tGeometry = tGeometry;
  return ray;
}

// Ray–box slab test. Returns (t0, t1) with t0 = max(t_near, 0); no hit when t1 ≤ t0.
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

// The part of the ray that is marched: t0 = max(t_near, n/(D·F), 0) (the near cut), t1 = t_far
// cut at the geometry, min(t_far, t_g) (§4). hitBox: the ray meets the box at all.
struct RaySpan {
  real t0;
  real t1;
  bool hitBox;
  bool clipped;  // clipping (§9) moved t0 or t1
};

RaySpan enterBox(IN_REF(Ray) ray, IN_REF(MarchParams) P) {
  vec2 slab = intersectBox(ray.origin, ray.dir, P.boxMin, P.boxMax);
  RaySpan span;
  span.hitBox = slab.y > slab.x;
  span.clipped = false;
  span.t0 = slab.x;
  if (P.nearCut > real(0.0f)) span.t0 = max(span.t0, P.nearCut / ray.cosine);
  span.t1 = min(slab.y, ray.tGeometry);
  return span;
}

// =============================================================================================
// §9 Clipping: the marched interval intersected with each kept region
// =============================================================================================

// The span cut to [from, to] (an empty span when they do not meet it); clipped says whether it
// changed.
RaySpan cutSpan(RaySpan span, real from, real to) {
  real t0 = max(span.t0, from);
  real t1 = min(span.t1, to);
  span.clipped = span.clipped || t0 > span.t0 || t1 < span.t1;
  span.t0 = t0;
  span.t1 = t1;
  return span;
}

// The half-space dot(n, p) ≤ c, plane = (n, c): the ray crosses the plane at t = (c − n·o)/(n·d)
// and runs out of the half-space there (n·d > 0: the interval ends) or into it (n·d < 0: it
// begins). A ray parallel to the plane keeps all of its interval (origin kept, on the plane
// counts) or none.
RaySpan clipToPlane(RaySpan span, IN_REF(Ray) ray, vec4 plane) {
  vec3 n = vec3(plane.x, plane.y, plane.z);
  real along = dot(n, ray.dir);
  real room = plane.w - dot(n, ray.origin);  // ≥ 0: the origin is kept
  if (along == real(0.0f)) {
    if (room < real(0.0f)) return cutSpan(span, span.t0, -VVRT_BIG);
    return span;
  }
  real t = room / along;
  if (along > real(0.0f)) return cutSpan(span, -VVRT_BIG, t);
  return cutSpan(span, t, VVRT_BIG);
}

// The clip box: the ray in the box's own frame (an affine map, so t stays the world distance)
// against its slabs. One interval, the box being convex.
RaySpan clipToBox(RaySpan span, IN_REF(Ray) ray, IN_REF(MarchParams) P) {
  vec3 o = vec3(dot(P.clipBoxRow0, ray.origin), dot(P.clipBoxRow1, ray.origin), dot(P.clipBoxRow2, ray.origin)) +
           P.clipBoxOffset;
  vec3 d = vec3(dot(P.clipBoxRow0, ray.dir), dot(P.clipBoxRow1, ray.dir), dot(P.clipBoxRow2, ray.dir));
  vec2 slab = intersectBox(o, d, -P.clipBoxHalf, P.clipBoxHalf);
  return cutSpan(span, slab.x, slab.y);
}

// Every plane, then the box: the samples (§4) are placed on what remains, from its start.
RaySpan clipSpan(RaySpan span, IN_REF(Ray) ray, IN_REF(MarchParams) P) {
  if (!(span.t1 > span.t0)) return span;  // nothing to clip (and a miss is not "clipped")
  for (int i = 0; i < P.clipPlaneCount; ++i) span = clipToPlane(span, ray, P.clipPlanes[i]);
  if (P.clipBox) span = clipToBox(span, ray, P);
  return span;
}

// =============================================================================================
// §2 Reconstruction
// =============================================================================================

// Linear interpolation a + (b − a)·w: one operation fewer than mix()'s a·(1 − w) + b·w, and
// exact at a = b. Used for every interpolation of the model (trilinear weights, the TF table).
real lerp(real a, real b, real w) { return a + (b - a) * w; }
vec4 lerp(vec4 a, vec4 b, real w) { return a + (b - a) * w; }

// Box-space point → continuous voxel coordinate g = u·n − ½ (cell-centred).
vec3 voxelCoordinate(vec3 p, IN_REF(MarchParams) P) {
  vec3 u = (p - P.boxMin) / (P.boxMax - P.boxMin);
  return u * vec3(P.dims) - vec3(real(0.5f));
}

// Trilinear interpolation at g, indices clamped to [0, n−1] (GL_LINEAR + GL_CLAMP_TO_EDGE): the
// cell (its two corners per axis and the weights), the 8 fetches, the blend. The 8 fetches and
// float weights are the "exact path" of §8.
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

real trilinearBlend(IN_REF(Corners) c, vec3 w) {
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

// =============================================================================================
// §4 Segments and samples
// =============================================================================================

// Jitter: j ∈ [0,1) for entry voxel v = floor(g_entry), an integer hash in unsigned arithmetic
// with wrap-around (the same bits in C++ and GLSL), its top 24 bits scaled by 2^−24 (exact in
// float and double). Anchored to the volume, so both eyes and both paths see the same pattern.
real jitterFraction(ivec3 v) {
  uint h = uint(v.x) * 73856093u ^ uint(v.y) * 19349663u ^ uint(v.z) * 83492791u;
  h = h ^ (h >> 16u);
  h = h * 0x7feb352du;
  h = h ^ (h >> 15u);
  h = h * 0x846ca68bu;
  h = h ^ (h >> 16u);
  return real(h >> 8u) * real(5.9604644775390625e-8f);
}

// The ray's segments, in local distance from the entry t0 (positions are taken from the entry
// point, so a far camera loses no precision along the ray). Segment k covers
// [max(kΔ − shift, 0), min((k+1)Δ − shift, len)] and is sampled at its midpoint; N =
// ceil((len + shift)/Δ). Jitter moves the grid by shift = (1 − j)·Δ (j > 0), so the first
// segment is [0, jΔ] (partial) and the full ones start at jΔ; shift = 0 is the plain grid. A
// ray that needs more than maxSegments keeps covering its whole chord with a wider step
// (capped) and is not jittered.
struct Segments {
  vec3 entry;         // box-space point at t0
  vec3 dir;           // box-space direction (a world distance per unit t)
  vec3 gEntry;        // the voxel coordinate at the entry; g is affine along the ray:
  vec3 gPerT;         // g(t) = gEntry + gPerT·t (no divide per sample)
  real len;           // t1 − t0
  real dt;            // Δ (the widened step when capped)
  real shift;         // the jittered grid's offset, 0 for the plain grid
  real fullExponent;  // Δ/Δ0: every segment but the partial ones has length Δ exactly
  int N;
  bool capped;
};

Segments placeSegments(IN_REF(Ray) ray, IN_REF(RaySpan) span, IN_REF(MarchParams) P) {
  Segments S;
  S.len = span.t1 - span.t0;
  S.dt = P.dt;
  S.entry = ray.origin + ray.dir * span.t0;
  S.dir = ray.dir;
  S.gEntry = voxelCoordinate(S.entry, P);
  S.shift = real(0.0f);
  if (P.jitter) {
    real j = jitterFraction(ivec3(floor(S.gEntry)));
    if (j > real(0.0f)) S.shift = (real(1.0f) - j) * S.dt;
  }
  real segmentsF = ceil((S.len + S.shift) / S.dt);
  S.capped = segmentsF > real(P.maxSegments);
  if (S.capped) {
    segmentsF = real(P.maxSegments);
    S.dt = S.len / segmentsF;
    S.shift = real(0.0f);
  }
  S.N = max(int(segmentsF), 1);
  S.gPerT = ray.dir / (P.boxMax - P.boxMin) * vec3(P.dims);
  S.fullExponent = S.dt / P.dt0;
  return S;
}

real segmentStart(int k, IN_REF(Segments) S) { return real(k) * S.dt - S.shift; }

// The sample of segment k: its midpoint, as a local distance from the entry.
real segmentMid(int k, IN_REF(Segments) S) {
  real start = segmentStart(k, S);
  return real(0.5f) * (max(start, real(0.0f)) + min(start + S.dt, S.len));
}

// The last segment may be partial, even of zero length after rounding; so is the jittered
// grid's first one, [0, jΔ] (never with shift = 0).
bool isPartial(int k, IN_REF(Segments) S) { return k + 1 == S.N || (k == 0 && S.shift > real(0.0f)); }

// ℓ_k, world units.
real segmentLength(int k, IN_REF(Segments) S) {
  real start = segmentStart(k, S);
  if (k + 1 == S.N) return max(S.len - max(start, real(0.0f)), real(0.0f));
  return isPartial(k, S) ? start + S.dt : S.dt;
}

vec3 samplePoint(real mid, IN_REF(Segments) S) { return S.entry + S.dir * mid; }
vec3 sampleVoxelCoordinate(real mid, IN_REF(Segments) S) { return S.gEntry + S.gPerT * mid; }

// =============================================================================================
// §5 Transfer function and opacity correction
// =============================================================================================

// The 1024-entry table read with linear interpolation at d·1023: the two entries and the
// weight of the lookup at d.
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

vec4 tableEntry(TableLookup L) { return lerp(tfEntry(L.j0), tfEntry(L.j1), L.w); }

vec4 transferFunction(real d) { return tableEntry(tableLookup(d)); }

// The alpha of tableEntry(L) from its two entries' alphas, bit for bit the same value: lets a
// sample whose alpha is 0 skip the colour lookup.
real transferAlpha(real a0, real a1, TableLookup L) { return lerp(a0, a1, L.w); }

// α = 1 − (1 − a)^(ℓ/Δ0), given the exponent ℓ/Δ0; α = a with correction off. A zero-length
// segment absorbs nothing; the branches also keep pow() away from 0^0 (undefined in GLSL).
real correctedAlpha(real a, real exponent, IN_REF(MarchParams) P) {
  if (!P.opacityCorrection) return a;
  // (1 − a)^1 = 1 − a exactly: a step of one voxel needs no pow() (and no rounding of 1−(1−a)),
  // and no branch on a (a is in [0,1]; the clamp is the two cases below).
  if (exponent == real(1.0f)) return clamp(a, real(0.0f), real(1.0f));
  if (a <= real(0.0f) || exponent <= real(0.0f)) return real(0.0f);
  if (a >= real(1.0f)) return real(1.0f);
  return real(1.0f) - pow(real(1.0f) - a, exponent);
}

// ℓ_k/Δ0 for segment k.
real correctionExponent(int k, IN_REF(Segments) S, IN_REF(MarchParams) P) {
  return isPartial(k, S) ? segmentLength(k, S) / P.dt0 : S.fullExponent;
}

// ℓ_k/Δ0 for a segment marchRay's loop takes. With VVRT_UNIT_SEGMENTS (GPU only; VolumePass
// defines it where it holds: Accumulate with correction, a step of exactly one voxel, no jitter,
// no ray long enough to be capped) every segment but the last is one Δ0 long, the loop stops
// before the last, and the exponent is the constant 1, so correctedAlpha's pow() is compiled out
// of the loop (llvmpipe runs both sides of a branch: it paid for the pow at every sample).
real loopExponent(int k, IN_REF(Segments) S, IN_REF(MarchParams) P) {
#ifdef VVRT_UNIT_SEGMENTS
  return real(1.0f);
#else
  return correctionExponent(k, S, P);
#endif
}

// =============================================================================================
// §7 Lighting
// =============================================================================================

// The gradient by central differences of the reconstructed field, one voxel either side, halved,
// in density per voxel (the 1e−6 threshold is applied to this).
vec3 gradientPerVoxel(vec3 p, IN_REF(MarchParams) P) {
  vec3 g = voxelCoordinate(p, P);
  real gx = trilinear(g + vec3(real(1.0f), real(0.0f), real(0.0f)), P.dims) -
            trilinear(g - vec3(real(1.0f), real(0.0f), real(0.0f)), P.dims);
  real gy = trilinear(g + vec3(real(0.0f), real(1.0f), real(0.0f)), P.dims) -
            trilinear(g - vec3(real(0.0f), real(1.0f), real(0.0f)), P.dims);
  real gz = trilinear(g + vec3(real(0.0f), real(0.0f), real(1.0f)), P.dims) -
            trilinear(g - vec3(real(0.0f), real(0.0f), real(1.0f)), P.dims);
  return vec3(gx, gy, gz) * real(0.5f);
}

// Two-sided Blinn–Phong's terms at a sample with gradient gv (gradientPerVoxel), light
// direction L and view direction V: the diffuse factor ka + kd·|N·L| and the specular's base
// |N·H|. Per voxel → per world unit: gv is divided by the voxel's size along each axis
// (voxelExtent, box units; a uniform model scale changes only the length, which normalisation
// removes).
struct ShadingTerms {
  real diffuse;
  real nh;
};

// shadingTerms with the half vector H = normalize(L + V) given (the GPU's headlight takes it once
// per ray: litRay, shadeHeadlight).
VVRT_INLINE ShadingTerms shadingTermsWith(vec3 gv, vec3 voxelExtent, vec3 L, vec3 H, IN_REF(MarchParams) P) {
  vec3 N = -normalize(gv / voxelExtent);
  ShadingTerms t;
  t.diffuse = P.ka + P.kd * abs(dot(N, L));
  t.nh = abs(dot(N, H));
  return t;
}

VVRT_INLINE ShadingTerms shadingTerms(vec3 gv, vec3 voxelExtent, vec3 L, vec3 V, IN_REF(MarchParams) P) {
  return shadingTermsWith(gv, voxelExtent, L, normalize(L + V), P);
}

// The shaded colour c' = c·(ka + kd·|N·L|) + ks·|N·H|^shininess (white light); not clamped.
// shadedColourWith takes the power |N·H|^shininess computed (the CPU's batches compute it for
// a batch at once, integerPowers).
vec3 shadedColourWith(vec3 c, real diffuse, real specularPower, IN_REF(MarchParams) P) {
  return c * diffuse + vec3(P.ks * specularPower);
}

#ifdef VVRT_GLSL
// |N·H|^shininess on the GPU. With VVRT_SHININESS_WHOLE n (VolumePass defines it for a whole
// shininess in [1, 1024], so one program per shininess, which only a scene or the command line
// sets): the CPU's binary power (integerPowers), in double, rounded once, so the same bits as the
// CPU's lit batches for the same base, where pow() is llvmpipe's exp2(n·log2 x) polynomials (about
// a quarter of a lit sample's shading). The loop has a constant count, so it unrolls and its tests
// fold: n = 32 is five squarings.
real specularPower(real nh, IN_REF(MarchParams) P) {
#ifdef VVRT_SHININESS_WHOLE
  double power = double(nh);
  double result = 1.0;
  for (int bit = 0; bit < 11; ++bit) {
    if (((VVRT_SHININESS_WHOLE >> bit) & 1) != 0) result = result * power;
    if ((VVRT_SHININESS_WHOLE >> bit) > 1) power = power * power;
  }
  return real(result);
#else
  return pow(nh, P.shininess);
#endif
}
#endif

vec3 shadedColour(vec3 c, ShadingTerms t, IN_REF(MarchParams) P) {
#ifdef VVRT_GLSL
  return shadedColourWith(c, t.diffuse, specularPower(t.nh, P), P);
#else
  return shadedColourWith(c, t.diffuse, pow(t.nh, P.shininess), P);
#endif
}

// Two-sided Blinn–Phong with a white light at box-space point p (the headlight: along the view),
// given the gradient gv there; a gradient shorter than 1e−6 leaves c unshaded.
vec3 shadeWithGradient(vec3 c, vec3 gv, vec3 p, vec3 viewDir, IN_REF(MarchParams) P) {
  if (length(gv) < real(1e-6f)) return c;
  vec3 voxelExtent = (P.boxMax - P.boxMin) / vec3(P.dims);
  vec3 V = -viewDir;
  vec3 L = V;
  // VVRT_HEADLIGHT (GPU only; VolumePass defines it where the light is not a point light): llvmpipe
  // runs both sides of a branch, so every sample paid for the point light's normalisation too.
#ifndef VVRT_HEADLIGHT
  if (P.pointLight) L = normalize(P.lightPosition - p);
#endif
  return shadedColour(c, shadingTerms(gv, voxelExtent, L, V, P), P);
}


#ifndef VVRT_GLSL
// The same gradient from a table of central differences (the CPU tracer's uint8 volumes,
// gradient_table.h): d(g + e_x) − d(g − e_x) is, with the sample's own weights, the trilinear
// blend of the voxels' D_x(i, j, k) = d(c(i + 1), c(j), c(k)) − d(c(i − 1), c(j), c(k)) (c: the
// clamp of §1), which is linear in the voxels. Taken on the grid widened by one entry on every
// side (i ∈ [−1, n], entry i + 1; D_x = 0 at i = −1 and i = n, as the clamped reads give), the
// blend needs no clamp of its own, so it holds in the outer half voxel too. Equal to
// gradientPerVoxel up to float rounding (other subtractions and blends), within §8; 8 entries
// per axis instead of 48 voxels.
//
// The 8 entries of a cell of the widened grid, per axis in the table's units (stored values):
// the density difference is D·scale, applied once after the blend (the weights sum to 1).
struct DifferenceCorners {
  Corners x;
  Corners y;
  Corners z;
  real scale;
};

// The cell of the widened grid a voxel coordinate g lies in: entries lo .. lo + 1 (lo = floor(g)
// + 1, in [0, n]) and the weights, trilinearCell's.
struct DifferenceCell {
  ivec3 lo;
  vec3 w;
};

DifferenceCell differenceCell(vec3 g, ivec3 n) {
  vec3 base = floor(g);
  DifferenceCell c;
  c.lo = clamp(ivec3(base) + ivec3(1), ivec3(0), n);
  c.w = g - base;
  return c;
}

// §7's ∂d/∂g_i = (d(g + e_i) − d(g − e_i))/2 from the central differences of the cell around g.
VVRT_INLINE vec3 gradientFromCentralDifferences(IN_REF(DifferenceCorners) D, vec3 w) {
  return vec3(trilinearBlend(D.x, w), trilinearBlend(D.y, w), trilinearBlend(D.z, w)) * (D.scale * real(0.5f));
}
#endif

#if defined(VVRT_GLSL) && defined(VVRT_LINE_GRADIENT)
// The lit exact path's sample (GPU, uint8 volumes): the density at g (trilinear's, the same
// corners and weights) and §7's gradient per voxel there, from 12 fetches of x-lines (voxelLine)
// instead of the density's 8 voxels and the six reads' 48. A lit sample needs the voxels of its
// cell's four x-rows, each widened to c(i − 1) .. c(i + 2) (4 fetches: the 8 corners and the x
// differences), and the rows one further out in y and in z (4 + 4). The six reads' differences
// are taken first, voxel by voxel, then blended with the cell's weights: d(g + e_x) − d(g − e_x) is
// the blend of D_x = d(c(i + 1)) − d(c(i − 1)) at the corners, as in the CPU's table of central
// differences, the clamp included (at g's edges the clamped reads give exactly these voxels). The
// same value as gradientPerVoxel up to float rounding (one set of weights for the six reads, and
// the sample's own g: the density's, which the lit hardware path takes too), within §8; the
// density is trilinear's, bit for bit. xyz: the gradient; w: the density.
vec4 gradientDensityFromLines(vec3 g, ivec3 n) {
  TrilinearCell t = trilinearCell(g, n);
  ivec3 i0 = ivec3(floor(g));
  int x = clamp(i0.x, -1, n.x - 1);
  int yMinus = clamp(i0.y - 1, 0, n.y - 1);
  int yPlus = clamp(i0.y + 2, 0, n.y - 1);
  int zMinus = clamp(i0.z - 1, 0, n.z - 1);
  int zPlus = clamp(i0.z + 2, 0, n.z - 1);
  // The cell's rows (y lo|hi, z lo|hi): .y and .z are its corners at lo.x and hi.x.
  vec4 r00 = voxelLine(ivec3(x, t.lo.y, t.lo.z));
  vec4 r10 = voxelLine(ivec3(x, t.hi.y, t.lo.z));
  vec4 r01 = voxelLine(ivec3(x, t.lo.y, t.hi.z));
  vec4 r11 = voxelLine(ivec3(x, t.hi.y, t.hi.z));
  vec4 yM0 = voxelLine(ivec3(x, yMinus, t.lo.z));
  vec4 yM1 = voxelLine(ivec3(x, yMinus, t.hi.z));
  vec4 yP0 = voxelLine(ivec3(x, yPlus, t.lo.z));
  vec4 yP1 = voxelLine(ivec3(x, yPlus, t.hi.z));
  vec4 zM0 = voxelLine(ivec3(x, t.lo.y, zMinus));
  vec4 zM1 = voxelLine(ivec3(x, t.hi.y, zMinus));
  vec4 zP0 = voxelLine(ivec3(x, t.lo.y, zPlus));
  vec4 zP1 = voxelLine(ivec3(x, t.hi.y, zPlus));
  Corners d;
  d.c000 = r00.y;
  d.c100 = r00.z;
  d.c010 = r10.y;
  d.c110 = r10.z;
  d.c001 = r01.y;
  d.c101 = r01.z;
  d.c011 = r11.y;
  d.c111 = r11.z;
  // Per corner (lo|hi per axis), the difference of the voxels one step beyond it either way.
  Corners dx;
  dx.c000 = r00.z - r00.x;
  dx.c100 = r00.w - r00.y;
  dx.c010 = r10.z - r10.x;
  dx.c110 = r10.w - r10.y;
  dx.c001 = r01.z - r01.x;
  dx.c101 = r01.w - r01.y;
  dx.c011 = r11.z - r11.x;
  dx.c111 = r11.w - r11.y;
  Corners dy;
  dy.c000 = r10.y - yM0.y;
  dy.c100 = r10.z - yM0.z;
  dy.c010 = yP0.y - r00.y;
  dy.c110 = yP0.z - r00.z;
  dy.c001 = r11.y - yM1.y;
  dy.c101 = r11.z - yM1.z;
  dy.c011 = yP1.y - r01.y;
  dy.c111 = yP1.z - r01.z;
  Corners dz;
  dz.c000 = r01.y - zM0.y;
  dz.c100 = r01.z - zM0.z;
  dz.c010 = r11.y - zM1.y;
  dz.c110 = r11.z - zM1.z;
  dz.c001 = zP0.y - r00.y;
  dz.c101 = zP0.z - r00.z;
  dz.c011 = zP1.y - r10.y;
  dz.c111 = zP1.z - r10.z;
  vec3 gradient = vec3(trilinearBlend(dx, t.w), trilinearBlend(dy, t.w), trilinearBlend(dz, t.w)) * real(0.5f);
  return vec4(gradient.x, gradient.y, gradient.z, trilinearBlend(d, t.w));
}
#endif

// The gradient the shading uses: from the table where the tracer has one (hasDifferenceTable),
// else the six reads. The GPU's exact path takes the six reads (a table read by texelFetch was
// slower on llvmpipe, docs/performance.md) where it shades once per ray (First); its lit
// Accumulate samples take theirs with the density (VVRT_LINE_GRADIENT: gradientDensityFromLines).
// Its lit hardware path (VVRT_FILTERED_GRADIENT) one filtered read of the same table.
vec3 sampleGradient(vec3 p, IN_REF(MarchParams) P) {
#ifdef VVRT_FILTERED_GRADIENT
  vec4 gd = filteredGradientDensity(voxelCoordinate(p, P));
  return vec3(gd.x, gd.y, gd.z);
#else
#ifndef VVRT_GLSL
  if (hasDifferenceTable()) {
    DifferenceCell c = differenceCell(voxelCoordinate(p, P), P.dims);
    return gradientFromCentralDifferences(voxelDifferences(c.lo), c.w);
  }
#endif
  return gradientPerVoxel(p, P);
#endif
}

vec3 shade(vec3 c, vec3 p, vec3 viewDir, IN_REF(MarchParams) P) {
  return shadeWithGradient(c, sampleGradient(p, P), p, viewDir, P);
}

// =============================================================================================
// §6 Compositing, front to back, one step per method
// =============================================================================================

// The state a ray carries from sample to sample.
struct Composite {
  vec3 C;                // composited colour (premultiplied)
  real A;                // composited opacity
  real densitySum;       // Average
  real densityMax;       // Maximum
  real previousDensity;  // First: the sample before, d_(k−1) ...
  real previousMid;      // ... and its position
  bool hit;              // First: the crossing was found ...
  real tHit;             // ... here (local distance from t0)
  real alpha;            // Accumulate: α_k of the last sample
};

Composite startComposite() {
  Composite s;
  s.C = vec3(real(0.0f));
  s.A = real(0.0f);
  s.densitySum = real(0.0f);
  s.densityMax = real(0.0f);
  s.previousDensity = real(0.0f);
  s.previousMid = real(0.0f);
  s.hit = false;
  s.tHit = real(0.0f);
  s.alpha = real(0.0f);
  return s;
}

// c_k: the sample's TF colour, shaded when lighting is on and the sample is visible (α_k > 0).
vec3 sampleColour(vec4 tf, real alpha, vec3 p, vec3 viewDir, IN_REF(MarchParams) P) {
  vec3 c = vec3(tf.x, tf.y, tf.z);
  if (P.lighting && alpha > real(0.0f)) c = shade(c, p, viewDir, P);
  return c;
}

// Average and Maximum colour one density: (c, a) = TF(d), C = a·c, A = a.
Composite colourDensity(Composite s, real d) {
  vec4 tf = transferFunction(d);
  s.C = vec3(tf.x, tf.y, tf.z) * tf.w;
  s.A = tf.w;
  return s;
}

// The density Average (d̄ over `count` samples) or Maximum (d_max) colours.
real compositedDensity(IN_REF(Composite) s, int count, IN_REF(MarchParams) P) {
  return P.method == VVRT_AVERAGE ? s.densitySum / real(count) : s.densityMax;
}
// One front-to-back step with α_k and c_k known: C ← C + (1 − A)·α_k·c_k, A ← A + (1 − A)·α_k.
Composite compositeOver(Composite s, vec3 c, real alpha) {
  s.C = s.C + c * ((real(1.0f) - s.A) * alpha);
  s.A = s.A + (real(1.0f) - s.A) * alpha;
  return s;
}

// Accumulate with α_k known (the second half of accumulateStep; the CPU's batches compute the
// α_k of a batch in lanes first): c_k shaded at p, composited.
Composite accumulateAlpha(Composite s, real alpha, TableLookup L, vec3 p, vec3 viewDir, IN_REF(MarchParams) P) {
  s.alpha = alpha;
  if (!(alpha <= real(0.0f)) || RECORD_SAMPLES) {
    s = compositeOver(s, sampleColour(tableEntry(L), alpha, p, viewDir, P), alpha);
  }
  return s;
}


// Accumulate: α_k from the TF alpha a_k (entries L) and the exponent ℓ_k/Δ0; c_k shaded at p;
// C ← C + (1 − A)·α_k·c_k, A ← A + (1 − A)·α_k.
Composite accumulateStep(Composite s, real tfAlpha, TableLookup L, real exponent, vec3 p, vec3 viewDir,
                         IN_REF(MarchParams) P) {
  // A TF alpha of 0 gives α = 0 (corrected or not): no colour, no gradient work.
  real alpha = real(0.0f);
  if (tfAlpha > real(0.0f) || RECORD_SAMPLES) alpha = correctedAlpha(tfAlpha, exponent, P);
  return accumulateAlpha(s, alpha, L, p, viewDir, P);
}

// Average and Maximum: the running sum and maximum; all N samples decide (see finishComposite).
// Records show the running result after sample k.
Composite densityStep(Composite s, int k, real d, IN_REF(MarchParams) P) {
  s.densitySum = s.densitySum + d;
  s.densityMax = max(s.densityMax, d);
  if (RECORD_SAMPLES) s = colourDensity(s, compositedDensity(s, k + 1, P));
  return s;
}

// First (density matching): the first k ≥ 1 with d_(k−1) < v ≤ d_k, or d_0 ≥ v; the hit is
// interpolated linearly between the two samples' midpoints.
Composite firstHitStep(Composite s, int k, real d, real mid, real isoValue) {
  bool crossed = (k == 0) ? (d >= isoValue) : (s.previousDensity < isoValue && isoValue <= d);
  if (crossed) {
    real tLocal = mid;
    if (k > 0) {
      real f = (isoValue - s.previousDensity) / (d - s.previousDensity);
      tLocal = s.previousMid + f * (mid - s.previousMid);
    }
    s.hit = true;
    s.tHit = tLocal;
  }
  s.previousDensity = d;
  s.previousMid = mid;
  return s;
}

// First, at the hit: C = TF(v).rgb, shaded at the hit point; A = 1.
Composite surfaceColour(Composite s, IN_REF(Segments) S, vec3 viewDir, IN_REF(MarchParams) P) {
  vec4 tfIso = transferFunction(P.isoValue);
  vec3 c = vec3(tfIso.x, tfIso.y, tfIso.z);
  if (P.lighting) c = shade(c, samplePoint(s.tHit, S), viewDir, P);
  s.C = c;
  s.A = real(1.0f);
  return s;
}

// Termination: Accumulate stops after the first sample with A ≥ cutoff (early ray termination
// on), First at its hit; Average and Maximum need every sample.
bool rayStops(IN_REF(Composite) s, IN_REF(MarchParams) P) {
  if (P.method == VVRT_ACCUMULATE) return P.earlyTermination && s.A >= P.cutoff;
  if (P.method == VVRT_FIRST) return s.hit;
  return false;
}

// After the last sample: Average and Maximum colour the density all N samples decided.
Composite finishComposite(Composite s, int N, IN_REF(MarchParams) P) {
  if (P.method == VVRT_AVERAGE || P.method == VVRT_MAXIMUM) s = colourDensity(s, compositedDensity(s, N, P));
  return s;
}

// §7 The final pixel: P = C + (1 − A)·B, B the background or the geometry colour behind.
vec3 finalPixel(IN_REF(RayResult) R, vec3 behind) {
  return R.C + behind * (real(1.0f) - R.A);
}

// =============================================================================================
// Empty-space skipping (Accumulate image renders; changes no result)
// =============================================================================================

// A 3D DDA over macro cells in voxel coordinates. A cell c covers g + ½ ∈ [c·B, (c+1)·B); an
// empty cell promises alpha 0 for every sample with g ∈ [c·B − 2, (c+1)·B + 1) per axis (the
// builder widens the cell by the voxels trilinear reconstruction reads there). emptyRadius(c) =
// r ≥ 1 makes the same promise for the cube of cells c ± (r − 1), so the step leaves that cube
// (one cell when r = 1, or when c is not empty: then `next` is where to look again). `next` is
// the first sample that may leave the cube widened by half a voxel, so every sample in
// [k, next) is inside the promise with half a voxel to spare for rounding. next ≥ k + 1, ≤ N.
struct SkipGrid {
  vec3 gPerTInverse;  // 1/gPerT per axis (0 where the ray is parallel to the axis)
  real dtInverse;
  real cellInverse;
};

SkipGrid skipGrid(IN_REF(Segments) S, IN_REF(MarchParams) P) {
  SkipGrid G;
  G.gPerTInverse = vec3(real(0.0f));
  for (int i = 0; i < 3; ++i) {
    if (S.gPerT[i] != real(0.0f)) G.gPerTInverse[i] = real(1.0f) / S.gPerT[i];
  }
  G.dtInverse = real(1.0f) / S.dt;
  G.cellInverse = real(1.0f) / real(max(P.cellSize, 1));
  return G;
}

struct CellStep {
  bool empty;
  int next;
  ivec3 cellLow;   // the cube of cells the promise covers (may reach outside the grid)
  ivec3 cellHigh;
};

CellStep macroCellStep(int k, IN_REF(Segments) S, IN_REF(SkipGrid) G, IN_REF(MarchParams) P) {
  real mid = segmentMid(k, S);
  vec3 g = sampleVoxelCoordinate(mid, S);
  ivec3 cell = clamp(ivec3(floor((g + vec3(real(0.5f))) * G.cellInverse)), ivec3(0), P.cellDims - ivec3(1));
  CellStep cs;
  int radius = emptyRadius(cell);
  cs.empty = radius > 0;
  ivec3 reach = ivec3(max(radius - 1, 0));
  cs.cellLow = cell - reach;
  cs.cellHigh = cell + reach;
  vec3 cellLow = vec3(cs.cellLow * P.cellSize) - vec3(real(1.0f));
  vec3 cellHigh = vec3((cs.cellHigh + ivec3(1)) * P.cellSize);
  real tExit = VVRT_BIG;
  for (int i = 0; i < 3; ++i) {
    if (S.gPerT[i] > real(0.0f)) tExit = min(tExit, (cellHigh[i] - g[i]) * G.gPerTInverse[i]);
    if (S.gPerT[i] < real(0.0f)) tExit = min(tExit, (cellLow[i] - g[i]) * G.gPerTInverse[i]);
  }
  // Sample j ≥ 1 sits at (j + ½)·Δ − shift (sample 0 and the last, partial ones, sit no later):
  // the first at or beyond the exit is ceil((exit + shift)/Δ − ½).
  real next = ceil((mid + tExit + S.shift) * G.dtInverse - real(0.5f));
  cs.next = int(clamp(next, real(k + 1), real(S.N)));
  return cs;
}

#ifndef VVRT_GLSL
// macroCellStep for the float march on the CPU, the same CellStep bit for bit: the three axes in
// one SIMD register (GCC's vector extension: SSE2 in the baseline copy) with what depends only
// on the ray chosen once per ray (which face each axis leaves by, which axes move), instead of
// three scalar floors and clamps, a 64-bit index and two branches per axis (~133 instructions a
// lookup, one dependent chain from sample to sample where the ray crosses empty space). Each
// value is the scalar one's: the same IEEE operations per lane in the same order; the cell's
// floor() is a truncation, which differs only below 0, where the clamp to cell 0 makes both 0;
// an axis that does not move (or a NaN exit, as min() there skips it) leaves the exit at BIG.
struct SkipLanes {
  float4 gEntry;  // S.gEntry, S.gPerT, G.gPerTInverse per axis (lane 3 unused)
  float4 gPerT;
  float4 gPerTInverse;
  int4 rising;  // gPerT > 0: the ray leaves a cube by its high face
  int4 moving;  // gPerT > 0 or < 0 (neither for 0 or NaN): the axis bounds the exit
  int4 cellMax;  // P.cellDims − 1
};

SkipLanes skipLanes(IN_REF(Segments) S, IN_REF(SkipGrid) G, IN_REF(MarchParams) P) {
  SkipLanes W{};
  if constexpr (std::is_same_v<real, float>) {
    std::memcpy(&W.gEntry, &S.gEntry, sizeof S.gEntry);
    std::memcpy(&W.gPerT, &S.gPerT, sizeof S.gPerT);
    std::memcpy(&W.gPerTInverse, &G.gPerTInverse, sizeof G.gPerTInverse);
    std::memcpy(&W.cellMax, &P.cellDims, sizeof P.cellDims);
    W.cellMax = W.cellMax - 1;
    const float4 zero = {0.0f, 0.0f, 0.0f, 0.0f};
    W.rising = W.gPerT > zero;
    W.moving = W.rising | (W.gPerT < zero);
  }
  return W;
}

VVRT_INLINE CellStep macroCellStepLanes(int k, IN_REF(Segments) S, IN_REF(SkipGrid) G, IN_REF(SkipLanes) W,
                                        IN_REF(MarchParams) P) {
  if constexpr (!std::is_same_v<real, float>) {
    return macroCellStep(k, S, G, P);
  } else {
    const float mid = segmentMid(k, S);
    const float4 g = W.gEntry + W.gPerT * mid;
    int4 cell = __builtin_convertvector((g + 0.5f) * G.cellInverse, int4);
    const int4 zero = {0, 0, 0, 0};
    cell = cell < zero ? zero : cell;
    cell = cell > W.cellMax ? W.cellMax : cell;
    CellStep cs;
    // The faces of the cell alone while its radius loads: (c + 1)·B high, c·B − 1 low; the
    // cube's are those ± reach·B (whole numbers below 2^24 in float, so exact: the same values
    // as the integer sums converted, with the radius's load two operations from the exit).
    const float4 cellFace = __builtin_convertvector(cell * P.cellSize, float4);
    const float4 face = W.rising ? cellFace + float(P.cellSize) : cellFace - 1.0f;
    const int radius = emptyRadius(ivec3(cell[0], cell[1], cell[2]));
    cs.empty = radius > 0;
    const int reach = max(radius - 1, 0);
    cs.cellLow = ivec3(cell[0], cell[1], cell[2]) - reach;
    cs.cellHigh = ivec3(cell[0], cell[1], cell[2]) + reach;
    const float reachFaces = float(reach * P.cellSize);
    float4 t = ((W.rising ? face + reachFaces : face - reachFaces) - g) * W.gPerTInverse;
    const float4 big = {VVRT_BIG, VVRT_BIG, VVRT_BIG, VVRT_BIG};
    t = W.moving ? t : big;
    float tExit = VVRT_BIG;
    for (int i = 0; i < 3; ++i) tExit = min(tExit, t[i]);
    // Sample j ≥ 1 sits at (j + ½)·Δ − shift: as macroCellStep.
    const float next = ceil((mid + tExit + S.shift) * G.dtInverse - real(0.5f));
    cs.next = int(clamp(next, real(k + 1), real(S.N)));
    return cs;
  }
}
#endif

// =============================================================================================
// A batch of samples: placement (§4), reconstruction (§2) and the TF alpha (§5) of VVRT_BATCH
// consecutive segments, each step a fixed-count loop with independent iterations (the C++
// compiler runs the arithmetic in SIMD lanes; the batched fetch hooks overlap the loads).
// Indices past the last segment repeat it and are never composited. The GPU uses batches of one.
// =============================================================================================

// Voxel coordinates g of a batch of positions, one array per axis (SIMD lanes on the CPU).
struct BatchPoints {
  real x[VVRT_BATCH];
  real y[VVRT_BATCH];
  real z[VVRT_BATCH];
};

// The trilinear density at each of a batch of voxel coordinates: trilinear() at every g[j], its
// cells, one hook call for the batch's 8 × VVRT_BATCH voxels (the CPU computes the offsets and
// gathers them in SIMD lanes), then the blends. The samples' densities and the lit batches'
// gradient reads both come from here.
struct BatchReads {
  real d[VVRT_BATCH];
};

// Sample j's 8 corners out of a batch's lanes (batchTrilinear's reads, the gradient table's).
VVRT_INLINE Corners batchCorners(IN_REF(CornerBatch) b, int j) {
  Corners c;
  c.c000 = b.c000[j];
  c.c100 = b.c100[j];
  c.c010 = b.c010[j];
  c.c110 = b.c110[j];
  c.c001 = b.c001[j];
  c.c101 = b.c101[j];
  c.c011 = b.c011[j];
  c.c111 = b.c111[j];
  return c;
}

#ifndef VVRT_GLSL
// batchTrilinear for the samples' densities (batchDensities) where the source reads a batch's
// corners from its cells (the bricked copy of the AVX2 float march): each sample's cell as
// floor(g), which the source clamps as its layout needs, and trilinearCell's weights g − floor(g);
// the same corners and blend, so the same bits.
// The clamped lo and hi, their 48 lanes through memory and an out-of-line call are left out,
// and the densities go straight to d (a copy of them through a BatchReads made GCC store them in
// halves and reload them whole, which the store buffer cannot forward). Not in batchTrilinear
// itself: inlined six times into batchGradients (the six reads of types without a table), it
// made the table's path there take 270 instructions more a lit batch.
VVRT_INLINE void cellTrilinear(IN_REF(BatchPoints) g, ivec3 n, real (&d)[VVRT_BATCH]) {
  CellIndices C;
  real wX[VVRT_BATCH], wY[VVRT_BATCH], wZ[VVRT_BATCH];
  for (int j = 0; j < VVRT_BATCH; ++j) {
    vec3 v = vec3(g.x[j], g.y[j], g.z[j]);
    vec3 base = floor(v);
    ivec3 i0 = ivec3(base);
    C.x[j] = i0.x;
    C.y[j] = i0.y;
    C.z[j] = i0.z;
    wX[j] = v.x - base.x;
    wY[j] = v.y - base.y;
    wZ[j] = v.z - base.z;
  }
  CornerBatch cb;
  voxelCellBatch(C, n, cb);
  for (int j = 0; j < VVRT_BATCH; ++j) d[j] = trilinearBlend(batchCorners(cb, j), vec3(wX[j], wY[j], wZ[j]));
}
#endif

VVRT_INLINE BatchReads batchTrilinear(IN_REF(BatchPoints) g, ivec3 n) {
  CornerIndices I;
  real wX[VVRT_BATCH], wY[VVRT_BATCH], wZ[VVRT_BATCH];
  for (int j = 0; j < VVRT_BATCH; ++j) {
    TrilinearCell t = trilinearCell(vec3(g.x[j], g.y[j], g.z[j]), n);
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
  CornerBatch cb = voxelCornersBatch(I);
  BatchReads r;
  for (int j = 0; j < VVRT_BATCH; ++j) r.d[j] = trilinearBlend(batchCorners(cb, j), vec3(wX[j], wY[j], wZ[j]));
  return r;
}

struct BatchDensities {
  real mid[VVRT_BATCH];      // the samples' positions (local distance from t0)
  real density[VVRT_BATCH];  // d_k
#if defined(VVRT_FILTERED_GRADIENT) || defined(VVRT_LINE_GRADIENT)
  vec3 gradient[VVRT_BATCH];  // §7's gradient per voxel, from the same reads as d_k
#endif
};

#ifdef VVRT_FILTERED_VOLUME
// The hardware-filtered fast path (RENDERING.md §8, GPU only): one filtered texture read per
// sample instead of 8 fetches. Its deviation from the exact path is measured by the golden tests
// and reported; the exact path below is what the agreement rule applies to.
BatchDensities batchDensities(int k0, IN_REF(Segments) S, IN_REF(MarchParams) P) {
  BatchDensities b;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    b.mid[j] = segmentMid(min(k0 + j, S.N - 1), S);
#ifdef VVRT_FILTERED_GRADIENT
    vec4 gd = filteredGradientDensity(sampleVoxelCoordinate(b.mid[j], S));
    b.density[j] = gd.w;
    b.gradient[j] = vec3(gd.x, gd.y, gd.z);
#else
    b.density[j] = filteredDensity(sampleVoxelCoordinate(b.mid[j], S));
#endif
  }
  return b;
}
#elif defined(VVRT_LINE_GRADIENT)
// The lit exact path (GPU, uint8): each sample's density and gradient from its x-lines.
BatchDensities batchDensities(int k0, IN_REF(Segments) S, IN_REF(MarchParams) P) {
  BatchDensities b;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    b.mid[j] = segmentMid(min(k0 + j, S.N - 1), S);
    vec4 gd = gradientDensityFromLines(sampleVoxelCoordinate(b.mid[j], S), P.dims);
    b.density[j] = gd.w;
    b.gradient[j] = vec3(gd.x, gd.y, gd.z);
  }
  return b;
}
#else
// The exact path: the samples' voxel coordinates, then batchTrilinear (or its fetch by cell,
// straight into b). Inline in C++: GCC kept it out of line once the fetch by cell was inline in
// it, and its 64-byte result went through memory.
VVRT_INLINE BatchDensities batchDensities(int k0, IN_REF(Segments) S, IN_REF(MarchParams) P) {
  BatchDensities b;
  BatchPoints g;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    b.mid[j] = segmentMid(min(k0 + j, S.N - 1), S);
    vec3 v = sampleVoxelCoordinate(b.mid[j], S);
    g.x[j] = v.x;
    g.y[j] = v.y;
    g.z[j] = v.z;
  }
#ifndef VVRT_GLSL
  if (hasCellBatch()) {
    cellTrilinear(g, P.dims, b.density);
    return b;
  }
#endif
  BatchReads r = batchTrilinear(g, P.dims);
  for (int j = 0; j < VVRT_BATCH; ++j) b.density[j] = r.d[j];
  return b;
}
#endif

// The TF alphas of a batch's densities: the table positions, one batched fetch of the two
// entries' alphas, the interpolation.
struct BatchAlphas {
  TableIndices T;
  real w[VVRT_BATCH];      // the lookups' weights
  real alpha[VVRT_BATCH];  // a_k = TF(d_k).a
  real alphaMax;
};

BatchAlphas batchAlphas(IN_REF(BatchDensities) b) {
  BatchAlphas a;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    TableLookup L = tableLookup(b.density[j]);
    a.T.j0[j] = L.j0;
    a.T.j1[j] = L.j1;
    a.w[j] = L.w;
  }
  TableAlphas fetched = tfAlphaBatch(a.T);
  for (int j = 0; j < VVRT_BATCH; ++j) {
    TableLookup L;
    L.j0 = a.T.j0[j];
    L.j1 = a.T.j1[j];
    L.w = a.w[j];
    a.alpha[j] = transferAlpha(fetched.a0[j], fetched.a1[j], L);
  }
#if VVRT_BATCH > 1
  // The largest alpha as a tree of pairwise maxima (the same value in any order; a running max
  // over the batch was a serial chain of scalar maxima).
  real m[VVRT_BATCH];
  for (int j = 0; j < VVRT_BATCH; ++j) m[j] = a.alpha[j];
  for (int width = VVRT_BATCH / 2; width > 0; width = width / 2) {
    for (int j = 0; j < width; ++j) m[j] = max(m[j], m[j + width]);
  }
  a.alphaMax = max(m[0], real(0.0f));
#else
  // (A batch of one has no tree: the GLSL compiler kept its loop, which never runs, and llvmpipe
  // paid ~35 instructions a sample for its bookkeeping.)
  a.alphaMax = max(a.alpha[0], real(0.0f));
#endif
  return a;
}

// The batch of a method that reads no TF alpha per sample: Average and Maximum colour one density
// after the march, First the iso-value at its hit (§6); only Accumulate composites a_k.
BatchAlphas noBatchAlphas() {
  BatchAlphas a;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    a.T.j0[j] = 0;
    a.T.j1[j] = 0;
    a.w[j] = real(0.0f);
    a.alpha[j] = real(0.0f);
  }
  a.alphaMax = real(0.0f);
  return a;
}

TableLookup batchLookup(IN_REF(BatchAlphas) a, int j) {
  TableLookup L;
  L.j0 = a.T.j0[j];
  L.j1 = a.T.j1[j];
  L.w = a.w[j];
  return L;
}

#if VVRT_BATCH > 1
// Accumulate's α_k for a whole batch (CPU batches only): correctedAlpha of each sample's TF alpha,
// 0 where that is 0 — the values accumulateStep computes, sample for sample. Without correction,
// or with every segment of the batch one Δ0 long (the usual step of one voxel, away from the
// chord's partial ends), that is a clamp the compiler runs in SIMD lanes; otherwise each sample's
// exponent and pow(). The compositing after it stays in sample order (marchRay).
struct BatchOpacity {
  real alpha[VVRT_BATCH];
};

BatchOpacity batchOpacity(int k0, IN_REF(BatchAlphas) a, IN_REF(Segments) S, IN_REF(MarchParams) P) {
  BatchOpacity o;
  bool edge = k0 == 0 || k0 + VVRT_BATCH >= S.N;  // may hold a partial segment (isPartial)
  if (!P.opacityCorrection) {
    for (int j = 0; j < VVRT_BATCH; ++j) o.alpha[j] = a.alpha[j] > real(0.0f) ? a.alpha[j] : real(0.0f);
  } else if (!edge && S.fullExponent == real(1.0f)) {
    for (int j = 0; j < VVRT_BATCH; ++j) {
      o.alpha[j] = a.alpha[j] > real(0.0f) ? min(a.alpha[j], real(1.0f)) : real(0.0f);
    }
  } else {
    for (int j = 0; j < VVRT_BATCH; ++j) {
      real exponent = edge ? correctionExponent(min(k0 + j, S.N - 1), S, P) : S.fullExponent;
      o.alpha[j] = a.alpha[j] > real(0.0f) ? correctedAlpha(a.alpha[j], exponent, P) : real(0.0f);
    }
  }
  return o;
}

// sampleGradient at each sample of a batch, the same values: from the table of central
// differences where there is one, else the six trilinear reads of every sample (g ± e_i, §7) as
// six batched fetches, with the blends and differences in SIMD lanes.
struct BatchGradients {
  real x[VVRT_BATCH];
  real y[VVRT_BATCH];
  real z[VVRT_BATCH];
};

// The batch's points moved by one voxel along an axis (g ± e_i; adding 0 on the other axes, as
// gradientPerVoxel's g ± vec3(...) does).
BatchPoints shiftedPoints(IN_REF(BatchPoints) g, vec3 offset) {
  BatchPoints s;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    s.x[j] = g.x[j] + offset.x;
    s.y[j] = g.y[j] + offset.y;
    s.z[j] = g.z[j] + offset.z;
  }
  return s;
}

#ifndef VVRT_GLSL
// (The table is the CPU's alone, like differenceCell above: GLSL compiles the batch without it.)
// The cells of the widened difference grid a batch reads (differenceCell's lo per sample), and
// their entries: x.c000[j] is D_x at sample j's entry lo, and so on (DifferenceCorners).
struct DifferenceIndices {
  int x[VVRT_BATCH];
  int y[VVRT_BATCH];
  int z[VVRT_BATCH];
};

struct DifferenceBatch {
  CornerBatch x;
  CornerBatch y;
  CornerBatch z;
  real scale;
};

// sampleGradient's table path for a batch: one batched fetch of each sample's 8 entries (8 words
// on the CPU), the blends in lanes; the values sampleGradient gives, sample for sample.
VVRT_INLINE BatchGradients batchGradientsFromDifferences(IN_REF(BatchPoints) g, IN_REF(MarchParams) P) {
  DifferenceIndices I;
  real wX[VVRT_BATCH], wY[VVRT_BATCH], wZ[VVRT_BATCH];
  for (int j = 0; j < VVRT_BATCH; ++j) {
    DifferenceCell c = differenceCell(vec3(g.x[j], g.y[j], g.z[j]), P.dims);
    I.x[j] = c.lo.x;
    I.y[j] = c.lo.y;
    I.z[j] = c.lo.z;
    wX[j] = c.w.x;
    wY[j] = c.w.y;
    wZ[j] = c.w.z;
  }
  DifferenceBatch D = voxelDifferencesBatch(I);
  BatchGradients G;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    DifferenceCorners d;
    d.x = batchCorners(D.x, j);
    d.y = batchCorners(D.y, j);
    d.z = batchCorners(D.z, j);
    d.scale = D.scale;
    vec3 v = gradientFromCentralDifferences(d, vec3(wX[j], wY[j], wZ[j]));
    G.x[j] = v.x;
    G.y[j] = v.y;
    G.z[j] = v.z;
  }
  return G;
}
#endif

BatchGradients batchGradients(IN_REF(BatchDensities) b, IN_REF(Segments) S, IN_REF(MarchParams) P) {
  BatchPoints g;  // the voxel coordinates of the sample points, as gradientPerVoxel takes them
  for (int j = 0; j < VVRT_BATCH; ++j) {
    vec3 v = voxelCoordinate(samplePoint(b.mid[j], S), P);
    g.x[j] = v.x;
    g.y[j] = v.y;
    g.z[j] = v.z;
  }
#ifndef VVRT_GLSL
  if (hasDifferenceTable()) return batchGradientsFromDifferences(g, P);
#endif
  vec3 ex = vec3(real(1.0f), real(0.0f), real(0.0f));
  vec3 ey = vec3(real(0.0f), real(1.0f), real(0.0f));
  vec3 ez = vec3(real(0.0f), real(0.0f), real(1.0f));
  BatchReads xp = batchTrilinear(shiftedPoints(g, ex), P.dims);
  BatchReads xm = batchTrilinear(shiftedPoints(g, -ex), P.dims);
  BatchReads yp = batchTrilinear(shiftedPoints(g, ey), P.dims);
  BatchReads ym = batchTrilinear(shiftedPoints(g, -ey), P.dims);
  BatchReads zp = batchTrilinear(shiftedPoints(g, ez), P.dims);
  BatchReads zm = batchTrilinear(shiftedPoints(g, -ez), P.dims);
  BatchGradients G;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    G.x[j] = (xp.d[j] - xm.d[j]) * real(0.5f);
    G.y[j] = (yp.d[j] - ym.d[j]) * real(0.5f);
    G.z[j] = (zp.d[j] - zm.d[j]) * real(0.5f);
  }
  return G;
}

#ifndef VVRT_GLSL
// A batch's compositing on the CPU (marchRay's Accumulate image renders): the new state, and
// where the ray stopped.
struct BatchRun {
  Composite s;
  int taken;     // samples of the batch stepped through (the last one stopped the ray if stopped)
  bool stopped;  // rayStops after sample taken − 1
};

// shadeWithGradient's terms for every sample of a batch, in SIMD lanes (the float kernel runs
// the normalisations' divides and square roots 8 at a time): whether the gradient is too short
// to shade, the diffuse factor ka + kd·|N·L| and the specular's base |N·H|, each computed with
// shadeWithGradient's operations in its order; the specular's power too where the shininess is
// a whole number (integerPowers), else pow() per visible sample in compositeLitBatch.
struct BatchShading {
  int flat[VVRT_BATCH];       // length(gv) < 1e−6: the sample keeps its TF colour
  real diffuse[VVRT_BATCH];   // ka + kd·|N·L|
  real nh[VVRT_BATCH];        // |N·H|
  bool haveSpecular;          // specular[] holds pow(nh, shininess) (integerPowers)
  real specular[VVRT_BATCH];
};

// pow(nh, n) for a whole batch when the shininess is a whole number n (the default 32, and every
// preset's) in the float kernel: binary powers in double, in lanes, rounded once to float. The
// products are exact or within a few units of 2^−53, so the result is x^n correctly rounded
// except within ~2^−50 of a rounding boundary; libm's powf is not correctly rounded everywhere
// (≤ 0.82 ulp), and the two differ by 1 ulp for 4823 of the 152 M floats in [0, 1] tried at
// n = 32 (every 7th; 55 198 at n = 2, where x·x in double is exact), never by more
// (docs/performance.md, fifth pass). Other shininesses, and the double kernel, keep pow().
VVRT_INLINE void integerPowers(BatchShading& sh, IN_REF(MarchParams) P) {
  sh.haveSpecular = false;
  if constexpr (std::is_same_v<real, float>) {
    const int n = int(P.shininess);
    if (!(real(n) == P.shininess && n >= 1 && n <= 1024)) return;
    double power[VVRT_BATCH], result[VVRT_BATCH];
    for (int j = 0; j < VVRT_BATCH; ++j) {
      power[j] = double(sh.nh[j]);
      result[j] = 1.0;
    }
    for (int e = n; e > 0; e >>= 1) {
      if ((e & 1) != 0) {
        for (int j = 0; j < VVRT_BATCH; ++j) result[j] = result[j] * power[j];
      }
      if (e > 1) {
        for (int j = 0; j < VVRT_BATCH; ++j) power[j] = power[j] * power[j];
      }
    }
    for (int j = 0; j < VVRT_BATCH; ++j) sh.specular[j] = float(result[j]);
    sh.haveSpecular = true;
  }
}

// One lane of batchShading with the light direction L at the sample (V = L for the headlight).
VVRT_INLINE void shadingLane(BatchShading& sh, int j, vec3 gv, vec3 voxelExtent, vec3 L, vec3 V,
                             IN_REF(MarchParams) P) {
  sh.flat[j] = length(gv) < real(1e-6f) ? 1 : 0;
  ShadingTerms t = shadingTerms(gv, voxelExtent, L, V, P);
  sh.diffuse[j] = t.diffuse;
  sh.nh[j] = t.nh;
}

// Two loops, one per kind of light, so that each is a straight run of arithmetic the compiler
// vectorises (a test of pointLight inside kept it scalar).
VVRT_INLINE BatchShading batchShading(IN_REF(BatchGradients) grad, IN_REF(BatchDensities) b, IN_REF(Segments) S,
                                      vec3 viewDir, IN_REF(MarchParams) P) {
  BatchShading sh;
  vec3 voxelExtent = (P.boxMax - P.boxMin) / vec3(P.dims);
  vec3 V = -viewDir;
  if (P.pointLight) {
    for (int j = 0; j < VVRT_BATCH; ++j) {
      vec3 L = normalize(P.lightPosition - samplePoint(b.mid[j], S));
      shadingLane(sh, j, vec3(grad.x[j], grad.y[j], grad.z[j]), voxelExtent, L, V, P);
    }
  } else {
    for (int j = 0; j < VVRT_BATCH; ++j) shadingLane(sh, j, vec3(grad.x[j], grad.y[j], grad.z[j]), voxelExtent, V, V, P);
  }
  integerPowers(sh, P);
  return sh;
}

// The float kernel's compositing in one SSE register (compositeLitLanes, compositeUnlitBatch):
// tableEntry's lerp of sample j's two entries, and compositeOver's two steps, the same operations
// in the same order per channel as the vec3/vec4 functions, so the same bits.
VVRT_INLINE float4 tableEntry4(IN_REF(BatchAlphas) a, int j) {
  const float4 e0 = tfEntry4(a.T.j0[j]);
  const float4 e1 = tfEntry4(a.T.j1[j]);
  return e0 + (e1 - e0) * a.w[j];
}

VVRT_INLINE void compositeOver4(float4& C, float& A, float4 c, float alpha) {
  const float f = (1.0f - A) * alpha;
  C = C + c * f;
  A = A + f;
}

// compositeLitBatch in the float kernel: its loop with the colour's channels in one SSE register,
// as in compositeUnlitBatch (the same operations in the same order per channel, so the same
// bits: tableEntry's lerp, shadedColourWith's c·diffuse + ks·power, compositeOver's two steps).
VVRT_INLINE BatchRun compositeLitLanes(Composite s, IN_REF(BatchOpacity) o, IN_REF(BatchAlphas) a,
                                       IN_REF(BatchShading) sh, int count, IN_REF(MarchParams) P) {
  BatchRun r;
  r.taken = count;
  r.stopped = false;
  float4 C = {s.C.x, s.C.y, s.C.z, 0.0f};
  float A = s.A;
  // With the powers computed (integerPowers), each sample's factor and specular term in lanes
  // first: a flat sample's c·1 + 0 is c bit for bit (the TF colours are finite and not −0), so
  // the loop takes every visible sample through the same two operations without a branch. (As
  // a loop over the arrays GCC kept a test and branch per sample.)
  using floatB = float __attribute__((vector_size(sizeof(float) * VVRT_BATCH)));
  using intB = int __attribute__((vector_size(sizeof(int) * VVRT_BATCH)));
  floatB diffuse = {}, specular = {};
  if (sh.haveSpecular) {
    floatB d, power;
    intB flat;
    std::memcpy(&d, sh.diffuse, sizeof d);
    std::memcpy(&power, sh.specular, sizeof power);
    std::memcpy(&flat, sh.flat, sizeof flat);
    const intB isFlat = flat != 0;
    diffuse = isFlat ? floatB{} + 1.0f : d;
    specular = isFlat ? floatB{} : P.ks * power;
  }
  for (int j = 0; j < count; ++j) {
    const float alpha = o.alpha[j];
    if (!(alpha <= 0.0f)) {
      float4 c = tableEntry4(a, j);
      if (sh.haveSpecular) {
        c = c * diffuse[j] + specular[j];
      } else if (sh.flat[j] == 0) {
        c = c * sh.diffuse[j] + P.ks * pow(sh.nh[j], P.shininess);
      }
      compositeOver4(C, A, c, alpha);
    }
    if (P.earlyTermination && A >= P.cutoff) {
      r.taken = j + 1;
      r.stopped = true;
      break;
    }
  }
  s.C = vec3(C[0], C[1], C[2]);
  s.A = A;
  s.alpha = o.alpha[r.taken - 1];
  r.s = s;
  return r;
}

// The lit Accumulate compositing of a batch with at least one TF alpha above 0: the batch's
// gradients (batchGradients) and shading terms (batchShading) in lanes, then in sample order
// each visible sample's colour shadeWithGradient gives, compositeOver and rayStops; invisible
// samples are neither shaded nor composited, as in accumulateAlpha.
VVRT_INLINE BatchRun compositeLitBatch(Composite s, IN_REF(BatchOpacity) o, IN_REF(BatchAlphas) a,
                                       IN_REF(BatchDensities) b, IN_REF(Segments) S, vec3 viewDir, int count,
                                       IN_REF(MarchParams) P) {
  BatchShading sh = batchShading(batchGradients(b, S, P), b, S, viewDir, P);
  if constexpr (std::is_same_v<real, float>) return compositeLitLanes(s, o, a, sh, count, P);
  BatchRun r;
  r.taken = count;
  r.stopped = false;
  for (int j = 0; j < count; ++j) {
    real alpha = o.alpha[j];
    if (!(alpha <= real(0.0f))) {
      vec4 tf = tableEntry(batchLookup(a, j));
      vec3 c = vec3(tf.x, tf.y, tf.z);
      if (sh.flat[j] == 0) {
        real specular = sh.haveSpecular ? sh.specular[j] : pow(sh.nh[j], P.shininess);
        c = shadedColourWith(c, sh.diffuse[j], specular, P);
      }
      s = compositeOver(s, c, alpha);
    }
    if (rayStops(s, P)) {
      r.taken = j + 1;
      r.stopped = true;
      break;
    }
  }
  s.alpha = o.alpha[r.taken - 1];
  r.s = s;
  return r;
}

// The unlit Accumulate compositing of a batch (marchRay's image renders on the CPU): for each
// sample in order, its TF colour c_k = tableEntry (the two entries' lerp), then compositeOver
// with α_k, then rayStops — the values of the scalar loop bit for bit (the same operations in
// the same order per channel), with the colour's four channels in one SIMD register in the float
// kernel instead of one at a time (glm's vec4), which halved the loop's instructions. An α_k of 0
// adds (1 − A)·0 = +0 to A and c·(+0) = +0 to C (the table's colours are finite), which leaves
// both bit for bit as they are, so every sample takes the step without a branch.
VVRT_INLINE BatchRun compositeUnlitBatch(Composite s, IN_REF(BatchOpacity) o, IN_REF(BatchAlphas) a, int count,
                                         IN_REF(MarchParams) P) {
  BatchRun r;
  r.taken = count;
  r.stopped = false;
  if constexpr (std::is_same_v<real, float>) {
    float4 C = {s.C.x, s.C.y, s.C.z, 0.0f};
    float A = s.A;
    for (int j = 0; j < count; ++j) {
      compositeOver4(C, A, tableEntry4(a, j), o.alpha[j]);
      if (P.earlyTermination && A >= P.cutoff) {
        r.taken = j + 1;
        r.stopped = true;
        break;
      }
    }
    s.C = vec3(C[0], C[1], C[2]);
    s.A = A;
  } else {
    for (int j = 0; j < count; ++j) {
      vec4 tf = tableEntry(batchLookup(a, j));
      s = compositeOver(s, vec3(tf.x, tf.y, tf.z), o.alpha[j]);
      if (rayStops(s, P)) {
        r.taken = j + 1;
        r.stopped = true;
        break;
      }
    }
  }
  s.alpha = o.alpha[r.taken - 1];
  r.s = s;
  return r;
}
#endif
#endif

// Sample k (midpoint mid, density d, TF alpha a_k from the entries L) through its method's
// compositing step.
Composite compositeSample(Composite s, int k, real mid, real d, real tfAlpha, TableLookup L,
                          IN_REF(Segments) S, vec3 viewDir, IN_REF(MarchParams) P) {
  if (P.method == VVRT_ACCUMULATE) {
    return accumulateStep(s, tfAlpha, L, correctionExponent(k, S, P), samplePoint(mid, S), viewDir, P);
  }
  if (P.method == VVRT_AVERAGE || P.method == VVRT_MAXIMUM) return densityStep(s, k, d, P);
  s = firstHitStep(s, k, d, mid, P.isoValue);
  if (s.hit) s = surfaceColour(s, S, viewDir, P);
  return s;
}

#ifdef VVRT_GLSL
// compositeSample with Accumulate's exponent ℓ_k/Δ0 as given (marchRay's loopExponent; GPU only,
// so the C++ kernels stay as they were).
Composite compositeSampleWith(Composite s, int k, real mid, real d, real tfAlpha, TableLookup L, real exponent,
                              IN_REF(Segments) S, vec3 viewDir, IN_REF(MarchParams) P) {
  if (P.method == VVRT_ACCUMULATE) return accumulateStep(s, tfAlpha, L, exponent, samplePoint(mid, S), viewDir, P);
  if (P.method == VVRT_AVERAGE || P.method == VVRT_MAXIMUM) return densityStep(s, k, d, P);
  s = firstHitStep(s, k, d, mid, P.isoValue);
  if (s.hit) s = surfaceColour(s, S, viewDir, P);
  return s;
}
#endif

#ifdef VVRT_GLSL
// The GL paths' lit shading (GPU only): shadeWithGradient's Blinn–Phong with what does not change
// along a ray taken once per ray (marchRay's `lit`; LLVM did not hoist it). With the headlight
// (VVRT_HEADLIGHT: VolumePass defines it where the light is not a point light) L = V and H are the
// ray's, computed as shadeWithGradient computes them; llvmpipe runs both sides of
// `if (P.pointLight)`, so without the define every sample paid for the point light's
// normalisations as well.
struct LitRay {
  vec3 V;
  vec3 H;
  vec3 voxelExtent;
};

LitRay litRay(vec3 viewDir, IN_REF(MarchParams) P) {
  LitRay R;
  R.voxelExtent = (P.boxMax - P.boxMin) / vec3(P.dims);
  R.V = -viewDir;
  R.H = normalize(R.V + R.V);
  return R;
}

// shadeWithGradient under the headlight with the ray's terms: the same operations, so the same
// values.
vec3 shadeHeadlight(vec3 c, vec3 gv, IN_REF(LitRay) R, IN_REF(MarchParams) P) {
  if (length(gv) < real(1e-6f)) return c;
  return shadedColour(c, shadingTermsWith(gv, R.voxelExtent, R.V, R.H, P), P);
}
#endif

#if (defined(VVRT_FILTERED_GRADIENT) || defined(VVRT_LINE_GRADIENT)) && VVRT_BATCH == 1
// The lit hardware path's Accumulate step (GPU, one sample per batch): accumulateStep with the
// gradient the density's read brought (§7's central differences, hardware-filtered), so a lit
// sample costs one filtered read, as an unlit one does, plus the shading. The lit exact path's
// x-lines (VVRT_LINE_GRADIENT) bring the exact gradient with the density the same way.
// Both shade with the ray's terms (lit: litRay).
Composite filteredLitStep(Composite s, IN_REF(BatchDensities) b, IN_REF(BatchAlphas) a, real exponent,
                          IN_REF(Segments) S, IN_REF(LitRay) lit, IN_REF(MarchParams) P) {
  s.alpha = real(0.0f);
  if (a.alpha[0] > real(0.0f)) s.alpha = correctedAlpha(a.alpha[0], exponent, P);
  if (!(s.alpha <= real(0.0f))) {
    vec4 tf = tableEntry(batchLookup(a, 0));
#ifdef VVRT_HEADLIGHT
    vec3 c = shadeHeadlight(vec3(tf.x, tf.y, tf.z), b.gradient[0], lit, P);
#else
    vec3 c = shadeWithGradient(vec3(tf.x, tf.y, tf.z), b.gradient[0], samplePoint(b.mid[0], S), -lit.V, P);
#endif
    s = compositeOver(s, c, s.alpha);
  }
  return s;
}
#endif

// The teaching record of sample k after its step: what the sample showed (Accumulate: TF(d_k),
// c_k and α_k as the step composited them; the other methods: TF(d_k) as it is) and the state.
SampleRecord sampleRecord(int k, real mid, real d, TableLookup L, real t0, IN_REF(Segments) S,
                          vec3 viewDir, IN_REF(Composite) s, IN_REF(MarchParams) P) {
  SampleRecord r;
  r.t = t0 + mid;
  r.position = samplePoint(mid, S);
  r.voxelCoord = sampleVoxelCoordinate(mid, S);
  r.segmentLength = segmentLength(k, S);
  r.density = d;
  if (P.method == VVRT_ACCUMULATE) {
    r.tfColor = tableEntry(L);
    r.shadedColor = sampleColour(r.tfColor, s.alpha, r.position, viewDir, P);
    r.alpha = s.alpha;
  } else {
    r.tfColor = transferFunction(d);
    r.shadedColor = vec3(r.tfColor.x, r.tfColor.y, r.tfColor.z);
    r.alpha = r.tfColor.w;
  }
  r.C = s.C;
  r.A = s.A;
  return r;
}

RayResult rayResult(IN_REF(RaySpan) span, IN_REF(Composite) s) {
  RayResult R;
  R.C = s.C;
  R.A = s.A;
  R.hitBox = span.hitBox;
  R.clipped = span.clipped;
  R.t0 = span.t0;
  R.t1 = span.t1;
  R.segments = 0;
  R.samplesTaken = 0;
  R.terminatedAt = -1;
  R.capped = false;
  R.surfaceHit = s.hit;
  R.tHit = s.hit ? span.t0 + s.tHit : real(0.0f);
  return R;
}

#if VVRT_BATCH > 1
#ifndef VVRT_GLSL
// The Accumulate march of an image render on the CPU (no records), lit or unlit, as a state and
// a step (one macro-cell lookup or one batch: the loop body the march had, the same values in the
// same order), so that the tracer can march several rays side by side in one thread (marchRays).
// Each ray's march is a chain of dependent latencies (a lookup's position → cell → radius → exit
// → next sample is ~100 cycles; the compositing's A ← A + (1 − A)·α ~10 a sample; a lit batch's
// gradient words → shading → colours another) that the core overlaps with the other rays'
// independent work. marchRay takes the same steps for one ray.
struct ImageMarch {
  RaySpan span;
  Segments S;
  SkipGrid G;
  SkipLanes W;
  Composite s;
  vec3 viewDir;  // the ray's, for the lit shading's headlight
  bool trySkip;
  bool lastWasEmpty;
  bool live;
  int checkAt;
  int taken;
  int terminatedAt;
  int k0;
};

VVRT_INLINE void beginImage(ImageMarch& m, IN_REF(Ray) ray, IN_REF(MarchParams) P) {
  m.span = clipSpan(enterBox(ray, P), ray, P);
  m.s = startComposite();
  m.viewDir = ray.viewDir;
  m.live = m.span.t1 > m.span.t0;
  m.taken = 0;
  m.terminatedAt = -1;
  m.k0 = 0;
  m.checkAt = 0;
  m.lastWasEmpty = true;
  m.trySkip = P.skipEmpty;
  if (!m.live) return;
  m.S = placeSegments(ray, m.span, P);
  m.G = skipGrid(m.S, P);
  if (m.trySkip) m.W = skipLanes(m.S, m.G, P);
  m.live = m.k0 < m.S.N;
}

// Skipping looks the macro cell up once per cell the ray crosses (checkAt: the first sample that
// may be in another cell), and only after a sample that contributed nothing (so dense regions
// pay nothing for it). A batch whose TF alphas are all 0 (so every α_k = 0) leaves C and A
// exactly as they are. Otherwise the batch's α_k in lanes, then the colours (lit: shaded) and
// the compositing in sample order, the steps and values of compositeSample. Lit is a template
// argument, not a test per step: the two steps are separate loops' bodies, so that the lit one's
// registers do not push the unlit one's out (8 % more instructions a sample when they shared).
template <bool Lit>
VVRT_INLINE void stepImage(ImageMarch& m, IN_REF(MarchParams) P) {
  const int k0 = m.k0;
  if (m.trySkip && m.lastWasEmpty && k0 >= m.checkAt) {
    CellStep cs = macroCellStepLanes(k0, m.S, m.G, m.W, P);
    if (cs.empty) {
      recordSkip(k0, cs.next, cs.cellLow, cs.cellHigh);
      m.k0 = cs.next;
      m.live = m.k0 < m.S.N;
      return;
    }
    m.checkAt = cs.next;
  }
  int count = min(VVRT_BATCH, m.S.N - k0);
  BatchDensities b = batchDensities(k0, m.S, P);
  BatchAlphas a = batchAlphas(b);
  if (!(a.alphaMax > real(0.0f))) {
    m.lastWasEmpty = true;
    // A cannot have grown: only the batch's first sample can meet a cutoff of 0.
    if (rayStops(m.s, P)) {
      m.taken = m.taken + 1;
      m.terminatedAt = k0;
      m.live = false;
      return;
    }
    m.taken = m.taken + count;
  } else {
    BatchOpacity o = batchOpacity(k0, a, m.S, P);
    BatchRun run =
        Lit ? compositeLitBatch(m.s, o, a, b, m.S, m.viewDir, count, P) : compositeUnlitBatch(m.s, o, a, count, P);
    m.s = run.s;
    m.taken = m.taken + run.taken;
    m.lastWasEmpty = m.s.alpha <= real(0.0f);
    if (run.stopped) {
      m.terminatedAt = k0 + run.taken - 1;
      m.live = false;
      return;
    }
  }
  m.k0 = k0 + VVRT_BATCH;
  m.live = m.k0 < m.S.N;
}

RayResult endImage(IN_REF(ImageMarch) m, IN_REF(MarchParams) P) {
  if (!(m.span.t1 > m.span.t0)) return rayResult(m.span, m.s);
  RayResult R = rayResult(m.span, finishComposite(m.s, m.S.N, P));
  R.segments = m.S.N;
  R.samplesTaken = m.taken;
  R.terminatedAt = m.terminatedAt;
  R.capped = m.S.capped;
  return R;
}

// Whether a march is an image render's Accumulate march (the state and step above): no
// per-sample records (they show every sample, so no skipping either).
bool imageMarch(IN_REF(MarchParams) P) { return P.method == VVRT_ACCUMULATE && !RECORD_SAMPLES; }

// One ray's image march, step after step (marchRay's, for the rays the tracer casts one by one).
template <bool Lit>
RayResult marchImage(IN_REF(Ray) ray, IN_REF(MarchParams) P) {
  ImageMarch m;
  beginImage(m, ray, P);
  while (m.live) stepImage<Lit>(m, P);
  return endImage(m, P);
}

// n rays' image marches, L of them at a time in turn: a ray that ends gives its place to the
// next, so the L chains stay side by side to the last rays.
template <int L, bool Lit>
void marchImages(const Ray* rays, int n, IN_REF(MarchParams) P, RayResult* out) {
  ImageMarch m[L] = {};
  int ray[L];
  int next = 0;
  for (int l = 0; l < L; ++l) {
    ray[l] = -1;
    if (next < n) {
      beginImage(m[l], rays[next], P);
      ray[l] = next++;
    }
  }
  for (bool any = next > 0; any;) {
    any = false;
    for (int l = 0; l < L; ++l) {
      if (ray[l] < 0) continue;
      any = true;
      if (m[l].live) {
        stepImage<Lit>(m[l], P);
        continue;
      }
      out[ray[l]] = endImage(m[l], P);
      ray[l] = -1;
      if (next < n) {
        beginImage(m[l], rays[next], P);
        ray[l] = next++;
      }
    }
  }
}

// n rays' marches, each exactly marchRay's (out[i] = marchRay(rays[i], P)); image marches L at a
// time (marchImages).
template <int L>
void marchRays(const Ray* rays, int n, IN_REF(MarchParams) P, RayResult* out) {
  if (!imageMarch(P)) {
    for (int i = 0; i < n; ++i) out[i] = marchRay(rays[i], P);
  } else if (P.lighting) {
    marchImages<L, true>(rays, n, P, out);
  } else {
    marchImages<L, false>(rays, n, P, out);
  }
}
#endif
#endif

// =============================================================================================
// The march: one ray through the box, the steps above in order (§3 → §4 → §5/§6 per sample →
// the result). Samples go in batches (sampleBatch); the compositing of a batch runs in sample
// order exactly as one sample at a time would (termination stops at the same sample; the rest
// of the batch is dropped).
// =============================================================================================
RayResult marchRay(Ray ray, MarchParams P) {
#if VVRT_BATCH > 1 && !defined(VVRT_GLSL)
  // An image render's Accumulate march on the CPU, lit or unlit: the state and step that
  // marchRays takes several rays through side by side (the loop below, for the GPU, has the
  // same steps).
  if (imageMarch(P)) return P.lighting ? marchImage<true>(ray, P) : marchImage<false>(ray, P);
#endif
  RaySpan span = clipSpan(enterBox(ray, P), ray, P);
  Composite s = startComposite();
  if (!(span.t1 > span.t0)) return rayResult(span, s);
  Segments S = placeSegments(ray, span, P);

  // Skipping looks the macro cell up once per cell the ray crosses (checkAt: the first sample
  // that may be in another cell), and only after a sample that contributed nothing (so dense
  // regions pay nothing for it); never when records are wanted (they show every sample).
  bool trySkip = P.skipEmpty && P.method == VVRT_ACCUMULATE && !RECORD_SAMPLES;
  SkipGrid G = skipGrid(S, P);
  bool lastWasEmpty = true;
  int checkAt = 0;
  int taken = 0;
  int terminatedAt = -1;
  int k0 = 0;
  // VVRT_LOOP_TAIL: the segments taken after the loop (the last one, with VVRT_UNIT_SEGMENTS).
#ifdef VVRT_UNIT_SEGMENTS
#if VVRT_BATCH != 1
#error "VVRT_UNIT_SEGMENTS is for the GPU's batches of one"
#endif
#define VVRT_LOOP_TAIL 1
#else
#define VVRT_LOOP_TAIL 0
#endif
#ifdef VVRT_GLSL
  LitRay lit = litRay(ray.viewDir, P);  // the lit steps' per-ray terms (LLVM did not hoist them)
  // The GPU's rays start at the first macro cell that may hold a visible sample: a loop of the
  // skip's steps alone, before the march's, whose every iteration pays for a sample whether it
  // skips or not (llvmpipe runs both sides of a branch). The same cells, so the same samples.
  while (trySkip && k0 < S.N - VVRT_LOOP_TAIL) {
    CellStep first = macroCellStep(k0, S, G, P);
    if (!first.empty) {
      checkAt = first.next;
      break;
    }
    recordSkip(k0, first.next, first.cellLow, first.cellHigh);
    k0 = first.next;
  }
#endif
  while (k0 < S.N - VVRT_LOOP_TAIL) {
    if (trySkip && lastWasEmpty && k0 >= checkAt) {
      CellStep cs = macroCellStep(k0, S, G, P);
      if (cs.empty) {
        recordSkip(k0, cs.next, cs.cellLow, cs.cellHigh);
        k0 = cs.next;
        continue;
      }
      checkAt = cs.next;
    }
    // One sample per batch (the GPU): a constant count, so the compositing loop below folds away
    // and the march is a single loop (llvmpipe runs every iteration of a nested loop in lockstep
    // across its lanes, with the bookkeeping of both loops).
    int count = VVRT_BATCH == 1 ? 1 : min(VVRT_BATCH, S.N - k0);
    BatchDensities b = batchDensities(k0, S, P);
    BatchAlphas a = P.method == VVRT_ACCUMULATE ? batchAlphas(b) : noBatchAlphas();

    // A batch whose TF alphas are all 0 (so every α_k = 0) leaves C and A exactly as they are.
    // Not for a batch of one: the step handles that sample the same way, and on llvmpipe (which
    // executes both sides of a branch) the shortcut would only be paid for twice.
    if (VVRT_BATCH > 1 && P.method == VVRT_ACCUMULATE && !RECORD_SAMPLES && !(a.alphaMax > real(0.0f))) {
      lastWasEmpty = true;
      // A cannot have grown: only the batch's first sample can meet a cutoff of 0.
      if (rayStops(s, P)) {
        taken = taken + 1;
        terminatedAt = k0;
        break;
      }
      taken = taken + count;
      k0 = k0 + VVRT_BATCH;
      continue;
    }

#if VVRT_BATCH > 1 && defined(VVRT_GLSL)
    // Accumulate image renders in GLSL's batches (the CPU's take marchImage above): the batch's
    // α_k in lanes, then the colours and the compositing in sample order (the same steps and
    // values as compositeSample).
    if (P.method == VVRT_ACCUMULATE && !RECORD_SAMPLES) {
      BatchOpacity o = batchOpacity(k0, a, S, P);
      // Two loops rather than a test per sample: the lit one's registers and calls kept the unlit
      // one from staying in registers (8 % more instructions per sample when they shared a loop).
      if (P.lighting) {
        // accumulateAlpha with the batch's gradients (computed once the batch has a visible
        // sample; the invisible ones are neither shaded nor composited, as there).
        BatchGradients grad;
        bool haveGradients = false;
        for (int j = 0; j < count; ++j) {
          s.alpha = o.alpha[j];
          if (!(s.alpha <= real(0.0f))) {
            if (!haveGradients) {
              grad = batchGradients(b, S, P);
              haveGradients = true;
            }
            vec4 tf = tableEntry(batchLookup(a, j));
            vec3 c = shadeWithGradient(vec3(tf.x, tf.y, tf.z), vec3(grad.x[j], grad.y[j], grad.z[j]),
                                       samplePoint(b.mid[j], S), ray.viewDir, P);
            s = compositeOver(s, c, s.alpha);
          }
          taken = taken + 1;
          lastWasEmpty = s.alpha <= real(0.0f);
          if (rayStops(s, P)) {
            terminatedAt = k0 + j;
            break;
          }
        }
      } else {
        for (int j = 0; j < count; ++j) {
          s.alpha = o.alpha[j];
          vec4 tf = tableEntry(batchLookup(a, j));
          s = compositeOver(s, vec3(tf.x, tf.y, tf.z), s.alpha);
          taken = taken + 1;
          lastWasEmpty = s.alpha <= real(0.0f);
          if (rayStops(s, P)) {
            terminatedAt = k0 + j;
            break;
          }
        }
      }
      if (terminatedAt >= 0) break;
      k0 = k0 + VVRT_BATCH;
      continue;
    }
#endif
#if (defined(VVRT_FILTERED_GRADIENT) || defined(VVRT_LINE_GRADIENT)) && VVRT_BATCH == 1
    // The lit hardware path (GPU, one sample per batch), and the lit exact path from its x-lines
    // (VVRT_LINE_GRADIENT): the gradient comes with the density's read.
    if (P.method == VVRT_ACCUMULATE && P.lighting && !RECORD_SAMPLES) {
      s = filteredLitStep(s, b, a, loopExponent(k0, S, P), S, lit, P);
      taken = taken + 1;
      lastWasEmpty = s.alpha <= real(0.0f);
      if (rayStops(s, P)) {
        terminatedAt = k0;
        break;
      }
      k0 = k0 + 1;
      continue;
    }
#endif
    for (int j = 0; j < count; ++j) {
      int k = k0 + j;
#ifdef VVRT_GLSL
      s = compositeSampleWith(s, k, b.mid[j], b.density[j], a.alpha[j], batchLookup(a, j), loopExponent(k, S, P), S,
                              ray.viewDir, P);
#else
      s = compositeSample(s, k, b.mid[j], b.density[j], a.alpha[j], batchLookup(a, j), S, ray.viewDir, P);
#endif
      taken = taken + 1;
      lastWasEmpty = s.alpha <= real(0.0f);
      if (RECORD_SAMPLES) {
        recordSample(k, sampleRecord(k, b.mid[j], b.density[j], batchLookup(a, j), span.t0, S, ray.viewDir, s, P));
      }
      if (rayStops(s, P)) {
        terminatedAt = k;
        break;
      }
    }
    if (terminatedAt >= 0) break;
    k0 = k0 + VVRT_BATCH;
  }
#ifdef VVRT_UNIT_SEGMENTS
  // The last segment (partial, ℓ/Δ0 ≤ 1: the pow), once per ray; the loop's steps for it. Not
  // looked up in the macro cells: a sample in an empty cell composites nothing either way.
  if (terminatedAt < 0 && k0 < S.N) {
    BatchDensities b = batchDensities(k0, S, P);
    BatchAlphas a = P.method == VVRT_ACCUMULATE ? batchAlphas(b) : noBatchAlphas();
    real exponent = correctionExponent(k0, S, P);
#if defined(VVRT_FILTERED_GRADIENT) || defined(VVRT_LINE_GRADIENT)
    if (P.method == VVRT_ACCUMULATE && P.lighting) {
      s = filteredLitStep(s, b, a, exponent, S, lit, P);
    } else {
      s = compositeSampleWith(s, k0, b.mid[0], b.density[0], a.alpha[0], batchLookup(a, 0), exponent, S,
                              ray.viewDir, P);
    }
#else
    s = compositeSampleWith(s, k0, b.mid[0], b.density[0], a.alpha[0], batchLookup(a, 0), exponent, S,
                            ray.viewDir, P);
#endif
    taken = taken + 1;
    if (rayStops(s, P)) terminatedAt = k0;
  }
#endif

  RayResult R = rayResult(span, finishComposite(s, S.N, P));
  R.segments = S.N;
  R.samplesTaken = taken;
  R.terminatedAt = terminatedAt;
  R.capped = S.capped;
  return R;
}
