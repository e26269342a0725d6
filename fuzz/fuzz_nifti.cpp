// libFuzzer target: the NIfTI-1 loader, as .nii or (input starting with the gzip magic) .nii.gz.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "core/volume_io.h"
#include "fuzz/fuzz_support.h"
#include "fuzz/fuzz_targets.h"

int dvr::fuzz::fuzz_nifti(const std::uint8_t *data, std::size_t size) {
    const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
    const std::string path = dvr::fuzz::write_scratch_file(gzip ? "input.nii.gz" : "input.nii", data, size);
    try {
        dvr::LoadReport report;
        dvr::load_nifti(path, dvr::NonFinitePolicy::zero, &report);
    } catch (const dvr::InputError &) {
    }
    return 0;
}
