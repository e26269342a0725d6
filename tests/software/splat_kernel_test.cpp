// The splatting kernel (docs/splatting.md) against numerical quadrature written here: its normalisation,
// its lattice ripple (the figure stated in software/splat_kernel.h), the closed-form footprint and
// partial chords, and the radial table against the exact footprint within its stated bound.
#include "software/splat_kernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace dvr {
namespace {

// Composite Simpson's rule with n (even) intervals.
template <typename F>
double simpson(F f, double a, double b, int n) {
    double h = (b - a) / n, sum = f(a) + f(b);
    for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
    return sum * h / 3.0;
}

// The untruncated, unnormalised Gaussian, written independently of the kernel.
double gaussian(double r2, double sigma) { return std::exp(-r2 / (2.0 * sigma * sigma)); }

TEST(SplatKernel, IntegratesToOneVoxel) {
    for (auto [radius, sigma] : {std::pair{2.0, 0.7}, std::pair{3.0, 1.0}, std::pair{1.5, 0.4}}) {
        SplatKernel kernel(radius, sigma);
        // Radial quadrature of 4 pi r^2 h(r) over the ball; the integrand is smooth on [0, R], so
        // Simpson with 20000 intervals is exact to ~1e-15 (error ~ h^4).
        double integral =
            simpson([&](double r) { return 4.0 * std::numbers::pi * r * r * kernel.value(r * r); }, 0.0,
                    radius, 20000);
        EXPECT_NEAR(integral, 1.0, 1e-12) << radius << " " << sigma;
        EXPECT_NEAR(kernel.value(0.0), kernel.normalisation(), 1e-15);
        EXPECT_EQ(kernel.value(radius * radius * (1.0 + 1e-12)), 0.0);  // truncated
        EXPECT_GT(kernel.value(radius * radius), 0.0);                  // closed ball
    }
}

// The lattice sum is 1-periodic and symmetric under u_a -> -u_a and permutations of the axes, so
// the symmetric eighth 0.5 >= u_x >= u_y >= u_z >= 0 holds its extremes.
TEST(SplatKernel, PartitionOfUnityWithinTheStatedRipple) {
    SplatKernel kernel(2.0, 0.7);
    const int n = 60;
    double deviation = 0.0;
    for (int a = 0; a <= n; ++a)
        for (int b = 0; b <= a; ++b)
            for (int c = 0; c <= b; ++c) {
                glm::dvec3 u(0.5 * a / n, 0.5 * b / n, 0.5 * c / n);
                deviation = std::max(deviation, std::abs(kernel.lattice_sum(u) - 1.0));
            }
    // The stated figure holds, and is not loose: a 61^3 sampling finds 99% of it (a 301^3 one
    // finds 0.01881; the sum is discontinuous, so samples approach the supremum from below).
    EXPECT_LE(deviation, kDefaultKernelRipple);
    EXPECT_GE(deviation, 0.98 * kDefaultKernelRipple);

    // Its average over the unit cell is the kernel's integral, 1: Monte Carlo with a fixed seed,
    // within 5 standard errors of the mean.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const int samples = 20000;
    double sum = 0.0, sum2 = 0.0;
    for (int s = 0; s < samples; ++s) {
        double v = kernel.lattice_sum({uniform(rng), uniform(rng), uniform(rng)});
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / samples, stderr_mean = std::sqrt((sum2 / samples - mean * mean) / samples);
    EXPECT_NEAR(mean, 1.0, 5.0 * stderr_mean);
}

TEST(SplatKernel, ExactFootprintMatchesQuadrature) {
    for (const std::pair<double, double> &kernel_size : {std::pair{2.0, 0.7}, std::pair{3.0, 1.0}}) {
        // Plain variables, not a structured binding: clang 14 cannot capture those in a lambda.
        const double radius = kernel_size.first, sigma = kernel_size.second;
        SplatKernel kernel(radius, sigma);
        for (double rho : {0.0, 0.1, 0.5, 0.9, 1.3, 1.7, 1.95, 1.999, 2.0, 2.5}) {
            double a = rho < radius ? std::sqrt(radius * radius - rho * rho) : 0.0;
            // The integrand is smooth on the chord; 4000 intervals give ~1e-14.
            double q =
                rho < radius
                    ? kernel.normalisation() *
                          simpson([&](double l) { return gaussian(rho * rho + l * l, sigma); }, -a, a, 4000)
                    : 0.0;
            EXPECT_NEAR(kernel.footprint(rho), q, 1e-9) << "rho " << rho;
            EXPECT_NEAR(kernel.footprint(-rho), q, 1e-9);
            // Parts of the chord, as where the eye plane cuts the kernel.
            for (double l0 : {-a, -0.3 * a, 0.0, 0.6 * a}) {
                double part = rho < radius
                                  ? kernel.normalisation() *
                                        simpson([&](double l) { return gaussian(rho * rho + l * l, sigma); },
                                                l0, a, 4000)
                                  : 0.0;
                EXPECT_NEAR(kernel.chord_integral(rho, l0, a), part, 1e-9) << rho << " " << l0;
            }
            EXPECT_NEAR(kernel.chord_integral(rho, -10.0, 10.0), kernel.footprint(rho), 1e-15);  // clamped
        }
    }
}

// The footprint integrates to 1 over the plane (it is the kernel's integral along one axis).
// Substituting rho = R (1 - s^2) removes the square-root edge, so Simpson converges fast.
TEST(SplatKernel, FootprintIntegratesToOneOverThePlane) {
    SplatKernel kernel(2.0, 0.7);
    const double R = kernel.radius();
    double integral = simpson(
        [&](double s) {
            double rho = R * (1.0 - s * s);
            return 2.0 * std::numbers::pi * rho * kernel.footprint(rho) * 2.0 * R * s;
        },
        0.0, 1.0, 20000);
    EXPECT_NEAR(integral, 1.0, 1e-10);
}

TEST(FootprintTable, WithinItsStatedBound) {
    for (const std::pair<double, double> &kernel_size : {std::pair{2.0, 0.7}, std::pair{3.0, 1.0}}) {
        // Plain variables, not a structured binding: clang 14 cannot capture those in a lambda.
        const double radius = kernel_size.first, sigma = kernel_size.second;
        SplatKernel kernel(radius, sigma);
        for (int size : {8, 16, 64, 256, 1024, 4096}) {
            FootprintTable table(kernel, size);
            ASSERT_EQ(table.samples().size(), size_t(size));
            EXPECT_EQ(table.samples().front(), kernel.footprint(0.0));
            EXPECT_EQ(table(radius), 0.0);
            EXPECT_EQ(table(radius + 1.0), 0.0);
            double error = 0.0;
            const int probes = 400000;
            for (int p = 0; p <= probes; ++p) {
                double rho = radius * p / probes;
                error = std::max(error, std::abs(table(rho) - kernel.footprint(rho)));
            }
            // The bound holds and is tight within a factor 2 (it is the error's leading term).
            EXPECT_LE(error, table.error_bound()) << radius << " " << size;
            EXPECT_GE(error, 0.5 * table.error_bound()) << radius << " " << size;
        }
    }
    // The figure stated in the header for the defaults.
    SplatKernel kernel(2.0, 0.7);
    FootprintTable table(kernel, 256);
    EXPECT_NEAR(table.error_bound(), 3.1e-4, 0.05e-4);
    EXPECT_NEAR(table.error_bound() / kernel.footprint(0.0), 9e-4, 0.5e-4);
}

}  // namespace
}  // namespace dvr
