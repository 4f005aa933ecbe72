#include "scene_renderer.hpp"

#include "capsule_instances.hpp"
#include "gl_program.hpp"
#include "overlay_geometry.hpp"
#include "view_transform.hpp"

#include "capsule_frag.hpp"
#include "capsule_vert.hpp"
#include "overlay_frag.hpp"
#include "overlay_vert.hpp"
#include "yuv_frag.hpp"
#include "yuv_vert.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace staples::render {
namespace {

void* attribute_offset(std::size_t bytes) { return reinterpret_cast<void*>(bytes); }

void check_gl(const GlFunctions& gl, const char* where) {
    const GLenum error = gl.GetError();
    if (error != GL_NO_ERROR)
        throw std::runtime_error(std::string("OpenGL error 0x") + std::to_string(error) + " in " + where);
}

}  // namespace

SceneRenderer::SceneRenderer(GlContext& context, int width, int height, const SceneStyle& style)
    : context_(context), width_(width), height_(height), style_(style) {
    if (width <= 0 || height <= 0) throw std::runtime_error("frame size must be positive");
    context_.make_current();
    gl_ = load_gl_functions(context_.loader());
    gl_renderer_ = gl_renderer_name(gl_);
    create_framebuffer();
    create_capsule_pipeline();
    if (style_.overlay) create_overlay_pipeline();
    check_gl(gl_, "renderer set-up");
}

SceneRenderer::~SceneRenderer() {
    context_.make_current();
    gl_.DeleteTextures(1, &yuv_texture_);
    gl_.DeleteFramebuffers(1, &yuv_framebuffer_);
    gl_.DeleteVertexArrays(1, &yuv_vertex_array_);
    gl_.DeleteProgram(yuv_program_);
    gl_.DeleteTextures(1, &atlas_texture_);
    gl_.DeleteBuffers(1, &overlay_buffer_);
    gl_.DeleteVertexArrays(1, &overlay_vertex_array_);
    gl_.DeleteProgram(overlay_program_);
    gl_.DeleteBuffers(1, &capsule_buffer_);
    gl_.DeleteVertexArrays(1, &capsule_vertex_array_);
    gl_.DeleteProgram(capsule_program_);
    gl_.DeleteBuffers(pixel_buffer_count, pixel_buffers_);
    gl_.DeleteTextures(1, &color_texture_);
    gl_.DeleteFramebuffers(1, &framebuffer_);
}

void SceneRenderer::create_framebuffer() {
    // A texture rather than a renderbuffer: a window in the same context can show the
    // frame straight from it (color_texture()), with no read-back.
    gl_.GenTextures(1, &color_texture_);
    gl_.BindTexture(GL_TEXTURE_2D, color_texture_);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl_.BindTexture(GL_TEXTURE_2D, 0);
    gl_.GenFramebuffers(1, &framebuffer_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_texture_, 0);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("framebuffer of " + std::to_string(width_) + "x" + std::to_string(height_) +
                                 " is not complete");
    gl_.GenBuffers(pixel_buffer_count, pixel_buffers_);
    for (const GLuint buffer : pixel_buffers_) {
        gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, buffer);
        gl_.BufferData(GL_PIXEL_PACK_BUFFER, GLsizeiptr(std::size_t(4) * width_ * height_), nullptr, GL_STREAM_READ);
    }
    gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
}

void SceneRenderer::create_capsule_pipeline() {
    capsule_program_ = link_program(gl_, capsule_vert_source, capsule_frag_source, "capsule");
    gl_.GenVertexArrays(1, &capsule_vertex_array_);
    gl_.BindVertexArray(capsule_vertex_array_);
    gl_.GenBuffers(1, &capsule_buffer_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, capsule_buffer_);
    constexpr auto stride = GLsizei(sizeof(CapsuleInstance));
    const auto attribute = [&](GLuint location, GLint size, std::size_t offset) {
        gl_.EnableVertexAttribArray(location);
        gl_.VertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, stride, attribute_offset(offset));
        gl_.VertexAttribDivisor(location, 1);
    };
    for (GLuint rod = 0; rod < 3; ++rod) attribute(rod, 4, offsetof(CapsuleInstance, axes) + rod * 4 * sizeof(float));
    attribute(3, 3, offsetof(CapsuleInstance, own));
    attribute(4, 4, offsetof(CapsuleInstance, fill));
    attribute(5, 4, offsetof(CapsuleInstance, edge));
}

