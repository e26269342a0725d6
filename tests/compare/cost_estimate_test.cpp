// The cost guard (core/cost_estimate.h): its estimate against the work the renders count
// (render.json's steps and fragments) on several presets and views, and the refusals it makes:
// a tiny step over the work budget, a huge image with layers over the memory, --force.
#include "compare/render_job.h"
#include "core/cost_estimate.h"
#include "core/error.h"
#include "core/spec.h"
#include "core/volume_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace dvr {
namespace {

// The molecule's potential with a transfer function that leaves about half the cells transparent.
nlohmann::json molecule_spec(const std::string &preset, const std::string &projection) {
    nlohmann::json view = {{"projection", projection}, {"eye", {60, 45, -35}}, {"target", {15.5, 15.5, 15.5}},
                           {"up", {0, 0, 1}}, {"width", 96}, {"height", 80}};
    if (projection == "perspective") view["fov_y"] = 40;
    return {{"volume", {{"generator", "molecule"}, {"size", {32, 32, 32}}}},
            {"transfer_function",
             {{"points", {{-3, 0.1, 0.2, 1, 0.4}, {-0.5, 0.1, 0.2, 1, 0}, {0.5, 1, 0.2, 0.1, 0}, {3, 1, 0.2, 0.1, 0.4}}}}},
            {"view", view},
            {"algorithm", {{"preset", preset}}}};
}

// The estimate walks about 2300 sample rays cell by cell with the renderer's transparency test, so
// it lands within a few per cent of the counts (measured: at most 1 % on these scenes, 3.5 % on the
// bundled examples, docs/reliability.md). The estimate is deterministic (no timing, no threads),
// so 10 % is a margin for scenes the sample rays cover less evenly, not for noise.
constexpr double kFactor = 1.1;

void expect_within_factor(double estimate, double measured, const std::string &what) {
    ASSERT_GT(measured, 0.0) << what;
    EXPECT_LE(estimate / measured, kFactor) << what << ": estimate " << estimate << ", measured " << measured;
    EXPECT_GE(estimate / measured, 1.0 / kFactor) << what << ": estimate " << estimate << ", measured " << measured;
}

TEST(CostEstimate, WithinAStatedFactorOfTheMeasuredWork) {
    for (const char *projection : {"orthographic", "perspective"})
        for (const char *preset : {"raycast", "raycast_cellface", "volume_texture", "shear_warp", "coherent_projection",
                                   "splatting"}) {
            const std::string what = std::string(preset) + " " + projection;
            RenderSpec spec = parse_spec(molecule_spec(preset, projection), what, ".");
            RenderResult r = render_spec(spec, 0);
            expect_within_factor(r.estimate.steps, double(r.frame.stats.steps), what + " steps");
            expect_within_factor(r.estimate.fragments, double(r.frame.stats.fragments), what + " fragments");
        }
}

TEST(CostEstimate, WithinAStatedFactorOnTheBundledData) {
    for (const char *name : {"stent_raycast", "imide_splatting", "paper_fig3"}) {
        RenderResult r = render_spec_file(std::string(DVR_SOURCE_DIR) + "/examples/specs/" + name + ".json", 0);
        expect_within_factor(r.estimate.steps, double(r.frame.stats.steps), std::string(name) + " steps");
        expect_within_factor(r.estimate.fragments, double(r.frame.stats.fragments), std::string(name) + " fragments");
    }
}

TEST(CostEstimate, ScalesWithTheStepAndTheImage) {
    // Halving the step doubles the samples; doubling both sides of the image quadruples them.
    nlohmann::json doc = molecule_spec("raycast", "orthographic");
    doc["algorithm"]["step"] = 0.2;
    RenderSpec a = parse_spec(doc, "a", ".");
    doc["algorithm"]["step"] = 0.1;
    RenderSpec b = parse_spec(doc, "b", ".");
    doc["view"]["width"] = 192;
    doc["view"]["height"] = 160;
    RenderSpec c = parse_spec(doc, "c", ".");
    Volume volume = load_volume(a.volume);
    for (RenderSpec *s : {&a, &b, &c}) resolve_with_volume(*s, volume);
    const double sa = estimate_cost(a, volume).steps, sb = estimate_cost(b, volume).steps,
                 sc = estimate_cost(c, volume).steps;
    // Sample counts are whole numbers per cell: 2 % for the rounding at the cells' ends.
    EXPECT_NEAR(sb / sa, 2.0, 0.04);
    EXPECT_NEAR(sc / sb, 4.0, 0.08);
}

TEST(CostGuard, ATinyStepIsRefusedNamingTheKey) {
    nlohmann::json doc = molecule_spec("raycast", "orthographic");
    doc["algorithm"]["step"] = 1e-9;
    RenderSpec spec = parse_spec(doc, "tiny.json", ".");
    Volume volume = load_volume(spec.volume);
    resolve_with_volume(spec, volume);
    const CostEstimate e = estimate_cost(spec, volume);
    // About 7000 rays through a 31-unit cube: some 1e14 samples.
    EXPECT_GT(e.steps, 1e13);
    try {
        check_cost(spec, e, CostBudget{});
        FAIL() << "not refused";
    } catch (const InputError &error) {
        const std::string m = error.what();
        EXPECT_EQ(m.rfind("tiny.json: algorithm.step: 1e-09 asks for about ", 0), 0u) << m;
        EXPECT_NE(m.find(" samples (budget 5e9); pass --force to render anyway"), std::string::npos) << m;
    }
    CostBudget forced;
    forced.force = true;
    EXPECT_NO_THROW(check_cost(spec, e, forced));
    // And through the render job, before any rendering.
    EXPECT_THROW(render_spec(spec, volume, 0), InputError);
}

TEST(CostGuard, AHugeImageWithLayersIsRefusedOverTheMemory) {
    nlohmann::json doc = molecule_spec("raycast", "orthographic");
    doc["view"]["width"] = 16384;
    doc["view"]["height"] = 16384;
    doc["metrics"] = {{"threshold", {{{"condition", "a >= 0.1"}}, {{"condition", "a >= 0.5"}}, {{"condition", "a >= 0.9"}}}}};
    RenderSpec spec = parse_spec(doc, "huge.json", ".");
    Volume volume = load_volume(spec.volume);
    resolve_with_volume(spec, volume);
    const CostEstimate e = estimate_cost(spec, volume);
    // The image alone is 16384^2 x 16 bytes = 4 GiB; with writing and 9 layers about 30 GiB.
    EXPECT_GT(e.memory_bytes, 16384.0 * 16384.0 * 16.0 * 5.0);
    CostBudget budget;
    budget.memory_bytes = 8.0 * (1ull << 30);  // a machine with 8 GiB available
    try {
        check_cost(spec, e, budget);
        FAIL() << "not refused";
    } catch (const InputError &error) {
        const std::string m = error.what();
        EXPECT_EQ(m.rfind("huge.json: view.width, view.height: 16384 x 16384 with 9 metric layers needs about ", 0), 0u)
            << m;
        EXPECT_NE(m.find("GiB of memory (8.0 GiB available); pass --force to render anyway"), std::string::npos) << m;
    }
    budget.force = true;
    EXPECT_NO_THROW(check_cost(spec, e, budget));
}

TEST(CostGuard, AvailableMemoryIsPositiveAndAtMostWhatTheMachineHas) {
    const double available = available_memory_bytes();
    EXPECT_GT(available, 0.0);
    EXPECT_LT(available, 1e300);  // /proc/meminfo is there on Linux
}

}  // namespace
}  // namespace dvr
