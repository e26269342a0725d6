#include "gl/vertex_record_check.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace dvr::gl {

namespace {

struct Key {
    glm::ivec3 cell;
    int polygon, vertex;
    bool operator==(const Key &o) const {
        return cell == o.cell && polygon == o.polygon && vertex == o.vertex;
    }
};
struct KeyHash {
    std::size_t operator()(const Key &k) const {
        std::size_t h = std::hash<int>()(k.cell.x);
        for (int v : {k.cell.y, k.cell.z, k.polygon, k.vertex}) h = h * 1000003u ^ std::hash<int>()(v);
        return h;
    }
};
Key key_of(const VertexRecord &r) { return {r.cell, r.polygon, r.vertex}; }

}  // namespace

bool VertexRecordComparison::passed() const {
    if (matched == 0 || only_in_gl != 0 || only_in_software != 0) return false;
    for (const RecordFieldDifference &f : fields)
        if (f.over_tolerance != 0) return false;
    return true;
}

double VertexRecordComparison::max_relative() const {
    double m = 0.0;
    for (const RecordFieldDifference &f : fields) m = std::max(m, f.max_relative);
    return m;
}

nlohmann::json VertexRecordComparison::to_json() const {
    nlohmann::json f = nlohmann::json::object();
    for (const RecordFieldDifference &d : fields)
        f[d.field] = {
            {"max_abs", d.max_abs}, {"max_relative", d.max_relative}, {"over_tolerance", d.over_tolerance}};
    return {{"tolerance", tolerance},
            {"tolerance_rule", "|gl - software| <= tolerance * max(1, |software|)"},
            {"gl_records", gl_records},
            {"software_records", software_records},
            {"matched", matched},
            {"only_in_gl", only_in_gl},
            {"only_in_software", only_in_software},
            {"fields", f},
            {"passed", passed()}};
}

VertexRecordComparison compare_vertex_records(const std::vector<VertexRecord> &gl,
                                              const std::vector<VertexRecord> &software, double tolerance) {
    VertexRecordComparison c;
    c.tolerance = tolerance;
    c.gl_records = std::int64_t(gl.size());
    c.software_records = std::int64_t(software.size());
    c.fields = {{"screen"}, {"t"}, {"data"}, {"thickness"}, {"rgba"}};
    std::unordered_map<Key, std::size_t, KeyHash> index;
    index.reserve(software.size());
    for (std::size_t i = 0; i < software.size(); ++i) index.emplace(key_of(software[i]), i);
    std::vector<bool> seen(software.size(), false);
    auto compare = [&](RecordFieldDifference &f, double g, double s) {
        double d = std::abs(g - s);
        if (!(d == d)) d = INFINITY;  // NaN on either side
        double r = d / std::max(1.0, std::abs(s));
        f.max_abs = std::max(f.max_abs, d);
        f.max_relative = std::max(f.max_relative, r);
        if (!(r <= tolerance)) ++f.over_tolerance;
    };
    for (const VertexRecord &g : gl) {
        auto it = index.find(key_of(g));
        if (it == index.end() || seen[it->second]) {
            ++c.only_in_gl;
            continue;
        }
        seen[it->second] = true;
        ++c.matched;
        const VertexRecord &s = software[it->second];
        for (int a = 0; a < 2; ++a) compare(c.fields[0], g.screen[a], s.screen[a]);
        compare(c.fields[1], g.t_front, s.t_front);
        compare(c.fields[1], g.t_back, s.t_back);
        compare(c.fields[2], g.data_front, s.data_front);
        compare(c.fields[2], g.data_back, s.data_back);
        compare(c.fields[3], g.thickness, s.thickness);
        for (int a = 0; a < 4; ++a) compare(c.fields[4], g.rgba[a], s.rgba[a]);
    }
    c.only_in_software = c.software_records - c.matched;
    return c;
}

}  // namespace dvr::gl
