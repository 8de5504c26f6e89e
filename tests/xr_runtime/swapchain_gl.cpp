// Swapchains as GL textures in the application's own context (XR_KHR_opengl_enable), and the
// read-back of submitted images for the dumps.
//
// Context rule (spec, XR_KHR_opengl_enable "Threading"): the application's context must not be
// current on another thread while it calls xrCreateSession, xrDestroySession, xrBeginSession,
// xrEndSession, the swapchain functions or xrEndFrame; it may be current on the calling thread.
// So the runtime touches GL only inside those calls: if the context is current here it is used as
// it is, otherwise it is made current for the call and the previous binding restored after.
//
// GL entry points all come from glXGetProcAddressARB (GLVND dispatches them to the current
// context's vendor): a process that also links libOSMesa, which exports gl* too, cannot bind
// these calls to the wrong library. GL state the runtime changes is saved and restored.
#include <algorithm>
#include <cstring>

#include <GL/gl.h>  // glext.h needs its types
#include <GL/glext.h>

#include "vvrt/tests/xr_runtime/runtime.h"

namespace vvrt::xrrt {
namespace {

struct GlFunctions {
  decltype(&glGetIntegerv) GetIntegerv = nullptr;
  decltype(&glGenTextures) GenTextures = nullptr;
  decltype(&glDeleteTextures) DeleteTextures = nullptr;
  decltype(&glBindTexture) BindTexture = nullptr;
  decltype(&glTexImage2D) TexImage2D = nullptr;
  decltype(&glTexParameteri) TexParameteri = nullptr;
  decltype(&glGetTexLevelParameteriv) GetTexLevelParameteriv = nullptr;
  decltype(&glReadPixels) ReadPixels = nullptr;
  decltype(&glPixelStorei) PixelStorei = nullptr;
  decltype(&glReadBuffer) ReadBuffer = nullptr;
  PFNGLTEXIMAGE3DPROC TexImage3D = nullptr;
  PFNGLBINDBUFFERPROC BindBuffer = nullptr;
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers = nullptr;
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer = nullptr;
  PFNGLFRAMEBUFFERTEXTURE2DPROC FramebufferTexture2D = nullptr;
  PFNGLFRAMEBUFFERTEXTURELAYERPROC FramebufferTextureLayer = nullptr;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus = nullptr;
  bool loaded = false;
};

template <class F>
void load(F& f, const char* name) {
  f = reinterpret_cast<F>(glXGetProcAddressARB(reinterpret_cast<const GLubyte*>(name)));
}

const GlFunctions* gl() {
  static GlFunctions f;
  if (!f.loaded) {
    load(f.GetIntegerv, "glGetIntegerv");
    load(f.GenTextures, "glGenTextures");
    load(f.DeleteTextures, "glDeleteTextures");
    load(f.BindTexture, "glBindTexture");
    load(f.TexImage2D, "glTexImage2D");
    load(f.TexParameteri, "glTexParameteri");
    load(f.GetTexLevelParameteriv, "glGetTexLevelParameteriv");
    load(f.ReadPixels, "glReadPixels");
    load(f.PixelStorei, "glPixelStorei");
    load(f.ReadBuffer, "glReadBuffer");
    load(f.TexImage3D, "glTexImage3D");
    load(f.BindBuffer, "glBindBuffer");
    load(f.GenFramebuffers, "glGenFramebuffers");
    load(f.DeleteFramebuffers, "glDeleteFramebuffers");
    load(f.BindFramebuffer, "glBindFramebuffer");
    load(f.FramebufferTexture2D, "glFramebufferTexture2D");
    load(f.FramebufferTextureLayer, "glFramebufferTextureLayer");
    load(f.CheckFramebufferStatus, "glCheckFramebufferStatus");
    f.loaded = f.GetIntegerv && f.GenTextures && f.DeleteTextures && f.BindTexture && f.TexImage2D && f.TexParameteri &&
               f.GetTexLevelParameteriv && f.ReadPixels && f.PixelStorei && f.ReadBuffer && f.TexImage3D &&
               f.BindBuffer && f.GenFramebuffers && f.DeleteFramebuffers && f.BindFramebuffer &&
               f.FramebufferTexture2D && f.FramebufferTextureLayer && f.CheckFramebufferStatus;
    if (!f.loaded) return nullptr;
  }
  return &f;
}

// Makes the session's context current for one call when it is not (see the file comment).
class ContextScope {
 public:
  explicit ContextScope(const Session& session) : session_(session) {
    previousContext_ = glXGetCurrentContext();
    if (previousContext_ == session.context) {
      ok_ = true;
      return;
    }
    previousDisplay_ = glXGetCurrentDisplay();
    previousDraw_ = glXGetCurrentDrawable();
    previousRead_ = glXGetCurrentReadDrawable();
    ok_ = glXMakeCurrent(session.display, session.drawable, session.context) == True;
    switched_ = ok_;
  }
  ~ContextScope() {
    if (!switched_) return;
    if (previousContext_) {
      glXMakeContextCurrent(previousDisplay_, previousDraw_, previousRead_, previousContext_);
    } else {
      glXMakeCurrent(session_.display, None, nullptr);
    }
  }
  ContextScope(const ContextScope&) = delete;
  ContextScope& operator=(const ContextScope&) = delete;
  bool ok() const { return ok_; }

