// The render target of the GL path: a framebuffer object with one RGBA32F or RGBA8 colour
// attachment, read back into a dvr::Image (float, premultiplied, row 0 at the top). Images larger
// than the implementation's limits are rendered in tiles (plan_tiles); a test hook lowers the limits.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/image.h"
#include "core/spec.h"
#include "gl/objects.h"

namespace dvr::gl {

struct GlLimits {
    int max_texture_size = 0;       // GL_MAX_TEXTURE_SIZE: 1D/2D textures (colour attachments, TF)
    int max_renderbuffer_size = 0;  // GL_MAX_RENDERBUFFER_SIZE
    int max_viewport_width = 0;     // GL_MAX_VIEWPORT_DIMS
    int max_viewport_height = 0;
    int max_3d_texture_size = 0;  // GL_MAX_3D_TEXTURE_SIZE: bricks of the volume
    // The largest framebuffer tile: the smallest of the 2D limits.
    int max_tile_width() const;
    int max_tile_height() const;
    nlohmann::json to_json() const;
};

// The current context's limits, each lowered to that of an active ScopedGlLimits.
GlLimits query_limits();

// Front-to-back "under" compositing into a framebuffer that holds the accumulation (C_acc, a_acc),
// with fragments carrying associated (C_i, a_i): C_acc += (1 - a_acc) C_i, a_acc += (1 - a_acc) a_i
// (docs/rendering-model.md (5)), i.e. glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE); no depth test, no culling.
void set_front_to_back_blending();

// Test hook: while alive, query_limits reports at most these values (0 leaves a limit as it is),
// so tiling and bricking can be tested without images or volumes of the real limits' size.
class ScopedGlLimits {
  public:
    explicit ScopedGlLimits(const GlLimits &lower);
    ~ScopedGlLimits();
    ScopedGlLimits(const ScopedGlLimits &) = delete;
    ScopedGlLimits &operator=(const ScopedGlLimits &) = delete;

  private:
    GlLimits previous_;
};

// A rectangle of the image: screen pixels [x0, x0 + width) x [y0, y0 + height), y0 from the top.
struct Tile {
    int x0 = 0, y0 = 0;
    int width = 0, height = 0;
};
// The whole image if it fits the limits, else a row-major grid of tiles of at most
// max_tile_width x max_tile_height (the last row and column smaller).
std::vector<Tile> plan_tiles(int width, int height, const GlLimits &limits);

const char *framebuffer_name(Framebuffer format);

class GlFramebuffer {
  public:
    // A width x height colour attachment (a texture, so it can be sampled by a later pass).
    // Throws std::runtime_error if GL reports the framebuffer incomplete or out of memory.
    GlFramebuffer(int width, int height, Framebuffer format);

    // Binds for drawing into the lower-left tile.width x tile.height pixels (the viewport).
    void bind(const Tile &tile) const;
    void clear(const glm::vec4 &color = glm::vec4(0.0f)) const;
    // Reads the tile's pixels back into image at (tile.x0, tile.y0), flipping rows: GL's row 0
    // is the bottom, the image's the top. RGBA8 reads back as value / 255.
    void read(const Tile &tile, Image &image) const;

    GLuint color_texture() const { return color_.get(); }
    Framebuffer format() const { return format_; }
    int width() const { return width_; }
    int height() const { return height_; }

  private:
    int width_ = 0, height_ = 0;
    Framebuffer format_ = Framebuffer::rgba32f;
    Texture color_;
    FramebufferObject framebuffer_;
};

}  // namespace dvr::gl
