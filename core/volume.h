// Volume: a regular grid of scalars (grid point (i,j,k) at origin + (i*sx, j*sy, k*sz), i fastest),
// held as float32 whatever the file's type (every integer type up to 24 bits is exact in float;
// wider integers and float64 are rounded, and Volume::source_type records what the file held).
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dvr {

enum class DataModel { cell, voxel };
const char *to_string(DataModel model);

// Axis-aligned box in world units.
struct Box {
    glm::dvec3 lower{0.0};
    glm::dvec3 upper{0.0};
};

struct Volume {
    glm::ivec3 dims{0};
    glm::dvec3 spacing{1.0};
    glm::dvec3 origin{0.0};
    std::vector<float> values;  // dims.x * dims.y * dims.z, i fastest, then j, then k
    std::string source_type = "float32";  // uint8 int8 uint16 int16 uint32 int32 uint64 int64 float32 float64
    std::string source;                   // file path or generator name, for messages and info
    float min_value = 0.0f;
    float max_value = 0.0f;

    std::size_t index(int i, int j, int k) const {
        return (static_cast<std::size_t>(k) * dims.y + j) * dims.x + i;
    }
    float at(int i, int j, int k) const { return values[index(i, j, k)]; }
    glm::dvec3 grid_point(int i, int j, int k) const {
        return origin + glm::dvec3(i, j, k) * spacing;
    }
    std::size_t point_count() const {
        return static_cast<std::size_t>(dims.x) * dims.y * dims.z;
    }
    glm::ivec3 cell_dims() const { return glm::max(dims - 1, glm::ivec3(0)); }

    // Cell model: [origin, origin + (n-1)s]. Voxel model: grown by s/2 on every side.
    Box box(DataModel model) const;
    // Recomputes min_value / max_value from values.
    void update_range();
};

}  // namespace dvr
