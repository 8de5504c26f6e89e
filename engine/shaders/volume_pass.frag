// volume_pass.frag — the live raycaster: the hooks raycast_core.glsl needs, read from textures,
// and a main() that sets up each pixel's ray from the view and composites over the geometry.
// Concatenated after "#version 450 core", a VOLUME_* define, VVRT_METHOD and VVRT_LIGHTING,
// raycast_prelude.glsl and raycast_core.glsl. All of the math is the core's; nothing here
// composites or looks up the TF except through it.
//
// The compositing method and lighting are compile-time constants (one program per combination,
// VolumePass builds them): llvmpipe, and GPUs short of uniform branching, run both sides of every
// branch for all lanes, so a run-time method pays for every method's work, and lighting off still
// pays for the gradient fetches of shade() (48; 12 from the corner texture) at every sample (~10x).

// The volume in its stored type: R8 / R16 (normalised by GL: v/255, v/65535), R16I (int16) or
// R32F (float32), mapped to density by densityScale/densityOffset and clamped (RENDERING.md §1).
#if defined(VOLUME_INT16)
uniform isampler3D volumeTexture;
#else
uniform sampler3D volumeTexture;
#endif
#ifdef VVRT_CORNER_QUADS
// The same voxels, 2×2 per texel (VolumePass's cornerQuads): texel (x, y, z) = the voxels (x, y),
// (x+1, y), (x, y+1), (x+1, y+1) of slice z, clamped to the grid (stored in bricks: cornerTexel). A cell's 8 corners are 2
// fetches; llvmpipe gathers lane by lane, so 8 single-voxel fetches cost ~4x as much.
#if defined(VOLUME_INT16)
uniform isampler3D cornerTexture;
#else
uniform sampler3D cornerTexture;
#endif
#endif
uniform float densityScale;
uniform float densityOffset;
uniform sampler1D tfTexture;          // 1024 RGBA32F entries (§5), read by texelFetch
uniform sampler3D emptyCellTexture;  // one empty radius per macro cell, r/255 in red (RGBA8)

// Depth compositing (§4): the geometry pass's colour and depth for this view, same size as the
// viewport. geometryDepth = 1 where there is no geometry.
uniform sampler2D geometryColor;
uniform sampler2D geometryDepth;
uniform bool geometryColourWithoutDepth;  // a haze drawn without depth stands behind (GeometryInput)
uniform bool hasGeometry;       // geometry colour stands behind the volume
uniform bool useGeometryDepth;  // and cuts the rays at its depth (off: the original's Fig. 12 bug)
uniform vec3 background;

uniform vec3 eyeWorld;
// The view's camera basis (world) and its projection as tangents, so each pixel's direction is
// RENDERING.md §3's D = normalize(x·R + y·U + F) (the core's pinholeDirection for symmetric
// views) rather than an unprojection through inverse(P·V), whose near/far terms cost ~1e-5 rad.
uniform vec3 cameraRight;
uniform vec3 cameraUp;
uniform vec3 cameraForward;
uniform vec2 tanScale;    // x, y tangent per NDC unit (1/P[0][0], 1/P[1][1])
uniform vec2 tanOffset;   // asymmetric frusta: P[2][0]/P[0][0], P[2][1]/P[1][1]
uniform vec2 depthTerms;  // P[2][2], P[3][2]: NDC depth → eye distance along the view axis
uniform mat4 inverseModel;       // world → box space
uniform ivec4 viewport;          // x, y, width, height in the target

// MarchParams, field by field (§4–§7), as VolumePass builds them (marchParams, the tracer's).
uniform vec3 boxMin;
uniform vec3 boxMax;
uniform ivec3 dims;
uniform float dt;
uniform float dt0;
uniform bool earlyTermination;
uniform float cutoff;
uniform float isoValue;
uniform bool opacityCorrection;
uniform int maxSegments;
uniform float ka;
uniform float kd;
uniform float ks;
uniform float shininess;
uniform bool pointLight;
uniform vec3 lightPosition;
uniform bool skipEmpty;
uniform int cellSize;
uniform ivec3 cellDims;
uniform bool jitter;
uniform float nearCut;  // §3: 0 for headless renders unless given; a live view's near plane
uniform int clipPlaneCount;
uniform vec4 clipPlanes[VVRT_MAX_CLIP_PLANES];
uniform bool clipBox;
uniform vec3 clipBoxRow0;
uniform vec3 clipBoxRow1;
uniform vec3 clipBoxRow2;
uniform vec3 clipBoxOffset;
uniform vec3 clipBoxHalf;

