#include "gl/framebuffer.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace dvr::gl {

namespace {
GlLimits g_lowered;  // 0: not lowered
int lowered(int actual, int lower) { return lower > 0 ? std::min(actual, lower) : actual; }
}  // namespace

int GlLimits::max_tile_width() const {
    return std::min({max_texture_size, max_renderbuffer_size, max_viewport_width});
}
int GlLimits::max_tile_height() const {
    return std::min({max_texture_size, max_renderbuffer_size, max_viewport_height});
}

nlohmann::json GlLimits::to_json() const {
    return {{"max_texture_size", max_texture_size},
            {"max_renderbuffer_size", max_renderbuffer_size},
            {"max_viewport_dims", {max_viewport_width, max_viewport_height}},
            {"max_3d_texture_size", max_3d_texture_size}};
}

GlLimits query_limits() {
    GlLimits l;
    GLint viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &l.max_texture_size);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &l.max_renderbuffer_size);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &l.max_3d_texture_size);
    l.max_viewport_width = viewport[0];
    l.max_viewport_height = viewport[1];
    l.max_texture_size = lowered(l.max_texture_size, g_lowered.max_texture_size);
    l.max_renderbuffer_size = lowered(l.max_renderbuffer_size, g_lowered.max_renderbuffer_size);
    l.max_viewport_width = lowered(l.max_viewport_width, g_lowered.max_viewport_width);
    l.max_viewport_height = lowered(l.max_viewport_height, g_lowered.max_viewport_height);
    l.max_3d_texture_size = lowered(l.max_3d_texture_size, g_lowered.max_3d_texture_size);
    return l;
}

ScopedGlLimits::ScopedGlLimits(const GlLimits &lower) : previous_(g_lowered) { g_lowered = lower; }
ScopedGlLimits::~ScopedGlLimits() { g_lowered = previous_; }

std::vector<Tile> plan_tiles(int width, int height, const GlLimits &limits) {
    int tw = std::max(1, limits.max_tile_width()), th = std::max(1, limits.max_tile_height());
    std::vector<Tile> tiles;
    for (int y = 0; y < height; y += th)
        for (int x = 0; x < width; x += tw)
            tiles.push_back(Tile{x, y, std::min(tw, width - x), std::min(th, height - y)});
    return tiles;
}

const char *framebuffer_name(Framebuffer format) {
    return format == Framebuffer::rgba32f ? "rgba32f" : "rgba8";
}

GlFramebuffer::GlFramebuffer(int width, int height, Framebuffer format)
    : width_(width),
      height_(height),
      format_(format),
      color_(make_texture()),
      framebuffer_(make_framebuffer()) {
    glBindTexture(GL_TEXTURE_2D, color_.get());
    glTexImage2D(GL_TEXTURE_2D, 0, format == Framebuffer::rgba32f ? GL_RGBA32F : GL_RGBA8, width, height, 0,
                 GL_RGBA, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    check_gl(fmt::format("a {} x {} {} colour attachment", width, height, framebuffer_name(format)));
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.get(), 0);
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error(fmt::format("GL: the {} x {} {} framebuffer is incomplete (status 0x{:04X})",
                                             width, height, framebuffer_name(format), status));
}

void GlFramebuffer::bind(const Tile &tile) const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    glViewport(0, 0, tile.width, tile.height);
}

void GlFramebuffer::clear(const glm::vec4 &color) const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.get());
    glClearColor(color.r, color.g, color.b, color.a);
    glClear(GL_COLOR_BUFFER_BIT);
}

void GlFramebuffer::read(const Tile &tile, Image &image) const {
    std::vector<glm::vec4> rows(static_cast<std::size_t>(tile.width) * tile.height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.get());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, tile.width, tile.height, GL_RGBA, GL_FLOAT, rows.data());
    check_gl("reading back the framebuffer");
    for (int j = 0; j < tile.height; ++j) {
        int y = tile.y0 + tile.height - 1 - j;  // GL row j counts from the bottom
        std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>(j) * tile.width, tile.width,
                    &image.at(tile.x0, y));
    }
}

void set_front_to_back_blending() {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE);
}

}  // namespace dvr::gl
