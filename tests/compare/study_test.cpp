// The speed/accuracy study and the tuner: the Pareto front on synthetic points, the order fit on
// synthetic series of known order, the boundary test behind the expected order, the study file's
// messages, a study's determinism, and the tuner's choice on a generator volume.
#include "compare/convergence_order.h"
#include "compare/pareto.h"
#include "compare/study.h"
#include "compare/study_file.h"
#include "compare/study_report.h"
#include "compare/tune.h"
#include "core/error.h"
#include "core/generators.h"
#include "io/png_file.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace dvr {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- Pareto front ----------------------------------------------------------------------------

TradeoffPoint at(double seconds, double error, double spread = 0.0) {
    return {seconds, seconds - spread, seconds + spread, error};
}

TEST(ParetoFront, OnePointIsOnTheFront) {
    EXPECT_EQ(pareto_front({at(1.0, 0.1)}), std::vector<bool>({true}));
}

TEST(ParetoFront, IdenticalPointsAreTiesBothOnTheFront) {
    EXPECT_EQ(pareto_front({at(1.0, 0.1, 0.1), at(1.0, 0.1, 0.1)}), std::vector<bool>({true, true}));
}

TEST(ParetoFront, EqualTimesGoToTheSmallerError) {
    // Same median and spread: the times cannot tell them apart, so the error decides.
    EXPECT_EQ(pareto_front({at(1.0, 0.2, 0.1), at(1.0, 0.1, 0.1)}), std::vector<bool>({false, true}));
}

TEST(ParetoFront, FasterBeyondTheSpreadAndLessAccurateStaysOnTheFront) {
    EXPECT_EQ(pareto_front({at(1.0, 0.2, 0.1), at(2.0, 0.1, 0.1)}), std::vector<bool>({true, true}));
}

TEST(ParetoFront, OverlappingSpreadsAreNotRankedByTheirMedians) {
    // 1.0 +- 0.3 and 1.4 +- 0.3 overlap: equally fast, so the more accurate one dominates although
    // its median is slower; without the spread both would be on the front.
    EXPECT_EQ(pareto_front({at(1.0, 0.2, 0.3), at(1.4, 0.1, 0.3)}), std::vector<bool>({false, true}));
    EXPECT_EQ(pareto_front({at(1.0, 0.2), at(1.4, 0.1)}), std::vector<bool>({true, true}));
}

TEST(ParetoFront, SlowerAndWorseIsDominated) {
    EXPECT_EQ(pareto_front({at(1.0, 0.1), at(2.0, 0.2), at(0.5, 0.3)}), std::vector<bool>({true, false, true}));
}

// ---- order fit ---------------------------------------------------------------------------------

TEST(ConvergenceOrder, FitsTheOrderOfAnExactPowerLaw) {
    for (double p : {1.0, 2.0}) {
        std::vector<double> steps = {0.8, 0.4, 0.2, 0.1}, errors;
        for (double h : steps) errors.push_back(0.3 * std::pow(h, p));
        OrderFit fit = fit_convergence_order(steps, errors, 0.0);
        ASSERT_TRUE(fit.defined);
        // Exact data: the least-squares slope is p up to the rounding of four logarithms.
        EXPECT_NEAR(fit.order, p, 1e-12);
        EXPECT_NEAR(fit.constant, 0.3, 1e-12);
        EXPECT_EQ(fit.count, 4u);
    }
}

TEST(ConvergenceOrder, LeavesOutAPreAsymptoticCoarseStep) {
    // Second order on the fine steps; the coarsest step's error is 5 times below the line (a coarse
    // step can hide the error as well as magnify it), so it is outside the asymptotic range.
    std::vector<double> steps = {1.6, 0.8, 0.4, 0.2, 0.1}, errors;
    for (double h : steps) errors.push_back(0.05 * h * h);
    errors[0] /= 5.0;
    OrderFit fit = fit_convergence_order(steps, errors, 0.0);
    ASSERT_TRUE(fit.defined);
    EXPECT_EQ(fit.count, 4u);
    EXPECT_NEAR(fit.order, 2.0, 1e-12);
    EXPECT_NE(fit.note.find("outside the asymptotic range"), std::string::npos);
}

