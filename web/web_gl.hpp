#pragma once
/// \file web_gl.hpp
/// The renderer's GL context in the page: a WebGL2 context of a canvas, whose entry
/// points the renderer loads by name as it does from OSMesa, EGL or GLFW.

#include "gl_context.hpp"

#include <string>

namespace staples::web {

class WebGlContext : public render::GlContext {
public:
    /// A WebGL2 context of the canvas `selector` (e.g. "#scene"); throws
    /// std::runtime_error when the browser has no WebGL2.
    explicit WebGlContext(const std::string& selector);
    void make_current() override;
    render::GlLoader loader() const override;
    std::string backend() const override { return "webgl2"; }

private:
    int handle_ = 0;
};

/// Copies the colour texture `texture` (a renderer's frame, width x height) onto the
/// canvas, which must have the same size.
void show_texture(unsigned texture, int width, int height);

}  // namespace staples::web
