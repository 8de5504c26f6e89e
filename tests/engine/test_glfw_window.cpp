// ctest-labels: gl window
// A real GLFW window (under a private Xvfb when DISPLAY is unset): it opens with a core
// context, clears, reads back its back and front buffers, swaps, and closes. Without a display,
// creation is an error value that says so, not a crash.
#include <gtest/gtest.h>

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <dlfcn.h>

#include <GLFW/glfw3.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>

// From GLFW/glfw3native.h (GLFW_EXPOSE_NATIVE_X11), declared here because that header also
// wants Xrandr's headers (libxrandr-dev), which nothing else needs.
extern "C" Display* glfwGetX11Display(void);
extern "C" Window glfwGetX11Window(GLFWwindow* window);

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/lsan_mesa.h"

namespace vvrt::gl {
namespace {

using test::ScopedEnv;

// The window's colour buffer `buffer` (GL_BACK or GL_FRONT) as RGBA8; GL's row order.
std::vector<std::uint8_t> readBuffer(GLenum buffer, glm::ivec2 size) {
  std::vector<std::uint8_t> rgba(std::size_t(size.x) * std::size_t(size.y) * 4u);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(buffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, size.x, size.y, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  return rgba;
}

std::size_t countOther(const std::vector<std::uint8_t>& rgba, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < rgba.size(); i += 4) {
    n += (rgba[i] != r || rgba[i + 1] != g || rgba[i + 2] != b) ? 1 : 0;
  }
  return n;
}

// What the X server shows in the window, as 0xRRGGBB pixels (row 0 at the top). Xlib is
// already loaded by GLFW; it is looked up rather than linked so that the tests need no X11
// link line. Empty when the lookup or XGetImage fails.
std::vector<unsigned long> windowPixelsOnServer(GLFWwindow* window, glm::ivec2 size) {
  using XGetImageFn = XImage* (*)(Display*, Drawable, int, int, unsigned, unsigned, unsigned long, int);
  using XSyncFn = int (*)(Display*, Bool);
  const auto getImage = reinterpret_cast<XGetImageFn>(dlsym(RTLD_DEFAULT, "XGetImage"));
  const auto sync = reinterpret_cast<XSyncFn>(dlsym(RTLD_DEFAULT, "XSync"));
  if (getImage == nullptr || sync == nullptr) return {};
  Display* display = glfwGetX11Display();
  sync(display, False);  // the swap's XPutImage has reached the server
  XImage* image =
      getImage(display, glfwGetX11Window(window), 0, 0, unsigned(size.x), unsigned(size.y), AllPlanes, ZPixmap);
  if (image == nullptr) return {};
  std::vector<unsigned long> pixels;
  for (int y = 0; y < size.y; ++y) {
    for (int x = 0; x < size.x; ++x) pixels.push_back(XGetPixel(image, x, y) & 0xFFFFFFul);
  }
  XDestroyImage(image);
  return pixels;
}

class GlfwWindow : public test::DisplayTest {};

TEST_F(GlfwWindow, OpensClearsReadsBackSwapsAndCloses) {
  constexpr std::uint8_t r = 51, g = 102, b = 204;  // exact in 8 bits
  for (int round = 0; round < 2; ++round) {         // the second checks GLFW re-initialises cleanly
    std::string error;
    ContextOptions options;
    options.kind = ContextKind::Glfw;
    options.size = {64, 48};
    options.title = "vvrt test";
    auto context = createContext(options, error);
    ASSERT_NE(context, nullptr) << error;
    EXPECT_EQ(context->kindName(), "glfw");
    const GlInfo& info = context->info();
    if (round == 0) std::cout << "GLFW GL: " << info.toString() << "\n";
    EXPECT_TRUE(info.coreProfile);
    EXPECT_GE(info.major * 10 + info.minor, 33);
    const glm::ivec2 size = context->framebufferSize();
    EXPECT_EQ(size, glm::ivec2(64, 48));

    context->pollEvents();
    glViewport(0, 0, size.x, size.y);
    glClearColor(r / 255.0f, g / 255.0f, b / 255.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    EXPECT_EQ(countOther(readBuffer(GL_BACK, size), r, g, b), 0u);
    context->swapBuffers();
    glFinish();
    // After the swap the frame is on screen: ask the X server.
    auto* glfw = dynamic_cast<GlfwContext*>(context.get());
    ASSERT_NE(glfw, nullptr);
    const std::vector<unsigned long> shown = windowPixelsOnServer(glfw->window(), size);
    ASSERT_EQ(shown.size(), std::size_t(size.x) * std::size_t(size.y));
    const unsigned long expected = (unsigned long)r << 16 | (unsigned long)g << 8 | b;
    std::size_t wrong = 0;
    for (unsigned long pixel : shown) wrong += pixel != expected ? 1 : 0;
    EXPECT_EQ(wrong, 0u) << "first pixel on the server: " << std::hex << shown[0];
    // GL_FRONT should hold the same frame, but Mesa's software GLX (drisw) keeps no front
    // buffer copy: it reads zeros there. Reported, not asserted.
    const std::size_t frontWrong = countOther(readBuffer(GL_FRONT, size), r, g, b);
    if (round == 0 && frontWrong != 0) {
      std::cout << "note: glReadPixels(GL_FRONT) after the swap differs in " << frontWrong << " pixels on "
                << info.renderer << " (driver keeps no front copy)\n";
    }
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    context->pollEvents();
    EXPECT_FALSE(context->shouldClose());
    context.reset();  // destroys the window and terminates GLFW
  }
}

TEST(GlfwNoDisplay, CreationFailsWithMessageNamingTheDisplay) {
  for (const char* display : {":99x", static_cast<const char*>(nullptr)}) {
    ScopedEnv env("DISPLAY", display);
    std::string error;
    auto context = createContext(ContextKind::Glfw, {64, 48}, "no display", error);
    EXPECT_EQ(context, nullptr);
    EXPECT_NE(error.find("display"), std::string::npos) << error;
    std::cout << "DISPLAY=" << (display ? display : "(unset)") << ": " << error << "\n";
  }
}

}  // namespace
}  // namespace vvrt::gl