TEST(ConvergenceOrder, ScatterAboutTheLineIsFitted) {
    // +-20 % alternating about a first-order line: the fit over all six stays within 0.15 of 1.
    std::vector<double> steps = {0.8, 0.4, 0.2, 0.1, 0.05, 0.025}, errors;
    for (std::size_t i = 0; i < steps.size(); ++i) errors.push_back(0.02 * steps[i] * (i % 2 ? 1.2 : 0.8));
    OrderFit fit = fit_convergence_order(steps, errors, 0.0);
    ASSERT_TRUE(fit.defined);
    EXPECT_EQ(fit.count, 6u);
    EXPECT_NEAR(fit.order, 1.0, 0.15);
}

TEST(ConvergenceOrder, ErrorsAtTheReferenceFloorAreLeftOut) {
    OrderFit fit = fit_convergence_order({0.4, 0.2, 0.1}, {4e-3, 2e-3, 1e-9}, 1e-8);
    ASSERT_TRUE(fit.defined);
    EXPECT_EQ(fit.count, 2u);
    EXPECT_NEAR(fit.order, 1.0, 1e-12);
    EXPECT_NE(fit.note.find("floor"), std::string::npos);
    EXPECT_FALSE(fit_convergence_order({0.4}, {1e-3}, 0.0).defined);
}

TEST(ConvergenceOrder, TheBoundaryDecidesTheExpectedOrder) {
    VolumeSpec ramp;
    ramp.generator = "ramp";
    ramp.size = glm::ivec3(8);
    ramp.value = 1.0;
    Volume v = generate_volume(ramp);
    // Opacity only above 0.5: the faces at x = 0 are transparent but the face at x = 1 is not.
    TransferFunction high({{0.0, {1, 1, 1}, 0.0}, {0.5, {1, 1, 1}, 0.0}, {1.0, {1, 1, 1}, 0.5}}, 1.0);
    EXPECT_FALSE(transparent_at_boundary(v, high));
    VolumeSpec blob;
    blob.generator = "marschner_lobb";
    blob.size = glm::ivec3(17);
    Volume ml = generate_volume(blob);
    TransferFunction none({{0.0, {1, 1, 1}, 0.0}, {1.0, {1, 1, 1}, 0.0}}, 1.0);
    EXPECT_TRUE(transparent_at_boundary(ml, none));
    EXPECT_EQ(expected_step_order(Preset::raycast, SamplingOrigin::entry, true).order, 2.0);
    EXPECT_EQ(expected_step_order(Preset::raycast, SamplingOrigin::entry, false).order, 1.0);
    EXPECT_EQ(expected_step_order(Preset::raycast, SamplingOrigin::midpoint, false).order, 2.0);
    EXPECT_FALSE(expected_step_order(Preset::coherent_projection, SamplingOrigin::entry, false).applies);
}

// ---- study files ---------------------------------------------------------------------------------

const char *kScene = R"({
  "volume": { "generator": "marschner_lobb", "size": [13, 13, 13] },
  "transfer_function": { "points": [[0, 0.2, 0.3, 0.9, 0.0], [0.5, 0.9, 0.6, 0.2, 0.3], [1, 1, 1, 1, 0.6]],
                         "opacity_unit_length": 4 },
  "view": { "eye": [30, 20, 40], "target": [6, 6, 6], "width": 16, "height": 16 },
  "algorithm": { "preset": "raycast", "step": 0.5 }
})";

json study_document(json variants) {
    return {{"scene", json::parse(kScene)}, {"repetitions", 1}, {"warmup", 0}, {"threads", 1},
            {"reference", {{"tolerance", 1e-5}}}, {"variants", variants}};
}

std::string message_of(const json &document) {
    try {
        StudyFile s = parse_study(document, "s.json", ".");
        (void)run_study(s);
    } catch (const InputError &e) {
        return e.what();
    }
    return "";
}

TEST(StudyFile, BadFilesGetOneLineNamingTheKey) {
    json d = study_document(json::array({{{"preset", "raycast"}, {"grid", {{"step", {0.5, 0.25}}}}}}));
    d["repetitons"] = 3;
    EXPECT_NE(message_of(d).find("repetitons"), std::string::npos) << message_of(d);
    EXPECT_NE(message_of(d).find("repetitions"), std::string::npos) << "suggests the accepted key";

    EXPECT_NE(message_of(study_document(json::array())).find("variants"), std::string::npos);

    json wrong_type = study_document(json::array({{{"preset", "raycast"}}}));
    wrong_type["repetitions"] = "three";
    EXPECT_NE(message_of(wrong_type).find("repetitions"), std::string::npos) << message_of(wrong_type);

    json bad_value = study_document(json::array({{{"preset", "raycast"}, {"grid", {{"step", {0.5, "fine"}}}}}}));
    EXPECT_NE(message_of(bad_value).find("algorithm.step"), std::string::npos) << message_of(bad_value);

    json unknown_grid_key = study_document(json::array({{{"preset", "raycast"}, {"grid", {{"stepp", {0.5}}}}}}));
    EXPECT_NE(message_of(unknown_grid_key).find("variants[0].grid.stepp"), std::string::npos)
        << message_of(unknown_grid_key);

    json unknown_preset = study_document(json::array({{{"preset", "raycats"}}}));
    EXPECT_NE(message_of(unknown_preset).find("raycats"), std::string::npos);
}

