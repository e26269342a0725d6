#include "compare/verify_page.h"

#include <fmt/format.h>

#include "compare/base64.h"
#include "compare/svg_text.h"
#include "io/png_file.h"

namespace dvr {

namespace {

using nlohmann::json;

std::string figure(double v) { return fmt::format("{:.3g}", v); }

std::string png_base64(const Image &image) {
    return base64_encode(encode_png_rgb8(image.width, image.height, rgb8_from_image(image)));
}

// A plain self-contained page: the summary lines, the images (the difference scaled to what it
// shows, and where it lies against the polygon edges), the verdicts, and a link to verify.json.
}  // namespace

std::string verify_page_html(const VerifyResult &result) {
    const json &report = result.report;
    const std::vector<std::string> &summary = result.summary;
    const Image &gl = result.gl, &software = result.software;
    const ScaledDifference &difference = result.difference;
    const Image *over_edges = result.over_edges ? &*result.over_edges : nullptr;
    std::string h =
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>dvrcompare verify</title>\n"
        "<style>body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse}"
        "td,th{border:1px solid #aaa;padding:2px 8px;text-align:left}img{image-rendering:pixelated;"
        "border:1px solid #888;max-width:30em}.bad{color:#b00}.good{color:#070}pre{background:#f4f4f4;"
        "padding:1em;overflow:auto}</style></head><body>\n";
    h += "<h1>dvrcompare verify: " + xml_escape(report["spec"].get<std::string>()) + "</h1>\n";
    bool passed = report["passed"].get<bool>();
    h += fmt::format("<p class=\"{}\"><b>{}</b> (vertex records: {}; unexpected differences: {})</p>\n",
                     passed ? "good" : "bad", passed ? "verify: pass" : "verify: FAIL",
                     report["vertex_records_passed"].get<bool>() ? "pass" : "FAIL", report["unexpected"].size());
    h += "<ul>\n";
    for (const std::string &line : summary) h += "<li>" + xml_escape(line) + "</li>\n";
    h += "</ul>\n";
    if (!report["notes"].empty()) {
        h += "<h2>Notes</h2><ul>\n";
        for (const auto &n : report["notes"]) h += "<li>" + xml_escape(n.get<std::string>()) + "</li>\n";
        h += "</ul>\n";
    }
    h += fmt::format("<h2>Images</h2><table><tr><th>GL</th><th>software base</th><th>|GL - software| x {:.3g}</th>{}"
                     "</tr><tr>",
                     difference.scale, over_edges ? "<th>differing pixels and polygon edges</th>" : "");
    for (const Image *image : {&gl, &software, &difference.picture, over_edges})
        if (image) h += "<td><img src=\"data:image/png;base64," + png_base64(*image) + "\"></td>";
    h += "</tr></table>\n";
    if (difference.differing == 0) {
        h += "<p>The images are identical.</p>\n";
    } else {
        h += fmt::format(
            "<p>The difference is magnified {:.3g} times, so that {} (the 99th percentile of the largest channel "
            "difference over the {} differing pixels) is white; the largest, {} at ({}, {}), is clamped. {}</p>\n",
            difference.scale, figure(difference.shown_max), difference.differing, figure(difference.largest),
            difference.largest_at.x, difference.largest_at.y,
            over_edges ? "Right: every differing pixel, dark red (small) to yellow (at or above that percentile), "
                         "over the projected polygon edges in grey."
                       : "");
    }
    if (report["image"].contains("edge_distance") && !report["image"]["edge_distance"].is_null()) {
        h += "<h2>(b) Difference by distance to the nearest polygon edge</h2>\n<table><tr><th>distance "
             "(pixels)</th><th>pixels</th><th>differing</th><th>max |d|</th><th>RMSE</th><th>share of "
             "sum |d|</th></tr>\n";
        for (const auto &b : report["image"]["edge_distance"]["bins"]) {
            std::string upper = b["upper"].is_null() ? "inf" : figure(b["upper"].get<double>());
            h += fmt::format(
                "<tr><td>[{}, {})</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2f}%</td></tr>\n",
                figure(b["lower"].get<double>()), upper, b["pixels"].get<std::int64_t>(),
                b["pixels_differing"].get<std::int64_t>(), figure(b["max_abs"].get<double>()),
                figure(b["rmse"].get<double>()), 100.0 * b["share_of_total_abs"].get<double>());
        }
        h += "</table>\n";
    }
    if (report["triangulation"].contains("policies")) {
        h += "<h2>(c) Triangulation</h2>\n<table><tr><th>software policy</th><th>RMSE against GL</th></tr>\n";
        for (const auto &p : report["triangulation"]["policies"])
            h += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", xml_escape(p["policy"].get<std::string>()),
                             figure(p["rmse"].get<double>()));
        h += "</table>\n";
    }
    h += "<h2>Against " + xml_escape(report["expected_differences_list"].get<std::string>()) +
         "</h2>\n<table><tr><th>comparison</th><th>verdict</th><th>causes and reasons</th></tr>\n";
    for (const auto &v : report["expected_differences"]) {
        bool expected = v["expected"].get<bool>();
        std::string detail;
        for (const auto &c : v["causes"]) detail += xml_escape(c.get<std::string>()) + "<br>";
        for (const auto &r : v["reasons"])
            detail += "<span class=\"bad\">" + xml_escape(r.get<std::string>()) + "</span><br>";
        h += fmt::format("<tr><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>\n",
                         xml_escape(v["comparison"].get<std::string>()), expected ? "good" : "bad",
                         expected ? "expected" : "UNEXPECTED", detail);
    }
    h += "</table>\n<p>Every number: <a href=\"verify.json\">verify.json</a>.</p>\n</body></html>\n";
    return h;
}


}  // namespace dvr
