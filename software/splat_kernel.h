// The reconstruction kernel of splatting (docs/splatting.md) and its footprint, in voxel
// units: the Gaussian h(u) = c exp(-|u|^2 / (2 sigma^2)) truncated to the closed ball |u| <= R and
// scaled (c) so that its integral over the ball is 1 voxel. In world units the kernel of voxel v is
// h(S^-1 (x - x_v)) with S = diag(spacing): ellipsoidal for unequal spacing, with integral
// sx*sy*sz, one voxel volume, so that the kernels of the lattice sum to 1 on average.
//
// Ripple (the kernel's aliasing): the lattice sum sum_p h(u - p) over Z^3 deviates from 1 by at most
// 0.0189 for the defaults R = 2, sigma = 0.7 (kDefaultKernelRipple, measured by
// splat_kernel_test on a 301^3 sampling of the symmetric eighth of the unit cell). It comes almost
// all from the truncation: h jumps by c exp(-R^2 / (2 sigma^2)) = 0.0033 at |u| = R, and the sum jumps
// whenever a lattice point crosses that sphere; the untruncated Gaussian's own aliasing is
// 6 exp(-2 pi^2 sigma^2) = 4e-4. A constant volume's optical depth along any ray is a line average of
// this sum, so its relative error is at most the ripple.
//
// Footprint: the line integral of h along a line at distance rho from the centre (voxel units), with
// half chord a = sqrt(R^2 - rho^2):
//     F(rho) = c exp(-rho^2 / (2 sigma^2)) sqrt(2 pi) sigma erf(a / (sqrt(2) sigma)),
// since |u|^2 = rho^2 + l^2 along the line and the integral of exp(-l^2 / (2 sigma^2)) over [-a, a] is
// sqrt(2 pi) sigma erf(a / (sqrt(2) sigma)). F(R) = 0, and the integral of F over the plane is 1.
// A ray in world units, x(t) = o + t d, is u(t) = S^-1 (o - x_v) + t S^-1 d in voxel units, so its
// world-length footprint is F(rho) / |S^-1 d| (spacing s, equal: s F(rho)).
#pragma once

#include <glm/glm.hpp>
#include <vector>

namespace dvr {

// max |lattice sum - 1| for kernel_radius 2, kernel_sigma 0.7 (see above).
constexpr double kDefaultKernelRipple = 0.0189;

class SplatKernel {
  public:
    // radius and sigma in voxel units, both > 0.
    SplatKernel(double radius, double sigma);

    double radius() const { return radius_; }
    double sigma() const { return sigma_; }
    // c: 1 / (integral over the ball of exp(-|u|^2 / (2 sigma^2))), in closed form
    // (2 pi sigma^2)^(3/2) (erf(R / (sqrt(2) sigma)) - sqrt(2 / pi) (R / sigma) exp(-R^2 / (2 sigma^2))).
    double normalisation() const { return c_; }
    // h at |u|^2 = r2: c exp(-r2 / (2 sigma^2)) for r2 <= R^2, else 0.
    double value(double r2) const;
    // The exact footprint F(rho) over the whole chord (0 for rho >= R).
    double footprint(double rho) const;
    // The integral of h along the line at distance rho, over the part l in [l0, l1] of the chord
    // (l measured from the line's point nearest the centre; clamped to [-a, a]); used where the
    // ray starts inside the kernel (the eye plane cuts it).
    double chord_integral(double rho, double l0, double l1) const;
    // sum over p in Z^3 of h(u - p): 1 up to the ripple.
    double lattice_sum(const glm::dvec3 &u) const;

  private:
    double radius_, sigma_;
    double c_;
    double inv_two_sigma2_;   // 1 / (2 sigma^2)
    double inv_sqrt2_sigma_;  // 1 / (sqrt(2) sigma)
};

// The radial footprint table (Westover): `size` samples F(R n / (size - 1)), n = 0..size-1, of the
// exact footprint, read by linear interpolation in rho. Its error is largest on the last interval,
// where F ~ 2 h(R) sqrt(2 R (R - rho)) has a square-root edge that linear interpolation misses by up
// to h(R) sqrt(2 R dr) / 2 (dr = R / (size - 1)); elsewhere it is at most dr^2 / 8 max|F''| <=
// dr^2 F(0) / (8 sigma^2). error_bound() is the sum, with 5% on the edge term for the next order in
// dr (checked against the exact footprint for sizes 8 to 4096). Defaults (256 samples): 3.1e-4, i.e.
// 9e-4 of F(0).
class FootprintTable {
  public:
    FootprintTable(const SplatKernel &kernel, int size);

    // F(rho) by linear interpolation; 0 for rho >= R.
    double operator()(double rho) const {
        if (!(rho < radius_)) return 0.0;
        double p = rho * inv_spacing_;
        int n = int(p);
        if (n > last_) n = last_;
        double w = p - double(n);
        return samples_[n] + (samples_[n + 1] - samples_[n]) * w;
    }
    const std::vector<double> &samples() const { return samples_; }
    double spacing() const { return radius_ / double(samples_.size() - 1); }
    // Bound on |table(rho) - kernel.footprint(rho)| over rho in [0, R].
    double error_bound() const { return error_bound_; }

  private:
    std::vector<double> samples_;
    double radius_;
    double inv_spacing_;
    int last_;  // the last interval's first sample
    double error_bound_;
};

}  // namespace dvr
