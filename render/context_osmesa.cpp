#include "context_osmesa.hpp"

#include <GL/osmesa.h>

#include <stdexcept>

namespace staples::render {
namespace {

constexpr int default_buffer_side = 16;

void* osmesa_proc_address(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

}  // namespace

OsmesaContext::OsmesaContext() : buffer_(4 * default_buffer_side * default_buffer_side) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesaCreateContextAttribs (core 3.3) failed");
    make_current();
}

OsmesaContext::~OsmesaContext() { OSMesaDestroyContext(static_cast<OSMesaContext>(context_)); }

void OsmesaContext::make_current() {
    if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE, default_buffer_side,
                           default_buffer_side))
        throw std::runtime_error("OSMesaMakeCurrent failed");
}

GlLoader OsmesaContext::loader() const { return &osmesa_proc_address; }

}  // namespace staples::render
