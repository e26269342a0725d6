// Verification of the vertex records of coherent projection: what GL received (float32, captured
// by transform feedback) against the software's records (double), matched by (cell, polygon,
// vertex). A value passes when |gl - software| <= tolerance * max(1, |software|): float32 rounding
// is at most 2^-24 = 6e-8 of the value, so 1e-7 passes exactly-rounded values and fails anything
// that lost more (a wrong attribute, order or key).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/frame.h"

namespace dvr::gl {

struct RecordFieldDifference {
    std::string field;  // screen, t, data, thickness, rgba
    double max_abs = 0.0;
    double max_relative = 0.0;  // |gl - software| / max(1, |software|)
    std::int64_t over_tolerance = 0;
};

struct VertexRecordComparison {
    double tolerance = 1e-7;
    std::int64_t gl_records = 0, software_records = 0, matched = 0;
    std::int64_t only_in_gl = 0, only_in_software = 0;
    std::vector<RecordFieldDifference> fields;
    // Every record matched and every value within the tolerance (and there were records).
    bool passed() const;
    double max_relative() const;
    nlohmann::json to_json() const;
};

VertexRecordComparison compare_vertex_records(const std::vector<VertexRecord> &gl,
                                              const std::vector<VertexRecord> &software,
                                              double tolerance = 1e-7);

}  // namespace dvr::gl
