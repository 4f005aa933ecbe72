#pragma once
/// \file gl_program.hpp
/// Compiling and linking a GLSL program from embedded vertex and fragment sources.

#include "gl_functions.hpp"

namespace staples::render {

/// Builds a program from GLSL 3.30 sources; throws std::runtime_error with the driver's
/// log when a stage does not compile or the program does not link.
GLuint link_program(const GlFunctions& gl, const char* vertex_source, const char* fragment_source,
                    const char* program_name);

}  // namespace staples::render
