// The dvrcompare Python module: the library's render, compare, probe and match as Python functions
// over numpy. Results are the numbers the commands write (report.json, probe.json, ...), as Python
// objects; images and layers are numpy arrays that own the renderer's buffers (no copy). Bad input
// raises ValueError with the one-line message the command prints.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "io/foreign_image.h"
#include "compare/match.h"
#include "compare/probe_job.h"
#include "compare/render_job.h"
#include "compare/study.h"
#include "compare/study_file.h"
#include "compare/tune.h"
#include "compare/verify_job.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/spec.h"
#include "core/volume_io.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

using dvr::InputError;

// nlohmann::json <-> Python through the json module: exact for doubles (both print 17 significant
// digits and parse them back), NaN written as null as in the commands' files.
py::object to_python(const nlohmann::json &j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json from_python(const py::handle &object, const std::string &where) {
    std::string text;
    try {
        text = py::module_::import("json").attr("dumps")(object).cast<std::string>();
    } catch (const py::error_already_set &e) {
        throw InputError(where + ": not JSON-serialisable: " + std::string(py::str(e.value())));
    }
    return nlohmann::json::parse(text);
}

// A numpy array that owns `buffer` (moved onto the heap, freed with the array): no copy.
template <typename T, typename Element>
py::array_t<Element> owning_array(std::vector<T> &&buffer, std::vector<py::ssize_t> shape) {
    auto *heap = new std::vector<T>(std::move(buffer));
    py::capsule owner(heap, [](void *p) { delete static_cast<std::vector<T> *>(p); });
    std::vector<py::ssize_t> strides(shape.size());
    py::ssize_t stride = sizeof(Element);
    for (std::size_t n = shape.size(); n-- > 0;) {
        strides[n] = stride;
        stride *= shape[n];
    }
    return py::array_t<Element>(shape, strides, reinterpret_cast<const Element *>(heap->data()), owner);
}

py::array_t<float> image_array(dvr::Image &&image) {
    const int w = image.width, h = image.height;
    static_assert(sizeof(glm::vec4) == 4 * sizeof(float), "glm::vec4 is four packed floats");
    return owning_array<glm::vec4, float>(std::move(image.pixels), {h, w, 4});
}

py::array_t<float> layer_array(dvr::Layer &&layer) {
    const int w = layer.width, h = layer.height;
    return owning_array<float, float>(std::move(layer.values), {h, w});
}

// numpy dtype -> the loaders' scalar type names.
std::string scalar_type(const py::dtype &dtype) {
    const char kind = dtype.kind();
    const auto size = dtype.itemsize();
    if (kind == 'f' && size == 4) return "float32";
    if (kind == 'f' && size == 8) return "float64";
    if ((kind == 'i' || kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8))
        return std::string(kind == 'u' ? "uint" : "int") + std::to_string(size * 8);
    throw InputError("volume: dtype " + py::str(static_cast<const py::handle &>(dtype)).cast<std::string>() +
                     " is not one of uint8 ... uint64, int8 ... int64, float32, float64");
}

glm::dvec3 triple(const py::handle &object, const char *name) {
    std::vector<double> v;
    try {
        v = object.cast<std::vector<double>>();
    } catch (const py::cast_error &) {
        throw InputError(std::string(name) + ": expected three numbers");
    }
    if (v.size() != 3) throw InputError(std::string(name) + ": expected three numbers, got " + std::to_string(v.size()));
    return {v[0], v[1], v[2]};
}

// A spec given as a dict, a JSON string or a path, and optionally a volume array: the parsed spec, the
// volume, and the resolved spec's volume entry when it came from the array.
struct SpecInput {
    dvr::RenderSpec spec;
    dvr::Volume volume;
    nlohmann::json array_volume;  // null unless the volume is an array
};

nlohmann::json spec_document(const py::object &spec, std::string &where, std::string &base_directory) {
    base_directory = fs::current_path().string();
    if (py::isinstance<py::dict>(spec)) {
        where = "spec";
        return from_python(spec, where);
    }
    std::string text;
    if (py::isinstance<py::str>(spec)) {
        text = spec.cast<std::string>();
    } else if (py::hasattr(spec, "__fspath__")) {
        text = py::str(spec.attr("__fspath__")()).cast<std::string>();
    } else {
        throw InputError("spec: expected a dict, a JSON string or a path");
    }
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && text[first] == '{') {
        where = "spec";
        try {
            return nlohmann::json::parse(text);
        } catch (const nlohmann::json::exception &e) {
            throw InputError(std::string("spec: not valid JSON: ") + e.what());
        }
    }
    where = text;  // a path: parsed as the command parses it
    return nullptr;
}

