#include "core/cost_estimate.h"

#include "core/error.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

namespace dvr {

namespace {

// The sample rays: at most kRaysPerAxis x kRaysPerAxis pixel centres spread evenly over the image.
constexpr int kRaysPerAxis = 48;
// The subsample of cells or voxels for the share that is not transparent.
constexpr double kSubsample = double(1 << 20);
// The software base's rows per band (software/project.h ProjectOptions::band_rows).
constexpr int kBandRows = 16;

// The same test software/project.cpp applies before binning a cell: transparent cells are skipped.
bool cell_transparent(const Volume &volume, const TransferFunction &tf, Interpolation interpolation, int i, int j,
                      int k) {
    float v[8];
    for (int n = 0; n < 8; ++n) v[n] = volume.at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
    if (interpolation == Interpolation::data) {
        float lo = v[0], hi = v[0];
        for (int n = 1; n < 8; ++n) {
            lo = std::min(lo, v[n]);
            hi = std::max(hi, v[n]);
        }
        return tf.transparent_over(lo, hi);
    }
    for (int n = 0; n < 8; ++n)
        if (tf.evaluate(v[n]).a > 0.0f) return false;
    return true;
}

// The principal axis of object-order slicing (docs/rendering-model.md (15)): largest |d_a| / s_a, ties x, y, z.
int principal_axis(const glm::dvec3 &d, const glm::dvec3 &spacing) {
    const glm::dvec3 g = glm::abs(d) / spacing;
    return g.x >= g.y && g.x >= g.z ? 0 : (g.y >= g.z ? 1 : 2);
}

// 3.1e13, 5e9, 1000, 1.5, 2.5e-3: two significant figures, no "+".
std::string sci(double value) {
    if (!(value > 0.0) || !std::isfinite(value)) return fmt::format("{}", value);
    int exponent = int(std::floor(std::log10(value)));
    double mantissa = value / std::pow(10.0, exponent);
    if (std::round(mantissa * 10.0) >= 100.0) {
        mantissa /= 10.0;
        ++exponent;
    }
    std::string m = fmt::format("{:.1f}", mantissa);
    if (m.size() > 2 && m.substr(m.size() - 2) == ".0") m.resize(m.size() - 2);
    if (exponent >= 0 && exponent <= 3) {  // 1.5, 42, 1000: the same two figures, no exponent
        const double rounded = std::round(mantissa * 10.0) / 10.0 * std::pow(10.0, exponent);
        return exponent == 0 ? m : fmt::format("{:.0f}", rounded);
    }
    return m + "e" + std::to_string(exponent);
}

std::string bytes_text(double bytes) {
    const double gib = 1024.0 * 1024.0 * 1024.0;
    if (bytes >= gib) return fmt::format("{:.1f} GiB", bytes / gib);
    return fmt::format("{:.0f} MiB", bytes / (1024.0 * 1024.0));
}

struct RayWalk {
    double steps = 0.0, fragments = 0.0;
};

class Estimator {
  public:
    Estimator(const RenderSpec &spec, const Volume &volume) : spec_(spec), volume_(volume), alg_(spec.algorithm) {
        threads_ = std::max(1u, std::thread::hardware_concurrency());
        gl_ = spec.backend.name == BackendName::gl;
    }