 private:
  const Session& session_;
  GLXContext previousContext_ = nullptr;
  Display* previousDisplay_ = nullptr;
  GLXDrawable previousDraw_ = 0, previousRead_ = 0;
  bool ok_ = false;
  bool switched_ = false;
};

struct Format {
  int64_t internalFormat;
  GLenum format, type;
  bool depth;
  const char* name;
};

// In the runtime's order of preference (spec: xrEnumerateSwapchainFormats lists preferred first).
const Format kFormats[] = {
    {GL_SRGB8_ALPHA8, GL_RGBA, GL_UNSIGNED_BYTE, false, "GL_SRGB8_ALPHA8"},
    {GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, false, "GL_RGBA8"},
    {GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, false, "GL_RGBA16F"},
    {GL_RGB10_A2, GL_RGBA, GL_UNSIGNED_INT_2_10_10_10_REV, false, "GL_RGB10_A2"},
    {GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, true, "GL_DEPTH_COMPONENT24"},
    {GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT, true, "GL_DEPTH_COMPONENT32F"},
    {GL_DEPTH24_STENCIL8, GL_DEPTH_STENCIL, GL_UNSIGNED_INT_24_8, true, "GL_DEPTH24_STENCIL8"},
    {GL_DEPTH32F_STENCIL8, GL_DEPTH_STENCIL, GL_FLOAT_32_UNSIGNED_INT_24_8_REV, true, "GL_DEPTH32F_STENCIL8"},
    {GL_DEPTH_COMPONENT16, GL_DEPTH_COMPONENT, GL_UNSIGNED_SHORT, true, "GL_DEPTH_COMPONENT16"},
};

const Format* findFormat(int64_t format) {
  for (const Format& f : kFormats) {
    if (f.internalFormat == format) return &f;
  }
  return nullptr;
}

GLenum bindingQuery(GLenum target) {
  switch (target) {
    case GL_TEXTURE_2D_ARRAY: return GL_TEXTURE_BINDING_2D_ARRAY;
    case GL_TEXTURE_CUBE_MAP: return GL_TEXTURE_BINDING_CUBE_MAP;
    default: return GL_TEXTURE_BINDING_2D;
  }
}

// Allocates the images of a swapchain in the current context; false (and nothing left behind)
// when GL did not give textures of the asked size.
bool createTextures(const GlFunctions& f, Swapchain& swapchain, std::string& error) {
  const Format* format = findFormat(swapchain.format);
  GLint previousTexture = 0, previousUnpack = 0;
  f.GetIntegerv(bindingQuery(swapchain.target), &previousTexture);
  f.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &previousUnpack);
  f.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);  // else a null pointer means "offset 0 of that buffer"
  std::vector<GLuint> textures(swapchain.textures.size());
  f.GenTextures(GLsizei(textures.size()), textures.data());
  bool ok = true;
  for (GLuint texture : textures) {
    f.BindTexture(swapchain.target, texture);
    for (uint32_t level = 0; level < swapchain.mipCount; ++level) {
      const GLsizei w = GLsizei(std::max(1u, swapchain.width >> level));
      const GLsizei h = GLsizei(std::max(1u, swapchain.height >> level));
      if (swapchain.target == GL_TEXTURE_2D_ARRAY) {
        f.TexImage3D(GL_TEXTURE_2D_ARRAY, GLint(level), GLint(format->internalFormat), w, h,
                     GLsizei(swapchain.arraySize), 0, format->format, format->type, nullptr);
      } else if (swapchain.target == GL_TEXTURE_CUBE_MAP) {
        for (GLenum face = 0; face < 6; ++face) {
          f.TexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, GLint(level), GLint(format->internalFormat), w, h, 0,
                       format->format, format->type, nullptr);
        }
      } else {
        f.TexImage2D(GL_TEXTURE_2D, GLint(level), GLint(format->internalFormat), w, h, 0, format->format, format->type,
                     nullptr);
      }
    }
    f.TexParameteri(swapchain.target, GL_TEXTURE_MAX_LEVEL, GLint(swapchain.mipCount - 1));
    f.TexParameteri(swapchain.target, GL_TEXTURE_MIN_FILTER,
                    swapchain.mipCount > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    f.TexParameteri(swapchain.target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    // Checked by size rather than glGetError, which would also swallow the application's errors.
    GLint width = 0;
    const GLenum query =
        swapchain.target == GL_TEXTURE_CUBE_MAP ? GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X) : swapchain.target;
    f.GetTexLevelParameteriv(query, 0, GL_TEXTURE_WIDTH, &width);
    if (width != GLint(swapchain.width)) ok = false;
  }
  f.BindTexture(swapchain.target, GLuint(previousTexture));
  f.BindBuffer(GL_PIXEL_UNPACK_BUFFER, GLuint(previousUnpack));
  if (!ok) {
    f.DeleteTextures(GLsizei(textures.size()), textures.data());
    error = "GL did not allocate " + std::to_string(swapchain.width) + "x" + std::to_string(swapchain.height) + " " +
            format->name + " textures";
    return false;
  }
  std::copy(textures.begin(), textures.end(), swapchain.textures.begin());
  return true;
}

