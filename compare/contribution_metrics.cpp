#include "compare/contribution_metrics.h"

#include "compare/threshold_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dvr {

namespace {

// Undefined values (NaN) are JSON null in memory too, not only when dumped.
nlohmann::json number(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }
nlohmann::json rgba_json(const glm::dvec4 &v) { return {number(v.x), number(v.y), number(v.z), number(v.w)}; }
nlohmann::json ivec3_json(const glm::ivec3 &v) { return {v.x, v.y, v.z}; }
bool nonzero(const glm::dvec4 &v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0 || v.w != 0.0; }

}  // namespace

// ---- pixel probe --------------------------------------------------------------------------------

glm::dvec4 PixelProbeResult::additive_sum() const {
    glm::dvec4 sum(0.0);
    for (const CellContribution &c : contributions) sum += c.additive();
    return sum;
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
              {"lower", pixel_count > 0 ? nlohmann::json{spread.lower.x, spread.lower.y} : nlohmann::json(nullptr)},
              {"upper", pixel_count > 0 ? nlohmann::json{spread.upper.x, spread.upper.y} : nlohmann::json(nullptr)}}}};
}

namespace {

// Two-pass statistics of the values at the contributing pixels.
template <typename Value>
RgbaStatistics statistics(const CellContributionMap &map, std::int64_t count, Value value) {
    RgbaStatistics out;
    if (count == 0) return out;
    glm::dvec4 sum(0.0), lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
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
    for (char c : kChannels) layers.emplace_back(fmt::format("data_probe{}_absolute_{}", index, c), w, h, kNotContributing);
    for (char c : kChannels) layers.emplace_back(fmt::format("data_probe{}_additive_{}", index, c), w, h, kNotContributing);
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

}  // namespace dvr
