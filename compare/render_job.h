// A render job: a spec file (or a parsed spec) in, a rendered Frame with its metrics out, and the
// render directory that holds it (image.exr, image.png, spec.resolved.json, render.json,
// layers/NAME.exr, probes.json, probes.csv, vertex_records.csv). Dispatches to the software base or
// the GL path by spec.backend; collects the metrics the spec asks for (none: no observer at all).
#pragma once

#include "core/cost_estimate.h"
#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"

#include <nlohmann/json.hpp>

#include <string>

namespace dvr {

struct RenderResult {
    RenderSpec spec;           // resolved against the volume
    nlohmann::json resolved;   // to_json(spec)
    Frame frame;
    int threads = 0;           // the threads the rendering ran on (1 for GL)
    CostEstimate estimate;     // what the cost guard estimated before rendering (render.json "estimate")
};

// Loads the volume, resolves the spec, checks the estimated cost against the process's budget
// (core/cost_estimate.h: InputError when over it), renders, collects metrics.
RenderResult render_spec(RenderSpec spec, int threads = 0);
RenderResult render_spec(RenderSpec spec, const Volume &volume, int threads = 0);
RenderResult render_spec_file(const std::string &path, int threads = 0);

// Writes a render directory atomically: everything goes into a temporary sibling directory that
// replaces `dir` at the end, so a failure never leaves a half-written directory. An existing `dir`
// is replaced only if it is empty or a render directory (holds render.json); otherwise an error.
void write_render_directory(const std::string &dir, const RenderResult &result);

// Reads a render directory back (image, layers, probes, stats, resolved spec).
struct RenderDirectory {
    std::string path;
    nlohmann::json resolved;
    nlohmann::json render;
    Frame frame;
};
RenderDirectory read_render_directory(const std::string &dir);
bool is_render_directory(const std::string &path);

}  // namespace dvr