XrResult lookupSwapchain(XrSwapchain handle, Swapchain*& swapchain, Session*& session) {
  swapchain = find(runtime().swapchains, idOf(handle));
  if (!swapchain) return XR_ERROR_HANDLE_INVALID;
  Instance* instance = nullptr;
  return lookupSession(toHandle<XrSession>(swapchain->session), session, instance);
}

}  // namespace

bool isDepthFormat(int64_t format) {
  const Format* f = findFormat(format);
  return f && f->depth;
}

const char* glFormatName(int64_t format) {
  const Format* f = findFormat(format);
  return f ? f->name : "?";
}

void destroySwapchain(Swapchain& swapchain, bool explicitDestroy) {
  Runtime& rt = runtime();
  Session* session = find(rt.sessions, swapchain.session);
  // Textures are deleted in the application's context. When a parent handle is destroyed instead
  // (no GL access allowed there), they are left to the context, which frees them with itself.
  if (session && !swapchain.textures.empty()) {
    const bool current = glXGetCurrentContext() == session->context;
    if (explicitDestroy || current) {
      ContextScope scope(*session);
      const GlFunctions* f = gl();
      if (scope.ok() && f) f->DeleteTextures(GLsizei(swapchain.textures.size()), swapchain.textures.data());
    }
  }
  if (session) {
    auto& list = session->swapchains;
    list.erase(std::remove(list.begin(), list.end(), swapchain.id), list.end());
  }
  rt.swapchains.erase(swapchain.id);
}

