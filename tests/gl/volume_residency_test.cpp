// The volume textures and occupancy grids a context makes are kept for its later renderings of the
// same volume (gl/volume_residency.h): a frame rendered again uploads and classifies nothing and
// gives the same bits; a changed value, control point or brick content is made again, and the
// image is then bit for bit the one a fresh context renders (nothing served stale).
#include "gl/volume_residency.h"

#include <gtest/gtest.h>

#include "gl/context.h"
#include "gl/render_gl.h"
#include "gl_test_support.h"

namespace dvr::gl {
namespace {

using namespace testing;

// The image a context that has rendered nothing else gives.
Image fresh_image(const RenderSpec &spec, const Volume &volume) {
    std::unique_ptr<GlContext> context = some_context();
    return render_gl(spec, volume, *context).image;
}

struct Case {
    Preset preset;
    Interpolation interpolation;
    std::string name;
};

class GlVolumeResidency : public ::testing::TestWithParam<Case> {
  protected:
    RenderSpec spec_for(const Volume &volume) const {
        RenderSpec spec = small_spec(GetParam().preset, Projection::perspective);
        spec.algorithm.interpolation = GetParam().interpolation;
        spec.backend.empty_space_skipping = true;
        resolve_with_volume(spec, volume);
        return spec;
    }
};

TEST_P(GlVolumeResidency, ARenderingAgainUploadsAndClassifiesNothingAndGivesTheSameBits) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = small_volume();
    const RenderSpec spec = spec_for(volume);
    std::unique_ptr<GlContext> context = some_context();
    ASSERT_TRUE(context);
    const Frame first = render_gl(spec, volume, *context);
    const VolumeResidency &kept = context->volumes();
    EXPECT_EQ(kept.uploads(), 1u);
    EXPECT_EQ(kept.classifications(), 1u);
    const Frame second = render_gl(spec, volume, *context);
    EXPECT_EQ(kept.uploads(), 1u);
    EXPECT_EQ(kept.classifications(), 1u);
    EXPECT_TRUE(same_bits(first.image, second.image));
    // Equal values in another object are the same volume: the key is the content, not an address.
    const Volume copy = volume;
    const Frame third = render_gl(spec, copy, *context);
    EXPECT_EQ(kept.uploads(), 1u);
    EXPECT_TRUE(same_bits(first.image, third.image));
    // Skipping off needs no grid, and the texture is still the kept one.
    RenderSpec no_skipping = spec;
    no_skipping.backend.empty_space_skipping = false;
    render_gl(no_skipping, volume, *context);
    EXPECT_EQ(kept.uploads(), 1u);
    EXPECT_EQ(kept.classifications(), 1u);
}

TEST_P(GlVolumeResidency, AChangedValueIsUploadedAgainAndNotServedStale) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = small_volume();
    const RenderSpec spec = spec_for(volume);
    std::unique_ptr<GlContext> context = some_context();
    ASSERT_TRUE(context);
    const Frame before = render_gl(spec, volume, *context);
    // One grid point near the centre, from about 0.5 to 0.95: visible under the transfer function.
    Volume changed = volume;
    changed.values[changed.index(3, 2, 3)] = 0.95f;
    const Frame after = render_gl(spec, changed, *context);
    EXPECT_EQ(context->volumes().uploads(), 2u);
    EXPECT_EQ(context->volumes().classifications(), 2u);
    EXPECT_FALSE(same_bits(before.image, after.image));  // the change shows: the check below can fail
    EXPECT_TRUE(same_bits(after.image, fresh_image(spec, changed)));
    // The smallest change of a value (one ulp) is a change too.
    Volume ulp = volume;
    float &v = ulp.values[ulp.index(3, 2, 3)];
    v = std::nextafter(v, 2.0f);
    render_gl(spec, ulp, *context);
    EXPECT_EQ(context->volumes().uploads(), 3u);
    // And back to the first volume: its image again, bit for bit.
    EXPECT_TRUE(same_bits(before.image, render_gl(spec, volume, *context).image));
}

TEST_P(GlVolumeResidency, AChangedTransferFunctionIsClassifiedAgainAndNotServedStale) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = small_volume();
    const RenderSpec spec = spec_for(volume);
    std::unique_ptr<GlContext> context = some_context();
    ASSERT_TRUE(context);
    const Frame before = render_gl(spec, volume, *context);
    // Opacity up from 0 below 0.3: the grid's transparent bricks change, as the classified colours.
    RenderSpec other = spec;
    std::vector<ControlPoint> points = other.transfer_function.points();
    points.front().opacity = 0.4;
    other.transfer_function = TransferFunction(points, other.transfer_function.opacity_unit_length());
    const Frame after = render_gl(other, volume, *context);
    EXPECT_EQ(context->volumes().classifications(), 2u);
    // A scalar texture does not depend on the transfer function; a pre-classified one does.
    EXPECT_EQ(context->volumes().uploads(), GetParam().interpolation == Interpolation::data ? 1u : 2u);
    EXPECT_FALSE(same_bits(before.image, after.image));
    EXPECT_TRUE(same_bits(after.image, fresh_image(other, volume)));
    EXPECT_TRUE(same_bits(before.image, render_gl(spec, volume, *context).image));
    EXPECT_EQ(context->volumes().classifications(), 2u);  // both grids kept
}

INSTANTIATE_TEST_SUITE_P(Gl, GlVolumeResidency,
                         ::testing::Values(Case{Preset::raycast, Interpolation::data, "raycast_data"},
                                Case{Preset::raycast, Interpolation::color, "raycast_color"},
                                Case{Preset::volume_texture, Interpolation::color, "slicing_color"},
                                Case{Preset::volume_texture, Interpolation::data, "slicing_data"}),
                         [](const auto &info) { return info.param.name; });

TEST(GlVolumeResidencyLimits, KeepsOnlyVolumesUnderItsBound) {
    // 256 MiB of float values: the MRI head (7.1 M values) is kept, a 512^3 volume is not.
    EXPECT_TRUE(VolumeResidency::small_enough(std::size_t(181) * 217 * 181));
    EXPECT_TRUE(VolumeResidency::small_enough(VolumeResidency::kMaxKeptBytes / sizeof(float)));
    EXPECT_FALSE(VolumeResidency::small_enough(VolumeResidency::kMaxKeptBytes / sizeof(float) + 1));
    EXPECT_FALSE(VolumeResidency::small_enough(std::size_t(512) * 512 * 512));
    VolumeResidency residency;
    EXPECT_TRUE(residency.keeps(small_volume()));
    residency.set_enabled(false);
    EXPECT_FALSE(residency.keeps(small_volume()));
}

}  // namespace
}  // namespace dvr::gl
