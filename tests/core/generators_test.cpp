// Generators against their closed forms: ramp and constant exactly, Marschner-Lobb at points where
// the formula reduces to a rational number, corners exactly, the molecule field from single charges.
#include "core/generators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace dvr {
namespace {

VolumeSpec generator(const std::string &name, glm::ivec3 size = glm::ivec3(0)) {
    VolumeSpec spec;
    spec.generator = name;
    spec.size = size;
    return spec;
}

TEST(Generators, Constant) {
    VolumeSpec spec = generator("constant", {2, 3, 4});
    spec.value = 0.375;
    spec.spacing = glm::dvec3(0.5, 1.0, 2.0);
    const Volume v = generate_volume(spec);
    EXPECT_EQ(v.dims, glm::ivec3(2, 3, 4));
    EXPECT_EQ(v.spacing, glm::dvec3(0.5, 1.0, 2.0));
    EXPECT_EQ(v.origin, glm::dvec3(0.0));
    EXPECT_EQ(v.source_type, "float32");
    EXPECT_EQ(v.source, "constant");
    ASSERT_EQ(v.values.size(), 24u);
    for (float x : v.values) EXPECT_EQ(x, 0.375f);
    EXPECT_EQ(v.min_value, 0.375f);
    EXPECT_EQ(v.max_value, 0.375f);
    EXPECT_EQ(generate_volume(generator("constant")).dims, glm::ivec3(16));
}

TEST(Generators, RampAlongEachAxis) {
    for (int axis = 0; axis < 3; ++axis) {
        VolumeSpec spec = generator("ramp", {5, 3, 9});
        spec.axis = axis;
        spec.value = 2.0;
        const Volume v = generate_volume(spec);
        const int n = v.dims[axis];
        for (int k = 0; k < v.dims.z; ++k)
            for (int j = 0; j < v.dims.y; ++j)
                for (int i = 0; i < v.dims.x; ++i) {
                    const int idx[3] = {i, j, k};
                    // 2 * idx / (n - 1) with n - 1 in {4, 2, 8}: dyadic rationals, exact in float.
                    EXPECT_EQ(v.at(i, j, k), 2.0f * idx[axis] / (n - 1)) << i << " " << j << " " << k;
                }
        EXPECT_EQ(v.min_value, 0.0f);
        EXPECT_EQ(v.max_value, 2.0f);
    }
    VolumeSpec bad = generator("ramp", {4, 4, 4});
    bad.axis = 3;
    EXPECT_THROW(generate_volume(bad), InputError);
}

TEST(Generators, MarschnerLobbClosedForms) {
    // At r = 0: rho_r = cos(2 pi 6) = 1, so rho = (1 - sin(pi z / 2) + 2 alpha) / (2 (1 + alpha)):
    // z = 0: 1.5 / 2.5 = 0.6; z = 1: 0.5 / 2.5 = 0.2; z = -1: 2.5 / 2.5 = 1.
    // At r = 1 (x = 1, y = 0): cos(pi / 2) = 0, rho_r = cos(0) = 1: the same values.
    // Tolerance 1e-12: a few double roundings of cos/sin.
    EXPECT_NEAR(marschner_lobb(0, 0, 0), 0.6, 1e-12);
    EXPECT_NEAR(marschner_lobb(0, 0, 1), 0.2, 1e-12);
    EXPECT_NEAR(marschner_lobb(0, 0, -1), 1.0, 1e-12);
    EXPECT_NEAR(marschner_lobb(1, 0, 0), 0.6, 1e-12);
    EXPECT_NEAR(marschner_lobb(0, -1, 1), 0.2, 1e-12);
    // r = 2/3: cos(pi / 3) = 1/2, rho_r = cos(6 pi) = 1 again. Where cos(pi r / 2) = 1/12,
    // rho_r = cos(pi) = -1, so rho(z = 0) = 1 / 2.5 = 0.4.
    const double r = 2.0 / std::numbers::pi * std::acos(1.0 / 12.0);
    EXPECT_NEAR(marschner_lobb(r, 0, 0), 0.4, 1e-12);
    EXPECT_NEAR(marschner_lobb(2.0 / 3.0, 0, 0), 0.6, 1e-12);

    const Volume v = generate_volume(generator("marschner_lobb"));
    ASSERT_EQ(v.dims, glm::ivec3(41));
    // Grid point 20 of 41 is x = 0 exactly; 40 is x = 1. Float32 storage: tolerance 1e-7 (half an ulp
    // of values near 1 is 6e-8).
    EXPECT_NEAR(v.at(20, 20, 20), 0.6, 1e-7);
    EXPECT_NEAR(v.at(20, 20, 40), 0.2, 1e-7);
    EXPECT_NEAR(v.at(20, 20, 0), 1.0, 1e-7);
    EXPECT_NEAR(v.at(40, 20, 20), 0.6, 1e-7);
    EXPECT_GE(v.min_value, 0.0f);
    EXPECT_LE(v.max_value, 1.0f);
    EXPECT_NEAR(v.max_value, 1.0, 1e-7);  // reached at (20, 20, 0)
    // The grid maps onto [-1, 1] whatever the spacing; the spacing only scales world positions.
    VolumeSpec spaced = generator("marschner_lobb", {9, 9, 5});
    spaced.spacing = glm::dvec3(0.25, 0.25, 0.5);
    spaced.alpha = 0.5;
    spaced.f_m = 3.0;
    const Volume w = generate_volume(spaced);
    EXPECT_EQ(w.spacing, spaced.spacing);
    EXPECT_NEAR(w.at(4, 4, 2), marschner_lobb(0, 0, 0, 3.0, 0.5), 1e-7);
    EXPECT_NEAR(w.at(1, 6, 3), marschner_lobb(-0.75, 0.5, 0.5, 3.0, 0.5), 1e-7);
}

TEST(Generators, CornersDefaultIsThePapersFigure3) {
    VolumeSpec spec = generator("corners");
    spec.value = 0.8;
    const Volume v = generate_volume(spec);
    ASSERT_EQ(v.dims, glm::ivec3(4));
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const bool corner = (i == 0 && j == 0 && k == 0) || (i == 3 && j == 3 && k == 0);
                EXPECT_EQ(v.at(i, j, k), corner ? 0.8f : 0.0f);
            }
    spec.size = glm::ivec3(3, 5, 2);
    spec.corners = {{2, 4, 1}};
    const Volume w = generate_volume(spec);
    EXPECT_EQ(w.at(2, 4, 1), 0.8f);
    EXPECT_EQ(w.at(0, 0, 0), 0.0f);
    EXPECT_EQ(w.max_value, 0.8f);
    spec.corners = {{3, 0, 0}};
    try {
        generate_volume(spec);
        ADD_FAILURE() << "no error for a corner outside the grid";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("(3, 0, 0)"), std::string::npos) << e.what();
    }
}

