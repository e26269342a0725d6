#include "gl/volume_textures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <tuple>

#include "core/error.h"

namespace dvr::gl {

std::vector<Brick> plan_bricks(const Volume &volume, const View &view, int max_points) {
    glm::ivec3 count(1);
    for (int a = 0; a < 3; ++a) {
        int n = volume.dims[a];
        if (n > max_points) {
            if (max_points < 2)
                throw_input_error(
                    volume.source.empty() ? std::string("volume") : volume.source,
                    "{} grid points along axis {} exceed GL_MAX_3D_TEXTURE_SIZE = {}, too small to "
                    "split into bricks",
                    n, a, max_points);
            count[a] = (n - 1 + max_points - 2) / (max_points - 1);  // ceil((n - 1) / (max - 1))
        }
    }
    // Eye position in bricks (perspective): the brick along each axis whose extent holds it,
    // -1 or count when the eye is outside the grid on that side.
    auto brick_first = [&](int a, int b) { return std::min(b * (max_points - 1), volume.dims[a] - 1); };
    glm::ivec3 eye_brick(0);
    for (int a = 0; a < 3; ++a) {
        eye_brick[a] = -1;
        for (int b = 0; b < count[a]; ++b) {
            double lower = volume.origin[a] + double(brick_first(a, b)) * volume.spacing[a];
            if (view.eye[a] >= lower) eye_brick[a] = b;
        }
        double upper = volume.origin[a] + double(volume.dims[a] - 1) * volume.spacing[a];
        if (view.eye[a] > upper) eye_brick[a] = count[a];
    }
    std::vector<std::tuple<int, int, int, int>> order;  // key, k, j, i
    for (int k = 0; k < count.z; ++k)
        for (int j = 0; j < count.y; ++j)
            for (int i = 0; i < count.x; ++i) {
                glm::ivec3 b(i, j, k);
                int key = 0;
                for (int a = 0; a < 3; ++a) {
                    if (view.projection == Projection::perspective)
                        key += std::abs(b[a] - eye_brick[a]);
                    else if (view.direction()[a] > 0.0)
                        key += b[a];
                    else if (view.direction()[a] < 0.0)
                        key += count[a] - 1 - b[a];
                }
                order.emplace_back(key, k, j, i);
            }
    std::sort(order.begin(), order.end());
    std::vector<Brick> bricks;
    for (auto [key, k, j, i] : order) {
        Brick brick;
        brick.index = glm::ivec3(i, j, k);
        for (int a = 0; a < 3; ++a) {
            brick.first[a] = brick_first(a, brick.index[a]);
            int last =
                brick.index[a] + 1 == count[a] ? volume.dims[a] - 1 : brick_first(a, brick.index[a] + 1);
            brick.dims[a] = last - brick.first[a] + 1;
            brick.box.lower[a] = volume.origin[a] + double(brick.first[a]) * volume.spacing[a];
            brick.box.upper[a] = volume.origin[a] + double(last) * volume.spacing[a];
        }
        bricks.push_back(brick);
    }
    return bricks;
}

TextureContent texture_content(const AlgorithmSpec &algorithm) {
    if (algorithm.interpolation == Interpolation::data) return TextureContent::scalar;
    return algorithm.color_interpolation == ColorInterpolation::associated ? TextureContent::associated
                                                                           : TextureContent::separate;
}

int interpolation_mode(TextureContent content) {
    switch (content) {
        case TextureContent::scalar:
            return 0;
        case TextureContent::associated:
            return 1;
        case TextureContent::separate:
            return 2;
    }
    return 0;
}

Texture upload_brick(const Volume &volume, const Brick &brick, TextureContent content,
                     const TransferFunction &transfer_function, int unit) {
    Texture texture = make_texture();
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(GL_TEXTURE_3D, texture.get());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    if (content == TextureContent::scalar) {
        // Straight from the volume's array: the brick is a sub-box of it.
        glPixelStorei(GL_UNPACK_ROW_LENGTH, volume.dims.x);
        glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, volume.dims.y);
        glPixelStorei(GL_UNPACK_SKIP_PIXELS, brick.first.x);
        glPixelStorei(GL_UNPACK_SKIP_ROWS, brick.first.y);
        glPixelStorei(GL_UNPACK_SKIP_IMAGES, brick.first.z);
        glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, brick.dims.x, brick.dims.y, brick.dims.z, 0, GL_RED, GL_FLOAT,
                     volume.values.data());
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, 0);
        glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
        glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
        glPixelStorei(GL_UNPACK_SKIP_IMAGES, 0);
    } else {
        // Classified at the grid points in float, as the software renderers classify.
        std::vector<glm::vec4> rgba(static_cast<std::size_t>(brick.dims.x) * brick.dims.y * brick.dims.z);
        std::size_t n = 0;
        for (int k = 0; k < brick.dims.z; ++k)
            for (int j = 0; j < brick.dims.y; ++j)
                for (int i = 0; i < brick.dims.x; ++i) {
                    glm::vec4 c = transfer_function.evaluate(
                        volume.at(brick.first.x + i, brick.first.y + j, brick.first.z + k));
                    rgba[n++] =
                        content == TextureContent::associated ? glm::vec4(glm::vec3(c) * c.a, c.a) : c;
                }
        glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA32F, brick.dims.x, brick.dims.y, brick.dims.z, 0, GL_RGBA,
                     GL_FLOAT, rgba.data());
    }
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    check_gl(fmt::format("a {} x {} x {} volume texture", brick.dims.x, brick.dims.y, brick.dims.z));
    return texture;
}

