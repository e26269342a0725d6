// Synthetic volumes with known values, for tests and for the paper's experiments. generate_volume
// reads spec.generator, spec.size (each >= 2; all 0 means the generator's default) and spec.spacing;
// the origin is 0 and values are float32 ("float32" source type, source = the generator's name).
//
//   constant        f = value everywhere. Default size 16^3.
//   ramp            f(i,j,k) = value * idx / (n - 1), idx and n the index and size along `axis`
//                   (0 = x, 1 = y, 2 = z): 0 at the first plane, `value` at the last. Default 16^3.
//   marschner_lobb  Marschner & Lobb (1994), sampled on [-1,1]^3 at the grid points
//                   (x = -1 + 2i/(nx-1), likewise y, z):
//                     rho(x,y,z) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2 + y^2)))) / (2 (1 +
//                     alpha)), rho_r(r)   = cos(2 pi f_M cos(pi r / 2)),
//                   with f_M = spec.f_m (6) and alpha = spec.alpha (0.25); values in [0, 1], 0.6 at the
//                   centre. Default 41^3.
//   corners         0 everywhere, `value` at each grid point of spec.corners (default (0,0,0) and
//                   (n-1,n-1,0)): the paper's Fig. 3 volume. Default 4^3.
//   molecule        A Hipip-like electrostatic field: f(p) = sum_c q_c / max(|p - p_c|, 0.5), distances
//                   in grid units (voxels), clamped to [-clamp, clamp]. spec.charges gives positions in
//                   grid units; by default a fixed set of 12 charges in two clusters, positive near
//                   x = 0.3 (n-1) and negative near x = 0.7 (n-1) (the paper's red and blue molecules),
//                   defined on a 64^3 grid and scaled by (n-1)/63 per axis. Default 64^3.
#pragma once

#include <string>
#include <vector>

#include "core/spec.h"
#include "core/volume.h"

namespace dvr {

// Throws InputError for an unknown generator (listing the accepted names) or bad parameters.
Volume generate_volume(const VolumeSpec &spec);

// The accepted generator names, in documentation order.
const std::vector<std::string> &generator_names();

// The Marschner-Lobb function at a point of [-1,1]^3.
double marschner_lobb(double x, double y, double z, double f_m = 6.0, double alpha = 0.25);

// The default molecule charges for a grid of the given dimensions (positions in grid units).
std::vector<VolumeSpec::Charge> default_molecule_charges(glm::ivec3 dims);

}  // namespace dvr
