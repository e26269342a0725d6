#include "compare/contribution_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "compare/threshold_metrics.h"

namespace dvr {

namespace {

// Undefined values (NaN) are JSON null in memory too, not only when dumped.
nlohmann::json number(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }
nlohmann::json rgba_json(const glm::dvec4 &v) { return {number(v.x), number(v.y), number(v.z), number(v.w)}; }
nlohmann::json ivec3_json(const glm::ivec3 &v) { return {v.x, v.y, v.z}; }
double number_from(const nlohmann::json &v) { return v.is_null() ? kUndefined : v.get<double>(); }
glm::dvec4 rgba_from(const nlohmann::json &v) {
    return glm::dvec4(number_from(v.at(0)), number_from(v.at(1)), number_from(v.at(2)), number_from(v.at(3)));
}
glm::ivec3 ivec3_from(const nlohmann::json &v) {
    return glm::ivec3(v.at(0).get<int>(), v.at(1).get<int>(), v.at(2).get<int>());
}
glm::ivec2 ivec2_from(const nlohmann::json &v) { return glm::ivec2(v.at(0).get<int>(), v.at(1).get<int>()); }
bool nonzero(const glm::dvec4 &v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0 || v.w != 0.0; }

}  // namespace

// ---- pixel probe --------------------------------------------------------------------------------

glm::dvec4 PixelProbeResult::additive_sum() const {
    glm::dvec4 sum(0.0);
    for (const CellContribution &c : contributions) sum += c.additive();
    return sum;
}

std::string pixel_probe_csv(const std::vector<PixelProbeResult> &probes) {
    const auto number = [](double v) { return std::isnan(v) ? std::string("nan") : fmt::format("{:.17g}", v); };
    const auto rgba = [&](const glm::dvec4 &v) {
        return fmt::format("{},{},{},{}", number(v.x), number(v.y), number(v.z), number(v.w));
    };
    std::string out =
        "pixel_x,pixel_y,order,cell_i,cell_j,cell_k,t_front,t_back,steps,absolute_r,absolute_g,absolute_b,"
        "absolute_a,additive_r,additive_g,additive_b,additive_a\n";
    for (const PixelProbeResult &probe : probes) {
        int order = 0;
        for (const CellContribution &c : probe.contributions)
            out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", probe.pixel.x, probe.pixel.y, order++, c.cell.x,
                               c.cell.y, c.cell.z, number(c.t_front), number(c.t_back), c.steps, rgba(c.absolute),
                               rgba(c.additive()));
    }
    return out;
}

nlohmann::json PixelProbeResult::to_json() const {
    nlohmann::json cells = nlohmann::json::array();
    for (const CellContribution &c : contributions) {
        cells.push_back({{"cell", ivec3_json(c.cell)},
                         {"t_front", c.t_front},
                         {"t_back", c.t_back},
                         {"steps", c.steps},
                         {"absolute", rgba_json(c.absolute)},
                         {"additive", rgba_json(c.additive())},
                         {"accumulated_before", rgba_json(c.accumulated_before)}});
    }
    return {{"pixel", {pixel.x, pixel.y}},
            {"steps", steps},
            {"cells_with_steps", cells_with_steps},
            {"t_entry", number(t_entry)},
            {"composite", rgba_json(composite)},
            {"additive_sum", rgba_json(additive_sum())},
            {"cells", std::move(cells)}};
}

PixelProbeResult PixelProbeResult::from_json(const nlohmann::json &json) {
    PixelProbeResult r;
    r.pixel = ivec2_from(json.at("pixel"));
    r.steps = json.at("steps").get<int>();
    r.cells_with_steps = json.at("cells_with_steps").get<int>();
    r.t_entry = number_from(json.at("t_entry"));
    r.composite = rgba_from(json.at("composite"));
    for (const nlohmann::json &cell : json.at("cells")) {
        CellContribution c;
        c.cell = ivec3_from(cell.at("cell"));
        c.t_front = number_from(cell.at("t_front"));
        c.t_back = number_from(cell.at("t_back"));
        c.steps = cell.at("steps").get<int>();
        c.absolute = rgba_from(cell.at("absolute"));
        c.accumulated_before = rgba_from(cell.at("accumulated_before"));
        r.contributions.push_back(c);
    }
    return r;
}

PixelProbe::PixelProbe(const std::vector<glm::ivec2> &pixels, int width, int height)
    : width_(width), slot_of_pixel_(static_cast<std::size_t>(width) * height, -1) {
    for (const glm::ivec2 &pixel : pixels) {
        int &slot = slot_of_pixel_[static_cast<std::size_t>(pixel.y) * width + pixel.x];
        if (slot < 0) {
            slot = static_cast<int>(slots_.size());
            slots_.emplace_back();
            slots_.back().result.pixel = pixel;
        }
        request_slots_.push_back(slot);
    }
}

