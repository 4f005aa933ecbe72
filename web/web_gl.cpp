#include "web_gl.hpp"

#include <GLES3/gl3.h>
#include <emscripten/html5.h>

#include <cstring>
#include <stdexcept>

// WebGL2 cannot map buffers, and emscripten's GLES3 layer has no glMapBufferRange without
// -sFULL_ES3. The renderer maps only in read_back(), which the page never calls: its
// frames stay on the GPU and are copied onto the canvas (show_texture), and a screenshot
// is the canvas's own (canvas.toBlob). These stand in for the two entry points.
extern "C" {
void* glMapBufferRange(GLenum, GLintptr, GLsizeiptr, GLbitfield) { return nullptr; }
GLboolean glUnmapBuffer(GLenum) { return GL_FALSE; }
}

namespace staples::web {
namespace {

// Every entry point of the renderer's table (gl_functions.hpp), linked statically from
// emscripten's WebGL2 library and found by name.
void* lookup(const char* name) {
#define STAPLES_GL_LOOKUP(type, member) \
    if (std::strcmp(name, "gl" #member) == 0) return reinterpret_cast<void*>(&gl##member);
    STAPLES_GL_FUNCTIONS(STAPLES_GL_LOOKUP)
#undef STAPLES_GL_LOOKUP
    return nullptr;
}

}  // namespace

WebGlContext::WebGlContext(const std::string& selector) {
    EmscriptenWebGLContextAttributes attributes;
    emscripten_webgl_init_context_attributes(&attributes);
    attributes.majorVersion = 2;
    attributes.minorVersion = 0;
    attributes.alpha = false;
    attributes.depth = false;
    attributes.stencil = false;
    attributes.antialias = false;             // the capsule shader anti-aliases its edges itself
    attributes.preserveDrawingBuffer = true;  // so that a screenshot (canvas.toBlob) sees the frame
    handle_ = static_cast<int>(emscripten_webgl_create_context(selector.c_str(), &attributes));
    if (handle_ <= 0) throw std::runtime_error("this browser gives the page no WebGL2 context");
    make_current();
}

void WebGlContext::make_current() { emscripten_webgl_make_context_current(handle_); }

render::GlLoader WebGlContext::loader() const { return &lookup; }

void show_texture(unsigned texture, int width, int height) {
    static GLuint framebuffer = 0;
    if (framebuffer == 0) glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    // The texture's first row is the bottom of the image, as the canvas's is.
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
}

}  // namespace staples::web

namespace staples::render {

std::string gl_renderer_name(const GlFunctions& gl) {
    const auto* name = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));
    return name != nullptr ? name : "unknown";
}

}  // namespace staples::render
