#pragma once
/// \file glfw_context.hpp
/// The GL context of a GLFW window as a render::GlContext, so the same SceneRenderer
/// that draws headless frames draws the viewer's scene (into its own framebuffer).

#include "gl_context.hpp"

struct GLFWwindow;

namespace staples::ui {

/// The window's context; entry points come from glfwGetProcAddress.
class GlfwContext : public render::GlContext {
public:
    explicit GlfwContext(GLFWwindow* window) : window_(window) {}
    void make_current() override;
    render::GlLoader loader() const override;
    std::string backend() const override { return "glfw"; }

private:
    GLFWwindow* window_;
};

}  // namespace staples::ui