    CostEstimate run() {
        CostEstimate e;
        const View &view = spec_.view;
        const double pixels = double(view.width) * double(view.height);
        const double layer_count = 3.0 * double(spec_.metrics.threshold.size()) + 10.0 * double(spec_.metrics.data_probe.size());
        double volume_bytes = 0.0;  // work-dependent buffers: bins, splat lists, GL buffers
        if (alg_.preset == Preset::splatting) {
            splats(e);
            volume_bytes = e.splats * (2.0 * 16.0 + 4.0) + 8.0 * e.splats * bands_per_item();
            volume_bytes += double(kBandRows) * view.width * (48.0 + 48.0 + 64.0) * threads_;  // band rays, pixels
        } else if (volume_.dims.x >= 2 && volume_.dims.y >= 2 && volume_.dims.z >= 2) {
            rays(e);
            const double visible = visible_cells();
            // The software base bins cells only under perspective (4 bytes per visible cell and
            // band; orthographic bands list theirs from the grid projection as they go).
            double bin_bytes = 8.0;
            if (!gl_) bin_bytes = view.projection == Projection::orthographic ? 0.0 : 4.0;
            volume_bytes = bin_bytes * visible * bands_per_item() + double(kBandRows) * view.width * 64.0 * threads_;
            if (gl_ && alg_.preset == Preset::coherent_projection) volume_bytes += 1024.0 * visible;
        }
        if (gl_) volume_bytes += double(volume_.point_count()) * (4.0 + 16.0) + pixels * 16.0 * 2.0;

        // The image: the frame's float RGBA, and while writing, an EXR copy and the 8-bit PNG.
        const double image_bytes = pixels * (16.0 + 16.0 + 4.0);
        // Per threshold: 3 float layers, copied into the frame, and a layer picture while writing;
        // per probed cell a map of 48-byte entries; per data probe 10 float layers; pixel probes an index.
        std::vector<glm::ivec3> probed = spec_.metrics.cell_probe;
        for (const glm::ivec3 &c : spec_.metrics.data_probe)
            if (std::find(probed.begin(), probed.end(), c) == probed.end()) probed.push_back(c);
        double layer_bytes = pixels * (28.0 * double(spec_.metrics.threshold.size()) + 48.0 * double(probed.size()) +
                                       44.0 * double(spec_.metrics.data_probe.size()) +
                                       (spec_.metrics.pixel_probe.empty() ? 0.0 : 4.0));
        e.memory_bytes = image_bytes + layer_bytes + volume_bytes;
        const std::string size = fmt::format("{} x {}", view.width, view.height);
        if (volume_bytes > image_bytes + layer_bytes) {
            e.memory_key = volume_key();
            e.memory_value = volume_value();
        } else {
            e.memory_key = "view.width, view.height";
            e.memory_value = layer_count > 0.0 ? fmt::format("{} with {} metric layers", size, layer_count) : size;
        }
        blame_work(e);
        return e;
    }

  private:
    std::string where() const { return spec_.source_file.empty() ? std::string("spec") : spec_.source_file; }

    std::string volume_key() const { return spec_.volume.path.empty() ? "volume.size" : "volume.path"; }
    std::string volume_value() const {
        const std::string name = spec_.volume.path.empty() ? spec_.volume.generator
                                                           : std::filesystem::path(spec_.volume.path).filename().string();
        return fmt::format("{} ({} x {} x {})", name, volume_.dims.x, volume_.dims.y, volume_.dims.z);
    }

    // Which key the work grows with most, each against its default: the step (half the smallest
    // spacing), the image (256 x 256), the kernel radius (2 voxels) or the volume (256 cells a side).
    void blame_work(CostEstimate &e) const {
        const View &view = spec_.view;
        const bool sampled = alg_.preset != Preset::splatting && alg_.preset != Preset::reference &&
                             (alg_.sampling == Sampling::regular || alg_.sampling == Sampling::slices);
        struct Candidate {
            double ratio;
            std::string key, value;
        };
        std::vector<Candidate> candidates;
        if (sampled) {
            const double default_step = 0.5 * std::min({volume_.spacing.x, volume_.spacing.y, volume_.spacing.z});
            candidates.push_back({default_step / alg_.step, "algorithm.step", fmt::format("{}", alg_.step)});
        }
        if (alg_.preset == Preset::splatting)
            candidates.push_back({std::pow(alg_.kernel_radius / 2.0, 2.0), "algorithm.kernel_radius",
                                  fmt::format("{}", alg_.kernel_radius)});
        candidates.push_back({double(view.width) * view.height / (256.0 * 256.0), "view.width, view.height",
                              fmt::format("{} x {}", view.width, view.height)});
        const double side = std::cbrt(std::max(1.0, double(volume_.point_count())));
        candidates.push_back({std::pow(side / 256.0, alg_.preset == Preset::splatting ? 3.0 : 1.0), volume_key(),
                              volume_value()});
        const Candidate &worst = *std::max_element(candidates.begin(), candidates.end(),
                                                   [](const Candidate &a, const Candidate &b) { return a.ratio < b.ratio; });
        e.work_key = worst.key;
        e.work_value = worst.value;
        if (e.fragments > e.steps) {
            e.work_unit = "fragments";
        } else if (alg_.preset == Preset::splatting) {
            e.work_unit = "splat crossings";
        } else if (sampled || alg_.sampling == Sampling::object_slices) {
            e.work_unit = "samples";
        } else {
            e.work_unit = "cell segments";
        }
    }

