#include "gl_functions.hpp"

#include <stdexcept>
#include <string>

namespace staples::render {

GlFunctions load_gl_functions(GlLoader loader) {
    GlFunctions gl;
#define STAPLES_GL_LOAD(type, name)                       \
    gl.name = reinterpret_cast<type>(loader("gl" #name)); \
    if (gl.name == nullptr) throw std::runtime_error("OpenGL context lacks gl" #name);
    STAPLES_GL_FUNCTIONS(STAPLES_GL_LOAD)
#undef STAPLES_GL_LOAD
    return gl;
}

}  // namespace staples::render