bool readSwapchainImage(Session& session, const Swapchain& swapchain, uint32_t arrayIndex, XrRect2Di rect,
                        std::vector<uint8_t>& rgba, std::string& error) {
  if (swapchain.lastReleased < 0) {
    error = "no released image";
    return false;
  }
  if (swapchain.target == GL_TEXTURE_CUBE_MAP) {
    error = "cube map swapchains are not read back";
    return false;
  }
  ContextScope scope(session);
  if (!scope.ok()) {
    error = "cannot make the session's GLX context current";
    return false;
  }
  const GlFunctions* f = gl();
  if (!f) {
    error = "GL entry points not found through glXGetProcAddressARB";
    return false;
  }
  const GLuint texture = swapchain.textures[size_t(swapchain.lastReleased)];
  GLint previousRead = 0, previousPack = 0, alignment = 4, rowLength = 0, skipRows = 0, skipPixels = 0;
  f->GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previousRead);
  f->GetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &previousPack);
  f->GetIntegerv(GL_PACK_ALIGNMENT, &alignment);
  f->GetIntegerv(GL_PACK_ROW_LENGTH, &rowLength);
  f->GetIntegerv(GL_PACK_SKIP_ROWS, &skipRows);
  f->GetIntegerv(GL_PACK_SKIP_PIXELS, &skipPixels);
  GLuint framebuffer = 0;
  f->GenFramebuffers(1, &framebuffer);
  f->BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  if (swapchain.target == GL_TEXTURE_2D_ARRAY) {
    f->FramebufferTextureLayer(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, texture, 0, GLint(arrayIndex));
  } else {
    f->FramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  }
  f->ReadBuffer(GL_COLOR_ATTACHMENT0);
  const GLenum status = f->CheckFramebufferStatus(GL_READ_FRAMEBUFFER);
  bool ok = status == GL_FRAMEBUFFER_COMPLETE;
  if (ok) {
    f->BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    f->PixelStorei(GL_PACK_ALIGNMENT, 1);
    f->PixelStorei(GL_PACK_ROW_LENGTH, 0);
    f->PixelStorei(GL_PACK_SKIP_ROWS, 0);
    f->PixelStorei(GL_PACK_SKIP_PIXELS, 0);
    const size_t w = size_t(rect.extent.width), h = size_t(rect.extent.height);
    std::vector<uint8_t> bottomUp(w * h * 4);
    f->ReadPixels(rect.offset.x, rect.offset.y, GLsizei(w), GLsizei(h), GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    // GL's image origin is the bottom-left corner (spec, XrSwapchainImageOpenGLKHR); PNG rows go
    // top first.
    rgba.resize(w * h * 4);
    for (size_t y = 0; y < h; ++y) std::memcpy(&rgba[y * w * 4], &bottomUp[(h - 1 - y) * w * 4], w * 4);
    f->PixelStorei(GL_PACK_ALIGNMENT, alignment);
    f->PixelStorei(GL_PACK_ROW_LENGTH, rowLength);
    f->PixelStorei(GL_PACK_SKIP_ROWS, skipRows);
    f->PixelStorei(GL_PACK_SKIP_PIXELS, skipPixels);
    f->BindBuffer(GL_PIXEL_PACK_BUFFER, GLuint(previousPack));
  } else {
    error = "read framebuffer incomplete (status 0x" + std::to_string(status) + ")";
  }
  f->BindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(previousRead));
  f->DeleteFramebuffers(1, &framebuffer);
  return ok;
}

// ---- entry points --------------------------------------------------------------------------

XrResult EnumerateSwapchainFormats(XrSession handle, uint32_t capacity, uint32_t* countOutput, int64_t* formats) {
  return guarded("xrEnumerateSwapchainFormats", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    const size_t count = sizeof(kFormats) / sizeof(kFormats[0]);
    const XrResult r = twoCall(capacity, countOutput, formats, count, [&](size_t i) {
      formats[i] = kFormats[i].internalFormat;
      return XR_SUCCESS;
    });
    return XR_FAILED(r) ? r : sessionSuccess(*session);
  });
}