out vec4 fragColor;

real fetchDensity(ivec3 i) {
#if defined(VOLUME_INT16)
  return clamp(float(texelFetch(volumeTexture, i, 0).x) * densityScale + densityOffset, 0.0f, 1.0f);
#else
  return clamp(texelFetch(volumeTexture, i, 0).x * densityScale + densityOffset, 0.0f, 1.0f);
#endif
}

#if defined(VVRT_FILTERED_VOLUME) && defined(VVRT_SLICE_SLABS)
// uint8 volumes: layer L holds slices 3L .. 3L + 3 in red .. alpha (VolumePass's sliceSlabs), read
// with GL_LINEAR + GL_CLAMP_TO_EDGE at (u, v) = ((g.x, g.y) + 0.5)/n: the two slices around the
// sample, lo and lo + 1 (channels lo − 3L and the next), filtered bilinearly in one fetch of 4
// texels, then blended along z with the sample's float weight, clamped as §2 clamps: below the
// first slice's centre (g.z < 0) lo = hi = 0, beyond the last (lo = n − 1) both are that slice.
// The hardware's weights in x and y, exact ones in z.
uniform sampler2DArray sliceSlabs;
uniform vec2 slabTexelSize;  // 1/n.x, 1/n.y
real filteredDensity(vec3 g) {
  real z = max(g.z, 0.0f);
  int lo = min(int(z), dims.z - 1);
  int layer = lo / 3;
  int c = lo - 3 * layer;
  vec4 t = texture(sliceSlabs, vec3((vec2(g.x, g.y) + vec2(0.5f)) * slabTexelSize, real(layer)));
  real d0 = c == 0 ? t.x : (c == 1 ? t.y : t.z);
  real d1 = c == 0 ? t.y : (c == 1 ? t.z : t.w);
  return clamp(lerp(d0, d1, z - real(lo)) * densityScale + densityOffset, 0.0f, 1.0f);
}
#elif defined(VVRT_FILTERED_VOLUME)
// GL_LINEAR + GL_CLAMP_TO_EDGE at texture coordinate u = (g + 0.5)/n: the same reconstruction
// as §2, with the hardware's (often 8-bit) interpolation weights.
real filteredDensity(vec3 g) {
  vec3 u = (g + vec3(0.5f)) / vec3(textureSize(volumeTexture, 0));
  return clamp(texture(volumeTexture, u).x * densityScale + densityOffset, 0.0f, 1.0f);
}
#endif

#ifdef VVRT_FILTERED_GRADIENT
// The lit hardware path's one read (uint8 volumes): VolumePass's gradient texture (RGBA16_SNORM,
// GL_LINEAR) on the grid widened by one texel per side (entry i + 1 for i ∈ [−1, n]); texel =
// 128·D/32767 per axis for the central differences D_i = v(c(i + 1)) − v(c(i − 1)) of the stored
// voxels (0 along an axis outside the grid, as the six clamped reads give there), and 128·v/32767.
// The filter's blend of the D is §7's gradient (the difference of two trilinear reads one voxel
// apart is the blend of the D with the sample's own weights), up to the filter's weights: one read
// instead of six, and the density with it. A flat field (D = 0) reads as exactly 0.
uniform sampler3D gradientTexture;
// 1/(n + 2), compiled in (VolumePass): a product where a division by textureSize() was.
const vec3 gradientTexelSize = VVRT_GRADIENT_TEXEL_SIZE;
vec4 filteredGradientDensity(vec3 g) {
  vec3 u = (g + vec3(1.5f)) * gradientTexelSize;
  vec4 t = texture(gradientTexture, u);
  // D/(2·255) per voxel in density, and v/255.
  const float gradientScale = 32767.0f / (128.0f * 510.0f);
  const float densityUnit = 32767.0f / (128.0f * 255.0f);
  return vec4(t.x * gradientScale, t.y * gradientScale, t.z * gradientScale,
              clamp(t.w * densityUnit * densityScale + densityOffset, 0.0f, 1.0f));
}
#endif

