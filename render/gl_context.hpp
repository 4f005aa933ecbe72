#pragma once
/// \file gl_context.hpp
/// A headless OpenGL 3.3 core context (OSMesa or EGL surfaceless) that the renderer
/// draws in through its own framebuffer object.

#include "gl_functions.hpp"

#include <memory>
#include <string>

namespace staples::render {

/// An offscreen OpenGL context; the renderer never touches its default framebuffer.
class GlContext {
public:
    virtual ~GlContext() = default;
    /// Makes this context current on the calling thread (again after another context was).
    virtual void make_current() = 0;
    /// Looks up GL entry points of this backend; valid while this context is current.
    virtual GlLoader loader() const = 0;
    /// "osmesa" or "egl".
    virtual std::string backend() const = 0;
};

/// Creates a context of the named backend: "osmesa", "egl", or "auto" (EGL first, since
/// that is also how a GPU is reached, then OSMesa). Throws std::runtime_error when none
/// can be created, with the reason of each backend tried.
std::unique_ptr<GlContext> make_gl_context(const std::string& backend);

/// The GL_RENDERER string of the current context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
std::string gl_renderer_name(const GlFunctions& gl);

}  // namespace staples::render
