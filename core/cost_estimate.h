// The cost guard: the work and memory a resolved spec asks for, estimated before rendering from the
// spec and the volume (rays through the volume, cells and samples on them, splats, image, layers
// and bins), and the check that refuses work over a budget or memory over what the machine has,
// naming the spec key that causes it (see docs/reliability.md for the model and measured factors).
#pragma once

#include "core/spec.h"
#include "core/volume.h"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace dvr {

struct CostEstimate {
    double rays = 0.0;          // pixels whose ray meets the volume's box
    double steps = 0.0;         // composite steps: samples, segments, splat crossings (render.json "steps")
    double fragments = 0.0;     // (pixel, cell) or (pixel, splat) pairs scan converted ("fragments")
    double splats = 0.0;        // splatting: voxels splatted
    double memory_bytes = 0.0;  // image, metric layers and their state, bins, band buffers, GL buffers
    // The spec key the work depends on most, its value as written, and what the work is counted in.
    std::string work_key, work_value, work_unit;
    std::string memory_key, memory_value;
    // What the guard compares with the budget: the larger of steps and fragments.
    double work() const { return steps > fragments ? steps : fragments; }
    nlohmann::json to_json() const;
};

// `spec` must be resolved against `volume` (resolve_with_volume). Cheap: about 2300 rays walked
// cell by cell, and a subsample of at most 2^20 cells or voxels for the transparent share.
CostEstimate estimate_cost(const RenderSpec &spec, const Volume &volume);

struct CostBudget {
    // Composite steps or fragments. 5e9 is about a quarter of an hour of the software base on this
    // project's 2 shared cores (docs/reliability.md); the bundled examples ask for at most 2.7e7.
    double work = 5e9;
    double memory_bytes = 0.0;  // 0: what the machine has now (available_memory_bytes)
    bool force = false;         // render whatever the estimate
};

// What this process may still allocate: the least of /proc/meminfo's MemAvailable, the address-space
// limit (RLIMIT_AS) less what is mapped, and the cgroup's memory.max less memory.current. A very
// large number where none of them can be read.
double available_memory_bytes();

// Throws InputError when the estimate is over the budget (and not forced), e.g.
// "stent.json: algorithm.step: 1e-09 asks for about 3.1e13 samples (budget 5e9); pass --force to
// render anyway", or "...: view.width, view.height: 16384 x 16384 with 9 metric layers need about
// 31.2 GiB of memory (20.1 GiB available); pass --force to render anyway".
void check_cost(const RenderSpec &spec, const CostEstimate &estimate, const CostBudget &budget);

// The process's budget, set once by the command line (--budget, --force) and checked by every
// render job (compare/render_job.h); the default above until then.
void set_cost_budget(const CostBudget &budget);
CostBudget cost_budget();

}  // namespace dvr
