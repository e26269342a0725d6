// libFuzzer target: the study file reader (compare/study_file), with the files it names. The input is
// up to four JSON files separated by a line "//--" (fuzz_support.h): study0.json is read as the study
// and may name study1.json ... study3.json as its scene spec, a base, or its peers file.
#include <cstddef>
#include <cstdint>
#include <string>

#include "compare/study_file.h"
#include "core/error.h"
#include "fuzz/fuzz_support.h"
#include "fuzz/fuzz_targets.h"

int dvr::fuzz::fuzz_study(const std::uint8_t *data, std::size_t size) {
    const std::string top = dvr::fuzz::write_scratch_chain("study", data, size);
    try {
        // parse_study_file expands the variants too (every grid point a parsed spec).
        (void)dvr::parse_study_file(top);
    } catch (const dvr::InputError &) {
    }
    return 0;
}
