#pragma once
/// \file context_egl.hpp
/// EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless): no display, no
/// window, no pbuffer; works without /dev/dri on llvmpipe and reaches a GPU where there is one.

#include "gl_context.hpp"

namespace staples::render {

/// An EGL desktop-GL core 3.3 context made current with no surface.
class EglContext final : public GlContext {
public:
    /// Creates and makes current the context; throws std::runtime_error on failure.
    EglContext();
    ~EglContext() override;
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    void make_current() override;
    GlLoader loader() const override;
    std::string backend() const override { return "egl"; }

private:
    void* display_ = nullptr;  // EGLDisplay
    void* context_ = nullptr;  // EGLContext
};

}  // namespace staples::render
