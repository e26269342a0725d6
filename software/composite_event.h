// CompositeEvent / CompositeObserver: the compositor emits one event per composite step (a sample,
// a cell segment or a splat) of one pixel; metric collectors (compare/) subscribe. Events of one
// pixel arrive in front-to-back order on one thread; different pixels may arrive concurrently, so
// an observer keeps its state per pixel. With no observer the renderer emits nothing.
#pragma once

#include <glm/glm.hpp>

namespace dvr {

struct CompositeEvent {
    int x = 0, y = 0;           // pixel
    glm::ivec3 cell{0};         // cell (cell model) or voxel (voxel model) index
    double t = 0.0;             // the step's position: sample point, back point of a segment, nearest point of a splat
    double t_front = 0.0;       // the interval of the ray the step stands for
    double t_back = 0.0;
    double t_entry = 0.0;       // the ray's entry into the volume box (volume distance = t - t_entry)
    int cells_entered = 0;      // cells entered from the volume entry up to the one holding the step
    glm::vec4 sample{0.0f};     // the step's (r, g, b, alpha), not premultiplied
    glm::vec4 absolute{0.0f};   // C_cell,i: associated RGBA of the step
    glm::vec4 accumulated_before{0.0f};  // associated RGBA accumulated in front of the step
};

class CompositeObserver {
  public:
    virtual ~CompositeObserver() = default;
    // Called for every step of every pixel, front to back.
    virtual void on_step(const CompositeEvent &event) = 0;
    // Whether cells_entered is needed (it costs a little per step).
    virtual bool needs_cells_entered() const { return true; }
};

}  // namespace dvr