TEST(StudyFile, AVariantTheBackendCannotRenderIsRefusedBeforeRendering) {
    json d = study_document(json::array({{{"preset", "raycast"}}, {{"preset", "shear_warp"}, {"backend", "gl"}}}));
    const std::string m = message_of(d);
    EXPECT_NE(m.find("variants[1]"), std::string::npos) << m;
    EXPECT_NE(m.find("backend"), std::string::npos) << m;
}

TEST(StudyFile, ASweptKeyThatDoesNotChangeTheRenderingIsRefused) {
    // Coherent projection samples at cell faces: its step is not used.
    json d = study_document(json::array({{{"preset", "coherent_projection"}, {"grid", {{"step", {1.0, 0.5}}}}}}));
    const std::string m = message_of(d);
    EXPECT_NE(m.find("variants[0].grid.step"), std::string::npos) << m;
    EXPECT_NE(m.find("does not change"), std::string::npos) << m;
}

// A grid is refused before it expands when it has more points than a study can time: a few long
// axes would otherwise parse specs for hours (and their product can overflow).
TEST(StudyFile, GridsOfTooManyPointsAreRefused) {
    auto steps = [](int n) {
        json values = json::array();
        for (int i = 0; i < n; ++i) values.push_back(0.5 + 1e-3 * i);
        return values;
    };
    json one = study_document(json::array({{{"preset", "raycast"}, {"grid", {{"step", steps(10001)}}}}}));
    EXPECT_NE(message_of(one).find("s.json: variants[0].grid: 10001 points (10001); a study has at most 10000"),
              std::string::npos)
        << message_of(one);
    json two = study_document(json::array({{{"preset", "raycast"}, {"grid", {{"step", steps(6000)}}}},
                                           {{"preset", "raycast"}, {"grid", {{"step", steps(6000)}}}}}));
    EXPECT_NE(message_of(two).find("12000 points in all; a study has at most 10000"), std::string::npos)
        << message_of(two);
}

TEST(StudyFile, GridsExpandRowMajorWithTheLastKeyFastest) {
    json d = study_document(json::array(
        {{{"preset", "raycast"}, {"grid", {{"interpolation", {"data", "color"}}, {"step", {0.5, 0.25, 0.125}}}}}}));
    StudyFile s = parse_study(d, "s.json", ".");
    std::vector<StudyPoint> points = expand_study(s);
    ASSERT_EQ(points.size(), 6u);
    EXPECT_EQ(points[1].spec.algorithm.step, 0.25);
    EXPECT_EQ(points[1].spec.algorithm.interpolation, Interpolation::data);
    EXPECT_EQ(points[3].spec.algorithm.interpolation, Interpolation::color);
    EXPECT_EQ(points[3].label, "raycast interpolation=color step=0.5");
}

json strip_times(json j) {
    if (j.is_object()) {
        json out = json::object();
        for (auto &item : j.items())
            if (item.key().find("seconds") == std::string::npos && item.key() != "pareto" && item.key() != "backend_info")
                out[item.key()] = strip_times(item.value());
        return out;
    }
    if (j.is_array()) {
        json out = json::array();
        for (auto &v : j) out.push_back(strip_times(v));
        return out;
    }
    return j;
}

