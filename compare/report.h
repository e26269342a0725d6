// The comparison report of two renderings: compare_frames computes the figures once (image
// metrics, and for every metric layer both frames hold: statistics, difference, correlation);
// make_report_json gathers them with both resolved specs and render stats (report.json), and
// write_report_html draws a self-contained page (PNG images embedded as base64, SVG colour bars
// and histograms). Files are written atomically (a temporary beside the file, then rename).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/difference.h"
#include "compare/image_metrics.h"
#include "core/frame.h"

namespace dvr {

// One rendering of the comparison. `frame` must outlive the calls that take the side.
struct ReportSide {
    std::string name;                        // shown in the report, e.g. "A: raycast_cellface"
    nlohmann::json resolved_spec = nullptr;  // its spec.resolved.json (null when not known)
    const Frame *frame = nullptr;
};

struct ReportOptions {
    std::string title = "dvrcompare comparison";
    ImageCompareOptions image;
    double magnify = 10.0;    // difference images: |A - B| * magnify (paper Fig. 4c)
    int histogram_bins = 32;  // layer-difference histograms in the HTML page
};

// One metric layer present in both frames (matched by name).
struct LayerComparison {
    std::string name;
    LayerStatistics statistics_a;
    LayerStatistics statistics_b;
    LayerDifference difference;     // A - B
    CorrelationResult correlation;  // of A and B over the pixels where both are defined
    nlohmann::json to_json() const;
};

struct FrameComparison {
    ImageMetrics image_metrics;
    std::vector<LayerComparison> layers;  // in A's order
    std::vector<std::string> layers_only_in_a;
    std::vector<std::string> layers_only_in_b;
};

// InputError when the images (or two layers of one name) differ in size.
FrameComparison compare_frames(const Frame &a, const Frame &b, const ReportOptions &options = {});

nlohmann::json make_report_json(const ReportSide &a, const ReportSide &b, const FrameComparison &comparison,
                                const ReportOptions &options = {});

// The HTML document as a string (what write_report_html writes).
std::string make_report_html(const ReportSide &a, const ReportSide &b, const FrameComparison &comparison,
                             const ReportOptions &options = {});

// Writes `text` to `path` through a temporary file in the same folder and a rename, so the file
// is either complete or absent. InputError naming the path on failure.
void write_text_file_atomic(const std::string &path, const std::string &text);

void write_report_json(const std::string &path, const nlohmann::json &report);
void write_report_html(const std::string &path, const ReportSide &a, const ReportSide &b,
                       const FrameComparison &comparison, const ReportOptions &options = {});

}  // namespace dvr