void PixelProbe::record(Slot &slot, const CompositeEvent &event) {
    PixelProbeResult &result = slot.result;
    if (!slot.has_open || event.cell != slot.open.cell) {
        close(slot);
        slot.open = CellContribution{};
        slot.open.cell = event.cell;
        slot.open.t_front = event.t_front;
        slot.open.accumulated_before = glm::dvec4(event.accumulated_before);
        slot.has_open = true;
        ++result.cells_with_steps;
    }
    CellContribution &open = slot.open;
    open.t_back = event.t_back;
    ++open.steps;
    open.absolute += (1.0 - open.absolute.w) * glm::dvec4(event.absolute);
    if (result.steps == 0) result.t_entry = event.t_entry;
    ++result.steps;
    result.composite = glm::dvec4(accumulated_after(event));
}

void PixelProbe::close(Slot &slot) {
    if (slot.has_open && nonzero(slot.open.absolute)) slot.result.contributions.push_back(slot.open);
    slot.has_open = false;
}

void PixelProbe::finish() {
    for (Slot &slot : slots_) close(slot);
}

std::vector<PixelProbeResult> PixelProbe::results() const {
    std::vector<PixelProbeResult> out;
    out.reserve(request_slots_.size());
    for (int slot : request_slots_) out.push_back(slots_[slot].result);
    return out;
}

// ---- one cell on every pixel --------------------------------------------------------------------

CellContributionMap::CellContributionMap(const glm::ivec3 &cell, int width, int height)
    : cell_(cell), width_(width), height_(height), entries_(static_cast<std::size_t>(width) * height) {}

bool CellContributionMap::contributes(int x, int y) const { return nonzero(entry(x, y).absolute); }

std::int64_t CellContributionMap::contributing_pixel_count() const {
    std::int64_t count = 0;
    for (const Entry &e : entries_) count += nonzero(e.absolute) ? 1 : 0;
    return count;
}

// ---- cell probe ---------------------------------------------------------------------------------

nlohmann::json RgbaStatistics::to_json() const {
    static const char *const kNames[4] = {"r", "g", "b", "a"};
    nlohmann::json out = nlohmann::json::object();
    for (int c = 0; c < 4; ++c) {
        out[kNames[c]] = {{"average", number(channels[c].average)},
                          {"min", number(channels[c].min)},
                          {"max", number(channels[c].max)},
                          {"standard_deviation", number(channels[c].standard_deviation)}};
    }
    return out;
}

nlohmann::json CellProbeResult::to_json() const {
    return {{"cell", ivec3_json(cell)},
            {"pixel_count", pixel_count},
            {"absolute", absolute.to_json()},
            {"additive", additive.to_json()},
            {"spread",
             {{"total_additive_alpha", spread.total_additive_alpha},
              {"centroid", {number(spread.centroid.x), number(spread.centroid.y)}},
              {"radius", number(spread.radius)},
              {"coefficient_of_variation", number(spread.coefficient_of_variation)},
              {"lower",
               pixel_count > 0 ? nlohmann::json{spread.lower.x, spread.lower.y} : nlohmann::json(nullptr)},
              {"upper",
               pixel_count > 0 ? nlohmann::json{spread.upper.x, spread.upper.y} : nlohmann::json(nullptr)}}}};
}

CellProbeResult CellProbeResult::from_json(const nlohmann::json &json) {
    static const char *const kNames[4] = {"r", "g", "b", "a"};
    CellProbeResult r;
    r.cell = ivec3_from(json.at("cell"));
    r.pixel_count = json.at("pixel_count").get<std::int64_t>();
    for (int c = 0; c < 4; ++c) {
        for (auto [key, stats] : {std::pair{"absolute", &r.absolute}, std::pair{"additive", &r.additive}}) {
            const nlohmann::json &s = json.at(key).at(kNames[c]);
            stats->channels[c] = {number_from(s.at("average")), number_from(s.at("min")),
                                  number_from(s.at("max")), number_from(s.at("standard_deviation"))};
        }
    }
    const nlohmann::json &spread = json.at("spread");
    r.spread.total_additive_alpha = number_from(spread.at("total_additive_alpha"));
    r.spread.centroid =
        glm::dvec2(number_from(spread.at("centroid").at(0)), number_from(spread.at("centroid").at(1)));
    r.spread.radius = number_from(spread.at("radius"));
    r.spread.coefficient_of_variation = number_from(spread.at("coefficient_of_variation"));
    if (!spread.at("lower").is_null()) {
        r.spread.lower = ivec2_from(spread.at("lower"));
        r.spread.upper = ivec2_from(spread.at("upper"));
    }
    return r;
}