TEST(Study, IsDeterministicInEverythingButItsTimes) {
    json d = study_document(json::array({{{"preset", "raycast"}, {"grid", {{"step", {0.8, 0.4, 0.2}}}}},
                                         {{"preset", "splatting"}, {"grid", {{"footprint_table_size", {16, 256}}}}}}));
    d["metrics"] = {{"threshold", json::array({{{"condition", "a >= 0.2"}}})}};
    StudyFile s = parse_study(d, "s.json", ".");
    StudyResult a = run_study(s);
    s.threads = 2;
    for (StudyVariant &v : s.variants) v.threads = 2;
    StudyResult b = run_study(s);
    json ja = strip_times(a.to_json()), jb = strip_times(b.to_json());
    // The thread count is recorded; everything else must agree bit for bit.
    for (json *j : {&ja, &jb})
        for (auto &p : (*j)["points"]) p.erase("threads");
    EXPECT_EQ(ja.dump(), jb.dump());
    // The threshold layer is compared against the reference's.
    ASSERT_FALSE(a.points.empty());
    ASSERT_EQ(a.points[0].layers.size(), 3u);
    EXPECT_EQ(a.points[0].layers[0].name, "threshold0_cells");
    // Errors fall with the step, and the order fit is recorded for the step sweep alone.
    EXPECT_GT(a.points[0].error.rmse, a.points[2].error.rmse);
    EXPECT_TRUE(a.variants[0].sweeps_step);
    EXPECT_FALSE(a.variants[1].sweeps_step);
    // The reference's own error is estimated, and far below the points' errors.
    EXPECT_GT(a.reference.estimated_error.rmse, 0.0);
    EXPECT_TRUE(a.reference.converged);
}