    // Rays through the volume, walked cell by cell (Amanatides and Woo): cells entered that are not
    // transparent are fragments; the steps are the samples (regular, slices), planes crossed
    // (object slices) or one segment per fragment (cell face, coherent projection, reference).
    void rays(CostEstimate &e) {
        const View &view = spec_.view;
        const int gx = std::min(view.width, kRaysPerAxis), gy = std::min(view.height, kRaysPerAxis);
        const double scale = double(view.width) * view.height / (double(gx) * gy);
        const Box box = volume_.box(DataModel::cell);
        for (int j = 0; j < gy; ++j)
            for (int i = 0; i < gx; ++i) {
                const int x = int((i + 0.5) * view.width / gx), y = int((j + 0.5) * view.height / gy);
                const Ray ray = view.pixel_ray(x, y);
                const std::optional<Interval> iv = intersect_box(ray, box);
                if (!iv) continue;
                e.rays += scale;
                RayWalk w = walk(ray, *iv);
                e.steps += scale * w.steps;
                e.fragments += scale * w.fragments;
            }
    }

    RayWalk walk(const Ray &ray, const Interval &iv) const {
        RayWalk w;
        const glm::ivec3 last = volume_.dims - 2;  // the last cell index per axis
        const glm::dvec3 g = ray.direction / volume_.spacing;  // grid units per unit t
        const glm::dvec3 u = (ray.origin + iv.t_entry * ray.direction - volume_.origin) / volume_.spacing;
        glm::ivec3 cell;
        glm::dvec3 t_max, t_delta;
        glm::ivec3 step;
        for (int a = 0; a < 3; ++a) {
            cell[a] = std::clamp(int(std::floor(u[a])), 0, last[a]);
            if (g[a] > 0.0) {
                step[a] = 1;
                t_max[a] = iv.t_entry + (cell[a] + 1 - u[a]) / g[a];
                t_delta[a] = 1.0 / g[a];
            } else if (g[a] < 0.0) {
                step[a] = -1;
                t_max[a] = iv.t_entry + (cell[a] - u[a]) / g[a];
                t_delta[a] = -1.0 / g[a];
            } else {
                step[a] = 0;
                t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
            }
        }
        // The reference integrates each cell's segment adaptively: one step per fragment in its
        // counts (its sub-steps are not counted there, nor estimated here).
        const bool sampled = alg_.preset != Preset::reference &&
                             (alg_.sampling == Sampling::regular || alg_.sampling == Sampling::slices);
        double dt = alg_.step;
        if (alg_.sampling == Sampling::slices && spec_.view.projection == Projection::perspective)
            dt = alg_.step / glm::dot(ray.direction, spec_.view.direction());
        const double t0 = alg_.sampling_origin == SamplingOrigin::eye ? 0.0
                          : alg_.sampling_origin == SamplingOrigin::midpoint ? iv.t_entry + 0.5 * std::min(dt, iv.t_exit - iv.t_entry)
                                                                             : iv.t_entry;
        const int axis = principal_axis(spec_.view.direction(), volume_.spacing);
        // GL ray casting and texture slicing sample the whole box: no cell is skipped there.
        const bool skips = !(gl_ && sampled);
        double t = iv.t_entry;
        const long long limit = 4LL * (volume_.dims.x + volume_.dims.y + volume_.dims.z);
        for (long long n = 0; n < limit && t < iv.t_exit; ++n) {
            const int a = t_max.x <= t_max.y && t_max.x <= t_max.z ? 0 : (t_max.y <= t_max.z ? 1 : 2);
            const double t_next = std::min(t_max[a], iv.t_exit);
            if (t_next > t && !(skips && cell_transparent(volume_, spec_.transfer_function, alg_.interpolation, cell.x,
                                                          cell.y, cell.z))) {
                w.fragments += 1.0;
                if (sampled)
                    w.steps += std::max(0.0, std::ceil((t_next - t0) / dt) - std::ceil((t - t0) / dt));
                else if (alg_.sampling == Sampling::object_slices)
                    w.steps += (t_next - t) * std::abs(g[axis]);
                else
                    w.steps += 1.0;
            }
            if (t_next >= iv.t_exit) break;
            cell[a] += step[a];
            if (cell[a] < 0 || cell[a] > last[a]) break;
            t = t_max[a];
            t_max[a] += t_delta[a];
        }
        return w;
    }

