// The libFuzzer entry point of one target, chosen at compile time by DVR_FUZZ_TARGET.
#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    return dvr::fuzz::DVR_FUZZ_TARGET(data, size);
}