void SceneRenderer::create_overlay_pipeline() {
    const float font_pixels = std::clamp(overlay_font_pixels(width_, height_) * style_.overlay_scale, 8.0f, 96.0f);
    atlas_ = std::make_unique<GlyphAtlas>(default_font_file(), font_pixels);
    overlay_program_ = link_program(gl_, overlay_vert_source, overlay_frag_source, "overlay");
    gl_.GenVertexArrays(1, &overlay_vertex_array_);
    gl_.BindVertexArray(overlay_vertex_array_);
    gl_.GenBuffers(1, &overlay_buffer_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, overlay_buffer_);
    constexpr auto stride = GLsizei(sizeof(OverlayVertex));
    gl_.EnableVertexAttribArray(0);
    gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, attribute_offset(offsetof(OverlayVertex, x)));
    gl_.EnableVertexAttribArray(1);
    gl_.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, attribute_offset(offsetof(OverlayVertex, u)));
    gl_.EnableVertexAttribArray(2);
    gl_.VertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, attribute_offset(offsetof(OverlayVertex, red)));

    gl_.GenTextures(1, &atlas_texture_);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, atlas_texture_);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas_->width(), atlas_->height(), 0, GL_RED, GL_UNSIGNED_BYTE,
                   atlas_->coverage().data());
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void SceneRenderer::set_read_back_layout(PixelLayout layout) {
    if (pending_ != 0) throw std::logic_error("SceneRenderer::set_read_back_layout with frames waiting");
    if (layout == PixelLayout::yuv420p && !yuv_read_back_fits(width_, height_))
        throw std::invalid_argument("the yuv420p read-back needs a width divisible by 8 and a height by 4");
    layout_ = layout;
    if (layout_ == PixelLayout::yuv420p && yuv_program_ == 0) {
        context_.make_current();
        create_yuv_pipeline();
        check_gl(gl_, "yuv set-up");
    }
}

// An RGBA8 target W/4 x 3H/2: its bytes, read back, are the yuv420p planes.
void SceneRenderer::create_yuv_pipeline() {
    yuv_program_ = link_program(gl_, yuv_vert_source, yuv_frag_source, "yuv");
    gl_.GenVertexArrays(1, &yuv_vertex_array_);
    gl_.GenTextures(1, &yuv_texture_);
    gl_.BindTexture(GL_TEXTURE_2D, yuv_texture_);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_ / 4, height_ + height_ / 2, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.BindTexture(GL_TEXTURE_2D, 0);
    gl_.GenFramebuffers(1, &yuv_framebuffer_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, yuv_framebuffer_);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, yuv_texture_, 0);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("the yuv420p framebuffer is not complete");
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
}

void SceneRenderer::convert_to_yuv() {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, yuv_framebuffer_);
    gl_.Disable(GL_BLEND);
    gl_.UseProgram(yuv_program_);
    gl_.Uniform1i(gl_.GetUniformLocation(yuv_program_, "frame"), 0);
    gl_.Uniform2f(gl_.GetUniformLocation(yuv_program_, "frame_size"), float(width_), float(height_));
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, color_texture_);
    gl_.BindVertexArray(yuv_vertex_array_);
    const GLint chroma = gl_.GetUniformLocation(yuv_program_, "chroma");
    // The luma rows, then the chroma rows: each draw has one kind of fragment.
    gl_.Viewport(0, 0, width_ / 4, height_);
    gl_.Uniform1i(chroma, 0);
    gl_.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl_.Viewport(0, height_, width_ / 4, height_ / 2);
    gl_.Uniform1i(chroma, 1);
    gl_.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl_.BindTexture(GL_TEXTURE_2D, 0);
}

void SceneRenderer::draw_capsules(const Snapshot& snapshot, const std::vector<Rgba>& fill) {
    const ViewTransform view = make_view_transform(snapshot.L, width_, height_, style_.window);
    const std::vector<CapsuleInstance> capsules = build_capsule_instances(snapshot, style_, view, fill);
    gl_.UseProgram(capsule_program_);
    const double scale_x = 2.0 / (view.visible.x_max - view.visible.x_min);
    const double scale_y = 2.0 / (view.visible.y_max - view.visible.y_min);
    // plane -> clip is plane * plane_scale + plane_offset.
    gl_.Uniform2f(gl_.GetUniformLocation(capsule_program_, "plane_scale"), float(scale_x), float(scale_y));
    gl_.Uniform2f(gl_.GetUniformLocation(capsule_program_, "plane_offset"), float(-1.0 - view.visible.x_min * scale_x),
                  float(-1.0 - view.visible.y_min * scale_y));
    gl_.Uniform1f(gl_.GetUniformLocation(capsule_program_, "pixel_size"), float(1.0 / view.pixels_per_unit));
    // Window -> plane, the inverse of plane -> clip -> window (gl_FragCoord is the pixel centre).
    const double window_x = 2.0 / (width_ * scale_x), window_y = 2.0 / (height_ * scale_y);
    gl_.Uniform4f(gl_.GetUniformLocation(capsule_program_, "window_to_plane"), float(window_x), float(window_y),
                  float(view.visible.x_min), float(view.visible.y_min));
    gl_.BindVertexArray(capsule_vertex_array_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, capsule_buffer_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(capsules.size() * sizeof(CapsuleInstance)), capsules.data(),
                   GL_STREAM_DRAW);
    gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(capsules.size()));
}