    // The cells that are not transparent, from a lattice subsample of at most kSubsample cells.
    double visible_cells() {
        const glm::ivec3 cells = volume_.dims - 1;
        const double total = double(cells.x) * cells.y * cells.z;
        const int stride = std::max(1, int(std::ceil(std::cbrt(total / kSubsample))));
        double seen = 0.0, visible = 0.0;
        for (int k = 0; k < cells.z; k += stride)
            for (int j = 0; j < cells.y; j += stride)
                for (int i = 0; i < cells.x; i += stride) {
                    seen += 1.0;
                    if (!cell_transparent(volume_, spec_.transfer_function, alg_.interpolation, i, j, k)) visible += 1.0;
                }
        visible_ = seen > 0.0 ? total * visible / seen : 0.0;
        return visible_;
    }

    // Bands one cell or splat covers: its height on screen over the band's rows, plus one.
    double bands_per_item() const {
        const View &view = spec_.view;
        const double s = std::max({volume_.spacing.x, volume_.spacing.y, volume_.spacing.z});
        double extent = s * std::sqrt(3.0);
        if (alg_.preset == Preset::splatting) extent = 2.0 * alg_.kernel_radius * s;
        const double pixels = extent / view.pixel_size();
        return std::min(1.0 + pixels / kBandRows, double(view.height) / kBandRows + 1.0);
    }

    // Splats: the voxels that are not transparent; per splat, the pixels of its screen box (the
    // fragments) and the crossings of the kernel's ball inside it (the steps, pi/4 of the box).
    void splats(CostEstimate &e) {
        const View &view = spec_.view;
        const std::size_t points = volume_.point_count();
        const std::size_t stride = std::max<std::size_t>(1, std::size_t(std::ceil(double(points) / kSubsample)));
        const glm::dvec3 s = volume_.spacing;
        const double r = alg_.kernel_radius;
        const double half_x = r * glm::length(s * view.right()) / view.pixel_size();
        const double half_y = r * glm::length(s * view.upward()) / view.pixel_size();
        double seen = 0.0, visible = 0.0, area = 0.0;
        for (std::size_t n = 0; n < points; n += stride) {
            seen += 1.0;
            const double f = volume_.values[n];
            if (spec_.transfer_function.transparent_over(f, f)) continue;
            const int i = int(n % volume_.dims.x), j = int((n / volume_.dims.x) % volume_.dims.y),
                      k = int(n / (std::size_t(volume_.dims.x) * volume_.dims.y));
            const glm::dvec3 c = volume_.grid_point(i, j, k);
            const ScreenPoint p = view.project(c);
            double scale = 1.0;
            if (view.projection == Projection::perspective) {
                if (!(p.view_depth > 0.0)) continue;
                scale = view.target_distance() / p.view_depth;
            }
            const double x0 = std::max(0.0, p.x - half_x * scale), x1 = std::min(double(view.width), p.x + half_x * scale);
            const double y0 = std::max(0.0, p.y - half_y * scale), y1 = std::min(double(view.height), p.y + half_y * scale);
            if (x1 <= x0 || y1 <= y0) continue;
            visible += 1.0;
            area += (x1 - x0) * (y1 - y0);
        }
        const double factor = seen > 0.0 ? double(points) / seen : 0.0;
        e.splats = visible * factor;
        e.fragments = area * factor;
        e.steps = e.fragments * (M_PI / 4.0);
        e.rays = std::min(double(view.width) * view.height, e.fragments);
    }

