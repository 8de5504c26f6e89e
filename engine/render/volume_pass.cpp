#include "vvrt/engine/render/volume_pass.h"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <vector>

#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/raycast/march_params.h"
#include "vvrt/raycast/raycast_kernel.h"

namespace vvrt::embedded {
extern const std::string_view raycastPrelude;
extern const std::string_view raycastCore;
extern const std::string_view volumePassFragment;
extern const std::string_view fullscreenVertex;
}  // namespace vvrt::embedded

namespace vvrt::engine {

VolumePass::VolumePass() {
  // Until a volume selects a variant, program() is an empty (unusable) program.
  program_ = programs_.emplace("", std::make_unique<gl::ShaderProgram>("volume raycaster")).first->second.get();
  glGenVertexArrays(1, &vertexArray_);
}

VolumePass::~VolumePass() {
  if (volumeTexture_) glDeleteTextures(1, &volumeTexture_);
  if (tfTexture_) glDeleteTextures(1, &tfTexture_);
  if (emptyCellTexture_) glDeleteTextures(1, &emptyCellTexture_);
  if (cornerTexture_) glDeleteTextures(1, &cornerTexture_);
  if (gradientTexture_) glDeleteTextures(1, &gradientTexture_);
  if (slabTexture_) glDeleteTextures(1, &slabTexture_);
  if (lineTexture_) glDeleteTextures(1, &lineTexture_);
  if (lineBuffer_) glDeleteBuffers(1, &lineBuffer_);
  if (vertexArray_) glDeleteVertexArrays(1, &vertexArray_);
}

void VolumePass::setFilter(VolumeFilter filter) {
  if (filter == filter_) return;
  filter_ = filter;
  selectProgram(false);
}

VolumeFilter VolumePass::filter() const { return filterable_ ? filter_ : VolumeFilter::Exact; }

void VolumePass::setNearCut(std::optional<float> distance) { nearCut_ = distance; }

namespace {
// The shader sources: the embedded copies, or — when VVRT_SHADER_DIR names a folder holding
// raycast_prelude.glsl, raycast_core.glsl and volume_pass.frag — those files, so a developer can
// edit the shaders and rebuild the program without recompiling (a failed build keeps the last
// good program running).
std::string shaderSource(const char* file, std::string_view embeddedText) {
  const char* dir = std::getenv("VVRT_SHADER_DIR");
  if (!dir || !*dir) return std::string(embeddedText);
  std::ifstream in(std::string(dir) + "/" + file);
  if (!in) return std::string(embeddedText);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The corner texture's texels: texel (x, y, z) holds the voxels (x, y), (x+1, y), (x, y+1) and
// (x+1, y+1) of slice z, indices clamped to the grid as §1 clamps them, so the 8 corners of a
// trilinear cell are two fetches (volume_pass.frag's voxelCorners) instead of eight. llvmpipe
// gathers texels lane by lane, and a fetch of 4 channels costs about what a fetch of 1 does.
template <class T>
std::vector<T> cornerQuads(const Volume& volume) {
  const glm::ivec3 n = volume.dims();
  const T* v = volume.as<T>();
  std::vector<T> quads(std::size_t(n.x) * std::size_t(n.y) * std::size_t(n.z) * 4);
  std::size_t o = 0;
  for (int z = 0; z < n.z; ++z) {
    for (int y = 0; y < n.y; ++y) {
      const int y1 = std::min(y + 1, n.y - 1);
      const T* row0 = v + volume.index(0, y, z);
      const T* row1 = v + volume.index(0, y1, z);
      for (int x = 0; x < n.x; ++x, o += 4) {
        const int x1 = std::min(x + 1, n.x - 1);
        quads[o] = row0[x];
        quads[o + 1] = row0[x1];
        quads[o + 2] = row1[x];
        quads[o + 3] = row1[x1];
      }
    }
  }
  return quads;
}

// The corner texture in bricks of 4×4×2 texels (volume_pass.frag's cornerTexel): texel (x, y, z)
// at ((x & 3) | (y & 3) << 2 | (z & 1) << 4 | (x >> 2) << 5, y >> 2, z >> 1), so the texels a ray's
// neighbouring samples (and a lit sample's gradient) read lie in one 32-texel run of memory
// rather than in rows a slice apart. Rows are 32·⌈n.x/4⌉ texels: volumes up to 256 voxels wide
// fit GL 4.5's guaranteed 2048 (wider ones keep the plain layout). Same values, same images;
// llvmpipe stores textures linearly, and there it is ~5–10 % faster.
bool cornerBricksFit(glm::ivec3 n) { return n.x <= 256; }
glm::ivec3 brickedCornerSize(glm::ivec3 n) { return {32 * ((n.x + 3) / 4), (n.y + 3) / 4, (n.z + 1) / 2}; }

// (Also the x-line buffer's layout, for its texel grid n: voxelLines.)
template <class T>
std::vector<T> brickedCorners(const std::vector<T>& quads, glm::ivec3 n) {
  const glm::ivec3 b = brickedCornerSize(n);
  std::vector<T> out(std::size_t(b.x) * std::size_t(b.y) * std::size_t(b.z) * 4, T{});
  for (int z = 0; z < n.z; ++z) {
    for (int y = 0; y < n.y; ++y) {
      for (int x = 0; x < n.x; ++x) {
        const int bx = (x & 3) | ((y & 3) << 2) | ((z & 1) << 4) | ((x >> 2) << 5);
        const std::size_t to =
            ((std::size_t(z >> 1) * std::size_t(b.y) + std::size_t(y >> 2)) * std::size_t(b.x) + std::size_t(bx)) * 4;
        const std::size_t from =
            (std::size_t(z) * std::size_t(n.y) + std::size_t(y)) * std::size_t(n.x) + std::size_t(x);
        std::copy_n(quads.begin() + std::ptrdiff_t(from * 4), 4, out.begin() + std::ptrdiff_t(to));
      }
    }
  }
  return out;
}

// The lit hardware path's texture (uint8 volumes; volume_pass.frag's filteredGradientDensity): on
// the grid widened by one entry per side, entry (i + 1, j + 1, k + 1) for i, j, k ∈ [−1, n] holds
// 128·D_x, 128·D_y, 128·D_z and 128·c(i, j, k) in RGBA16_SNORM, where D_x = v(c(i + 1), c(j), c(k))
// − v(c(i − 1), c(j), c(k)) (c the clamp of §1) and D_x = 0 where i is outside the grid (the six
// clamped reads of §7 give 0 there): the CPU tracer's table of central differences
// (gradient_table.h), exact integers (|128·D| ≤ 32640). Filtered with GL_LINEAR, its first three
// channels are §7's gradient per voxel, up to the filter's weights (volume_pass.frag scales them);
// its fourth the density. Signed, so that D = 0 reads as exactly 0: where the field is flat the
// gradient must stay under §7's 1e−6 and the sample unshaded, as on the CPU (an unsigned ½ + D/510
// has no exact ½, and the sphere's flat inside came out shaded). (In RGBA8 the filtered
// differences lose too much: llvmpipe blends 8-bit texels to 8 bits, and the default lit MRI had
// 10 % of its pixels more than 1/255 from the CPU's, max 45/255.)
// `v`: the n.x × n.y × n.z voxels, x fastest (Volume::index).
std::vector<std::int16_t> gradientTexels(const std::uint8_t* v, glm::ivec3 n) {
  const glm::ivec3 w = n + glm::ivec3(2);
  std::vector<std::int16_t> out(std::size_t(w.x) * std::size_t(w.y) * std::size_t(w.z) * 4);
  const auto row = [&](int y, int z) {
    return v + std::size_t(n.x) *
                   (std::size_t(std::clamp(y, 0, n.y - 1)) + std::size_t(n.y) * std::size_t(std::clamp(z, 0, n.z - 1)));
  };
  const auto encode = [](int d) { return std::int16_t(d * 128); };
  std::size_t o = 0;
  for (int z = -1; z <= n.z; ++z) {
    const bool inZ = z >= 0 && z < n.z;
    for (int y = -1; y <= n.y; ++y) {
      const bool inY = y >= 0 && y < n.y;
      const std::uint8_t* r = row(y, z);
      const std::uint8_t *yUp = row(y + 1, z), *yDown = row(y - 1, z);
      const std::uint8_t *zUp = row(y, z + 1), *zDown = row(y, z - 1);
      for (int x = -1; x <= n.x; ++x, o += 4) {
        const int cx = std::clamp(x, 0, n.x - 1);
        const bool inX = x >= 0 && x < n.x;
        out[o] = encode(inX ? int(r[std::min(x + 1, n.x - 1)]) - int(r[std::max(x - 1, 0)]) : 0);
        out[o + 1] = encode(inY ? int(yUp[cx]) - int(yDown[cx]) : 0);
        out[o + 2] = encode(inZ ? int(zUp[cx]) - int(zDown[cx]) : 0);
        out[o + 3] = encode(int(r[cx]));
      }
    }
  }
  return out;
}

// The lit exact path's x-lines (uint8 volumes; volume_pass.frag's voxelLine, the core's
// gradientDensityFromLines): texel (x + 1, y, z) for x ∈ [−1, n.x − 1] holds the voxels c(x − 1),
// c(x), c(x + 1), c(x + 2) of row (y, z), c the clamp of §1, in red .. alpha. One fetch gives a
// trilinear cell's two corners along x at lo.x = c(x), hi.x = c(x + 1) (x = floor(g.x), so the
// clamp's edge cases need no select) and the voxels one beyond either side, which §7's central
// differences along x take: a lit sample's 32 voxels are 12 fetches (its four rows, and the rows
// one further out in y and in z), against 14 from the corner texture, and no per-corner selects.
std::vector<std::uint8_t> voxelLines(const std::uint8_t* v, glm::ivec3 n) {
  const std::size_t width = std::size_t(n.x) + 1;
  std::vector<std::uint8_t> lines(width * std::size_t(n.y) * std::size_t(n.z) * 4);
  std::size_t o = 0;
  for (int z = 0; z < n.z; ++z) {
    for (int y = 0; y < n.y; ++y) {
      const std::uint8_t* row = v + std::size_t(n.x) * (std::size_t(y) + std::size_t(n.y) * std::size_t(z));
      for (int x = -1; x < n.x; ++x, o += 4) {
        if (x >= 1 && x + 2 < n.x) {
          std::memcpy(lines.data() + o, row + (x - 1), 4);  // inside the row: no clamp
          continue;
        }
        for (int c = 0; c < 4; ++c) lines[o + std::size_t(c)] = row[std::clamp(x - 1 + c, 0, n.x - 1)];
      }
    }
  }
  return lines;
}

// The bound texture's sampling for hardware-filtered reads: `filter` both ways (GL_NEAREST for a
// format that cannot filter), clamped to the edge on every axis (a filtered read at the grid's
// edge blends with the edge texel, as §1's clamp does), one level.
void filteredClamped(GLenum target, GLint filter) {
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (target == GL_TEXTURE_3D) glTexParameteri(target, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
}

// The slab texture's texels: layer L is a slab of slices, texel (x, y) holding the voxels (x, y,
// 3L), (x, y, 3L + 1), (x, y, 3L + 2) and (x, y, 3L + 3) (clamped to the grid, as §1 clamps) in
// red, green, blue and alpha, so any two neighbouring slices z, z + 1 lie side by side in one
// texel of layer z/3. GL_LINEAR on the 2D array filters both bilinearly in one fetch of 4 texels,
// and the shader blends them along z with the sample's float weight (volume_pass.frag's
// filteredDensity): the hardware path's reconstruction with 4 texels fetched instead of a 3D
// read's 8, and 2 cache lines a read instead of 4, at 4/3 bytes a voxel. llvmpipe gathers texels
// lane by lane and inlines only fetches from RGBA8-like textures (a 3D R8 read is a call to a
// generic function).
int slabLayers(glm::ivec3 n) { return (n.z + 2) / 3; }

std::vector<std::uint8_t> sliceSlabs(const Volume& volume) {
  const glm::ivec3 n = volume.dims();
  const std::uint8_t* v = volume.as<std::uint8_t>();
  const std::size_t slice = std::size_t(n.x) * std::size_t(n.y);
  std::vector<std::uint8_t> slabs(slice * std::size_t(slabLayers(n)) * 4);
  for (int layer = 0; layer < slabLayers(n); ++layer) {
    std::uint8_t* out = slabs.data() + std::size_t(layer) * slice * 4;
    for (int c = 0; c < 4; ++c) {
      const std::uint8_t* from = v + volume.index(0, 0, std::min(3 * layer + c, n.z - 1));
      for (std::size_t i = 0; i < slice; ++i) out[4 * i + std::size_t(c)] = from[i];
    }
  }
  return slabs;
}

// The core's MarchParams as the shader's uniforms of the same names (volume_pass.frag), so the
// live raycaster marches with exactly the tracer's parameters.
void setMarchUniforms(gl::ShaderProgram& p, const MarchParamsOf<float>& P) {
  p.setUniform("boxMin", P.boxMin);
  p.setUniform("boxMax", P.boxMax);
  p.setUniform("dims", P.dims);
  p.setUniform("dt", P.dt);
  p.setUniform("dt0", P.dt0);
  p.setUniform("earlyTermination", P.earlyTermination ? 1 : 0);
  p.setUniform("cutoff", P.cutoff);
  p.setUniform("isoValue", P.isoValue);
  p.setUniform("opacityCorrection", P.opacityCorrection ? 1 : 0);
  p.setUniform("maxSegments", P.maxSegments);
  p.setUniform("ka", P.ka);
  p.setUniform("kd", P.kd);
  p.setUniform("ks", P.ks);
  p.setUniform("shininess", P.shininess);
  p.setUniform("pointLight", P.pointLight ? 1 : 0);
  p.setUniform("lightPosition", P.lightPosition);
  p.setUniform("skipEmpty", P.skipEmpty ? 1 : 0);
  p.setUniform("cellSize", P.cellSize);
  p.setUniform("cellDims", P.cellDims);
  p.setUniform("jitter", P.jitter ? 1 : 0);
  p.setUniform("nearCut", P.nearCut);
  p.setUniform("clipPlaneCount", P.clipPlaneCount);
  for (int i = 0; i < P.clipPlaneCount; ++i) {
    p.setUniform("clipPlanes[" + std::to_string(i) + "]", P.clipPlanes[i]);
  }
  p.setUniform("clipBox", P.clipBox ? 1 : 0);
  p.setUniform("clipBoxRow0", P.clipBoxRow0);
  p.setUniform("clipBoxRow1", P.clipBoxRow1);
  p.setUniform("clipBoxRow2", P.clipBoxRow2);
  p.setUniform("clipBoxOffset", P.clipBoxOffset);
  p.setUniform("clipBoxHalf", P.clipBoxHalf);
}

// A float as a GLSL literal that reads back as the same float (9 significant digits).
std::string floatLiteral(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9gf", double(v));
  return text;
}

// The lit GL paths' shading defines (raycast_core.glsl's litRay, specularPower): the headlight
// compiled in where there is no point light, and a whole shininess in [1, 1024] as the CPU's
// binary power (one program per shininess, which a scene or the command line sets, not a slider).
std::string shadingDefines(const RenderSettings& settings) {
  std::string defines;
  if (!settings.pointLight) defines += "#define VVRT_HEADLIGHT 1\n";
  if (const int n = int(settings.shininess); float(n) == settings.shininess && n >= 1 && n <= 1024)
    defines += "#define VVRT_SHININESS_WHOLE " + std::to_string(n) + "\n";
  return defines;
}

static_assert(kMaxClipPlanes == VVRT_MAX_CLIP_PLANES, "the settings' plane limit is the core's");
}  // namespace

std::string VolumePass::programDefines() const {
  // One sample per batch on the GPU: the batches are for the CPU's SIMD lanes, and on a GPU (and
  // llvmpipe) small arrays only cost registers.
  std::string defines = "#define VVRT_BATCH 1\n" + volumeDefine_;
  if (filter() == VolumeFilter::Hardware) defines += "#define VVRT_FILTERED_VOLUME 1\n";
  if (filter() == VolumeFilter::Hardware && hasSlabs_) defines += "#define VVRT_SLICE_SLABS 1\n";
  if (hasCorners_) defines += "#define VVRT_CORNER_QUADS 1\n";
  if (hasCorners_ && cornerBricksFit(shape_.dims)) defines += "#define VVRT_CORNER_BRICKS 1\n";
  // The program draw() will run: the gradient texture is built there, on the first frame that
  // reads it (syncGradients), so the choice is made on whether it can be.
  if (gradientsWanted() && gradientsPossible_) {
    defines += "#define VVRT_FILTERED_GRADIENT 1\n";
    defines += shadingDefines(settings_);  // the lit hardware sample's (shadeHeadlight)
    // The texture coordinate's 1/(n + 2) as a constant (a program per volume shape): 17 M of 416 M
    // JIT instructions fewer per 256² lit MRI frame than the same floats from a uniform.
    const glm::vec3 t = glm::vec3(1.0f) / glm::vec3(shape_.dims + glm::ivec3(2));
    defines += "#define VVRT_GRADIENT_TEXEL_SIZE vec3(" + floatLiteral(t.x) + ", " + floatLiteral(t.y) + ", " +
               floatLiteral(t.z) + ")\n";
  }
  if (unitSegments()) defines += "#define VVRT_UNIT_SEGMENTS 1\n";
  // Accumulate only: the other methods shade once per ray at most, and would fetch 12 texels a
  // sample for a gradient they do not use. Built in draw() too (syncLines).
  if (linesWanted() && linesPossible_) {
    defines += "#define VVRT_LINE_GRADIENT 1\n";
    defines += shadingDefines(settings_);  // its shading, the same values with less work (shadeHeadlight)
  }
  defines += "#define VVRT_METHOD " + std::to_string(int(settings_.compositing)) + "\n";
  defines += std::string("#define VVRT_LIGHTING ") + (settings_.lighting ? "true" : "false") + "\n";
  return defines;
}

bool VolumePass::unitSegments() const {
  // The loop's segments are all one Δ0 long (raycast_core.glsl's loopExponent) when Δ = Δ0
  // exactly (a step of 1, so the exponent Δ/Δ0 is 1 in float), no jitter moves the first
  // segment, and no ray is capped: a chord is at most the box's diagonal, |e|/(δ·step) steps
  // (the model's scale cancels), and the count is ceil((len + shift)/Δ); 2 spare for rounding.
  if (settings_.compositing != Compositing::Accumulate || !settings_.opacityCorrection || settings_.jitter)
    return false;
  const float step = settings_.stepVoxels * stepFactor_;
  if (step != 1.0f) return false;
  const double diagonalSteps = double(glm::length(shape_.extent)) / double(shape_.voxelSize);
  return diagonalSteps + 2.0 < double(settings_.maxSegments);
}

void VolumePass::setStepFactor(float factor) {
  const float f = factor > 0.0f ? factor : 1.0f;
  if (f == stepFactor_) return;
  stepFactor_ = f;
  selectProgram(false);  // a step of one voxel has its own program (unitSegments)
}

bool VolumePass::gradientsWanted() const { return filter() == VolumeFilter::Hardware && settings_.lighting; }

bool VolumePass::gradientTextureInUse() const {
  return gradientTexture_ != 0 && program_ != nullptr && gradientsWanted() && gradientsPossible_;
}

void VolumePass::syncGradients() {
  const bool want = gradientsWanted() && gradientsPossible_;
  if (want == (gradientTexture_ != 0)) return;
  if (want) {
    uploadGradients();
    // Where the GPU could not hold it, the lit hardware path keeps the six reads.
    if (!gradientTexture_) gradientsPossible_ = false;
  } else {
    // An unlit or exact frame never reads it: 8 bytes a voxel given back.
    glDeleteTextures(1, &gradientTexture_);
    gradientTexture_ = 0;
  }
  selectProgram(false);
}

bool VolumePass::linesWanted() const {
  return filter() == VolumeFilter::Exact && settings_.lighting && settings_.compositing == Compositing::Accumulate;
}

void VolumePass::syncLines() {
  const bool want = linesWanted() && linesPossible_;
  if (want == (lineTexture_ != 0)) return;
  if (want) {
    uploadLines();
    // Where the GPU could not hold them, the lit exact path keeps the corner texture's reads.
    if (!lineTexture_) linesPossible_ = false;
  } else {
    dropLines();  // 4 bytes a voxel that no frame of the current state reads
  }
  selectProgram(false);
}

void VolumePass::dropLines() {
  if (lineTexture_) glDeleteTextures(1, &lineTexture_);
  lineTexture_ = 0;
  if (lineBuffer_) glDeleteBuffers(1, &lineBuffer_);
  lineBuffer_ = 0;
}

std::vector<std::uint8_t> VolumePass::storedVoxelsU8() const {
  const glm::ivec3 dims = shape_.dims;
  std::vector<std::uint8_t> voxels(std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z));
  glBindTexture(GL_TEXTURE_3D, volumeTexture_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTexImage(GL_TEXTURE_3D, 0, GL_RED, GL_UNSIGNED_BYTE, voxels.data());
  glBindTexture(GL_TEXTURE_3D, 0);
  return voxels;
}

void VolumePass::selectProgram(bool retryFailed) {
  if (!volumeTexture_) return;
  const std::string key = programDefines();
  auto it = programs_.find(key);
  if (it == programs_.end()) {
    it = programs_.emplace(key, std::make_unique<gl::ShaderProgram>("volume raycaster")).first;
    buildProgram(*it->second, key);
  } else if (retryFailed && !it->second->usable()) {
    buildProgram(*it->second, key);
  }
  program_ = it->second.get();
}

void VolumePass::buildProgram(gl::ShaderProgram& program, const std::string& defines) {
  gl::ShaderStageSource vs{"#version 450 core", {std::string(embedded::fullscreenVertex)}};
  gl::ShaderStageSource fs{"#version 450 core",
                           {defines, shaderSource("raycast_prelude.glsl", embedded::raycastPrelude),
                            shaderSource("raycast_core.glsl", embedded::raycastCore),
                            shaderSource("volume_pass.frag", embedded::volumePassFragment)}};
  program.build(vs, fs);
}

void VolumePass::setVolume(const Volume& volume) {
  GLenum internal = GL_R8, format = GL_RED, type = GL_UNSIGNED_BYTE;
  std::string define = "#define VOLUME_UNORM 1\n";
  // Normalised types arrive as v/255 or v/65535 already; int16 and float32 map through the range.
  densityScale_ = 1.0f;
  densityOffset_ = 0.0f;
  switch (volume.dtype()) {
    case DType::UInt8: break;
    case DType::UInt16:
      internal = GL_R16;
      type = GL_UNSIGNED_SHORT;
      break;
    case DType::Int16:
      internal = GL_R16I;
      format = GL_RED_INTEGER;
      type = GL_SHORT;
      define = "#define VOLUME_INT16 1\n";
      densityScale_ = volume.densityScale();
      densityOffset_ = volume.densityOffset();
      break;
    case DType::Float32:
      internal = GL_R32F;
      type = GL_FLOAT;
      define = "#define VOLUME_FLOAT 1\n";
      densityScale_ = volume.densityScale();
      densityOffset_ = volume.densityOffset();
      break;
  }
  const glm::ivec3 n = volume.dims();
  const std::string what = std::to_string(n.x) + "x" + std::to_string(n.y) + "x" + std::to_string(n.z) + " " +
                           std::string(toString(volume.dtype()));
  // Errors left by earlier calls are not this upload's: report them as theirs, then start clean.
  gl::discardPendingGlErrors("the volume upload");
  uploadProblem_.clear();
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  if (maxSize > 0 && (n.x > maxSize || n.y > maxSize || n.z > maxSize)) {
    // glTexImage3D would fail with GL_INVALID_VALUE and leave an empty texture: a blank view.
    rejectVolume("the volume (" + what + ") is larger than this GPU's 3D texture limit of " + std::to_string(maxSize) +
                 " voxels per axis (GL_MAX_3D_TEXTURE_SIZE)");
    return;
  }
  if (!volumeTexture_) glGenTextures(1, &volumeTexture_);
  glBindTexture(GL_TEXTURE_3D, volumeTexture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_3D, 0, GLint(internal), n.x, n.y, n.z, 0, format, type, volume.data());
  if (const unsigned int error = gl::takeGlError()) {
    glBindTexture(GL_TEXTURE_3D, 0);
    const double mib = double(volume.bytes()) / (1024.0 * 1024.0);
    std::ostringstream why;
    why.precision(3);
    why << "the GPU could not store the volume (" << what << ", " << mib << " MiB): " << gl::glErrorName(error)
        << (error == GL_OUT_OF_MEMORY ? " (not enough GPU memory)" : "");
    rejectVolume(why.str());
    return;
  }
  // The exact path reads with texelFetch (no filtering applies); the hardware path reads with
  // GL_LINEAR + GL_CLAMP_TO_EDGE, the reconstruction of §2. Integer textures cannot filter.
  filterable_ = volume.dtype() != DType::Int16;
  const GLint filter = filterable_ ? GL_LINEAR : GL_NEAREST;
  filteredClamped(GL_TEXTURE_3D, filter);
  glBindTexture(GL_TEXTURE_3D, 0);
  uploadCorners(volume,
                internal == GL_R8     ? GL_RGBA8
                : internal == GL_R16  ? GL_RGBA16
                : internal == GL_R16I ? GL_RGBA16I
                                      : GL_RGBA32F,
                format == GL_RED_INTEGER ? GL_RGBA_INTEGER : GL_RGBA, type);
  // The gradient texture waits for the first lit hardware frame (syncGradients): an unlit or
  // exact session never builds it (~45 ms and 8 bytes a voxel for the MRI).
  if (gradientTexture_) glDeleteTextures(1, &gradientTexture_);
  gradientTexture_ = 0;
  gradientsPossible_ = gradientTextureFits(volume);
  // The lit exact path's x-lines likewise wait for the first lit exact frame (syncLines).
  dropLines();
  linesPossible_ = lineBufferFits(volume);
  uploadSliceSlabs(volume);
  shape_ = VolumeShape::of(volume);
  cells_ = std::make_shared<const MacroCellGrid>(volume);
  volumeDefine_ = define;
  selectProgram(true);
  // The empty-cell radii depend on the volume as well as the TF: refresh them.
  if (hasTable_) {
    const TransferFunction::Table table = table_;
    uploadTable(table);
  }
}

void VolumePass::uploadCorners(const Volume& volume, unsigned int internal, unsigned int format, unsigned int type) {
  hasCorners_ = false;
  // Beyond 1 GiB for the copy (a volume over 256 MiB) the eight fetches stay: the corner texture
  // is a speed-up, not worth a host allocation that could fail or a GPU's memory.
  if (volume.bytes() > (std::size_t(1) << 28)) {
    if (cornerTexture_) glDeleteTextures(1, &cornerTexture_);
    cornerTexture_ = 0;
    return;
  }
  std::vector<std::byte> quads;
  const bool bricks = cornerBricksFit(volume.dims());
  // (No copy of the plain quads when they are not bricked: they can be 1 GiB.)
  const auto store = [&quads](const auto& values) {
    quads.resize(values.size() * sizeof(values[0]));
    std::memcpy(quads.data(), values.data(), quads.size());
  };
  const auto take = [&](const auto& plain) {
    if (bricks) {
      store(brickedCorners(plain, volume.dims()));
    } else {
      store(plain);
    }
  };
  switch (volume.dtype()) {
    case DType::UInt8: take(cornerQuads<std::uint8_t>(volume)); break;
    case DType::UInt16: take(cornerQuads<std::uint16_t>(volume)); break;
    case DType::Int16: take(cornerQuads<std::int16_t>(volume)); break;
    case DType::Float32: take(cornerQuads<float>(volume)); break;
  }
  const glm::ivec3 n = bricks ? brickedCornerSize(volume.dims()) : volume.dims();
  if (!cornerTexture_) glGenTextures(1, &cornerTexture_);
  glBindTexture(GL_TEXTURE_3D, cornerTexture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_3D, 0, GLint(internal), n.x, n.y, n.z, 0, format, type, quads.data());
  // Four times the volume's memory: where the GPU cannot hold it, the shader falls back to eight
  // fetches from the volume texture (the same values, slower).
  hasCorners_ = gl::takeGlError() == 0;
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
  glBindTexture(GL_TEXTURE_3D, 0);
  if (!hasCorners_) {
    glDeleteTextures(1, &cornerTexture_);
    cornerTexture_ = 0;
  }
}

bool VolumePass::gradientTextureFits(const Volume& volume) const {
  // uint8 volumes only (their differences are integers the texture holds exactly); the others
  // keep §7's six reads. Not beyond 64 MiB of voxels: the texture is 8 bytes a voxel.
  if (volume.dtype() != DType::UInt8 || volume.bytes() > (std::size_t(1) << 26)) return false;
  const glm::ivec3 n = volume.dims() + glm::ivec3(2);
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  return n.x <= maxSize && n.y <= maxSize && n.z <= maxSize;
}

void VolumePass::uploadGradients() {
  // The voxels from the R8 volume texture (exactly the stored bytes), so the pass holds no copy
  // of the volume for a texture that may never be built.
  const glm::ivec3 dims = shape_.dims;
  gl::discardPendingGlErrors("the gradient texture's upload");
  std::vector<std::uint8_t> voxels = storedVoxelsU8();
  const glm::ivec3 n = dims + glm::ivec3(2);
  glGenTextures(1, &gradientTexture_);
  glBindTexture(GL_TEXTURE_3D, gradientTexture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  {
    const std::vector<std::int16_t> texels = gradientTexels(voxels.data(), dims);
    voxels = {};
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA16_SNORM, n.x, n.y, n.z, 0, GL_RGBA, GL_SHORT, texels.data());
  }
  const bool stored = gl::takeGlError() == 0;
  filteredClamped(GL_TEXTURE_3D, GL_LINEAR);
  glBindTexture(GL_TEXTURE_3D, 0);
  if (!stored) {
    glDeleteTextures(1, &gradientTexture_);
    gradientTexture_ = 0;
  }
}

bool VolumePass::lineBufferFits(const Volume& volume) const {
  // uint8 only (RGBA8, the format llvmpipe's fetch inlines; the density is v/255 as is), and, as
  // for the gradient texture, not beyond 64 MiB of voxels (4 bytes a voxel): beyond, the lit
  // exact path keeps the corner texture's reads (the same voxels).
  if (volume.dtype() != DType::UInt8 || volume.bytes() > (std::size_t(1) << 26)) return false;
  const glm::ivec3 n = volume.dims();
  const glm::ivec3 b = brickedCornerSize(glm::ivec3(n.x + 1, n.y, n.z));
  const std::size_t texels = std::size_t(b.x) * std::size_t(b.y) * std::size_t(b.z);
  GLint maxTexels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
  return texels <= std::size_t(std::max(maxTexels, 0));
}

void VolumePass::uploadLines() {
  dropLines();
  // From the R8 volume texture's bytes, as the gradient texture is: the pass keeps no copy.
  const glm::ivec3 n = shape_.dims;
  const glm::ivec3 plain(n.x + 1, n.y, n.z);
  gl::discardPendingGlErrors("the x-line buffer's upload");
  // A buffer texture: one index a fetch (the row's start plus x), where a 3D texture's fetch
  // computes and bounds-checks three coordinates per lane.
  glGenBuffers(1, &lineBuffer_);
  glBindBuffer(GL_TEXTURE_BUFFER, lineBuffer_);
  {
    const std::vector<std::uint8_t> lines = brickedCorners(voxelLines(storedVoxelsU8().data(), n), plain);
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(lines.size()), lines.data(), GL_STATIC_DRAW);
  }
  glGenTextures(1, &lineTexture_);
  glBindTexture(GL_TEXTURE_BUFFER, lineTexture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA8, lineBuffer_);
  const bool stored = gl::takeGlError() == 0;
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  if (!stored) dropLines();
}

void VolumePass::uploadSliceSlabs(const Volume& volume) {
  hasSlabs_ = false;
  const glm::ivec3 n = volume.dims();
  GLint maxLayers = 0, maxSize = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  // uint8 only (other types are not RGBA8, where the fetch would be the generic function anyway),
  // and, as for the corner texture, not beyond 256 MiB of volume: there the filtered read stays
  // the 3D one (the same reconstruction from 8 texels).
  if (volume.dtype() != DType::UInt8 || volume.bytes() > (std::size_t(1) << 28) || slabLayers(n) > maxLayers ||
      n.x > maxSize || n.y > maxSize) {
    if (slabTexture_) glDeleteTextures(1, &slabTexture_);
    slabTexture_ = 0;
    return;
  }
  const std::vector<std::uint8_t> slabs = sliceSlabs(volume);
  if (!slabTexture_) glGenTextures(1, &slabTexture_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, slabTexture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, n.x, n.y, slabLayers(n), 0, GL_RGBA, GL_UNSIGNED_BYTE, slabs.data());
  hasSlabs_ = gl::takeGlError() == 0;
  filteredClamped(GL_TEXTURE_2D_ARRAY, GL_LINEAR);
  glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
  if (!hasSlabs_) {
    glDeleteTextures(1, &slabTexture_);
    slabTexture_ = 0;
  }
}

void VolumePass::rejectVolume(std::string why) {
  // Not logged here: whoever draws says it once, in its own words (problem()).
  uploadProblem_ = std::move(why);
  if (volumeTexture_) glDeleteTextures(1, &volumeTexture_);
  volumeTexture_ = 0;
  if (cornerTexture_) glDeleteTextures(1, &cornerTexture_);
  cornerTexture_ = 0;
  hasCorners_ = false;
  if (gradientTexture_) glDeleteTextures(1, &gradientTexture_);
  gradientTexture_ = 0;
  gradientsPossible_ = false;
  if (slabTexture_) glDeleteTextures(1, &slabTexture_);
  slabTexture_ = 0;
  hasSlabs_ = false;
  dropLines();
  linesPossible_ = false;
  cells_.reset();
}

std::string VolumePass::problem() const {
  if (!uploadProblem_.empty()) return uploadProblem_;
  if (volumeTexture_ && !program_->usable()) {
    return "the raycasting shader did not build" +
           (program_->lastError().empty() ? std::string() : ": " + program_->lastError());
  }
  return {};
}

void VolumePass::setTransferFunction(const TransferFunction& tf) { uploadTable(tf.table()); }

void VolumePass::uploadTable(const TransferFunction::Table& table) {
  table_ = table;
  hasTable_ = true;
  if (!tfTexture_) glGenTextures(1, &tfTexture_);
  glBindTexture(GL_TEXTURE_1D, tfTexture_);
  glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA32F, TransferFunction::kTableSize, 0, GL_RGBA, GL_FLOAT, table_.data());
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAX_LEVEL, 0);
  glBindTexture(GL_TEXTURE_1D, 0);
  if (cells_) {
    // The empty radii, as the CPU tracer skips with them (MacroCellGrid::emptyRadii).
    const std::vector<std::uint8_t> radii = cells_->emptyRadii(cells_->emptyFlags(table_));
    const glm::ivec3 c = cells_->cellDims();
    if (!emptyCellTexture_) glGenTextures(1, &emptyCellTexture_);
    glBindTexture(GL_TEXTURE_3D, emptyCellTexture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // As RGBA8 (the radius in red, normalised: r/255, exact in float), not R8UI: llvmpipe inlines
    // a fetch from an RGBA8 texture and calls a generic function, with per-lane level
    // arithmetic, for any other format (182 instructions a fetch against ~40; the march looks a
    // cell up at every sample, docs/performance.md).
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA8, c.x, c.y, c.z, 0, GL_RED, GL_UNSIGNED_BYTE, radii.data());
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
    glBindTexture(GL_TEXTURE_3D, 0);
  }
}