void SceneRenderer::draw_overlay(const Snapshot& snapshot, const StapleColors& colors) {
    const std::vector<OverlayVertex> vertices = build_overlay(snapshot, style_, colors, *atlas_, width_, height_);
    gl_.UseProgram(overlay_program_);
    gl_.Uniform2f(gl_.GetUniformLocation(overlay_program_, "image_size"), float(width_), float(height_));
    gl_.Uniform1i(gl_.GetUniformLocation(overlay_program_, "glyph_atlas"), 0);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, atlas_texture_);
    gl_.BindVertexArray(overlay_vertex_array_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, overlay_buffer_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(OverlayVertex)), vertices.data(),
                   GL_STREAM_DRAW);
    gl_.DrawArrays(GL_TRIANGLES, 0, GLsizei(vertices.size()));
}

void SceneRenderer::draw(const Snapshot& snapshot, bool read_back_later) {
    if (snapshot.rods.size() != std::size_t(snapshot.N) || !(snapshot.L > 0.0))
        throw std::runtime_error("snapshot is incomplete (N, L or rods missing)");
    if (pending_ == pixel_buffer_count)
        throw std::logic_error("SceneRenderer::draw with every pixel buffer waiting to be read back");
    context_.make_current();
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_.Viewport(0, 0, width_, height_);
    gl_.Disable(GL_DEPTH_TEST);
    gl_.Enable(GL_BLEND);
    gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl_.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT);

    const StapleColors colors = color_staples(snapshot, style_.color, style_.color_range);
    draw_capsules(snapshot, colors.fill);
    if (style_.overlay) draw_overlay(snapshot, colors);

    if (!read_back_later) {
        check_gl(gl_, "frame drawing");
        return;
    }
    // The copy into the pixel buffer is queued, not waited for: the caller can prepare
    // (or draw) the next frame before mapping this one in read_back().
    if (layout_ == PixelLayout::yuv420p) convert_to_yuv();
    gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, pixel_buffers_[(oldest_pending_ + pending_) % pixel_buffer_count]);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    if (layout_ == PixelLayout::yuv420p)
        gl_.ReadPixels(0, 0, width_ / 4, height_ + height_ / 2, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    else
        gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    gl_.Flush();
    check_gl(gl_, "frame drawing");
    ++pending_;
}

bool SceneRenderer::read_back(RgbaImage& image) {
    if (pending_ == 0) return false;
    context_.make_current();
    const bool yuv = layout_ == PixelLayout::yuv420p;
    const std::size_t row_bytes = std::size_t(4) * width_;
    const std::size_t bytes = yuv ? std::size_t(width_) * (height_ + height_ / 2) : row_bytes * height_;
    gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, pixel_buffers_[oldest_pending_]);
    const auto* mapped = static_cast<const std::uint8_t*>(
        gl_.MapBufferRange(GL_PIXEL_PACK_BUFFER, 0, GLsizeiptr(bytes), GL_MAP_READ_BIT));
    if (mapped == nullptr) {
        gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
        check_gl(gl_, "frame read-back");
        throw std::runtime_error("cannot map the frame's pixel buffer");
    }
    image.width = width_;
    image.height = height_;
    image.pixels.resize(bytes);
    image.layout = layout_;
    if (yuv) {
        std::memcpy(image.pixels.data(), mapped, bytes);  // flipped by the conversion already
    } else {
        // GL's first row is the bottom of the image; PNG and video start at the top.
        for (int row = 0; row < height_; ++row)
            std::memcpy(image.pixels.data() + row_bytes * row, mapped + row_bytes * (height_ - 1 - row), row_bytes);
    }
    gl_.UnmapBuffer(GL_PIXEL_PACK_BUFFER);
    gl_.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    check_gl(gl_, "frame read-back");
    oldest_pending_ = (oldest_pending_ + 1) % pixel_buffer_count;
    --pending_;
    return true;
}

void SceneRenderer::render(const Snapshot& snapshot, RgbaImage& image) {
    if (pending_ != 0) throw std::logic_error("SceneRenderer::render with frames waiting to be read back");
    draw(snapshot);
    read_back(image);
}

RgbaImage SceneRenderer::render(const Snapshot& snapshot) {
    RgbaImage image;
    render(snapshot, image);
    return image;
}

}  // namespace staples::render