XrResult CreateSwapchain(XrSession handle, const XrSwapchainCreateInfo* createInfo, XrSwapchain* swapchainOut) {
  return guarded("xrCreateSwapchain", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(createInfo, XR_TYPE_SWAPCHAIN_CREATE_INFO) || !swapchainOut) return XR_ERROR_VALIDATION_FAILURE;
    const XrSwapchainCreateInfo& info = *createInfo;
    const Format* format = findFormat(info.format);
    if (!format) return XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED;
    const XrSwapchainCreateFlags knownFlags =
        XR_SWAPCHAIN_CREATE_PROTECTED_CONTENT_BIT | XR_SWAPCHAIN_CREATE_STATIC_IMAGE_BIT;
    if (info.createFlags & ~knownFlags) return XR_ERROR_VALIDATION_FAILURE;
    if (info.createFlags & XR_SWAPCHAIN_CREATE_PROTECTED_CONTENT_BIT) return XR_ERROR_FEATURE_UNSUPPORTED;
    // A colour format cannot be a depth attachment and the other way round.
    if ((format->depth && (info.usageFlags & XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT)) ||
        (!format->depth && (info.usageFlags & XR_SWAPCHAIN_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT))) {
      return XR_ERROR_FEATURE_UNSUPPORTED;
    }
    if (info.sampleCount != 1) return XR_ERROR_FEATURE_UNSUPPORTED;  // maxSwapchainSampleCount is 1
    if (info.width == 0 || info.height == 0 || info.width > instance->script.maxViewWidth ||
        info.height > instance->script.maxViewHeight || info.arraySize == 0 || info.mipCount == 0 ||
        (info.faceCount != 1 && info.faceCount != 6) ||
        (info.faceCount == 6 && (info.arraySize != 1 || info.width != info.height))) {
      return XR_ERROR_VALIDATION_FAILURE;
    }
    uint32_t maxMips = 1;
    while ((std::max(info.width, info.height) >> maxMips) > 0) ++maxMips;
    if (info.mipCount > maxMips) return XR_ERROR_VALIDATION_FAILURE;

    auto swapchain = std::make_unique<Swapchain>();
    swapchain->session = session->id;
    swapchain->createFlags = info.createFlags;
    swapchain->usageFlags = info.usageFlags;
    swapchain->format = info.format;
    swapchain->width = info.width;
    swapchain->height = info.height;
    swapchain->arraySize = info.arraySize;
    swapchain->faceCount = info.faceCount;
    swapchain->mipCount = info.mipCount;
    swapchain->target = info.faceCount == 6  ? GL_TEXTURE_CUBE_MAP
                        : info.arraySize > 1 ? GL_TEXTURE_2D_ARRAY
                                             : GL_TEXTURE_2D;
    swapchain->textures.assign((info.createFlags & XR_SWAPCHAIN_CREATE_STATIC_IMAGE_BIT) ? 1 : 3, 0);
    {
      ContextScope scope(*session);
      if (!scope.ok()) {
        logError("xrCreateSwapchain", "cannot make the session's GLX context current");
        return XR_ERROR_RUNTIME_FAILURE;
      }
      const GlFunctions* f = gl();
      if (!f) {
        logError("xrCreateSwapchain", "GL entry points not found through glXGetProcAddressARB");
        return XR_ERROR_RUNTIME_FAILURE;
      }
      std::string error;
      if (!createTextures(*f, *swapchain, error)) {
        logError("xrCreateSwapchain", error);
        return XR_ERROR_RUNTIME_FAILURE;
      }
    }
    Runtime& rt = runtime();
    swapchain->id = rt.nextId++;
    session->swapchains.push_back(swapchain->id);
    *swapchainOut = toHandle<XrSwapchain>(swapchain->id);
    rt.swapchains.emplace(swapchain->id, std::move(swapchain));
    return sessionSuccess(*session);
  });
}

XrResult DestroySwapchain(XrSwapchain handle) {
  return guarded("xrDestroySwapchain", [&] {
    Swapchain* swapchain = find(runtime().swapchains, idOf(handle));
    if (!swapchain) return XR_ERROR_HANDLE_INVALID;
    destroySwapchain(*swapchain, true);
    return XR_SUCCESS;
  });
}