namespace {

// Two-pass statistics of the values at the contributing pixels.
template <typename Value>
RgbaStatistics statistics(const CellContributionMap &map, std::int64_t count, Value value) {
    RgbaStatistics out;
    if (count == 0) return out;
    glm::dvec4 sum(0.0), lo(std::numeric_limits<double>::infinity()),
        hi(-std::numeric_limits<double>::infinity());
    for (int y = 0; y < map.height(); ++y) {
        for (int x = 0; x < map.width(); ++x) {
            if (!map.contributes(x, y)) continue;
            const glm::dvec4 v = value(x, y);
            sum += v;
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
    }
    const glm::dvec4 average = sum / static_cast<double>(count);
    glm::dvec4 squares(0.0);
    for (int y = 0; y < map.height(); ++y) {
        for (int x = 0; x < map.width(); ++x) {
            if (!map.contributes(x, y)) continue;
            const glm::dvec4 d = value(x, y) - average;
            squares += d * d;
        }
    }
    const glm::dvec4 deviation = glm::sqrt(squares / static_cast<double>(count));
    for (int c = 0; c < 4; ++c) out.channels[c] = {average[c], lo[c], hi[c], deviation[c]};
    return out;
}

ContributionSpread spread_of(const CellContributionMap &map, std::int64_t count, double average_alpha,
                             double deviation_alpha) {
    ContributionSpread out;
    if (count == 0) return out;
    out.lower = glm::ivec2(map.width(), map.height());
    out.upper = glm::ivec2(-1);
    double total = 0.0;
    glm::dvec2 moment(0.0);
    for (int y = 0; y < map.height(); ++y) {
        for (int x = 0; x < map.width(); ++x) {
            if (!map.contributes(x, y)) continue;
            const double w = map.additive(x, y).w;
            total += w;
            moment += w * glm::dvec2(x + 0.5, y + 0.5);
            out.lower = glm::min(out.lower, glm::ivec2(x, y));
            out.upper = glm::max(out.upper, glm::ivec2(x, y));
        }
    }
    out.total_additive_alpha = total;
    if (total > 0.0) {
        out.centroid = moment / total;
        double second = 0.0;
        for (int y = 0; y < map.height(); ++y) {
            for (int x = 0; x < map.width(); ++x) {
                if (!map.contributes(x, y)) continue;
                const glm::dvec2 d = glm::dvec2(x + 0.5, y + 0.5) - out.centroid;
                second += map.additive(x, y).w * glm::dot(d, d);
            }
        }
        out.radius = std::sqrt(second / total);
    }
    if (average_alpha > 0.0) out.coefficient_of_variation = deviation_alpha / average_alpha;
    return out;
}

}  // namespace

CellProbeResult cell_probe(const CellContributionMap &map) {
    CellProbeResult out;
    out.cell = map.cell();
    out.pixel_count = map.contributing_pixel_count();
    out.absolute = statistics(map, out.pixel_count, [&](int x, int y) { return map.absolute(x, y); });
    out.additive = statistics(map, out.pixel_count, [&](int x, int y) { return map.additive(x, y); });
    out.spread = spread_of(map, out.pixel_count, out.additive.channels[3].average,
                           out.additive.channels[3].standard_deviation);
    return out;
}

// ---- data probe ---------------------------------------------------------------------------------

std::vector<Layer> data_probe_layers(const CellContributionMap &map, int index) {
    constexpr float kNotContributing = std::numeric_limits<float>::quiet_NaN();
    static const char kChannels[4] = {'r', 'g', 'b', 'a'};
    const int w = map.width(), h = map.height();
    std::vector<Layer> layers;
    layers.reserve(10);
    layers.emplace_back(fmt::format("data_probe{}_absolute", index), w, h, kNotContributing);
    layers.emplace_back(fmt::format("data_probe{}_additive", index), w, h, kNotContributing);
    for (char c : kChannels)
        layers.emplace_back(fmt::format("data_probe{}_absolute_{}", index, c), w, h, kNotContributing);
    for (char c : kChannels)
        layers.emplace_back(fmt::format("data_probe{}_additive_{}", index, c), w, h, kNotContributing);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (!map.contributes(x, y)) continue;
            const glm::dvec4 absolute = map.absolute(x, y), additive = map.additive(x, y);
            layers[0].at(x, y) = static_cast<float>(absolute.w);
            layers[1].at(x, y) = static_cast<float>(additive.w);
            for (int c = 0; c < 4; ++c) {
                layers[2 + c].at(x, y) = static_cast<float>(absolute[c]);
                layers[6 + c].at(x, y) = static_cast<float>(additive[c]);
            }
        }
    }
    return layers;
}

std::string no_contribution_warning(const PixelProbeResult &probe) {
    if (!probe.contributions.empty()) return "";
    return fmt::format("pixel ({}, {}) has no contributing cell (its ray misses the volume or sees only "
                       "transparent cells)",
                       probe.pixel.x, probe.pixel.y);
}

std::string few_pixels_warning(const glm::ivec3 &cell, std::int64_t pixels, std::int64_t image_pixels) {
    if (pixels == 0)
        return fmt::format("cell ({}, {}, {}) lights no pixel of the image (it is transparent, hidden or outside "
                           "the view)", cell.x, cell.y, cell.z);
    if (pixels * 1000 < image_pixels)
        return fmt::format("cell ({}, {}, {}) lights only {} of the image's {} pixels", cell.x, cell.y, cell.z, pixels,
                           image_pixels);
    return "";
}

}  // namespace dvr
