#include "software/splat_kernel.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace dvr {

SplatKernel::SplatKernel(double radius, double sigma) : radius_(radius), sigma_(sigma) {
    if (!(radius > 0.0) || !(sigma > 0.0))
        throw_input_error("algorithm.kernel_radius, kernel_sigma", "must be > 0, got {} and {}", radius,
                          sigma);
    const double pi = std::numbers::pi;
    double z = radius / (std::sqrt(2.0) * sigma);
    double ball = std::pow(2.0 * pi * sigma * sigma, 1.5) *
                  (std::erf(z) - std::sqrt(2.0 / pi) * (radius / sigma) * std::exp(-z * z));
    c_ = 1.0 / ball;
    inv_two_sigma2_ = 1.0 / (2.0 * sigma * sigma);
    inv_sqrt2_sigma_ = 1.0 / (std::sqrt(2.0) * sigma);
}

double SplatKernel::value(double r2) const {
    if (!(r2 <= radius_ * radius_)) return 0.0;
    return c_ * std::exp(-r2 * inv_two_sigma2_);
}

double SplatKernel::footprint(double rho) const {
    rho = std::abs(rho);
    if (!(rho < radius_)) return 0.0;
    double a = std::sqrt((radius_ - rho) * (radius_ + rho));
    return c_ * std::exp(-rho * rho * inv_two_sigma2_) * std::sqrt(2.0 * std::numbers::pi) * sigma_ *
           std::erf(a * inv_sqrt2_sigma_);
}

double SplatKernel::chord_integral(double rho, double l0, double l1) const {
    rho = std::abs(rho);
    if (!(rho < radius_)) return 0.0;
    double a = std::sqrt((radius_ - rho) * (radius_ + rho));
    l0 = std::clamp(l0, -a, a);
    l1 = std::clamp(l1, -a, a);
    if (!(l1 > l0)) return 0.0;
    // integral of exp(-l^2 / (2 sigma^2)) over [l0, l1] = sqrt(pi / 2) sigma (erf(l1 / (sqrt 2 sigma)) -
    // erf(...)).
    return c_ * std::exp(-rho * rho * inv_two_sigma2_) * std::sqrt(0.5 * std::numbers::pi) * sigma_ *
           (std::erf(l1 * inv_sqrt2_sigma_) - std::erf(l0 * inv_sqrt2_sigma_));
}

double SplatKernel::lattice_sum(const glm::dvec3 &u) const {
    const int reach = int(std::ceil(radius_)) + 1;
    glm::ivec3 base(glm::floor(u));
    double sum = 0.0;
    for (int k = base.z - reach; k <= base.z + reach; ++k)
        for (int j = base.y - reach; j <= base.y + reach; ++j)
            for (int i = base.x - reach; i <= base.x + reach; ++i) {
                glm::dvec3 v = u - glm::dvec3(i, j, k);
                sum += value(glm::dot(v, v));
            }
    return sum;
}

FootprintTable::FootprintTable(const SplatKernel &kernel, int size) : radius_(kernel.radius()) {
    if (size < 2) throw_input_error("algorithm.footprint_table_size", "must be at least 2, got {}", size);
    samples_.resize(size_t(size));
    for (int n = 0; n < size; ++n)
        samples_[size_t(n)] = kernel.footprint(radius_ * double(n) / double(size - 1));
    samples_.back() = 0.0;
    inv_spacing_ = double(size - 1) / radius_;
    last_ = size - 2;
    double dr = spacing();
    double edge = kernel.value(radius_ * radius_) * std::sqrt(2.0 * radius_ * dr) / 2.0;
    double smooth = dr * dr * kernel.footprint(0.0) / (8.0 * kernel.sigma() * kernel.sigma());
    error_bound_ = 1.05 * edge + smooth;
}

}  // namespace dvr