#ifdef VVRT_CORNER_QUADS
// Densities of a corner texel, component by component as fetchDensity maps one voxel.
// Where voxel i's texel lies: in bricks of 4×4×2 texels (VolumePass's brickedCorners, volumes up
// to 256 voxels wide), so that neighbouring reads share cache lines; else at i.
ivec3 cornerTexel(ivec3 i) {
#ifdef VVRT_CORNER_BRICKS
  return ivec3((i.x & 3) | ((i.y & 3) << 2) | ((i.z & 1) << 4) | ((i.x >> 2) << 5), i.y >> 2, i.z >> 1);
#else
  return i;
#endif
}

vec4 cornerQuad(ivec3 i) {
#ifdef VOLUME_UNORM
  // uint8 and uint16: GL normalises the voxel, densityScale is 1 and densityOffset 0, so the
  // mapping is the identity (clamp(v·1 + 0, 0, 1) = v for v in [0, 1]): 6.6 % of an unlit frame.
  return texelFetch(cornerTexture, cornerTexel(i), 0);
#else
  return clamp(vec4(texelFetch(cornerTexture, cornerTexel(i), 0)) * densityScale + densityOffset, vec4(0.0f), vec4(1.0f));
#endif
}

// The texel at (lo.x, lo.y) holds lo and lo + 1 per axis; where the core's hi equals lo (at the
// grid's edges, §1's clamp) the corner is lo's voxel, so the selects give exactly the 8 values
// the fetches below would.
Corners voxelCorners(ivec3 lo, ivec3 hi) {
  vec4 a = cornerQuad(lo);
  vec4 b = cornerQuad(ivec3(lo.x, lo.y, hi.z));
  bool sx = hi.x != lo.x;
  bool sy = hi.y != lo.y;
  Corners c;
  c.c000 = a.x;
  c.c100 = sx ? a.y : a.x;
  c.c010 = sy ? a.z : a.x;
  c.c110 = sy ? (sx ? a.w : a.z) : c.c100;
  c.c001 = b.x;
  c.c101 = sx ? b.y : b.x;
  c.c011 = sy ? b.z : b.x;
  c.c111 = sy ? (sx ? b.w : b.z) : c.c101;
  return c;
}
#else
Corners voxelCorners(ivec3 lo, ivec3 hi) {
  Corners c;
  c.c000 = fetchDensity(ivec3(lo.x, lo.y, lo.z));
  c.c100 = fetchDensity(ivec3(hi.x, lo.y, lo.z));
  c.c010 = fetchDensity(ivec3(lo.x, hi.y, lo.z));
  c.c110 = fetchDensity(ivec3(hi.x, hi.y, lo.z));
  c.c001 = fetchDensity(ivec3(lo.x, lo.y, hi.z));
  c.c101 = fetchDensity(ivec3(hi.x, lo.y, hi.z));
  c.c011 = fetchDensity(ivec3(lo.x, hi.y, hi.z));
  c.c111 = fetchDensity(ivec3(hi.x, hi.y, hi.z));
  return c;
}
#endif

#ifdef VVRT_LINE_GRADIENT
// The lit exact path's x-lines (uint8 volumes; VolumePass's voxelLines): texel (i.x + 1, i.y, i.z)
// holds the voxels c(i.x − 1) .. c(i.x + 2) of row (i.y, i.z), clamped to the grid, i.x ∈ [−1,
// n.x − 1]. RGBA8 (llvmpipe inlines its fetch), v/255: the density fetchDensity gives a uint8 voxel
// (its mapping is the identity), so no mapping here.
// A buffer texture, rows of n.x + 1 texels.
uniform samplerBuffer lineTexture;
// The texel's index is a sum of one term per axis (the bricks' bit fields do not overlap, so their
// OR is their sum), so that the 12 reads of a sample share their terms: one for x, and one for
// each of the four rows in y and in z, where a product over the axes was formed per read.
vec4 voxelLine(ivec3 i) {
  int x = i.x + 1;
  int brickRow = 32 * ((dims.x + 4) >> 2);
  int brickSlab = brickRow * ((dims.y + 3) >> 2);
  int alongX = (x & 3) | ((x >> 2) << 5);
  int alongY = (i.y >> 2) * brickRow + ((i.y & 3) << 2);
  int alongZ = (i.z >> 1) * brickSlab + ((i.z & 1) << 4);
  return texelFetch(lineTexture, alongZ + alongY + alongX);
}
#endif