// The spec's warnings (keys given where they do not apply) as Python warnings, the lines the
// commands print on stderr.
void warn_spec(const dvr::RenderSpec &spec) {
    for (const std::string &w : spec.warnings)
        if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
}

SpecInput read_spec_unwarned(const py::object &spec, const py::object &volume, const py::object &spacing,
                             const py::object &origin);

SpecInput read_spec(const py::object &spec, const py::object &volume, const py::object &spacing,
                    const py::object &origin) {
    SpecInput input = read_spec_unwarned(spec, volume, spacing, origin);
    warn_spec(input.spec);
    return input;
}

SpecInput read_spec_unwarned(const py::object &spec, const py::object &volume, const py::object &spacing,
                             const py::object &origin) {
    SpecInput input;
    std::string where, base_directory;
    nlohmann::json document = spec_document(spec, where, base_directory);
    if (volume.is_none()) {
        input.spec = document.is_null() ? dvr::parse_spec_file(where) : dvr::parse_spec(document, where, base_directory);
        input.volume = dvr::load_volume(input.spec.volume);
        return input;
    }
    if (document.is_null()) {
        const fs::path path(where);
        std::ifstream in(path);
        if (!in) throw InputError(where + ": file not found");
        try {
            document = nlohmann::json::parse(in);
        } catch (const nlohmann::json::exception &e) {
            throw InputError(where + ": not valid JSON: " + e.what());
        }
        base_directory = path.parent_path().string();
    }
    if (!document.is_object()) throw InputError(where + ": a spec is a JSON object");
    nlohmann::json &v = document["volume"];
    if (v.is_null()) v = nlohmann::json::object();
    for (const char *key : {"path", "generator"})
        if (v.contains(key))
            throw InputError(where + ": volume." + key +
                             ": the volume is given as an array; remove volume.path / volume.generator or the array");
    // The array as a grid: numpy's C order (k, j, i) is the files' order, i fastest.
    py::array array = py::array::ensure(volume);
    if (!array) throw InputError("volume: expected a numpy array");
    if (array.ndim() != 3)
        throw InputError("volume: the array has " + std::to_string(array.ndim()) +
                         " dimensions; expected 3, shaped (nz, ny, nx)");
    const std::string type = scalar_type(array.dtype());
    array = py::array::ensure(array, py::array::c_style);  // a copy only when not C-contiguous
    const glm::ivec3 dims(static_cast<int>(array.shape(2)), static_cast<int>(array.shape(1)),
                          static_cast<int>(array.shape(0)));
    const glm::dvec3 s = triple(spacing, "spacing"), o = triple(origin, "origin");
    // The array first, so its errors name it (volume.non_finite read here as the spec reader does).
    const dvr::NonFinitePolicy policy =
        v.contains("non_finite") && v["non_finite"] == "zero" ? dvr::NonFinitePolicy::zero : dvr::NonFinitePolicy::error;
    input.volume = dvr::volume_from_memory("volume", dims, type, array.data(), s, o, policy);
    // The spec's grid-dependent checks see a generator of the same grid; the array replaces it.
    v["generator"] = "constant";
    v["size"] = {dims.x, dims.y, dims.z};
    v["spacing"] = {s.x, s.y, s.z};
    input.spec = dvr::parse_spec(document, where, base_directory);
    input.array_volume = {{"array", {{"shape", {dims.z, dims.y, dims.x}}, {"dtype", type},
                                     {"spacing", {s.x, s.y, s.z}}, {"origin", {o.x, o.y, o.z}}}},
                          {"data_model", dvr::to_string(input.spec.volume.data_model)},
                          {"non_finite", dvr::to_string(input.spec.volume.non_finite)}};
    return input;
}

