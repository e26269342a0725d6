// The cost guard's estimate for backend gl against the steps the GL path counts (samples passed:
// slice fragments, coherent projection's polygon fragments, splat fragments). Ray casting in GLSL
// counts nothing, so it is not checked here.
#include "core/cost_estimate.h"
#include "core/spec.h"
#include "core/volume_io.h"
#include "gl/gl_test_support.h"
#include "gl/render_gl.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace dvr {
namespace {

TEST(CostEstimateGl, StepsWithinAStatedFactorOfWhatTheGlPathCounts) {
    DVR_REQUIRE_SOME_GL_CONTEXT();
    for (const char *preset : {"volume_texture", "coherent_projection", "splatting"})
        for (const char *projection : {"orthographic", "perspective"}) {
            nlohmann::json view = {{"projection", projection}, {"eye", {60, 45, -35}}, {"target", {15.5, 15.5, 15.5}},
                                   {"up", {0, 0, 1}}, {"width", 96}, {"height", 80}};
            if (std::string(projection) == "perspective") view["fov_y"] = 40;
            const nlohmann::json doc = {
                {"volume", {{"generator", "molecule"}, {"size", {32, 32, 32}}}},
                {"transfer_function",
                 {{"points", {{-3, 0.1, 0.2, 1, 0.4}, {-0.5, 0.1, 0.2, 1, 0}, {0.5, 1, 0.2, 0.1, 0}, {3, 1, 0.2, 0.1, 0.4}}}}},
                {"view", view},
                {"algorithm", {{"preset", preset}}},
                {"backend", "gl"}};
            const std::string what = std::string(preset) + " " + projection;
            RenderSpec spec = parse_spec(doc, what, ".");
            // The estimate is of the exact path's work: slicing's skipping leaves out fragments
            // (of samples that add 0) that the estimate counts.
            spec.backend.empty_space_skipping = false;
            const Volume volume = load_volume(spec.volume);
            resolve_with_volume(spec, volume);
            const double estimate = estimate_cost(spec, volume).steps;
            const double measured = double(render_gl(spec, volume).stats.steps);
            // Measured 0.991 to 1.002 (docs/reliability.md); 10 %, as for the software base.
            ASSERT_GT(measured, 0.0) << what;
            EXPECT_NEAR(estimate / measured, 1.0, 0.1) << what << ": estimate " << estimate << ", measured " << measured;
        }
}

}  // namespace
}  // namespace dvr