// The batched hooks of the march: one fetch per corner and sample, as above.
CornerBatch voxelCornersBatch(CornerIndices I) {
  CornerBatch b;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    Corners c = voxelCorners(ivec3(I.loX[j], I.loY[j], I.loZ[j]), ivec3(I.hiX[j], I.hiY[j], I.hiZ[j]));
    b.c000[j] = c.c000;
    b.c100[j] = c.c100;
    b.c010[j] = c.c010;
    b.c110[j] = c.c110;
    b.c001[j] = c.c001;
    b.c101[j] = c.c101;
    b.c011[j] = c.c011;
    b.c111[j] = c.c111;
  }
  return b;
}

vec4 tfEntry(int j) { return texelFetch(tfTexture, j, 0); }

TableAlphas tfAlphaBatch(TableIndices T) {
  TableAlphas a;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    a.a0[j] = tfEntry(T.j0[j]).w;
    a.a1[j] = tfEntry(T.j1[j]).w;
  }
  return a;
}
// MacroCellGrid::emptyRadii, as the CPU tracer reads them.
int emptyRadius(ivec3 c) { return int(texelFetch(emptyCellTexture, c, 0).x * 255.0f + 0.5f); }
void recordSample(int k, SampleRecord s) {}
void recordSkip(int from, int to, ivec3 cellLow, ivec3 cellHigh) {}


void main() {
  ivec2 local = ivec2(gl_FragCoord.xy) - ivec2(viewport.x, viewport.y);
  vec2 ndc = (vec2(local) + vec2(0.5f)) / vec2(float(viewport.z), float(viewport.w)) * 2.0f - vec2(1.0f);

  // The pixel's ray: from the eye through the pixel centre, t measured from the eye as on the CPU
  // (RENDERING.md §3); the near cut, when there is one, is the core's (enterBox), so a camera
  // inside the volume samples the same grid as the tracer.
  vec3 D = normalize(cameraRight * (ndc.x * tanScale.x + tanOffset.x) + cameraUp * (ndc.y * tanScale.y + tanOffset.y) +
                     cameraForward);
  float cosine = dot(D, cameraForward);

  // Geometry behind (§4): its depth unprojected to a world point and measured along the ray.
  float tGeometry = VVRT_BIG;
  vec3 behind = background;
  float depth = 1.0f;
  if (hasGeometry) {
    depth = texelFetch(geometryDepth, local, 0).x;
    if (depth >= 1.0f && geometryColourWithoutDepth) behind = texelFetch(geometryColor, local, 0).xyz;
    if (depth < 1.0f) {
      behind = texelFetch(geometryColor, local, 0).xyz;
      // Window depth → eye-space distance along the view axis → distance along this ray.
      float axial = depthTerms.y / (depth * 2.0f - 1.0f + depthTerms.x);
      if (useGeometryDepth) tGeometry = axial / cosine;
    }
  }
  // The geometry's depth goes on into the target, so transparent geometry drawn after the
  // volume is depth-tested against the opaque geometry.
  gl_FragDepth = depth;

  MarchParams P;
  P.boxMin = boxMin;
  P.boxMax = boxMax;
  P.dims = dims;
  P.dt = dt;
  P.dt0 = dt0;
  P.method = VVRT_METHOD;
  P.earlyTermination = earlyTermination;
  P.cutoff = cutoff;
  P.isoValue = isoValue;
  P.lighting = VVRT_LIGHTING;
  P.opacityCorrection = opacityCorrection;
  P.maxSegments = maxSegments;
  P.ka = ka;
  P.kd = kd;
  P.ks = ks;
  P.shininess = shininess;
  P.pointLight = pointLight;
  P.lightPosition = lightPosition;
  P.skipEmpty = skipEmpty;
  P.cellSize = cellSize;
  P.cellDims = cellDims;
  P.jitter = jitter;
  P.nearCut = nearCut;
  P.clipPlaneCount = clipPlaneCount;
  P.clipPlanes = clipPlanes;
  P.clipBox = clipBox;
  P.clipBoxRow0 = clipBoxRow0;
  P.clipBoxRow1 = clipBoxRow1;
  P.clipBoxRow2 = clipBoxRow2;
  P.clipBoxOffset = clipBoxOffset;
  P.clipBoxHalf = clipBoxHalf;

  vec4 originBox = inverseModel * vec4(eyeWorld, 1.0f);
  vec3 dirBox = mat3(inverseModel) * D;
  RayResult R = marchRay(boxRay(vec3(originBox.x, originBox.y, originBox.z), dirBox, cosine, tGeometry), P);
  fragColor = vec4(finalPixel(R, behind), 1.0f);
}
