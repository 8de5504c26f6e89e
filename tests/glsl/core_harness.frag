// A minimal fragment shader around raycast_core.glsl, so glslangValidator checks the shared
// math as GLSL 4.50 core (what OSMesa and the engine use). The hooks fetch from textures the way
// the live raycaster will: exact voxel fetches and two TF entries interpolated in float (§8).
uniform sampler3D volumeTexture;
uniform sampler1D tfTexture;
uniform sampler3D emptyCellTexture;
uniform vec3 eyeBox;
uniform mat3 inverseModelRotation;

real voxelDensity(ivec3 i) { return texelFetch(volumeTexture, i, 0).x; }
vec4 tfEntry(int j) { return texelFetch(tfTexture, j, 0); }
void recordSample(int k, SampleRecord s) {}
bool emptyCell(ivec3 c) { return texelFetch(emptyCellTexture, c, 0).x > 0.5f; }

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
  vec3 dir = inverseModelRotation * normalize(rayDirectionWorld);
  RayResult R = marchRay(eyeBox, dir, normalize(dir), VVRT_BIG, P);
  fragColor = vec4(finalPixel(R, vec3(0.68f)), 1.0f);
}
