// dvrcompare: the command line. Parses arguments (CLI11) and dispatches to apps/command_*.cpp.
// Input errors print one line on stderr and exit 2; differences found by `compare` exit 1.
// SIGINT and SIGTERM stop the work (core/cancellation.h): one line, no output, exit 128 + signal.
#include "apps/commands.h"
#include "core/cancellation.h"
#include "core/cost_estimate.h"
#include "core/error.h"

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <exception>

int main(int argc, char **argv) {
    CLI::App app{"dvrcompare: explains why two direct volume rendering images differ"};
    app.require_subcommand(1);

    dvr::cli::RenderOptions render;
    auto *render_cmd = app.add_subcommand("render", "Render a spec into a render directory");
    render_cmd->add_option("spec", render.spec, "Spec file (JSON)")->required();
    render_cmd->add_option("-o,--output", render.output_dir, "Output directory")->required();
    render_cmd->add_option("-j,--threads", render.threads, "Threads (0: all cores)");

    dvr::cli::InfoOptions info;
    auto *info_cmd = app.add_subcommand("info", "Print a volume's grid, type, spacing, range and histogram");
    info_cmd->add_option("volume", info.volume, "Volume file (.nrrd, .nii, .nii.gz)")->required();

    dvr::cli::CompareOptions compare;
    auto *compare_cmd = app.add_subcommand("compare", "Render two specs (or read two render directories) and compare them");
    compare_cmd->add_option("a", compare.a, "Spec file or render directory A")->required();
    compare_cmd->add_option("b", compare.b, "Spec file or render directory B")->required();
    compare_cmd->add_option("-o,--output", compare.output_dir, "Output directory")->required();
    compare_cmd->add_option("--fail", compare.fail, "Fail (exit 1) if a pixel differs by more than this (0-1 scale)");
    compare_cmd->add_option("--warn", compare.warn, "Warn if a pixel differs by more than this (0-1 scale)");
    compare_cmd->add_option("--failpercent", compare.fail_percent, "Allow this percentage of pixels above --fail");
    compare_cmd->add_option("-j,--threads", compare.threads, "Threads (0: all cores)");

    dvr::cli::ProbeOptions probe;
    auto *probe_cmd = app.add_subcommand("probe", "Pixel or cell probe: which cells contribute, and how much");
    probe_cmd->add_option("spec", probe.spec, "Spec file (JSON)")->required();
    probe_cmd->add_option("-o,--output", probe.output_dir, "Output directory")->required();
    auto *pixel_opt = probe_cmd->add_option("--pixel", probe.pixel, "Pixel X,Y")->delimiter(',')->expected(2);
    auto *cell_opt = probe_cmd->add_option("--cell", probe.cell, "Cell I,J,K")->delimiter(',')->expected(3);
    pixel_opt->excludes(cell_opt);
    probe_cmd->add_option("--channel", probe.channel, "Channel the probe pictures draw: r, g, b or a (default a)");
    probe_cmd->add_option("-j,--threads", probe.threads, "Threads (0: all cores)");

    dvr::cli::VerifyOptions verify;
    auto *verify_cmd = app.add_subcommand("verify", "Hardware (GL) against the software base for one spec");
    verify_cmd->add_option("spec", verify.spec, "Spec file (JSON)")->required();
    verify_cmd->add_option("-o,--output", verify.output_dir, "Output directory")->required();
    verify_cmd->add_option("--expected", verify.expected_differences,
                           "A list of expected differences (the format of gl/expected_differences.txt) to "
                           "check against instead of the compiled-in one");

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
    study_cmd->add_option("-j,--threads", study.threads, "Threads (0: all cores; default: the study file's, else 0)");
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
    tune_cmd->add_option("-j,--threads", tune.threads, "Threads (0: all cores)");

    // The cost guard's options, on every command that renders (core/cost_estimate.h).
    dvr::CostBudget budget;
    for (CLI::App *cmd : {render_cmd, compare_cmd, probe_cmd, verify_cmd, study_cmd, tune_cmd}) {
        cmd->add_option("--budget", budget.work,
                        "Refuse a spec estimated to need more composite steps or fragments than this (default 5e9)")
            ->check(CLI::PositiveNumber);
        cmd->add_flag("--force", budget.force, "Render even when the estimate is over the budget or the memory available");
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    dvr::set_cost_budget(budget);
    // `info` never polls the flag: there Ctrl-C keeps its default action and ends the process.
    if (!*info_cmd) dvr::install_cancellation_handlers();
    try {
        if (*render_cmd) return dvr::cli::render(render);
        if (*info_cmd) return dvr::cli::info(info);
        if (*compare_cmd) return dvr::cli::compare(compare);
        if (*probe_cmd) return dvr::cli::probe(probe);
        if (*verify_cmd) return dvr::cli::verify(verify);
        if (*study_cmd) return dvr::cli::study(study);
        if (*tune_cmd) return dvr::cli::tune(tune);
    } catch (const dvr::Cancelled &) {
        const int signal_number = dvr::cancellation_signal();
        std::fprintf(stderr, "dvrcompare: interrupted (%s); no output written\n",
                     signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
        return 128 + (signal_number ? signal_number : SIGINT);
    } catch (const dvr::InputError &e) {
        std::fprintf(stderr, "dvrcompare: %s\n", e.what());
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "dvrcompare: error: %s\n", e.what());
        return 2;
    }
    return 2;
}
