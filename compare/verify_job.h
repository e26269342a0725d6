// The GL hardware path against the software base for one spec: the procedure behind `dvrcompare
// verify` and the Python module's verify(), with its typed result. GL renders the spec (backend gl;
// a spec naming software is rendered with egl and rgba32f, and the notes say so); the software base
// renders the same spec with the hardware's rasterization rules (fill rule top_left for coherent
// projection and splatting; for coherent projection the triangles GL draws). It measures
//   (a) the vertex records GL received (transform feedback) against the software's, per field;
//   (b) the image difference binned by the distance to the nearest projected polygon edge;
//   (c) which software polygonalization matches the GL image best (coherent projection);
//   (d) RGBA8 against RGBA32F on GL; (e) llvmpipe against softpipe (EGL: in this process, one
//       after the other; OSMesa, which loads one driver per process: in a `dvrcompare render`
//       subprocess);
// each checked against a list of expected differences (gl/expected_differences.txt, compiled in).
// Verification fails when (a) fails or a difference is unexpected, as dEQP fails a test.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/difference_pictures.h"
#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr {

struct VerifyJobOptions {
    // The list of expected differences as text and its name (a file's path); empty: the compiled-in
    // gl/expected_differences.txt.
    std::string expected_differences_text;
    std::string expected_differences_name;
    // The dvrcompare executable that renders OSMesa's second driver in a subprocess; empty: (e) is
    // not measured on OSMesa, and the report says why.
    std::string render_executable;
};

struct VerifyResult {
    nlohmann::json report;              // verify.json
    std::vector<std::string> summary;   // one line per measurement, (a) to (e), then the verdicts
    std::vector<std::string> notes;     // what verify changed in the spec, and why
    std::string headline;               // "verify SPEC: PRESET on GL (...) against the software base (...)"
    Image gl, software;                 // the two images compared in (b)
    ScaledDifference difference;        // |gl - software| scaled to what it shows
    std::optional<Image> over_edges;    // the differing pixels over the polygon edges, where there are edges
    bool passed = false;
};

// InputError naming the spec's algorithm.preset when the GL path does not render it, or naming the
// list of expected differences when it does not parse; throws InputError in a build without GL.
VerifyResult run_verify(RenderSpec spec, const Volume &volume, const VerifyJobOptions &options = {});

// Writes verify.json, verify.html, gl.png, software.png, difference.png and (with edges)
// difference_edges.png into an existing directory.
void write_verify_directory(const std::string &dir, const VerifyResult &result);

}  // namespace dvr
