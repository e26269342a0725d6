// The subcommands of `dvrcompare`, one function each (apps/command_*.cpp). Each returns the process
// exit code; InputError propagates to main, which prints its one line and exits 2.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dvr {
struct ForeignImageConventions;
}

namespace dvr::cli {

// Prints each warning of a parsed spec (RenderSpec::warnings) on stderr as "dvrcompare: warning: ...",
// each line once per process however many specs repeat it (apps/spec_warnings.cpp).
void print_spec_warnings(const std::vector<std::string> &warnings);

struct RenderOptions {
    std::string spec;
    std::string output_dir;
    int threads = 0;  // 0: all cores
};
int render(const RenderOptions &options);

struct InfoOptions {
    std::string volume;
    // .raw files only: the grid and value type a spec's volume.dims and volume.type would give.
    std::vector<int> dims;
    std::string type;
    std::string endian = "little";
    long long header_bytes = 0;
};
int info(const InfoOptions &options);

// How to read another renderer's image file (io/foreign_image.h): compare's and match's options.
struct ImageConventionOptions {
    std::string alpha = "file";       // file, premultiplied, straight
    std::string background;           // "R,G,B" it was composited over; empty: none (the file has alpha)
    std::string transfer = "linear";  // linear, srgb
    std::string row_order = "top";    // top, bottom
    bool any_given() const {          // some option differs from its default
        return alpha != "file" || !background.empty() || transfer != "linear" || row_order != "top";
    }
};
// InputError naming the option (--alpha, --background, --transfer, --row-order) whose value is bad.
ForeignImageConventions parse_image_conventions(const ImageConventionOptions &options);

struct CompareOptions {
    std::string a, b;  // spec files, render directories or image files (compare/foreign_image.h)
    std::string output_dir;
    double fail = -1.0, warn = -1.0;  // tolerances on the max absolute difference (0-1); < 0: unset
    double fail_percent = 0.0;        // share of pixels allowed above fail
    std::string magnify = "10";       // difference images: |A - B| x this, or "auto" (auto_magnify)
    int threads = 0;
    ImageConventionOptions conventions;  // of an image file side
};
int compare(const CompareOptions &options);

struct ProbeOptions {
    std::string spec;
    std::string output_dir;
    std::string pixel;  // "X,Y", as given (parsed and checked by probe())
    std::string cell;   // "I,J,K"
    std::string channel = "a";  // the channel the pixel-probe pictures draw: r, g, b or a
    bool channel_given = false;  // --channel was on the command line
    int threads = 0;
};
int probe(const ProbeOptions &options);

struct VerifyOptions {
    std::string spec;
    std::string output_dir;
    std::string expected_differences;  // a list to check against instead of the compiled-in one
};
int verify(const VerifyOptions &options);

struct MatchCommandOptions {
    std::string spec;
    std::string image;
    std::string output_dir;
    ImageConventionOptions conventions;  // the image's, as for compare
    int threads = 0;
};
int match(const MatchCommandOptions &options);

struct StudyOptions {
    std::string file;  // a study file, or with --steps a spec file
    std::string output_dir;
    std::vector<double> steps;  // the shorthand: the spec's algorithm at these steps
    std::optional<double> tolerance;    // shorthand only: the reference's bound (default 1e-6)
    std::optional<int> repetitions;     // shorthand only: timed renders per point (default 3)
    std::optional<int> threads;         // overrides the study file's threads
    std::string peers;                  // a points file of other renderers (overrides the study file's)
};
int study(const StudyOptions &options);

struct TuneOptions {
    std::string spec;
    std::string output_dir;
    std::optional<double> max_rmse;     // bound on the study's RMSE (0-1 scale)
    std::optional<double> max_abs;      // bound on the largest |difference| (0-1 scale)
    std::vector<std::string> algorithms;  // presets to try (default: the spec's)
    double tolerance = 1e-6;            // the reference's bound
    int repetitions = 3;
    int threads = 0;
};
int tune(const TuneOptions &options);

struct SchemaOptions {
    std::string document = "spec";  // the document described: spec
    bool markdown = false;          // the reference page instead of the JSON Schema
};
int schema(const SchemaOptions &options);

}  // namespace dvr::cli
