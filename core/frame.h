// Frame: what one rendering produces, whatever the backend: the image, the metric layers, the
// probes, the per-vertex records of polygon projection, and figures about the work done.
#pragma once

#include "core/image.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

namespace dvr {

// One vertex of one projected polygon of one cell, as coherent projection shades it (docs/rendering-model.md (9)).
// The software and GL paths both produce these; `verify` compares them to 1e-7.
struct VertexRecord {
    glm::ivec3 cell{0};
    int polygon = 0;       // index of the projected polygon within the cell
    int vertex = 0;        // index of the vertex within the polygon
    glm::dvec2 screen{0};  // continuous pixel coordinates
    double t_front = 0.0, t_back = 0.0;
    double data_front = 0.0, data_back = 0.0;
    double thickness = 0.0;  // t_back - t_front, 0 at silhouette vertices
    glm::dvec4 rgba{0.0};    // associated (premultiplied) vertex colour
};

struct RenderStats {
    double seconds = 0.0;
    std::int64_t cells_visited = 0;  // cells (or voxels) projected and scan converted
    std::int64_t cells_skipped = 0;  // cells the transfer function makes fully transparent
    std::int64_t fragments = 0;      // (pixel, cell) pairs scan converted
    std::int64_t steps = 0;          // composite steps (samples, segments, splats)
    nlohmann::json to_json() const {
        return {{"seconds", seconds}, {"cells_visited", cells_visited}, {"cells_skipped", cells_skipped},
                {"fragments", fragments}, {"steps", steps}};
    }
};

struct Frame {
    Image image;
    std::vector<Layer> layers;
    nlohmann::json probes = nlohmann::json::object();
    std::vector<VertexRecord> vertex_records;
    RenderStats stats;
    nlohmann::json backend_info = nlohmann::json::object();  // e.g. GL renderer string
};

}  // namespace dvr
