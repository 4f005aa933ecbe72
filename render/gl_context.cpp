#include "gl_context.hpp"

#include "context_egl.hpp"
#include "context_osmesa.hpp"

#include <stdexcept>

namespace staples::render {

std::unique_ptr<GlContext> make_gl_context(const std::string& backend) {
    if (backend == "osmesa") return std::make_unique<OsmesaContext>();
    if (backend == "egl") return std::make_unique<EglContext>();
    if (backend != "auto") throw std::runtime_error("unknown GL backend '" + backend + "' (osmesa, egl, auto)");
    std::string egl_reason;
    try {
        return std::make_unique<EglContext>();
    } catch (const std::runtime_error& error) {
        egl_reason = error.what();
    }
    try {
        return std::make_unique<OsmesaContext>();
    } catch (const std::runtime_error& error) {
        throw std::runtime_error("no headless GL context: egl: " + egl_reason + "; osmesa: " + error.what());
    }
}

std::string gl_renderer_name(const GlFunctions& gl) {
    const auto* name = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));
    return name != nullptr ? name : "unknown";
}

}  // namespace staples::render