TexelMapping texel_mapping(const Volume &volume, const Brick &brick) {
    glm::dvec3 dims(brick.dims);
    glm::dvec3 scale = 1.0 / (volume.spacing * dims);
    glm::dvec3 offset = (0.5 - glm::dvec3(brick.first) - volume.origin / volume.spacing) / dims;
    return TexelMapping{glm::vec3(scale), glm::vec3(offset)};
}

TransferFunctionTextures upload_transfer_function(const TransferFunction &transfer_function,
                                                  const GlLimits &limits, int scalar_unit, int value_unit) {
    const auto &points = transfer_function.points();
    int n = static_cast<int>(points.size());
    if (n > limits.max_texture_size)
        throw_input_error("transfer_function.points", "{} control points exceed GL_MAX_TEXTURE_SIZE = {}", n,
                          limits.max_texture_size);
    std::vector<float> scalars(std::max(n, 1), 0.0f);
    std::vector<glm::vec4> values(std::max(n, 1), glm::vec4(0.0f));
    for (int i = 0; i < n; ++i) {
        scalars[i] = float(points[i].scalar);
        values[i] = glm::vec4(glm::vec3(points[i].rgb), float(points[i].opacity));
    }
    TransferFunctionTextures tf{make_texture(), make_texture(), n};
    auto upload = [](const Texture &texture, int unit, GLenum internal, GLenum format, int count,
                     const void *data) {
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindTexture(GL_TEXTURE_1D, texture.get());
        glTexImage1D(GL_TEXTURE_1D, 0, internal, count, 0, format, GL_FLOAT, data);
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    };
    upload(tf.scalars, scalar_unit, GL_R32F, GL_RED, std::max(n, 1), scalars.data());
    upload(tf.values, value_unit, GL_RGBA32F, GL_RGBA, std::max(n, 1), values.data());
    check_gl("the transfer function textures");
    return tf;
}

void set_classification_uniforms(GLuint program, TextureContent content, const TexelMapping &mapping,
                                 const TransferFunction &transfer_function, int volume_unit,
                                 const TransferFunctionTextures &tf, int scalar_unit, int value_unit) {
    glUniform1i(glGetUniformLocation(program, "u_volume"), volume_unit);
    glUniform1i(glGetUniformLocation(program, "u_interpolation"), interpolation_mode(content));
    glUniform3fv(glGetUniformLocation(program, "u_texture_scale"), 1, &mapping.scale.x);
    glUniform3fv(glGetUniformLocation(program, "u_texture_offset"), 1, &mapping.offset.x);
    glUniform1f(glGetUniformLocation(program, "u_unit"), float(transfer_function.opacity_unit_length()));
    glUniform1i(glGetUniformLocation(program, "u_tf_scalars"), scalar_unit);
    glUniform1i(glGetUniformLocation(program, "u_tf_values"), value_unit);
    glUniform1i(glGetUniformLocation(program, "u_tf_count"), tf.count);
}

}  // namespace dvr::gl
