#include "glfw_context.hpp"

#include <GLFW/glfw3.h>

namespace staples::ui {
namespace {

// glfwGetProcAddress returns a function pointer type; the renderer's loader returns void*.
void* glfw_loader(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

}  // namespace

void GlfwContext::make_current() {
    if (glfwGetCurrentContext() != window_) glfwMakeContextCurrent(window_);
}

render::GlLoader GlfwContext::loader() const { return &glfw_loader; }

}  // namespace staples::ui
