#pragma once
/// \file context_osmesa.hpp
/// Mesa's off-screen software context (libOSMesa), core profile 3.3.

#include "gl_context.hpp"

#include <vector>

namespace staples::render {

/// An OSMesa core-profile context bound to a tiny buffer of its own; drawing goes to
/// the renderer's framebuffer object, so the buffer's size does not limit the image.
class OsmesaContext final : public GlContext {
public:
    /// Creates and makes current the context; throws std::runtime_error on failure.
    OsmesaContext();
    ~OsmesaContext() override;
    OsmesaContext(const OsmesaContext&) = delete;
    OsmesaContext& operator=(const OsmesaContext&) = delete;

    void make_current() override;
    GlLoader loader() const override;
    std::string backend() const override { return "osmesa"; }

private:
    void* context_ = nullptr;            // OSMesaContext
    std::vector<unsigned char> buffer_;  // the default framebuffer OSMesa insists on
};

}  // namespace staples::render
