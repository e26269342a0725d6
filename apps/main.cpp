// dvrcompare: the command line. Parses arguments (CLI11) and dispatches to apps/command_*.cpp.
// Input errors print one line on stderr and exit 2; differences found by `compare` exit 1.
// Each command's --help lists its options with their defaults and accepted values, its output files
// and its exit statuses. SIGINT and SIGTERM stop the work (core/cancellation.h): one line, no output,
// exit 128 + signal.
#include "apps/commands.h"
#include "core/cancellation.h"
#include "core/cost_estimate.h"
#include "core/error.h"
#include "core/spec_reader.h"

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace {

constexpr const char *kThreads = "Threads; 0: all cores";

// -j N: an integer >= 0, refused in one line naming the value.
const CLI::Validator kThreadCount(
    [](std::string &text) -> std::string {
        try {
            std::size_t used = 0;
            const long v = std::stol(text, &used);
            if (used == text.size() && v >= 0 && v <= 4096) return "";
        } catch (const std::exception &) {
        }
        return "\"" + text + "\" is not a thread count (an integer in 0..4096; 0: all cores)";
    },
    "0..4096");

// --alpha, --background, --transfer, --row-order: how `which` (an image file, the image) is read.
void add_image_convention_options(CLI::App *command, dvr::cli::ImageConventionOptions &options,
                                  const std::string &which) {
    command->add_option("--alpha", options.alpha, "The alpha of " + which + ": file (what its format declares: PNG "
                        "straight, EXR premultiplied), premultiplied or straight")
        ->capture_default_str();
    command->add_option("--background", options.background, "R,G,B (0-1) " + which + " was composited over; what it is "
                        "compared with is composited over it too and alpha is not compared. Default: none (the image "
                        "needs alpha)");
    command->add_option("--transfer", options.transfer, "The values of " + which + ": linear (intensities, as "
                        "renderers write framebuffers) or srgb (decoded with the sRGB curve)")
        ->capture_default_str();
    command->add_option("--row-order", options.row_order, "Which stored row of " + which + " is the top: top or "
                        "bottom (a glReadPixels dump)")
        ->capture_default_str();
}

// An unknown first word is a misspelt command more often than anything else: name the closest.
int unknown_command(const CLI::App &app, const std::string &word) {
    std::vector<std::string> names;
    for (const CLI::App *sub : app.get_subcommands([](const CLI::App *) { return true; }))
        names.push_back(sub->get_name());
    std::string list;
    for (const std::string &n : names) list += (list.empty() ? "" : ", ") + n;
    const std::string guess = dvr::closest_match(word, names);
    if (guess.empty())
        std::fprintf(stderr, "dvrcompare: \"%s\" is not a command (commands: %s; see dvrcompare --help)\n",
                     word.c_str(), list.c_str());
    else
        std::fprintf(stderr, "dvrcompare: \"%s\" is not a command; did you mean %s? (commands: %s)\n",
                     word.c_str(), guess.c_str(), list.c_str());
    return 2;
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"dvrcompare: explains why two direct volume rendering images differ.\n"
                 "Specs: docs/spec.md. Exit status 2 on bad input (one line on stderr naming the file, key or "
                 "value), with nothing written."};
    app.require_subcommand(1);

    dvr::cli::RenderOptions render;
    auto *render_cmd = app.add_subcommand("render", "Render a spec into a render directory");
    render_cmd->add_option("spec", render.spec, "Spec file (JSON; docs/spec.md)")->required();
    render_cmd->add_option("-o,--output", render.output_dir, "Output directory (written whole or not at all)")
        ->required();
    render_cmd->add_option("-j,--threads", render.threads, kThreads)
        ->check(kThreadCount)
        ->capture_default_str();
    render_cmd->footer(
        "Writes DIR/image.exr (float RGBA, premultiplied), image.png, spec.resolved.json (every default "
        "filled in), render.json (time, threads used, counts); with metrics in the spec also layers/NAME.exr "
        "and .png, probes.json, probes.csv, vertex_records.csv.\nExit status: 0 rendered, 2 bad input.\n");

    dvr::cli::InfoOptions info;
    auto *info_cmd = app.add_subcommand("info", "Print a volume's grid, type, spacing, range and histogram");
    info_cmd->add_option("volume", info.volume, "Volume file: .nrrd, .nhdr, .nii, .nii.gz, .vti, .mha, .mhd, or .raw with --dims and --type")
        ->required();
    info_cmd->add_option("--dims", info.dims, ".raw: grid points I,J,K")->delimiter(',')->expected(3);
    info_cmd->add_option("--type", info.type, ".raw: value type")
        ->check(CLI::IsMember({"uint8", "int8", "uint16", "int16", "uint32", "int32", "uint64", "int64", "float32",
                               "float64"}));
    info_cmd->add_option("--endian", info.endian, ".raw: byte order")
        ->check(CLI::IsMember({"little", "big"}))
        ->capture_default_str();
    info_cmd->add_option("--header-bytes", info.header_bytes, ".raw: bytes to skip at the start")
        ->check(CLI::Range(0LL, 1LL << 40))
        ->capture_default_str();
    info_cmd->footer("Prints to stdout; writes no file.\nExit status: 0, or 2 on bad input.\n");

    dvr::cli::CompareOptions compare;
    auto *compare_cmd = app.add_subcommand("compare", "Render two specs (or read render directories, or another renderer's image files) and compare them");
    compare_cmd->add_option("a", compare.a, "Spec file, render directory or image file A (any format OpenImageIO reads)")->required();
    compare_cmd->add_option("b", compare.b, "Spec file, render directory or image file B (any format OpenImageIO reads)")->required();
    compare_cmd->add_option("-o,--output", compare.output_dir, "Output directory (written whole or not at all)")
        ->required();
    auto *fail_opt = compare_cmd->add_option(
        "--fail", compare.fail, "Exit 1 if more than --failpercent % of the pixels differ by more than this in some channel (0-1 scale); default: unset");
    compare_cmd->add_option("--warn", compare.warn, "Print how many pixels differ by more than this (0-1 scale); default: unset");
    compare_cmd->add_option("--failpercent", compare.fail_percent, "With --fail: the percentage of pixels allowed above it, in [0, 100]")
        ->needs(fail_opt)
        ->capture_default_str();
    compare_cmd->add_option("--magnify", compare.magnify,
                            "Difference pictures show |A - B| times this: a positive number, or auto (one in a hundred "
                            "differing pixels saturates)")
        ->capture_default_str();
    compare_cmd->add_option("-j,--threads", compare.threads, kThreads)
        ->check(kThreadCount)
        ->capture_default_str();
    add_image_convention_options(compare_cmd, compare.conventions, "an image file");
    compare_cmd->footer(
        "Writes DIR/report.json (every number), report.html (self-contained), difference.png (|A - B|, magnified), "
        "difference_signed.png, difference.exr (A - B, float), layers/ (the A - B metric layers, when both sides "
        "have metrics), and a/, b/: the render directory of each side rendered here.\n"
        "Exit status: without --fail, 0 when the images are identical and 1 when they differ; with --fail T, 1 "
        "when more than --failpercent % of the pixels differ by more than T, else 0; 2 on bad input.\n");

    dvr::cli::MatchCommandOptions match;
    auto *match_cmd = app.add_subcommand("match", "Which algorithm made an image: the spec's scene rendered with the Table 1 simulations and their axes, ranked by distance to the image");
    match_cmd->add_option("spec", match.spec, "Spec file (JSON): the scene the image's renderer was given")->required();
    match_cmd->add_option("image", match.image, "Image file (any format OpenImageIO reads)")->required();
    match_cmd->add_option("-o,--output", match.output_dir, "Output directory (written whole or not at all)")->required();
    add_image_convention_options(match_cmd, match.conventions, "the image");
    match_cmd->add_option("-j,--threads", match.threads, kThreads)
        ->check(kThreadCount)
        ->capture_default_str();
    match_cmd->footer(
        "Writes DIR/match.json (every candidate with its settings and distance, ranked), report.json and "
        "report.html (the nearest candidate against the image, as compare writes them) and nearest/ (its render "
        "directory).\nExit status: 0, or 2 on bad input.\n");

    dvr::cli::ProbeOptions probe;
    auto *probe_cmd = app.add_subcommand("probe", "Pixel or cell probe: which cells contribute, and how much");
    probe_cmd->add_option("spec", probe.spec, "Spec file (JSON; docs/spec.md)")->required();
    probe_cmd->add_option("-o,--output", probe.output_dir, "Output directory (written whole or not at all)")->required();
    auto *pixel_opt = probe_cmd->add_option("--pixel", probe.pixel, "Pixel X,Y (x to the right, y down, from 0)");
    auto *cell_opt = probe_cmd->add_option("--cell", probe.cell, "Cell I,J,K (voxel for splatting), from 0");
    pixel_opt->excludes(cell_opt);
    auto *channel_opt = probe_cmd->add_option("--channel", probe.channel, "--pixel only: the channel the pictures draw: r, g, b or a")
        ->capture_default_str();
    channel_opt->excludes(cell_opt);
    probe_cmd->add_option("-j,--threads", probe.threads, kThreads)
        ->check(kThreadCount)
        ->capture_default_str();
    probe_cmd->footer(
        "Writes DIR/probe.json and probe.csv; for --pixel also probe_absolute.svg/.png, probe_additive.svg/.png "
        "(the contributing cells seen from the side) and their *_cells zooms; for --cell data_probe_absolute.exr/.png "
        "and data_probe_additive.exr/.png. Warns on stderr when the probe lights few or no pixels.\n"
        "Exit status: 0, or 2 on bad input.\n");

    dvr::cli::VerifyOptions verify;
    auto *verify_cmd = app.add_subcommand("verify", "Hardware (GL) against the software base for one spec");
    verify_cmd->add_option("spec", verify.spec, "Spec file (JSON; docs/spec.md)")->required();
    verify_cmd->add_option("-o,--output", verify.output_dir, "Output directory (written whole or not at all)")->required();
    verify_cmd->add_option("--expected", verify.expected_differences,
                           "A list of expected differences (the format of gl/expected_differences.txt) to "
                           "check against instead of the compiled-in one");
    verify_cmd->footer(
        "Writes DIR/verify.json, verify.html, gl.png, software.png, difference.png.\n"
        "Exit status: 0 when the vertex records GL received match the software's (or do not apply), 1 when they "
        "do not, 2 on bad input or in a build without GL. Differences listed in gl/expected_differences.txt are "
        "reported, not failed.\n");

    dvr::cli::StudyOptions study;
    auto *study_cmd = app.add_subcommand(
        "study", "Speed against accuracy across Table 1: a study file's variants against the reference, the "
                 "Pareto front, convergence orders (writes study.json, study.csv, pareto.svg, order_N.svg, study.html)");
    study_cmd->add_option("file", study.file, "Study file (JSON), or a spec file with --steps")->required();
    study_cmd->add_option("-o,--output", study.output_dir, "Output directory")->required();
    study_cmd->add_option("--steps", study.steps, "Shorthand: the spec's algorithm at these steps (world units), e.g. 1,0.5,0.25")
        ->delimiter(',');
    study_cmd->add_option("--tolerance", study.tolerance, "With --steps: the reference's error bound per channel (default 1e-6)");
    study_cmd->add_option("--repetitions", study.repetitions, "With --steps: timed renders per point (default 3)");
    study_cmd->add_option("-j,--threads", study.threads, "Threads (0: all cores; default: the study file's, else 0)")
        ->check(kThreadCount);
    study_cmd->add_option("--peers", study.peers,
                          "Points file of other renderers {\"peers\": [{name, seconds, image}]} scored and drawn beside "
                          "the study's points (scripts/vtk/vtk_peers.sh writes one for VTK)");

    dvr::cli::TuneOptions tune;
    auto *tune_cmd = app.add_subcommand(
        "tune", "The cheapest setting within an error bound: searches the knobs of the spec's algorithm (or of "
                "--algorithms) and writes the fastest spec whose error against the reference stays within the bound");
    tune_cmd->add_option("spec", tune.spec, "Spec file (JSON)")->required();
    tune_cmd->add_option("-o,--output", tune.output_dir, "Output directory (spec.json, tune.json)")->required();
    tune_cmd->add_option("--max-rmse", tune.max_rmse, "Bound on rmse_rgba against the reference (0-1 scale)");
    tune_cmd->add_option("--max-abs", tune.max_abs, "Bound on the largest |difference| of any channel (0-1 scale)");
    tune_cmd->add_option("--algorithms", tune.algorithms, "Presets to try, e.g. raycast,volume_texture (default: the spec's)")
        ->delimiter(',');
    tune_cmd->add_option("--tolerance", tune.tolerance, "The reference's error bound per channel (default 1e-6)");
    tune_cmd->add_option("--repetitions", tune.repetitions, "Timed renders of each candidate (default 3)");
    tune_cmd->add_option("-j,--threads", tune.threads, kThreads)->check(kThreadCount)->capture_default_str();

    // The cost guard's options, on every command that renders (core/cost_estimate.h).
    dvr::CostBudget budget;
    for (CLI::App *cmd : {render_cmd, compare_cmd, match_cmd, probe_cmd, verify_cmd, study_cmd, tune_cmd}) {
        cmd->add_option("--budget", budget.work,
                        "Refuse a spec estimated to need more composite steps or fragments than this (default 5e9)")
            ->check(CLI::PositiveNumber);
        cmd->add_flag("--force", budget.force, "Render even when the estimate is over the budget or the memory available");
    }

    dvr::cli::SchemaOptions schema;
    auto *schema_cmd = app.add_subcommand(
        "schema", "Print the JSON Schema of a spec or a study file (docs/spec.schema.json, docs/study.schema.json), or with --markdown its reference (docs/spec.md, docs/study.md)");
    schema_cmd->add_option("document", schema.document, "The document described: spec or study")
        ->check(CLI::IsMember({"spec", "study"}))
        ->capture_default_str();
    schema_cmd->add_flag("--markdown", schema.markdown, "Print the Markdown reference instead of the JSON Schema");
    schema_cmd->footer("Prints to stdout; writes no file.\nExit status: 0, or 2 on bad input.\n");

    if (argc >= 2 && argv[1][0] != '-') {
        bool known = false;
        for (const CLI::App *sub : app.get_subcommands([](const CLI::App *) { return true; }))
            known = known || sub->get_name() == argv[1];
        if (!known) return unknown_command(app, argv[1]);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help
        // One line, like every other input error.
        std::fprintf(stderr, "dvrcompare: %s (see --help)\n", e.what());
        return 2;
    }
    probe.channel_given = channel_opt->count() > 0;
    dvr::set_cost_budget(budget);
    // `info` never polls the flag: there Ctrl-C keeps its default action and ends the process.
    if (!*info_cmd) dvr::install_cancellation_handlers();
    try {
        if (*render_cmd) return dvr::cli::render(render);
        if (*info_cmd) return dvr::cli::info(info);
        if (*compare_cmd) return dvr::cli::compare(compare);
        if (*probe_cmd) return dvr::cli::probe(probe);
        if (*match_cmd) return dvr::cli::match(match);
        if (*verify_cmd) return dvr::cli::verify(verify);
        if (*study_cmd) return dvr::cli::study(study);
        if (*tune_cmd) return dvr::cli::tune(tune);
        if (*schema_cmd) return dvr::cli::schema(schema);
    } catch (const dvr::Cancelled &) {
        const int signal_number = dvr::cancellation_signal();
        std::fprintf(stderr, "dvrcompare: interrupted (%s); no output written\n",
                     signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
        return 128 + (signal_number ? signal_number : SIGINT);
    } catch (const dvr::InputError &e) {
        std::fprintf(stderr, "dvrcompare: %s\n", e.what());
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "dvrcompare: internal error: %s\n", e.what());
        return 3;
    }
    return 2;
}
