// libFuzzer target: the threshold-condition parser. Besides not crashing, a parsed condition must
// keep its documented round trip: parse(to_string()) is the same condition (same text, same answers).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/condition.h"
#include "core/error.h"
#include "fuzz/fuzz_targets.h"

int dvr::fuzz::fuzz_condition(const std::uint8_t *data, std::size_t size) {
    const std::string text(reinterpret_cast<const char *>(data), size);
    dvr::Condition condition;
    try {
        condition = dvr::Condition::parse(text, "fuzz");
    } catch (const dvr::InputError &) {
        return 0;
    }
    dvr::Condition again;
    try {
        again = dvr::Condition::parse(condition.to_string(), "fuzz (canonical text)");
    } catch (const dvr::InputError &e) {
        std::fprintf(stderr, "canonical text \"%s\" does not parse: %s\n", condition.to_string().c_str(), e.what());
        std::abort();
    }
    if (again.to_string() != condition.to_string() || again.size() != condition.size()) {
        std::fprintf(stderr, "round trip changed \"%s\" into \"%s\"\n", condition.to_string().c_str(),
                     again.to_string().c_str());
        std::abort();
    }
    // The same answers on a few RGBA values, in float and double.
    const float values[] = {0.0f, 0.1f, 0.2f, 0.25f, 0.5f, 1.0f, -1.0f};
    for (float r : values)
        for (float a : values) {
            const glm::vec4 f(r, 0.5f * r, 1.0f - r, a);
            const glm::dvec4 d(f);
            if (condition(f) != again(f) || condition(d) != again(d)) {
                std::fprintf(stderr, "\"%s\" answers differently after the round trip\n", condition.to_string().c_str());
                std::abort();
            }
        }
    return 0;
}
