#include "context_egl.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace staples::render {
namespace {

void* egl_proc_address(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

bool has_extension(const char* list, const char* name) {
    if (list == nullptr) return false;
    const std::size_t length = std::strlen(name);
    for (const char* at = std::strstr(list, name); at != nullptr; at = std::strstr(at + 1, name)) {
        const bool starts = at == list || at[-1] == ' ';
        const bool ends = at[length] == '\0' || at[length] == ' ';
        if (starts && ends) return true;
    }
    return false;
}

[[noreturn]] void fail(const std::string& what) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
    throw std::runtime_error(what + " failed (EGL error " + code + ")");
}

}  // namespace

EglContext::EglContext() {
    const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client_extensions, "EGL_MESA_platform_surfaceless"))
        throw std::runtime_error("EGL lacks EGL_MESA_platform_surfaceless");
    EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) fail("eglGetPlatformDisplay(surfaceless)");
    if (!eglInitialize(display, nullptr, nullptr)) fail("eglInitialize");
    display_ = display;
    if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(OpenGL)");

    // EGL_SURFACE_TYPE defaults to windows, which the surfaceless platform has none of.
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                        EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display, config_attributes, &config, 1, &count) || count < 1) {
        const char* display_extensions = eglQueryString(display, EGL_EXTENSIONS);
        if (!has_extension(display_extensions, "EGL_KHR_no_config_context")) fail("eglChooseConfig(OpenGL, pbuffer)");
        config = EGL_NO_CONFIG_KHR;
    }
    const EGLint context_attributes[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) fail("eglCreateContext(core 3.3)");
    make_current();
}

EglContext::~EglContext() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    // No eglTerminate: the surfaceless display is shared by every context of the
    // process, and terminating it would invalidate the others.
    eglDestroyContext(display_, context_);
}

void EglContext::make_current() {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) fail("eglMakeCurrent(no surface)");
}

GlLoader EglContext::loader() const { return &egl_proc_address; }

}  // namespace staples::render
