#include "egl_context.h"

#include <dlfcn.h>
#include <epoxy/egl.h>

#include <map>
#include <mutex>

#include "facies/core/error.h"

namespace facies::internal {
namespace {

// eglInitialize and eglTerminate are not reference counted (EGL 1.5): the display is one per
// process, so terminating it for one context would break every other (a renderer made and
// dropped while another lives: kAuto probing the driver does exactly that). Count them here.
std::mutex display_mutex;
std::map<EGLDisplay, int> display_users;

bool InitializeDisplay(EGLDisplay display) {
  std::lock_guard lock(display_mutex);
  EGLint major = 0, minor = 0;
  if (display_users[display] == 0 && !eglInitialize(display, &major, &minor)) {
    display_users.erase(display);
    return false;
  }
  ++display_users[display];
  return true;
}

void ReleaseDisplay(EGLDisplay display) {
  std::lock_guard lock(display_mutex);
  if (--display_users[display] == 0) {
    eglTerminate(display);
    display_users.erase(display);
  }
}

std::string EglErrorText() {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%04x", eglGetError());
  return buffer;
}

}  // namespace

EglContext::EglContext() {
  // libepoxy aborts the process when it cannot load libEGL: look first, so that a machine
  // without it gets an error (and kAuto the CPU rasterizer).
  if (void* egl = dlopen("libEGL.so.1", RTLD_LAZY | RTLD_LOCAL)) {
    dlclose(egl);
  } else {
    throw Error(
        "no EGL library (libEGL.so.1) for OpenGL rendering; install libegl1 and Mesa "
        "(libegl-mesa0, libgl1-mesa-dri) or a GPU driver, or render with --backend cpu");
  }
  // Surfaceless rendering needs no window system: Mesa offers it on GPUs and on llvmpipe.
  EGLDisplay display = EGL_NO_DISPLAY;
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
    display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display == EGL_NO_DISPLAY || !InitializeDisplay(display)) {
    throw Error("no EGL display for offscreen rendering (EGL error " + EglErrorText() +
                "); install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri) or a GPU driver");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    const std::string error = EglErrorText();
    ReleaseDisplay(display);
    throw Error("EGL cannot bind the OpenGL API (error " + error + ")");
  }
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  eglChooseConfig(display, config_attributes, &config, 1, &count);
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                       3,
                                       EGL_CONTEXT_MINOR_VERSION,
                                       3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  EGLContext context = eglCreateContext(display, count > 0 ? config : EGL_NO_CONFIG_KHR,
                                        EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) {
    ReleaseDisplay(display);
    throw Error("no OpenGL 3.3 core context (EGL error " + EglErrorText() + ")");
  }
  display_ = display;
  context_ = context;
  MakeCurrent();
}

EglContext::~EglContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  ReleaseDisplay(display_);
}

void EglContext::MakeCurrent() const {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    throw Error("cannot make the EGL context current (error " + EglErrorText() + ")");
  }
}

}  // namespace facies::internal
