#include "gl/volume_residency.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>

#include "gl/context.h"

namespace dvr::gl {

namespace {

// Bit equality of doubles (so -0 and 0 differ, and a NaN equals the same NaN): the key is what
// the texture or grid was made from, not a numerical tolerance.
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_bits(const glm::dvec3 &a, const glm::dvec3 &b) {
    return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}
bool same_points(const std::vector<ControlPoint> &a, const std::vector<ControlPoint> &b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same_bits(a[i].scalar, b[i].scalar) || !same_bits(a[i].rgb, b[i].rgb) ||
            !same_bits(a[i].opacity, b[i].opacity))
            return false;
    return true;
}

template <class Entry>
void evict_oldest(std::vector<Entry> &entries, std::size_t capacity) {
    if (entries.size() < capacity) return;
    entries.erase(std::min_element(entries.begin(), entries.end(),
                                   [](const Entry &a, const Entry &b) { return a.last_use < b.last_use; }));
}

}  // namespace

void VolumeResidency::use(const Volume &volume) {
    if (!keeps(volume)) throw std::logic_error("VolumeResidency: asked to keep a volume it does not keep");
    const Volume &v = volume_;
    if (have_volume_ && volume.dims == v.dims && same_bits(volume.spacing, v.spacing) &&
        same_bits(volume.origin, v.origin) && volume.values.size() == v.values.size() &&
        std::memcmp(volume.values.data(), v.values.data(), v.values.size() * sizeof(float)) == 0 &&
        std::memcmp(&volume.min_value, &v.min_value, sizeof(float)) == 0 &&
        std::memcmp(&volume.max_value, &v.max_value, sizeof(float)) == 0)
        return;
    clear();
    volume_ = volume;
    have_volume_ = true;
}

GLuint VolumeResidency::brick_texture(const Brick &brick, TextureContent content,
                                      const TransferFunction &transfer_function, int unit) {
    if (!have_volume_) throw std::logic_error("VolumeResidency: a texture was asked for before use()");
    ++clock_;
    // Only pre-classified content depends on the transfer function.
    const bool classified = content != TextureContent::scalar;
    for (TextureEntry &e : textures_)
        if (e.first == brick.first && e.dims == brick.dims && e.content == content &&
            (!classified || same_points(e.points, transfer_function.points()))) {
            e.last_use = clock_;
            glActiveTexture(GL_TEXTURE0 + unit);
            glBindTexture(GL_TEXTURE_3D, e.texture.get());
            return e.texture.get();
        }
    Texture texture = upload_brick(volume_, brick, content, transfer_function, unit);
    ++uploads_;
    evict_oldest(textures_, kCapacity);
    textures_.push_back(TextureEntry{brick.first, brick.dims, content,
                                     classified ? transfer_function.points() : std::vector<ControlPoint>{},
                                     std::move(texture), clock_});
    return textures_.back().texture.get();
}

const Occupancy &VolumeResidency::occupancy(const RenderSpec &spec, long long max_bytes) {
    if (!have_volume_) throw std::logic_error("VolumeResidency: an occupancy grid was asked for before use()");
    ++clock_;
    const TransferFunction &tf = spec.transfer_function;
    for (OccupancyEntry &e : occupancies_)
        if (e.max_bytes == max_bytes && same_bits(e.unit, tf.opacity_unit_length()) &&
            same_points(e.points, tf.points())) {
            e.last_use = clock_;
            return e.occupancy;
        }
    Occupancy occupancy = classify_occupancy(spec, volume_, max_bytes);
    ++classifications_;
    evict_oldest(occupancies_, kCapacity);
    occupancies_.push_back(OccupancyEntry{tf.points(), tf.opacity_unit_length(), max_bytes, std::move(occupancy), clock_});
    return occupancies_.back().occupancy;
}

void VolumeResidency::clear() {
    textures_.clear();  // deletes their textures (the context is current: a rendering asks)
    occupancies_.clear();
    volume_ = Volume{};
    have_volume_ = false;
}

VolumeResidency::~VolumeResidency() {
    for (TextureEntry &e : textures_) (void)e.texture.release();
}

VolumeResidency &current_volume_residency() {
    GlContext *context = GlContext::current();
    if (!context) throw std::logic_error("a GL volume texture was asked for with no GlContext current");
    return context->volumes();
}

}  // namespace dvr::gl