py::dict render_result_dict(dvr::RenderResult &&result, const nlohmann::json &array_volume) {
    py::dict out;
    nlohmann::json resolved = result.resolved;
    if (!array_volume.is_null()) resolved["volume"] = array_volume;
    out["spec"] = to_python(resolved);
    out["stats"] = to_python(result.frame.stats.to_json());
    out["probes"] = to_python(result.frame.probes);
    py::dict layers;
    for (dvr::Layer &layer : result.frame.layers) {
        const std::string name = layer.name;
        layers[py::str(name)] = layer_array(std::move(layer));
    }
    out["layers"] = layers;
    out["image"] = image_array(std::move(result.frame.image));
    return out;
}

py::dict render(const py::object &spec, const py::object &volume, const py::object &spacing,
                const py::object &origin, int threads) {
    SpecInput input = read_spec(spec, volume, spacing, origin);
    dvr::RenderResult result;
    {
        py::gil_scoped_release release;
        result = dvr::render_spec(std::move(input.spec), input.volume, threads);
    }
    return render_result_dict(std::move(result), input.array_volume);
}

// ---- compare ------------------------------------------------------------------------------------

dvr::ForeignImageConventions conventions_from(const std::string &alpha, const py::object &background,
                                              const std::string &transfer, const std::string &row_order) {
    dvr::ForeignImageConventions c;
    c.alpha = dvr::parse_alpha_convention(alpha, "alpha");
    c.transfer = dvr::parse_transfer_curve(transfer, "transfer");
    c.row_order = dvr::parse_row_order(row_order, "row_order");
    if (!background.is_none()) c.background = triple(background, "background");
    return c;
}

// One side of a comparison: a render() result, an (H, W, 4) array, a render directory, an image file or
// a spec (dict, JSON string, path).
struct Side {
    std::string name;
    nlohmann::json resolved = nullptr;
    nlohmann::json foreign = nullptr;
    dvr::Frame frame;
    bool rendered_or_read = false;  // false: an image from outside (composited over a background if given)
};

