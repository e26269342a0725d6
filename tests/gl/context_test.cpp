// GL contexts: EGL surfaceless and OSMesa each create, clear and read back; both can live in one
// process and be switched; both render the same scene to the same bits (same Mesa driver).
#include "gl/context.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "gl/framebuffer.h"
#include "gl/gl_api.h"
#include "gl/render_gl.h"
#include "gl_test_support.h"

namespace dvr::gl {
namespace {

using testing::small_spec;
using testing::small_volume;

class ContextKinds : public ::testing::TestWithParam<GlContextKind> {};

TEST_P(ContextKinds, CreatesClearsAndReadsBack) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    auto context = GlContext::create(GetParam(), 8, 6);
    const GlContextInfo &info = context->info();
    EXPECT_TRUE(context->is_current());
    EXPECT_FALSE(info.renderer.empty());
    EXPECT_TRUE(info.version.rfind("4.5", 0) == 0 || info.version.rfind("3.3", 0) == 0) << info.version;
    EXPECT_EQ(info.provider.rfind(context_kind_name(GetParam()), 0), 0u) << info.provider;

    Tile tile{0, 0, 8, 6};
    GlFramebuffer rgba32f(8, 6, Framebuffer::rgba32f);
    rgba32f.bind(tile);
    // Distinct values per channel, not representable in 8 bits: a float attachment keeps them exactly.
    const glm::vec4 color(0.11f, 0.27f, 0.72f, 0.93f);  // none near a half step of 1/255
    rgba32f.clear(color);
    Image image(8, 6);
    rgba32f.read(tile, image);
    for (const glm::vec4 &p : image.pixels) EXPECT_EQ(p, color);

    GlFramebuffer rgba8(8, 6, Framebuffer::rgba8);
    rgba8.clear(color);
    rgba8.read(tile, image);
    for (const glm::vec4 &p : image.pixels)
        for (int c = 0; c < 4; ++c)  // unorm8: the nearest of k/255, read back as a float
            EXPECT_NEAR(p[c], std::round(color[c] * 255.0f) / 255.0f, 1e-7f);
}

TEST_P(ContextKinds, RowZeroOfTheImageIsTheTop) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    auto context = GlContext::create(GetParam(), 4, 4);
    // Clear the top half (GL rows 2, 3: GL counts rows from the bottom) with a scissor.
    Tile tile{0, 0, 4, 4};
    GlFramebuffer framebuffer(4, 4, Framebuffer::rgba32f);
    framebuffer.clear(glm::vec4(0.0f));
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 2, 4, 2);
    framebuffer.clear(glm::vec4(1.0f));
    glDisable(GL_SCISSOR_TEST);
    Image image(4, 4);
    framebuffer.read(tile, image);
    EXPECT_EQ(image.at(0, 0), glm::vec4(1.0f));
    EXPECT_EQ(image.at(3, 1), glm::vec4(1.0f));
    EXPECT_EQ(image.at(0, 2), glm::vec4(0.0f));
    EXPECT_EQ(image.at(3, 3), glm::vec4(0.0f));
}

INSTANTIATE_TEST_SUITE_P(Gl, ContextKinds, ::testing::Values(GlContextKind::egl, GlContextKind::osmesa),
                         [](const auto &info) { return std::string(context_kind_name(info.param)); });

TEST(Context, EglAndOsmesaSwitchInOneProcessAndRenderTheSameBits) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    Volume volume = small_volume();
    RenderSpec spec = small_spec(Preset::volume_texture, Projection::perspective);
    auto egl = GlContext::create(GlContextKind::egl, 32, 28);
    Frame first = render_gl(spec, volume, *egl);
    auto osmesa = GlContext::create(GlContextKind::osmesa, 32, 28);  // while the EGL context lives
    EXPECT_TRUE(osmesa->is_current());
    EXPECT_FALSE(egl->is_current());
    Frame second = render_gl(spec, volume, *osmesa);
    Frame third = render_gl(spec, volume, *egl);  // back to EGL: released OSMesa, reloaded glad
    EXPECT_TRUE(egl->is_current());
    EXPECT_FALSE(osmesa->is_current());
    Frame fourth = render_gl(spec, volume, *osmesa);

    EXPECT_EQ(first.backend_info["context"], "egl");
    EXPECT_EQ(second.backend_info["context"], "osmesa");
    double alpha = 0;
    for (const glm::vec4 &p : first.image.pixels) alpha += p.a;
    EXPECT_GT(alpha, 20.0);  // the scene is not empty
    // The same Mesa driver compiles the same shaders for both providers, so the images agree bit
    // for bit. With different drivers (GALLIUM_DRIVER differing) this would not hold.
    ASSERT_EQ(egl->info().renderer, osmesa->info().renderer);
    EXPECT_EQ(first.image.pixels, second.image.pixels);
    EXPECT_EQ(first.image.pixels, third.image.pixels);
    EXPECT_EQ(first.image.pixels, fourth.image.pixels);
}

TEST(Context, NamesEveryFailedAttempt) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    // Mesa has no driver of this name: every EGL display fails to initialise. EGL reads
    // GALLIUM_DRIVER at each initialisation of a terminated display, so this leaves no trace.
    try {
        GlContext::create(GlContextKind::egl, 4, 4, "no_such_driver");
        FAIL() << "a context was created with a driver that does not exist";
    } catch (const GlUnavailable &e) {
        std::string message = e.what();
        EXPECT_NE(message.find("egl surfaceless: eglInitialize failed: EGL_NOT_INITIALIZED (0x3001)"),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("egl device"), std::string::npos) << message;
    }
    // And the default driver still works afterwards.
    EXPECT_NO_THROW(GlContext::create(GlContextKind::egl, 4, 4));
}

TEST(Context, EglLoadsAnotherGalliumDriverOnceTheDisplayIsTerminated) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    std::string first_renderer;
    {
        auto context = GlContext::create(GlContextKind::egl, 4, 4, "llvmpipe");
        first_renderer = context->info().renderer;
    }
    auto softpipe = GlContext::create(GlContextKind::egl, 4, 4, "softpipe");
    EXPECT_EQ(softpipe->info().renderer, "softpipe");
    EXPECT_EQ(softpipe->info().major, 3);  // softpipe offers core 3.3, not 4.5
    EXPECT_EQ(first_renderer.rfind("llvmpipe", 0), 0u) << first_renderer;
}

TEST(Context, OsmesaKeepsItsFirstDriverAndSaysSo) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    auto first = GlContext::create(GlContextKind::osmesa, 4, 4);
    std::string other = first->info().renderer.rfind("softpipe", 0) == 0 ? "llvmpipe" : "softpipe";
    try {
        GlContext::create(GlContextKind::osmesa, 4, 4, other);
        FAIL() << "OSMesa switched its driver within the process";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("backend.gallium_driver"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace dvr::gl