TEST(Generators, MoleculeSingleChargesAndClamp) {
    VolumeSpec spec = generator("molecule", {5, 5, 5});
    spec.charges = {{{2, 2, 2}, 1.0}};
    const Volume v = generate_volume(spec);
    // 1 / max(r, 0.5): at the charge 2, one voxel away 1, at (4,2,2) 1/2, at the corner 1/sqrt(12).
    EXPECT_EQ(v.at(2, 2, 2), 2.0f);
    EXPECT_EQ(v.at(3, 2, 2), 1.0f);
    EXPECT_EQ(v.at(4, 2, 2), 0.5f);
    EXPECT_NEAR(v.at(0, 0, 0), 1.0 / std::sqrt(12.0), 1e-7);  // float32 storage
    // Two opposite charges: zero on the bisecting plane x = 2.
    spec.charges = {{{1, 2, 2}, 3.0}, {{3, 2, 2}, -3.0}};
    spec.clamp = 4.0;
    const Volume w = generate_volume(spec);
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 5; ++j) EXPECT_NEAR(w.at(2, j, k), 0.0, 1e-7) << j << " " << k;
    // 3 / 0.5 - 3 / 2 = 4.5 at the positive charge: clamped to 4.
    EXPECT_EQ(w.at(1, 2, 2), 4.0f);
    EXPECT_EQ(w.at(3, 2, 2), -4.0f);
    EXPECT_EQ(w.max_value, 4.0f);
    EXPECT_EQ(w.min_value, -4.0f);
}

TEST(Generators, MoleculeDefault) {
    const Volume v = generate_volume(generator("molecule"));
    ASSERT_EQ(v.dims, glm::ivec3(64));
    EXPECT_EQ(default_molecule_charges(v.dims).size(), 12u);
    // A positive cluster in the lower-x half and a negative one in the upper half.
    std::size_t argmax = 0, argmin = 0;
    for (std::size_t n = 0; n < v.values.size(); ++n) {
        if (v.values[n] > v.values[argmax]) argmax = n;
        if (v.values[n] < v.values[argmin]) argmin = n;
    }
    EXPECT_LT(static_cast<int>(argmax % 64), 32);
    EXPECT_GE(static_cast<int>(argmin % 64), 32);
    EXPECT_GT(v.max_value, 1.0f);
    EXPECT_LT(v.min_value, -1.0f);
    EXPECT_LE(v.max_value, 10.0f);
    EXPECT_GE(v.min_value, -10.0f);
    // Deterministic: the same bits twice.
    EXPECT_EQ(generate_volume(generator("molecule")).values, v.values);
    // Scaled to other sizes: charges stay inside the grid.
    for (const auto &c : default_molecule_charges({17, 9, 33})) {
        EXPECT_GE(glm::min(glm::min(c.position.x, c.position.y), c.position.z), 0.0);
        EXPECT_LE(c.position.x, 16.0);
        EXPECT_LE(c.position.y, 8.0);
        EXPECT_LE(c.position.z, 32.0);
    }
}

TEST(Generators, BadInput) {
    try {
        generate_volume(generator("sphere"));
        ADD_FAILURE() << "no error for an unknown generator";
    } catch (const InputError &e) {
        const std::string m = e.what();
        for (const char *name : {"sphere", "constant", "ramp", "marschner_lobb", "corners", "molecule"})
            EXPECT_NE(m.find(name), std::string::npos) << m;
    }
    try {
        generate_volume(generator("constant", {4, 1, 4}));
        ADD_FAILURE() << "no error for a size of 1";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("4 x 1 x 4"), std::string::npos) << e.what();
    }
    VolumeSpec spec = generator("constant", {2, 2, 2});
    spec.spacing = glm::dvec3(1.0, 0.0, 1.0);
    EXPECT_THROW(generate_volume(spec), InputError);
}

}  // namespace
}  // namespace dvr
