// VolumeResidency: the volume textures and occupancy grids a context has made, kept for the
// renderings that follow in the same context, keyed by exactly what each derives from: the
// volume's grid and the bits of every value (a copy is kept and compared once per rendering),
// then a texture by its brick, its content and, for pre-classified content, the transfer
// function's control points; a grid by the control points and the uniform block size. A frame rendered again uploads and
// classifies nothing; a changed value or control point is never served stale. Each GlContext owns
// one; its textures go with the context.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/transfer_function.h"
#include "core/volume.h"
#include "gl/occupancy.h"
#include "gl/objects.h"
#include "gl/volume_textures.h"

namespace dvr::gl {

class VolumeResidency {
  public:
    // Volumes of at most this many bytes of values are kept (the copy that keys them costs as
    // much host memory again); larger ones are uploaded by each rendering, as before.
    static constexpr std::size_t kMaxKeptBytes = std::size_t(256) << 20;
    // Textures and occupancy grids kept at most for the kept volume (the least recently used goes).
    static constexpr std::size_t kCapacity = 4;

    // Whether a volume of `values` values is small enough to be kept.
    static bool small_enough(std::size_t values) { return values <= kMaxKeptBytes / sizeof(float); }
    // Whether this context keeps `volume`: small enough, and keeping not turned off.
    bool keeps(const Volume &volume) const { return enabled_ && small_enough(volume.values.size()); }
    // Off for a context made for one rendering (render_gl without a context): a copy kept for no
    // later frame would only cost its memory and the time to make it.
    void set_enabled(bool enabled) { enabled_ = enabled; }

    // Makes `volume` the kept one, for the calls below: a grid or any value unequal (in bits) to the
    // kept copy's drops every texture and grid and keeps a copy of this one. Requires keeps(volume).
    void use(const Volume &volume);

    // The texture of `brick` of the kept volume with `content`, bound to texture unit `unit`: the
    // kept one when it derives from equal inputs, else uploaded (upload_brick) and kept. The name
    // stays valid until use() is given another volume or kCapacity other textures are asked for,
    // or the context goes.
    GLuint brick_texture(const Brick &brick, TextureContent content, const TransferFunction &transfer_function,
                         int unit);
    // classify_occupancy(spec, kept volume, max_bytes), kept the same way (the reference stays valid
    // as the name above).
    const Occupancy &occupancy(const RenderSpec &spec, long long max_bytes);

    std::uint64_t uploads() const { return uploads_; }                  // textures uploaded (misses)
    std::uint64_t classifications() const { return classifications_; }  // grids classified (misses)

    // Deletes every texture and forgets the volume (the context must be current).
    void clear();

    VolumeResidency() = default;
    VolumeResidency(const VolumeResidency &) = delete;
    VolumeResidency &operator=(const VolumeResidency &) = delete;
    // Deletes nothing: the textures go with their context (as ProgramCache's programs).
    ~VolumeResidency();

  private:
    struct TextureEntry {
        glm::ivec3 first{0}, dims{0};
        TextureContent content = TextureContent::scalar;
        std::vector<ControlPoint> points;  // pre-classified content only
        Texture texture;
        std::uint64_t last_use = 0;
    };
    struct OccupancyEntry {
        std::vector<ControlPoint> points;
        double unit = 0.0;
        long long max_bytes = 0;
        Occupancy occupancy;
        std::uint64_t last_use = 0;
    };
    bool enabled_ = true;
    bool have_volume_ = false;
    Volume volume_;  // the copy the textures and grids derive from
    std::vector<TextureEntry> textures_;
    std::vector<OccupancyEntry> occupancies_;
    std::uint64_t clock_ = 0, uploads_ = 0, classifications_ = 0;
};

// The volume residency of the current GlContext (throws std::logic_error when none is current).
VolumeResidency &current_volume_residency();

}  // namespace dvr::gl