void VolumePass::setSettings(const RenderSettings& settings, const ModelTransform& model) {
  settings_ = settings;
  model_ = model;
  selectProgram(false);
}

bool VolumePass::draw(const View& view, const GeometryInput& geometry) {
  if (!volumeTexture_) return false;
  syncGradients();
  syncLines();
  if (!program_->usable() || !tfTexture_ || !emptyCellTexture_) return false;
  gl::ShaderProgram& p = *program_;
  p.use();
  const glm::mat4 inverseModel = glm::inverse(model_.matrix());

  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_3D, volumeTexture_);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_1D, tfTexture_);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_3D, emptyCellTexture_);
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_2D, geometry.colorTexture);
  glActiveTexture(GL_TEXTURE4);
  glBindTexture(GL_TEXTURE_2D, geometry.depthTexture);
  glActiveTexture(GL_TEXTURE5);
  glBindTexture(GL_TEXTURE_3D, cornerTexture_);
  glActiveTexture(GL_TEXTURE6);
  glBindTexture(GL_TEXTURE_3D, gradientTexture_);
  // Unit 7: main's lit hardware path binds its gradient texture at 6.
  glActiveTexture(GL_TEXTURE7);
  glBindTexture(GL_TEXTURE_2D_ARRAY, slabTexture_);
  glActiveTexture(GL_TEXTURE8);
  glBindTexture(GL_TEXTURE_BUFFER, lineTexture_);
  glActiveTexture(GL_TEXTURE0);
  p.setUniform("volumeTexture", 0);
  p.setUniform("tfTexture", 1);
  p.setUniform("emptyCellTexture", 2);
  p.setUniform("geometryColor", 3);
  p.setUniform("geometryDepth", 4);
  if (hasCorners_) p.setUniform("cornerTexture", 5);
  if (gradientTexture_) p.setUniform("gradientTexture", 6);
  if (lineTexture_) p.setUniform("lineTexture", 8);
  if (hasSlabs_ && filter() == VolumeFilter::Hardware) {
    p.setUniform("sliceSlabs", 7);
    p.setUniform("slabTexelSize", glm::vec2(1.0f / float(shape_.dims.x), 1.0f / float(shape_.dims.y)));
  }
  p.setUniform("hasGeometry", geometry.depthTexture != 0 ? 1 : 0);
  p.setUniform("useGeometryDepth", geometry.depthTexture != 0 && geometry.useDepth ? 1 : 0);
  p.setUniform("geometryColourWithoutDepth", geometry.depthTexture != 0 && geometry.colourWithoutDepth ? 1 : 0);
  p.setUniform("background", settings_.background);
  p.setUniform("densityScale", densityScale_);
  p.setUniform("densityOffset", densityOffset_);
  p.setUniform("eyeWorld", view.eyePosition());
  {
    // Camera basis and projection tangents, in double so the shader's per-pixel direction is
    // RENDERING.md §3's formula to float precision.
    const glm::dmat4 inverseView = glm::inverse(glm::dmat4(view.view));
    const glm::dmat4 P(view.projection);
    p.setUniform("cameraRight", glm::vec3(glm::normalize(glm::dvec3(inverseView[0]))));
    p.setUniform("cameraUp", glm::vec3(glm::normalize(glm::dvec3(inverseView[1]))));
    p.setUniform("cameraForward", glm::vec3(-glm::normalize(glm::dvec3(inverseView[2]))));
    p.setUniform("tanScale", glm::vec2(float(1.0 / P[0][0]), float(1.0 / P[1][1])));
    p.setUniform("tanOffset", glm::vec2(float(P[2][0] / P[0][0]), float(P[2][1] / P[1][1])));
    // Eye-space z_e = −P[3][2] / (ndc_z + P[2][2]); the shader wants the distance −z_e in front.
    p.setUniform("depthTerms", glm::vec2(float(P[2][2]), float(P[3][2])));
  }
  p.setUniform("inverseModel", inverseModel);
  p.setUniform("viewport", view.viewport);
  RenderSettings marched = settings_;
  marched.stepVoxels *= stepFactor_;
  MarchParamsOf<float> march = marchParams<MarchParamsOf<float>>(marched, shape_, model_, cells_.get());
  // The near cut as set, or the view's near plane (eye-space distance n = P[3][2]/(P[2][2] − 1)).
  march.nearCut = nearCut_ ? *nearCut_ : float(double(view.projection[3][2]) / (double(view.projection[2][2]) - 1.0));
  setMarchUniforms(p, march);

  glViewport(view.viewport.x, view.viewport.y, view.viewport.z, view.viewport.w);
  // The shader writes the geometry's depth on (gl_FragDepth), so the translucent geometry drawn
  // after it is hidden behind the opaque (docs/geometry-shading.md, layer 5). GL writes depth
  // only while the depth test is enabled: with it disabled the target kept its cleared 1.0 and
  // the screen's quads and the ghost samples showed through the rays in front of them.
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glBindVertexArray(vertexArray_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDepthFunc(GL_LESS);
  glDisable(GL_DEPTH_TEST);
  return true;
}

}  // namespace vvrt::engine