dvr::Image image_from_array(const py::handle &object, const std::string &where) {
    py::array_t<float, py::array::c_style | py::array::forcecast> a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
    if (!a || a.ndim() != 3 || a.shape(2) != 4)
        throw InputError(where + ": expected an image array shaped (height, width, 4)");
    dvr::Image image(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
    std::memcpy(image.pixels.data(), a.data(), image.pixels.size() * sizeof(glm::vec4));
    return image;
}

Side read_side(const py::object &object, const std::string &which, const dvr::ForeignImageConventions &conventions,
               int threads) {
    Side side;
    side.name = which;
    if (py::isinstance<py::dict>(object) && object.cast<py::dict>().contains("image") &&
        object.cast<py::dict>().contains("spec")) {
        const py::dict d = object.cast<py::dict>();
        side.frame.image = image_from_array(d["image"], which + "[\"image\"]");
        side.resolved = from_python(d["spec"], which);
        if (d.contains("layers"))
            for (const auto &[name, layer] : d["layers"].cast<py::dict>()) {
                py::array_t<float, py::array::c_style | py::array::forcecast> a =
                    py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(layer);
                dvr::Layer l(py::str(name).cast<std::string>(), static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
                std::memcpy(l.values.data(), a.data(), l.values.size() * sizeof(float));
                side.frame.layers.push_back(std::move(l));
            }
        side.rendered_or_read = true;
        return side;
    }
    if (py::isinstance<py::array>(object)) {
        side.frame.image = image_from_array(object, which);
        return side;
    }
    if (py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__")) {
        const std::string text = py::str(py::isinstance<py::str>(object) ? object : object.attr("__fspath__")());
        const std::string extension = fs::path(text).extension().string();
        if (dvr::is_render_directory(text)) {
            dvr::RenderDirectory dir = dvr::read_render_directory(text);
            side.name = text;
            side.resolved = std::move(dir.resolved);
            side.frame = std::move(dir.frame);
            side.rendered_or_read = true;
            return side;
        }
        if (text.find('{') == std::string::npos && extension != ".json" && !fs::is_directory(text)) {
            dvr::ForeignImage image = dvr::read_foreign_image(text, conventions);
            side.name = text;
            side.frame.image = std::move(image.image);
            side.foreign = std::move(image.description);
            return side;
        }
    }
    SpecInput input = read_spec(object, py::none(), py::none(), py::none());
    dvr::RenderResult result;
    {
        py::gil_scoped_release release;
        result = dvr::render_spec(std::move(input.spec), input.volume, threads);
    }
    side.resolved = result.resolved;
    side.frame = std::move(result.frame);
    side.rendered_or_read = true;
    return side;
}

py::dict compare(const py::object &a, const py::object &b, const std::string &alpha, const py::object &background,
                 const std::string &transfer, const std::string &row_order, int threads) {
    const dvr::ForeignImageConventions conventions = conventions_from(alpha, background, transfer, row_order);
    Side side_a = read_side(a, "a", conventions, threads);
    Side side_b = read_side(b, "b", conventions, threads);
    if (conventions.background)
        for (Side *side : {&side_a, &side_b})
            if (side->rendered_or_read)
                side->frame.image = dvr::composite_over(side->frame.image, *conventions.background);
    dvr::ReportOptions options;
    dvr::FrameComparison comparison;
    nlohmann::json report;
    {
        py::gil_scoped_release release;
        comparison = dvr::compare_frames(side_a.frame, side_b.frame, options);
        report = dvr::make_report_json({side_a.name, side_a.resolved, &side_a.frame},
                                       {side_b.name, side_b.resolved, &side_b.frame}, comparison, options);
    }
    if (!side_a.foreign.is_null()) report["a"]["foreign_image"] = side_a.foreign;
    if (!side_b.foreign.is_null()) report["b"]["foreign_image"] = side_b.foreign;
    py::dict out = to_python(report);
    py::dict layers;
    for (dvr::LayerComparison &lc : comparison.layers) {
        const std::string name = lc.name;
        layers[py::str(name)] = layer_array(std::move(lc.difference.layer));
    }
    out["layer_differences"] = layers;
    return out;
}

// ---- probe --------------------------------------------------------------------------------------

py::dict probe(const py::object &spec, const py::object &pixel, const py::object &cell, const py::object &volume,
               const py::object &spacing, const py::object &origin, int threads) {
    std::optional<glm::ivec2> p;
    std::optional<glm::ivec3> c;
    if (!pixel.is_none()) {
        const auto v = pixel.cast<std::vector<int>>();
        if (v.size() != 2) throw InputError("pixel: expected (x, y)");
        p = glm::ivec2(v[0], v[1]);
    }
    if (!cell.is_none()) {
        const auto v = cell.cast<std::vector<int>>();
        if (v.size() != 3) throw InputError("cell: expected (i, j, k)");
        c = glm::ivec3(v[0], v[1], v[2]);
    }
    if (p.has_value() == c.has_value()) throw InputError("probe: give exactly one of pixel=(x, y) and cell=(i, j, k)");
    SpecInput input = read_spec(spec, volume, spacing, origin);
    dvr::ProbeResult result;
    {
        py::gil_scoped_release release;
        result = dvr::run_probe(std::move(input.spec), input.volume, p, c, threads);
    }
    // probe.json's content, and for a cell its data probe as two arrays.
    py::dict out;
    out["preset"] = dvr::to_string(result.render.spec.algorithm.preset);
    if (result.pixel) {
        out["pixel_probe"] = to_python(result.pixel->to_json());
        const glm::vec4 px = result.render.frame.image.at(p->x, p->y);
        out["rendered_pixel"] = py::make_tuple(px.x, px.y, px.z, px.w);
    } else {
        out["cell_probe"] = to_python(result.cell->to_json());
        py::dict data_probe;
        for (dvr::Layer &layer : result.render.frame.layers)
            for (const char *kind : {"absolute", "additive"})
                if (layer.name == "data_probe" + std::to_string(result.data_probe_index) + "_" + kind)
                    data_probe[kind] = layer_array(std::move(layer));
        out["data_probe"] = data_probe;
    }
    return out;
}

// ---- match --------------------------------------------------------------------------------------

py::dict match(const py::object &spec, const py::object &image, const std::string &alpha, const py::object &background,
               const std::string &transfer, const std::string &row_order, int threads) {
    const dvr::ForeignImageConventions conventions = conventions_from(alpha, background, transfer, row_order);
    dvr::Image target;
    nlohmann::json description = nullptr;
    if (py::isinstance<py::array>(image)) {
        target = image_from_array(image, "image");
    } else {
        const std::string path = py::str(py::isinstance<py::str>(image) ? image : image.attr("__fspath__")());
        dvr::ForeignImage foreign = dvr::read_foreign_image(path, conventions);
        target = std::move(foreign.image);
        description = std::move(foreign.description);
    }
    SpecInput input = read_spec(spec, py::none(), py::none(), py::none());
    dvr::MatchOptions options;
    options.background = conventions.background;
    options.threads = threads;
    dvr::MatchResult result;
    {
        py::gil_scoped_release release;
        result = dvr::match_image(input.spec, input.volume, target, options);
    }
    nlohmann::json j = result.to_json();
    if (!description.is_null()) j["image"] = description;
    return to_python(j);
}

// ---- study and tune -----------------------------------------------------------------------------

std::string path_text(const py::object &object, const char *what) {
    if (py::isinstance<py::str>(object)) return object.cast<std::string>();
    if (py::hasattr(object, "__fspath__")) return py::str(object.attr("__fspath__")()).cast<std::string>();
    throw InputError(std::string(what) + ": expected a path");
}

py::dict study(const py::object &study, const std::vector<double> &steps, double tolerance, int repetitions,
               const py::object &threads) {
    dvr::StudyFile file;
    if (!steps.empty()) {
        // The command's shorthand `study SPEC --steps ...`, with its checks.
        if (!(tolerance > 0.0) || !(tolerance < 1.0))
            dvr::throw_input_error("tolerance", "{} is not in (0, 1)", tolerance);
        if (repetitions < 1) dvr::throw_input_error("repetitions", "{} is not at least 1", repetitions);
        file = dvr::step_study(path_text(study, "study"), steps, tolerance, repetitions,
                               threads.is_none() ? 0 : threads.cast<int>());
    } else if (py::isinstance<py::dict>(study)) {
        file = dvr::parse_study(from_python(study, "study"), "study", fs::current_path().string());
    } else {
        file = dvr::parse_study_file(path_text(study, "study"));
    }
    if (!threads.is_none() && steps.empty()) file.threads = threads.cast<int>();
    dvr::StudyResult result;
    {
        py::gil_scoped_release release;
        result = dvr::run_study(file);
    }
    return to_python(result.to_json());
}

py::dict tune(const py::object &spec, const py::object &max_rmse, const py::object &max_abs,
              const std::vector<std::string> &algorithms, double tolerance, int repetitions, int threads) {
    dvr::TuneRequest request;
    request.spec_path = path_text(spec, "spec");
    if (max_rmse.is_none() && max_abs.is_none())
        throw InputError("tune: give the bound: max_rmse=E and/or max_abs=E (0-1 scale)");
    if (!max_rmse.is_none()) request.max_rmse = max_rmse.cast<double>();
    if (!max_abs.is_none()) request.max_abs = max_abs.cast<double>();
    request.algorithms = algorithms;
    request.tolerance = tolerance;
    request.repetitions = repetitions;
    request.threads = threads;
    dvr::check_tune_request(request);
    dvr::TuneResult result;
    {
        py::gil_scoped_release release;
        result = dvr::run_tune(request);
    }
    return to_python(result.to_json());
}

// ---- verify -------------------------------------------------------------------------------------

// The dvrcompare executable that renders OSMesa's second driver: the argument, else $DVRCOMPARE_EXE,
// else the one this module was built beside (when it is still there).
std::string verify_executable(const py::object &given) {
    if (!given.is_none()) return given.cast<std::string>();
    if (const char *env = std::getenv("DVRCOMPARE_EXE"); env && *env) return env;
#ifdef DVR_BUILT_EXECUTABLE
    if (fs::exists(DVR_BUILT_EXECUTABLE)) return DVR_BUILT_EXECUTABLE;
#endif
    return {};
}

py::dict verify(const py::object &spec, const py::object &volume, const py::object &spacing, const py::object &origin,
                const py::object &expected_differences, const py::object &dvrcompare_executable) {
    dvr::VerifyJobOptions job;
    if (!expected_differences.is_none()) {
        const std::string path = expected_differences.cast<std::string>();
        std::ifstream in(path);
        if (!in) throw InputError(path + ": cannot read the list of expected differences");
        std::stringstream text;
        text << in.rdbuf();
        job.expected_differences_text = text.str();
        job.expected_differences_name = path;
    }
    job.render_executable = verify_executable(dvrcompare_executable);
    SpecInput input = read_spec(spec, volume, spacing, origin);
    dvr::VerifyResult result;
    {
        py::gil_scoped_release release;
        result = dvr::run_verify(std::move(input.spec), input.volume, job);
    }
    // verify.json's content, the summary the command prints, and the two images.
    py::dict out = to_python(result.report);
    out["summary"] = py::cast(result.summary);
    out["gl_image"] = image_array(std::move(result.gl));
    out["software_image"] = image_array(std::move(result.software));
    return out;
}

}  // namespace

PYBIND11_MODULE(dvrcompare, m) {
    m.doc() = "dvrcompare: explains why two direct volume rendering images differ (Kim & Pang's projection-based "
              "data-level comparison). See docs/python.md.";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const dvr::InputError &e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });
    m.def("render", &render, py::arg("spec"), py::kw_only(), py::arg("volume") = py::none(),
          py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0), py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
          py::arg("threads") = 0,
          "Renders a spec (dict, JSON string or path). volume: a numpy array shaped (nz, ny, nx) (i fastest, as "
          "in files) replacing the spec's volume file, with its spacing and origin. Returns a dict: image "
          "(H, W, 4) float32 premultiplied RGBA, row 0 at the top; layers {name: (H, W) float32, NaN where not "
          "defined}; probes; stats; spec (the resolved spec, as spec.resolved.json).");
    m.def("compare", &compare, py::arg("a"), py::arg("b"), py::kw_only(), py::arg("alpha") = "file",
          py::arg("background") = py::none(), py::arg("transfer") = "linear", py::arg("row_order") = "top",
          py::arg("threads") = 0,
          "Compares two renderings: each a render() result, an (H, W, 4) premultiplied array, a render directory, "
          "another renderer's image file (read with the alpha, background, transfer and row_order conventions) or a "
          "spec. Returns report.json's content as a dict, plus layer_differences {name: A - B array}.");
    m.def("probe", &probe, py::arg("spec"), py::kw_only(), py::arg("pixel") = py::none(), py::arg("cell") = py::none(),
          py::arg("volume") = py::none(), py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
          py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0), py::arg("threads") = 0,
          "A pixel probe (pixel=(x, y)) or a cell probe (cell=(i, j, k)): probe.json's content as a dict; a cell "
          "probe adds its data probe as arrays.");
    m.def("match", &match, py::arg("spec"), py::arg("image"), py::kw_only(), py::arg("alpha") = "file",
          py::arg("background") = py::none(), py::arg("transfer") = "linear", py::arg("row_order") = "top",
          py::arg("threads") = 0,
          "Which algorithm made this image: renders the spec's scene with the Table 1 simulations and the axes that "
          "distinguish them, ranked by RMSE to the image (match.json's content).");
    m.def("verify", &verify, py::arg("spec"), py::kw_only(), py::arg("volume") = py::none(),
          py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0), py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
          py::arg("expected_differences") = py::none(), py::arg("dvrcompare_executable") = py::none(),
          "The GL hardware path against the software base for one spec, as the verify command runs it: "
          "verify.json's content as a dict (passed, vertex_records, image, triangulation, framebuffer, "
          "gallium_driver, expected_differences, unexpected, notes), plus summary (the lines the command "
          "prints) and gl_image, software_image ((H, W, 4) float32). expected_differences: a list file in "
          "place of the compiled-in one. dvrcompare_executable renders OSMesa's second driver in a subprocess "
          "(default: $DVRCOMPARE_EXE, else the one built beside this module).");
    m.def("study", &study, py::arg("study"), py::kw_only(), py::arg("steps") = std::vector<double>{},
          py::arg("tolerance") = 1e-6, py::arg("repetitions") = 3, py::arg("threads") = py::none(),
          "The speed/accuracy study of the study command: a study file (path or dict), or a spec path with "
          "steps=[...] (the command's --steps shorthand). Returns study.json's content.");
    m.def("tune", &tune, py::arg("spec"), py::kw_only(), py::arg("max_rmse") = py::none(),
          py::arg("max_abs") = py::none(), py::arg("algorithms") = std::vector<std::string>{},
          py::arg("tolerance") = 1e-6, py::arg("repetitions") = 3, py::arg("threads") = 0,
          "The cheapest setting of the spec's algorithm (or of algorithms=[presets]) within the bound, as the tune "
          "command finds it. Returns tune.json's content.");
}