XrResult EnumerateSwapchainImages(XrSwapchain handle, uint32_t capacity, uint32_t* countOutput,
                                  XrSwapchainImageBaseHeader* images) {
  return guarded("xrEnumerateSwapchainImages", [&] {
    Swapchain* swapchain = nullptr;
    Session* session = nullptr;
    if (XrResult r = lookupSwapchain(handle, swapchain, session); XR_FAILED(r)) return r;
    auto* gl = reinterpret_cast<XrSwapchainImageOpenGLKHR*>(images);
    const XrResult r = twoCall(capacity, countOutput, images, swapchain->textures.size(), [&](size_t i) {
      if (gl[i].type != XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR) return XR_ERROR_VALIDATION_FAILURE;
      gl[i].image = swapchain->textures[i];
      return XR_SUCCESS;
    });
    return XR_FAILED(r) ? r : sessionSuccess(*session);
  });
}

// Spec 10.1.3: images go acquired -> waited -> released, oldest first; at most all of them
// acquired at once, and a static swapchain's one image only once.
XrResult AcquireSwapchainImage(XrSwapchain handle, const XrSwapchainImageAcquireInfo* acquireInfo, uint32_t* index) {
  return guarded("xrAcquireSwapchainImage", [&] {
    Swapchain* swapchain = nullptr;
    Session* session = nullptr;
    if (XrResult r = lookupSwapchain(handle, swapchain, session); XR_FAILED(r)) return r;
    if (acquireInfo && acquireInfo->type != XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO) return XR_ERROR_VALIDATION_FAILURE;
    if (!index) return XR_ERROR_VALIDATION_FAILURE;
    if (swapchain->acquired.size() + swapchain->waited.size() >= swapchain->textures.size()) {
      return XR_ERROR_CALL_ORDER_INVALID;
    }
    if ((swapchain->createFlags & XR_SWAPCHAIN_CREATE_STATIC_IMAGE_BIT) && swapchain->acquireCount > 0) {
      return XR_ERROR_CALL_ORDER_INVALID;
    }
    const uint32_t image = swapchain->nextImage;
    swapchain->nextImage = (image + 1) % uint32_t(swapchain->textures.size());
    swapchain->acquired.push_back(image);
    ++swapchain->acquireCount;
    *index = image;
    return sessionSuccess(*session);
  });
}

XrResult WaitSwapchainImage(XrSwapchain handle, const XrSwapchainImageWaitInfo* waitInfo) {
  return guarded("xrWaitSwapchainImage", [&] {
    Swapchain* swapchain = nullptr;
    Session* session = nullptr;
    if (XrResult r = lookupSwapchain(handle, swapchain, session); XR_FAILED(r)) return r;
    if (!hasType(waitInfo, XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO)) return XR_ERROR_VALIDATION_FAILURE;
    if (swapchain->acquired.empty()) return XR_ERROR_CALL_ORDER_INVALID;
    // The images are ready at once (the application's own GL queue orders the work), so the
    // timeout never expires.
    swapchain->waited.push_back(swapchain->acquired.front());
    swapchain->acquired.pop_front();
    return sessionSuccess(*session);
  });
}

XrResult ReleaseSwapchainImage(XrSwapchain handle, const XrSwapchainImageReleaseInfo* releaseInfo) {
  return guarded("xrReleaseSwapchainImage", [&] {
    Swapchain* swapchain = nullptr;
    Session* session = nullptr;
    if (XrResult r = lookupSwapchain(handle, swapchain, session); XR_FAILED(r)) return r;
    if (releaseInfo && releaseInfo->type != XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO) return XR_ERROR_VALIDATION_FAILURE;
    if (swapchain->waited.empty()) return XR_ERROR_CALL_ORDER_INVALID;
    swapchain->lastReleased = swapchain->waited.front();
    swapchain->waited.pop_front();
    return sessionSuccess(*session);
  });
}

}  // namespace vvrt::xrrt