    const RenderSpec &spec_;
    const Volume &volume_;
    const AlgorithmSpec &alg_;
    unsigned threads_ = 1;
    bool gl_ = false;
    double visible_ = 0.0;
};

double meminfo_available() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kb = 0.0;
    std::string unit;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024.0;
    return std::numeric_limits<double>::infinity();
}

double mapped_bytes() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmSize:", 0) == 0) return std::stod(line.substr(7)) * 1024.0;
    return 0.0;
}

double read_number(const std::string &path) {
    std::ifstream in(path);
    std::string text;
    if (!(in >> text) || text == "max") return std::numeric_limits<double>::infinity();
    try {
        return std::stod(text);
    } catch (...) {
        return std::numeric_limits<double>::infinity();
    }
}

std::mutex budget_mutex;
CostBudget process_budget;

}  // namespace

nlohmann::json CostEstimate::to_json() const {
    return {{"rays", rays},           {"steps", steps},       {"fragments", fragments},
            {"splats", splats},       {"memory_bytes", memory_bytes}, {"work_key", work_key},
            {"work_unit", work_unit}, {"memory_key", memory_key}};
}

CostEstimate estimate_cost(const RenderSpec &spec, const Volume &volume) { return Estimator(spec, volume).run(); }

double available_memory_bytes() {
    double available = meminfo_available();
    rlimit limit{};
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
        available = std::min(available, double(limit.rlim_cur) - mapped_bytes());
    const double cgroup = read_number("/sys/fs/cgroup/memory.max") - read_number("/sys/fs/cgroup/memory.current");
    if (std::isfinite(cgroup)) available = std::min(available, cgroup);
    return std::isfinite(available) ? std::max(0.0, available) : 1e300;
}

void check_cost(const RenderSpec &spec, const CostEstimate &estimate, const CostBudget &budget) {
    if (budget.force) return;
    const std::string where = spec.source_file.empty() ? std::string("spec") : spec.source_file;
    if (estimate.work() > budget.work)
        throw InputError(fmt::format("{}: {}: {} asks for about {} {} (budget {}); pass --force to render anyway",
                                     where, estimate.work_key, estimate.work_value, sci(estimate.work()),
                                     estimate.work_unit, sci(budget.work)));
    const double memory = budget.memory_bytes > 0.0 ? budget.memory_bytes : available_memory_bytes();
    if (estimate.memory_bytes > memory)
        throw InputError(fmt::format("{}: {}: {} needs about {} of memory ({} available); pass --force to render anyway",
                                     where, estimate.memory_key, estimate.memory_value,
                                     bytes_text(estimate.memory_bytes), bytes_text(memory)));
}

void set_cost_budget(const CostBudget &budget) {
    std::lock_guard lock(budget_mutex);
    process_budget = budget;
}

CostBudget cost_budget() {
    std::lock_guard lock(budget_mutex);
    return process_budget;
}

}  // namespace dvr
