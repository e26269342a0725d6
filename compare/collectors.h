// MetricCollection: the metric collectors a spec's MetricsSpec asks for (threshold metrics, pixel,
// cell and data probes), as one CompositeObserver that hands every composite step to them; finish()
// then writes their layers into Frame::layers and the probes into Frame::probes.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "compare/contribution_metrics.h"
#include "compare/threshold_metrics.h"
#include "core/frame.h"
#include "core/spec.h"
#include "software/composite_event.h"

namespace dvr {

class MetricCollection final : public CompositeObserver {
  public:
    // Parses the threshold conditions and checks that the probed pixels lie inside the image; throws
    // InputError naming the spec key. Probed cells are not checked here (the spec is, against the grid).
    explicit MetricCollection(const RenderSpec &spec);

    void on_step(const CompositeEvent &event) override;
    // Only the threshold metrics need cells_entered.
    bool needs_cells_entered() const override { return !thresholds_.empty(); }

    // After rendering (every thread joined): appends the layers to frame.layers (threshold<N>_*, then
    // data_probe<N>_*) and sets these keys of frame.probes: {"threshold": [...], "pixel_probe": [...],
    // "cell_probe": [...], "data_probe": [...]} (keys only for the metrics asked for). Call once.
    void finish(Frame &frame);

    const std::vector<ThresholdMetric> &thresholds() const { return thresholds_; }
    // Valid after finish().
    const std::vector<PixelProbeResult> &pixel_probe_results() const { return pixel_results_; }
    const std::vector<CellProbeResult> &cell_probe_results() const { return cell_results_; }

  private:
    int width_, height_;
    std::vector<ThresholdMetric> thresholds_;
    std::unique_ptr<PixelProbe> pixel_probe_;
    std::vector<CellContributionMap> cell_maps_;  // one per distinct probed cell (cell and data probes)
    std::vector<int> cell_probe_maps_;            // map of each metrics.cell_probe entry
    std::vector<int> data_probe_maps_;            // map of each metrics.data_probe entry
    bool finished_ = false;
    std::vector<PixelProbeResult> pixel_results_;
    std::vector<CellProbeResult> cell_results_;
};

// The collectors the spec asks for, or nullptr when spec.metrics.any() is false, so that the
// renderer runs with no observer at all.
std::unique_ptr<MetricCollection> make_collectors(const RenderSpec &spec);

}  // namespace dvr
