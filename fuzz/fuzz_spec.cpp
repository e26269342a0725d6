// libFuzzer target: the spec reader with `base` chains. The input is up to four JSON files separated
// by a line "//--" (never valid JSON, so the separator is unambiguous): spec0.json is read, and may
// name spec1.json ... spec3.json (or itself) as its base. The resolved spec is then checked against a
// small volume (its generator's, when it has a small one) and written out as JSON.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/generators.h"
#include "core/spec.h"
#include "fuzz/fuzz_support.h"
#include "fuzz/fuzz_targets.h"

namespace {

dvr::Volume small_volume(const dvr::RenderSpec &spec) {
    const glm::ivec3 s = spec.volume.size;
    if (!spec.volume.generator.empty() && s.x > 0 && s.y > 0 && s.z > 0 &&
        static_cast<long long>(s.x) * s.y * s.z <= 16 * 16 * 16)
        return dvr::generate_volume(spec.volume);
    dvr::VolumeSpec ramp;
    ramp.generator = "ramp";
    ramp.size = {4, 4, 4};
    return dvr::generate_volume(ramp);
}

}  // namespace

int dvr::fuzz::fuzz_spec(const std::uint8_t *data, std::size_t size) {
    const std::string top = dvr::fuzz::write_scratch_chain("spec", data, size);
    try {
        dvr::RenderSpec spec = dvr::parse_spec_file(top);
        dvr::Volume volume = small_volume(spec);
        dvr::resolve_with_volume(spec, volume);
        (void)dvr::to_json(spec).dump();
    } catch (const dvr::InputError &) {
    }
    return 0;
}
