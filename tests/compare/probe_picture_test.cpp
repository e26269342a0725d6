// The pixel probe picture on a hand-built probe of three cells along an axis-aligned ray: each cell
// drawn in its colormap colour, in front-to-back order from left to right, the arrow and the titles.
#include "compare/probe_picture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "compare/colormap.h"

namespace dvr {
namespace {

// View along -z onto the box [0, 4]^3: d = -z, r = +x, u = +y, so the side view (looking along -x)
// has depth 10 - z to the right and y up.
ProbeGeometry axis_geometry(int points = 5) {
    View view;
    view.eye = glm::dvec3(2.0, 2.0, 10.0);
    view.target = glm::dvec3(2.0, 2.0, 2.0);
    view.up = glm::dvec3(0.0, 1.0, 0.0);
    view.width = view.height = 8;
    view.extent = 4.0;
    view.finalize();
    Volume volume;
    volume.dims = glm::ivec3(points);
    return probe_geometry(view, volume, DataModel::cell);
}

// Cells (1,1,3), (1,1,2), (1,1,1) front to back with additive alpha 0.2, 0.5, 0.1.
PixelProbeResult three_cells() {
    PixelProbeResult probe;
    probe.pixel = glm::ivec2(3, 3);
    probe.steps = 4;
    probe.cells_with_steps = 4;
    probe.t_entry = 6.0;
    const double additive[3] = {0.2, 0.5, 0.1};
    double transmittance = 1.0;
    for (int n = 0; n < 3; ++n) {
        CellContribution c;
        c.cell = glm::ivec3(1, 1, 3 - n);
        c.t_front = 6.0 + n;
        c.t_back = 7.0 + n;
        c.steps = 1;
        c.accumulated_before = glm::dvec4(0.0, 0.0, 0.0, 1.0 - transmittance);
        c.absolute = glm::dvec4(0.0, 0.0, 0.0, additive[n] / transmittance);
        transmittance -= additive[n];
        probe.contributions.push_back(c);
    }
    return probe;
}

struct Found {
    int count = 0;
    double x = 0.0, y = 0.0;  // centroid
};

Found find_colour(const std::vector<unsigned char> &rgb, int width, const glm::vec3 &colour) {
    auto byte = [](float v) { return static_cast<unsigned char>(std::lround(255.0 * v)); };
    Found f;
    for (std::size_t p = 0; p * 3 < rgb.size(); ++p) {
        if (rgb[3 * p] == byte(colour.x) && rgb[3 * p + 1] == byte(colour.y) &&
            rgb[3 * p + 2] == byte(colour.z)) {
            ++f.count;
            f.x += static_cast<double>(p % width);
            f.y += static_cast<double>(p / width);
        }
    }
    if (f.count > 0) f.x /= f.count, f.y /= f.count;
    return f;
}

TEST(ProbePicture, CellsInTheirColoursFrontToBackLeftToRight) {
    const ProbeGeometry geometry = axis_geometry();
    const PixelProbeResult probe = three_cells();
    ProbePictureOptions options;  // additive alpha
    const std::vector<unsigned char> rgb = probe_picture_rgb(probe, geometry, options);
    ASSERT_EQ(rgb.size(), static_cast<std::size_t>(options.width) * options.height * 3);

    // The scale runs 0 .. 0.5: the cells are at t = 0.4, 1 and 0.2.
    const Found front = find_colour(rgb, options.width, colormap_color(0.4, Colormap::viridis));
    const Found middle = find_colour(rgb, options.width, colormap_color(1.0, Colormap::viridis));
    const Found back = find_colour(rgb, options.width, colormap_color(0.2, Colormap::viridis));
    // The colour bar holds one column of each colour (14 pixels) at most; a cell holds far more.
    ASSERT_GT(front.count, 100);
    ASSERT_GT(middle.count, 100);
    ASSERT_GT(back.count, 100);
    EXPECT_LT(front.x, middle.x);
    EXPECT_LT(middle.x, back.x);
    // Same cell row: about the same height (the colour bar's few pixels pull the centroids a little).
    EXPECT_NEAR(front.y, middle.y, 3.0);
    EXPECT_NEAR(back.y, middle.y, 3.0);
    // Cells are squares from the side: equal steps from one to the next.
    EXPECT_NEAR(middle.x - front.x, back.x - middle.x, 2.0);

    // The arrow lies left of the cells: it points into the volume where the ray enters.
    const Found arrow = find_colour(rgb, options.width, glm::vec3(0.902f, 0.333f, 0.051f));
    ASSERT_GT(arrow.count, 20);
    EXPECT_LT(arrow.x, front.x);

    // In a larger volume, zooming onto the cells makes them larger.
    const ProbeGeometry large = axis_geometry(17);
    const Found small = find_colour(probe_picture_rgb(probe, large, options), options.width,
                                    colormap_color(1.0, Colormap::viridis));
    options.frame_cells = true;
    const Found zoomed = find_colour(probe_picture_rgb(probe, large, options), options.width,
                                     colormap_color(1.0, Colormap::viridis));
    EXPECT_GT(small.count, 20);
    EXPECT_GT(zoomed.count, 4 * small.count);
}

TEST(ProbePicture, AbsoluteScaleAndSvgContent) {
    const ProbeGeometry geometry = axis_geometry();
    const PixelProbeResult probe = three_cells();
    ProbePictureOptions options;
    options.kind = ContributionKind::absolute;
    const std::string svg = probe_picture_svg(probe, geometry, options);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("</svg>\n"), std::string::npos);
    EXPECT_NE(svg.find("pixel (3, 3): absolute contribution, channel a; 3 contributing cells of 4"),
              std::string::npos);
    EXPECT_NE(svg.find("viewing direction"), std::string::npos);
    // Absolute alphas 0.2, 0.625, 0.3333: the middle cell is the largest and gets the top colour.
    EXPECT_NE(svg.find("cell (1, 1, 2): 0.625"), std::string::npos);
    std::size_t polygons = 0;
    for (std::size_t at = svg.find("<polygon"); at != std::string::npos; at = svg.find("<polygon", at + 1))
        ++polygons;
    EXPECT_EQ(polygons, 5u);  // the volume outline, three cells, the arrowhead
}

TEST(ProbePicture, NoContributionStillDrawsTheVolumeAndArrow) {
    const ProbeGeometry geometry = axis_geometry();
    PixelProbeResult probe;
    probe.pixel = glm::ivec2(0, 0);
    ProbePictureOptions options;
    const std::string svg = probe_picture_svg(probe, geometry, options);
    EXPECT_NE(svg.find("0 contributing cells"), std::string::npos);
    const std::vector<unsigned char> rgb = probe_picture_rgb(probe, geometry, options);
    EXPECT_GT(find_colour(rgb, options.width, glm::vec3(0.902f, 0.333f, 0.051f)).count, 20);
    EXPECT_GT(find_colour(rgb, options.width, glm::vec3(0.945f)).count, 1000);  // the volume's side
    // The picture says why it is empty: pixel (0, 0)'s ray (x = 0.25, y = 3.75 of the box [0, 4]^3
    // seen along -z) meets the box, so it sees only transparent cells.
    EXPECT_NE(svg.find("no cell contributes: the ray sees only transparent cells"), std::string::npos);
    int red = 0;  // the note is the picture's only red (glyph edges blend it with the background)
    for (std::size_t p = 0; p * 3 < rgb.size(); ++p)  // not the orange arrow (green 85)
        red += rgb[3 * p] > 150 && rgb[3 * p + 1] < 60 && rgb[3 * p + 2] < 60;
    EXPECT_GT(red, 50);
}

TEST(ProbePicture, ThePngCarriesTheTitleAndTheColourBarNumbers) {
    // Text is drawn in near-black ink (0.13): the title band and the tick numbers hold such pixels,
    // which the drawing without text had none of above the plot.
    const ProbeGeometry geometry = axis_geometry();
    ProbePictureOptions options;
    const std::vector<unsigned char> rgb = probe_picture_rgb(three_cells(), geometry, options);
    auto dark_in_rows = [&](int y0, int y1) {
        int n = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < options.width; ++x) {
                const unsigned char *px = &rgb[(static_cast<std::size_t>(y) * options.width + x) * 3];
                n += px[0] < 90 && px[1] < 90 && px[2] < 90 && px[0] == px[1] && px[1] == px[2];
            }
        return n;
    };
    EXPECT_GT(dark_in_rows(0, 34), 100);                                   // the title
    EXPECT_GT(dark_in_rows(options.height - 20, options.height), 20);      // the tick numbers
}

}  // namespace
}  // namespace dvr
