// libFuzzer target: the NRRD loader (teem) on one attached-header file. Bad input must end in one
// InputError; anything else (a crash, a sanitizer report, another exception, a leak) is a finding.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "core/volume_io.h"
#include "fuzz/fuzz_support.h"
#include "fuzz/fuzz_targets.h"

int dvr::fuzz::fuzz_nrrd(const std::uint8_t *data, std::size_t size) {
    const std::string path = dvr::fuzz::write_scratch_file("input.nrrd", data, size);
    try {
        dvr::LoadReport report;
        dvr::load_nrrd(path, dvr::NonFinitePolicy::zero, &report);
    } catch (const dvr::InputError &) {
    }
    return 0;
}
