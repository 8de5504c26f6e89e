// A minimal fragment shader around raycast_core.glsl, so glslangValidator checks the shared
// math as GLSL 4.50 core (what OSMesa and the engine use). The hooks fetch from textures the way
// the live raycaster will: exact voxel fetches and two TF entries interpolated in float (§8).
uniform sampler3D volumeTexture;
uniform sampler1D tfTexture;
uniform sampler3D emptyCellTexture;
uniform vec3 eyeBox;
uniform mat3 inverseModelRotation;

real fetchVoxel(ivec3 i) { return texelFetch(volumeTexture, i, 0).x; }
vec4 tfEntry(int j) { return texelFetch(tfTexture, j, 0); }
Corners voxelCorners(ivec3 lo, ivec3 hi) {
  Corners c;
  c.c000 = fetchVoxel(ivec3(lo.x, lo.y, lo.z));
  c.c100 = fetchVoxel(ivec3(hi.x, lo.y, lo.z));
  c.c010 = fetchVoxel(ivec3(lo.x, hi.y, lo.z));
  c.c110 = fetchVoxel(ivec3(hi.x, hi.y, lo.z));
  c.c001 = fetchVoxel(ivec3(lo.x, lo.y, hi.z));
  c.c101 = fetchVoxel(ivec3(hi.x, lo.y, hi.z));
  c.c011 = fetchVoxel(ivec3(lo.x, hi.y, hi.z));
  c.c111 = fetchVoxel(ivec3(hi.x, hi.y, hi.z));
  return c;
}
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
TableAlphas tfAlphaBatch(TableIndices T) {
  TableAlphas a;
  for (int j = 0; j < VVRT_BATCH; ++j) {
    a.a0[j] = tfEntry(T.j0[j]).w;
    a.a1[j] = tfEntry(T.j1[j]).w;
  }
  return a;
}
void recordSample(int k, SampleRecord s) {}
void recordSkip(int from, int to, ivec3 cellLow, ivec3 cellHigh) {}
// One flag per cell: a radius of 1 where empty.
int emptyRadius(ivec3 c) { return (texelFetch(emptyCellTexture, c, 0).x > 0.5f) ? 1 : 0; }

in vec3 rayDirectionWorld;
out vec4 fragColor;

void main() {
  MarchParams P;
  P.boxMin = vec3(-0.5f);
  P.boxMax = vec3(0.5f);
  P.dims = textureSize(volumeTexture, 0);
  P.dt = 1.0f / 256.0f;
  P.dt0 = 1.0f / 256.0f;
  P.method = VVRT_ACCUMULATE;
  P.earlyTermination = true;
  P.cutoff = 0.99f;
  P.isoValue = 0.5f;
  P.lighting = true;
  P.opacityCorrection = true;
  P.maxSegments = 65536;
  P.ka = 0.25f;
  P.kd = 0.75f;
  P.ks = 0.25f;
  P.shininess = 32.0f;
  P.pointLight = false;
  P.lightPosition = vec3(0.0f);
  P.skipEmpty = true;
  P.cellSize = 8;
  P.cellDims = textureSize(emptyCellTexture, 0);
  P.jitter = true;
  P.nearCut = 0.05f;
  P.clipPlaneCount = 1;
  P.clipPlanes[0] = vec4(0.0f, 0.0f, 1.0f, 0.2f);
  P.clipBox = true;
  P.clipBoxRow0 = vec3(1.0f, 0.0f, 0.0f);
  P.clipBoxRow1 = vec3(0.0f, 1.0f, 0.0f);
  P.clipBoxRow2 = vec3(0.0f, 0.0f, 1.0f);
  P.clipBoxOffset = vec3(0.0f);
  P.clipBoxHalf = vec3(0.4f);
  vec3 dir = inverseModelRotation * normalize(rayDirectionWorld);
  RayResult R = marchRay(boxRay(eyeBox, dir, 1.0f, VVRT_BIG), P);
  fragColor = vec4(finalPixel(R, vec3(0.68f)), 1.0f);
}
