#include "compare/collectors.h"

#include <fmt/format.h>

#include <stdexcept>

#include "core/error.h"

namespace dvr {

namespace {

std::string spec_name(const RenderSpec &spec) { return spec.source_file.empty() ? "spec" : spec.source_file; }

int map_of_cell(std::vector<CellContributionMap> &maps, const glm::ivec3 &cell, int width, int height) {
    for (std::size_t m = 0; m < maps.size(); ++m) {
        if (maps[m].cell() == cell) return static_cast<int>(m);
    }
    maps.emplace_back(cell, width, height);
    return static_cast<int>(maps.size()) - 1;
}

}  // namespace

MetricCollection::MetricCollection(const RenderSpec &spec)
    : width_(spec.view.width), height_(spec.view.height) {
    const MetricsSpec &metrics = spec.metrics;
    const std::string where = spec_name(spec);
    thresholds_.reserve(metrics.threshold.size());
    for (std::size_t n = 0; n < metrics.threshold.size(); ++n) {
        const ThresholdSpec &threshold = metrics.threshold[n];
        Condition condition = Condition::parse(threshold.condition,
                                               fmt::format("{}: metrics.threshold[{}].condition", where, n));
        thresholds_.emplace_back(static_cast<int>(n), std::move(condition), threshold.on, width_, height_);
    }
    for (std::size_t n = 0; n < metrics.pixel_probe.size(); ++n) {
        const glm::ivec2 &p = metrics.pixel_probe[n];
        if (p.x < 0 || p.y < 0 || p.x >= width_ || p.y >= height_) {
            throw_input_error(fmt::format("{}: metrics.pixel_probe[{}]", where, n),
                              "pixel [{}, {}] is outside the {}x{} image (x in 0..{}, y in 0..{})", p.x, p.y,
                              width_, height_, width_ - 1, height_ - 1);
        }
    }
    if (!metrics.pixel_probe.empty())
        pixel_probe_ = std::make_unique<PixelProbe>(metrics.pixel_probe, width_, height_);
    for (const glm::ivec3 &cell : metrics.cell_probe)
        cell_probe_maps_.push_back(map_of_cell(cell_maps_, cell, width_, height_));
    for (const glm::ivec3 &cell : metrics.data_probe)
        data_probe_maps_.push_back(map_of_cell(cell_maps_, cell, width_, height_));
}

void MetricCollection::on_step(const CompositeEvent &event) {
    // A renderer never sends a pixel outside the image; the check keeps a faulty one from writing
    // out of bounds, at the cost of two compares.
    if (static_cast<unsigned>(event.x) >= static_cast<unsigned>(width_) ||
        static_cast<unsigned>(event.y) >= static_cast<unsigned>(height_)) {
        return;
    }
    for (ThresholdMetric &threshold : thresholds_) threshold.on_step(event);
    if (pixel_probe_) pixel_probe_->on_step(event);
    for (CellContributionMap &map : cell_maps_) {
        if (event.cell == map.cell()) map.on_step(event);
    }
}

void MetricCollection::finish(Frame &frame) {
    if (finished_) throw std::logic_error("MetricCollection::finish called twice");
    finished_ = true;
    nlohmann::json &probes = frame.probes;
    if (!probes.is_object()) probes = nlohmann::json::object();
    if (!thresholds_.empty()) {
        nlohmann::json list = nlohmann::json::array();
        for (const ThresholdMetric &threshold : thresholds_) {
            list.push_back(threshold.summary());
            frame.layers.push_back(threshold.cells());
            frame.layers.push_back(threshold.eye_distance());
            frame.layers.push_back(threshold.volume_distance());
        }
        probes["threshold"] = std::move(list);
    }
    if (pixel_probe_) {
        pixel_probe_->finish();
        pixel_results_ = pixel_probe_->results();
        nlohmann::json list = nlohmann::json::array();
        for (const PixelProbeResult &result : pixel_results_) {
            list.push_back(result.to_json());
            const std::string warning = no_contribution_warning(result);
            if (!warning.empty()) list.back()["warning"] = warning;
        }
        probes["pixel_probe"] = std::move(list);
    }
    if (!cell_probe_maps_.empty()) {
        nlohmann::json list = nlohmann::json::array();
        for (int m : cell_probe_maps_) {
            cell_results_.push_back(cell_probe(cell_maps_[m]));
            list.push_back(cell_results_.back().to_json());
            const std::string warning = few_pixels_warning(cell_maps_[m].cell(), cell_maps_[m].contributing_pixel_count(),
                                                           std::int64_t(width_) * height_);
            if (!warning.empty()) list.back()["warning"] = warning;
        }
        probes["cell_probe"] = std::move(list);
    }
    if (!data_probe_maps_.empty()) {
        nlohmann::json list = nlohmann::json::array();
        for (std::size_t n = 0; n < data_probe_maps_.size(); ++n) {
            const CellContributionMap &map = cell_maps_[data_probe_maps_[n]];
            std::vector<Layer> layers = data_probe_layers(map, static_cast<int>(n));
            nlohmann::json names = nlohmann::json::array();
            for (Layer &layer : layers) {
                names.push_back(layer.name);
                frame.layers.push_back(std::move(layer));
            }
            list.push_back({{"index", n},
                            {"cell", {map.cell().x, map.cell().y, map.cell().z}},
                            {"pixel_count", map.contributing_pixel_count()},
                            {"layers", std::move(names)}});
            const std::string warning =
                few_pixels_warning(map.cell(), map.contributing_pixel_count(), std::int64_t(width_) * height_);
            if (!warning.empty()) list.back()["warning"] = warning;
        }
        probes["data_probe"] = std::move(list);
    }
}

std::unique_ptr<MetricCollection> make_collectors(const RenderSpec &spec) {
    if (!spec.metrics.any()) return nullptr;
    return std::make_unique<MetricCollection>(spec);
}

}  // namespace dvr
