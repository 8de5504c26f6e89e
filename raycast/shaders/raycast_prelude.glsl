// raycast_prelude.glsl — what GLSL needs before raycast_core.glsl: the scalar type and the
// constant that turns per-sample records off. The hooks (voxelCorners, tfEntry, recordSample,
// ...) are defined by the shader that includes the core, after it.
#define VVRT_GLSL 1
#define real float
// A read-only struct parameter: a value in GLSL (which has no references), a const reference in C++.
#define IN_REF(T) T
const bool RECORD_SAMPLES = false;