TEST(Study, WritesTheDirectoryWithAParetoColumnAndEscapedNames) {
    json d = study_document(json::array({{{"preset", "raycast"}, {"name", "<script>x</script>"},
                                          {"grid", {{"step", {0.8, 0.4}}}}}}));
    StudyFile s = parse_study(d, "s.json", ".");
    StudyResult r = run_study(s);
    const fs::path dir = fs::temp_directory_path() / "dvr_study_report_test";
    fs::remove_all(dir);
    write_study_directory(dir.string(), r);
    for (const char *f : {"study.json", "study.csv", "pareto.svg", "order_0.svg", "study.html"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    std::ifstream csv(dir / "study.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_NE(header.find(",pareto"), std::string::npos);
    std::ifstream html(dir / "study.html");
    std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
    EXPECT_EQ(page.find("<script>"), std::string::npos);
    EXPECT_NE(page.find("&lt;script&gt;"), std::string::npos);
    fs::remove_all(dir);
}

TEST(Study, PeersAreScoredAgainstTheSameReferenceAndJoinTheFront) {
    json d = study_document(json::array({{{"preset", "raycast"}, {"grid", {{"step", {0.8, 0.4}}}}}}));
    StudyFile s = parse_study(d, "s.json", ".");
    StudyResult first = run_study(s);
    const fs::path dir = fs::temp_directory_path() / "dvr_study_peers_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Another renderer's image: the reference itself as an 8-bit PNG without alpha, "rendered" in 1 ns
    // (faster than any render of the study, however small).
    write_png((dir / "same.png").string(), first.reference.image);
    std::ofstream(dir / "peers.json") << R"({ "peers": [ { "name": "8-bit copy", "seconds": 1e-9,
        "image": "same.png", "image_conventions": { "alpha": false } } ] })";
    s.peers_file = (dir / "peers.json").string();
    StudyResult r = run_study(s);
    ASSERT_EQ(r.peers.size(), 1u);
    EXPECT_EQ(r.peers[0].error.channels, "rgb");
    // 8-bit rounding of values in [0, 1]: at most half a step, plus float rounding.
    EXPECT_LE(r.peers[0].error.max_abs, 0.5 / 255 + 1e-6);
    EXPECT_TRUE(r.peers[0].pareto);  // the fastest and the most accurate
    // An rgb study scores its own points on r, g, b too.
    StudyFile rgb = s;
    rgb.error_alpha = false;
    StudyResult r_rgb = run_study(rgb);
    EXPECT_EQ(r_rgb.points[0].error.channels, "rgb");
    EXPECT_EQ(r_rgb.to_json()["error"]["name"], "rmse_rgb");
    for (const StudyPointResult &p : r.points) EXPECT_FALSE(p.pareto);

    std::ofstream(dir / "small.json") << R"({ "peers": [ { "name": "x", "seconds": 1, "image": "tiny.png" } ] })";
    write_png((dir / "tiny.png").string(), Image(3, 3));
    s.peers_file = (dir / "small.json").string();
    try {
        (void)run_study(s);
        FAIL();
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("peers[0].image"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("3 x 3"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

// ---- tune ------------------------------------------------------------------------------------------

// run_tune on `scene` written to a temporary directory of its own, one thread, one timed render
// per candidate, within rmse_rgba max_rmse against a reference at tolerance 1e-5.
TuneResult tune_scene(const std::string &name, const json &scene, double max_rmse) {
    const fs::path dir = fs::temp_directory_path() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "scene.json") << scene.dump();
    TuneRequest request;
    request.spec_path = (dir / "scene.json").string();
    request.max_rmse = max_rmse;
    request.tolerance = 1e-5;
    request.repetitions = 1;
    request.threads = 1;
    TuneResult r = run_tune(request);
    fs::remove_all(dir);
    return r;
}

TEST(Tune, ChoosesTheCoarsestStepThatMeetsTheBound) {
    TuneResult r = tune_scene("dvr_tune_test", json::parse(kScene), 2e-3);
    ASSERT_TRUE(r.found);
    EXPECT_LE(r.winner.error.rmse, 2e-3);
    EXPECT_TRUE(r.verified_meets);
    // The next coarser step on the search grid, under the winner's sampling rule, was rendered and
    // does not meet the bound.
    auto rule_of = [](const TuneCandidate &c) { return c.settings.value("sampling_origin", std::string("entry")); };
    bool coarser_fails = false;
    for (const TuneCandidate &c : r.candidates)
        if (rule_of(c) == rule_of(r.winner) && c.grid_index == r.winner.grid_index + 1) coarser_fails = !c.meets;
    EXPECT_TRUE(coarser_fails);
    // The written spec renders to the same bits as the winner did (the verification used it).
    EXPECT_EQ(r.verified_error.rmse, r.winner.error.rmse);
    // Both rules were searched: the left sum from the entry point (the spec's) and the midpoint
    // rule, which is second order on this smooth volume where the left sum is first, so its
    // coarsest step within the bound is at least the left sum's.
    int coarsest[2] = {-1000, -1000};
    for (const TuneCandidate &c : r.candidates) {
        const int m = rule_of(c) == "midpoint" ? 1 : 0;
        if (c.meets) coarsest[m] = std::max(coarsest[m], c.grid_index);
    }
    EXPECT_GT(coarsest[0], -1000);
    EXPECT_GT(coarsest[1], -1000);
    EXPECT_GE(coarsest[1], coarsest[0]);
    // And the midpoint rule with the opacity correction table (the fast path), whose error is the
    // formula's to float rounding: its coarsest step within the bound is the midpoint rule's.
    int coarsest_table = -1000;
    for (const TuneCandidate &c : r.candidates)
        if (c.settings.value("opacity_correction_table", false) && c.meets)
            coarsest_table = std::max(coarsest_table, c.grid_index);
    EXPECT_EQ(coarsest_table, coarsest[1]);
}

TEST(Tune, CellFaceRulesIncludeThePreintegrationTableUnderDataInterpolation) {
    json scene = json::parse(kScene);
    scene["algorithm"] = {{"preset", "raycast_cellface"}, {"interpolation", "data"}};
    TuneResult r = tune_scene("dvr_tune_cellface_test", scene, 1e-2);
    std::vector<std::string> labels;
    for (const TuneCandidate &c : r.candidates) labels.push_back(c.label);
    const std::vector<std::string> expected = {
        "raycast_cellface cell_face_rule=average_data", "raycast_cellface cell_face_rule=preintegrated",
        "raycast_cellface cell_face_rule=preintegrated_table",
        "raycast_cellface cell_face_rule=preintegrated_table preintegration_arithmetic=float32"};
    EXPECT_EQ(labels, expected);
    // The table stands in for the exact rule within 1e-2 (docs/rendering-model.md states its
    // measured bound, far below that): every pre-integrated choice meets this bound.
    ASSERT_TRUE(r.found);
    for (std::size_t i = 1; i < r.candidates.size(); ++i) EXPECT_TRUE(r.candidates[i].meets) << labels[i];
    EXPECT_TRUE(r.verified_meets);
}

TEST(Tune, BadRequestsNameTheOption) {
    TuneRequest request;
    request.spec_path = "/nonexistent/spec.json";
    request.max_rmse = 2.0;
    try {
        check_tune_request(request);
        FAIL();
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("--max-rmse"), std::string::npos) << e.what();
    }
    request.max_rmse = 0.01;
    request.algorithms = {"reference"};
    try {
        check_tune_request(request);
        FAIL();
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("--algorithms"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace dvr
