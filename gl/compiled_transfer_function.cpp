#include "gl/compiled_transfer_function.h"

#include <bit>
#include <cstdint>

#include <fmt/format.h>

namespace dvr::gl {

namespace {
// A float constant written as its bits: exact, with no decimal parsing in the GLSL compiler.
std::string literal(double value) {
    return fmt::format("uintBitsToFloat(0x{:08x}u)", std::bit_cast<std::uint32_t>(float(value)));
}

std::string vec4_literal(const ControlPoint &p) {
    return fmt::format("vec4({}, {}, {}, {})", literal(p.rgb.r), literal(p.rgb.g), literal(p.rgb.b),
                       literal(p.opacity));
}
}  // namespace

std::string compiled_transfer_function(const TransferFunction &transfer_function) {
    const auto &points = transfer_function.points();
    const int n = static_cast<int>(points.size());
    std::string s = "#define DVR_TF_COMPILED 1\nvec4 tf_evaluate(float f) {\n";
    if (n == 0) return s + "    return vec4(0.0);\n}\n";
    if (n == 1) return s + fmt::format("    return {};\n}}\n", vec4_literal(points[0]));
    // As the binary search: i = the last point with scalar <= f, found as the last j for which
    // f < s_j is false (the search's own comparison); below the first point the first value,
    // from the last point on the last value, else the piece (i, i + 1) interpolated.
    s += fmt::format("    float sa = {}, sb = {};\n", literal(points[0].scalar), literal(points[1].scalar));
    s += fmt::format("    vec4 va = {}, vb = {};\n", vec4_literal(points[0]), vec4_literal(points[1]));
    for (int j = 1; j + 1 < n; ++j)
        s += fmt::format("    if (!(f < {})) {{ sa = {}; sb = {}; va = {}; vb = {}; }}\n", literal(points[j].scalar),
                         literal(points[j].scalar), literal(points[j + 1].scalar), vec4_literal(points[j]),
                         vec4_literal(points[j + 1]));
    s += fmt::format("    if (f < {}) return {};\n", literal(points[0].scalar), vec4_literal(points[0]));
    s += fmt::format("    if (!(f < {})) return {};\n", literal(points[n - 1].scalar), vec4_literal(points[n - 1]));
    s += "    float w = (f - sa) / (sb - sa);\n    return va + (vb - va) * w;\n}\n";
    return s;
}

}  // namespace dvr::gl
