// The one include of OpenXR's platform header with the Xlib + OpenGL bindings
// (XrGraphicsBindingOpenGLXlibKHR, XrSwapchainImageOpenGLKHR, xrGetOpenGLGraphicsRequirementsKHR)
// and the X11/GLX types it names. Xlib's macros that collide with ordinary names are undone
// afterwards; GL/gl.h comes along with GLX, so never include this next to glad (xr/ makes no GL
// calls anyway: engine/gl does).
#pragma once

#include <GL/glx.h>
#include <X11/Xlib.h>

#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <openxr/openxr.h>
#include <openxr/openxr_platform.h>

#undef None
#undef Bool
#undef Status
#undef Success
#undef Always
#undef True
#undef False
