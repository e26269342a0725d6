// Shear-warp with its intermediate image (Lacroute & Levoy), the option on top of the ideal
// shear-warp of docs/rendering-model.md (15) (algorithm.intermediate_image): rays leave the pixels of an intermediate
// image aligned with the grid of the first slice of the principal axis (one pixel per grid point), take
// their samples where they cross the slices (bilinear in the slice, colour classification as the spec
// says), and the intermediate image is then warped onto the screen by bilinear resampling, the
// step that blurs. Orthographic views only.
#pragma once

#include "core/frame.h"
#include "core/spec.h"
#include "core/volume.h"

namespace dvr {

struct IntermediateImage {
    int axis = 2;                 // the principal axis a; b = (a+1)%3, c = (a+2)%3
    Image image;                  // width along b, height along c
    glm::dvec2 origin{0.0};       // world (b, c) of pixel (0, 0) on the first slice's plane
    double first_slice = 0.0;     // world coordinate of the first slice along a
};

IntermediateImage render_intermediate_image(const RenderSpec &spec, const Volume &volume);
Frame render_shear_warp_intermediate(const RenderSpec &spec, const Volume &volume);

}  // namespace dvr
