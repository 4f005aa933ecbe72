#include "gl_program.hpp"

#include <stdexcept>
#include <string>

namespace staples::render {
namespace {

GLuint compile_stage(const GlFunctions& gl, GLenum stage, const char* source, const std::string& name) {
    const GLuint shader = gl.CreateShader(stage);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint compiled = GL_FALSE;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &compiled);
    if (compiled != GL_TRUE) {
        char log[2048] = {};
        gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
        gl.DeleteShader(shader);
        throw std::runtime_error("shader " + name + " does not compile: " + log);
    }
    return shader;
}

}  // namespace

GLuint link_program(const GlFunctions& gl, const char* vertex_source, const char* fragment_source,
                    const char* program_name) {
    const std::string name = program_name;
    const GLuint vertex = compile_stage(gl, GL_VERTEX_SHADER, vertex_source, name + ".vert");
    const GLuint fragment = compile_stage(gl, GL_FRAGMENT_SHADER, fragment_source, name + ".frag");
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vertex);
    gl.AttachShader(program, fragment);
    gl.LinkProgram(program);
    gl.DeleteShader(vertex);
    gl.DeleteShader(fragment);
    GLint linked = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &linked);
    if (linked != GL_TRUE) {
        char log[2048] = {};
        gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
        gl.DeleteProgram(program);
        throw std::runtime_error("program " + name + " does not link: " + log);
    }
    return program;
}

}  // namespace staples::render
