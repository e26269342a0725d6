// The programs a context builds are kept for its later renderings (gl/program_cache.h): a frame
// rendered again in the same context builds nothing and gives the same bits, another variant of
// the shader builds its own program, each context keeps its own, and the cache stays bounded.
#include "gl/program_cache.h"

#include <gtest/gtest.h>

#include "gl/render_gl.h"
#include "gl_test_support.h"

namespace dvr::gl {
namespace {

using namespace testing;

TEST(GlProgramCache, ARenderingAgainBuildsNothingAndGivesTheSameBits) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = small_volume();
    std::unique_ptr<GlContext> context = some_context();
    ASSERT_TRUE(context);
    for (Preset preset : {Preset::raycast, Preset::volume_texture}) {
        SCOPED_TRACE(to_string(preset));
        RenderSpec spec = small_spec(preset, Projection::perspective);
        resolve_with_volume(spec, volume);
        Frame first = render_gl(spec, volume, *context);
        const std::uint64_t built = context->programs().builds();
        EXPECT_GT(built, 0u);
        Frame second = render_gl(spec, volume, *context);
        EXPECT_EQ(context->programs().builds(), built);  // the program came from the cache
        EXPECT_TRUE(same_bits(first.image, second.image));
        // Another compiled variant (early termination is a #define of the ray caster) is another program.
        if (preset == Preset::raycast) {
            spec.algorithm.early_termination = 0.9;
            render_gl(spec, volume, *context);
            EXPECT_EQ(context->programs().builds(), built + 1);
            spec.algorithm.early_termination.reset();
            Frame third = render_gl(spec, volume, *context);
            EXPECT_EQ(context->programs().builds(), built + 1);
            EXPECT_TRUE(same_bits(first.image, third.image));  // uniforms of the other variant left nothing behind
        }
    }
}

TEST(GlProgramCache, EachContextKeepsItsOwnPrograms) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = small_volume();
    std::unique_ptr<GlContext> a = some_context(), b = some_context();
    ASSERT_TRUE(a && b);
    RenderSpec spec = small_spec(Preset::raycast, Projection::orthographic);
    resolve_with_volume(spec, volume);
    Frame on_a = render_gl(spec, volume, *a);
    Frame on_b = render_gl(spec, volume, *b);
    EXPECT_EQ(a->programs().builds(), 1u);
    EXPECT_EQ(b->programs().builds(), 1u);
    Frame again = render_gl(spec, volume, *a);
    EXPECT_EQ(a->programs().builds(), 1u);
    EXPECT_TRUE(same_bits(on_a.image, on_b.image));
    EXPECT_TRUE(same_bits(on_a.image, again.image));
    b.reset();  // its programs go with it; a's stay usable
    Frame after = render_gl(spec, volume, *a);
    EXPECT_TRUE(same_bits(on_a.image, after.image));
}

TEST(GlProgramCache, StaysBoundedAndRebuildsWhatItDropped) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    const Volume volume = small_volume();
    std::unique_ptr<GlContext> context = some_context();
    ASSERT_TRUE(context);
    RenderSpec spec = small_spec(Preset::raycast, Projection::orthographic);
    resolve_with_volume(spec, volume);
    const Frame reference = render_gl(spec, volume, *context);
    // Each step is another program (the step is a uniform, the early-termination threshold too:
    // vary the transfer function, which is compiled into the shader).
    for (int n = 0; n < int(ProgramCache::kCapacity) + 3; ++n) {
        RenderSpec other = spec;
        std::vector<ControlPoint> points = other.transfer_function.points();
        points.back().opacity = 0.5 + 0.01 * n;
        other.transfer_function = TransferFunction(points, other.transfer_function.opacity_unit_length());
        render_gl(other, volume, *context);
        EXPECT_LE(context->programs().size(), ProgramCache::kCapacity);
    }
    const std::uint64_t built = context->programs().builds();
    const Frame again = render_gl(spec, volume, *context);  // dropped long ago: built again
    EXPECT_EQ(context->programs().builds(), built + 1);
    EXPECT_TRUE(same_bits(reference.image, again.image));
}

}  // namespace
}  // namespace dvr::gl
