#include "gl/objects.h"

#include <fmt/format.h>

#include <stdexcept>

namespace dvr::gl {

void delete_texture(GLuint name) { glDeleteTextures(1, &name); }
void delete_framebuffer(GLuint name) { glDeleteFramebuffers(1, &name); }
void delete_buffer(GLuint name) { glDeleteBuffers(1, &name); }
void delete_vertex_array(GLuint name) { glDeleteVertexArrays(1, &name); }
void delete_program(GLuint name) { glDeleteProgram(name); }

Texture make_texture() {
    GLuint name = 0;
    glGenTextures(1, &name);
    return Texture(name);
}
FramebufferObject make_framebuffer() {
    GLuint name = 0;
    glGenFramebuffers(1, &name);
    return FramebufferObject(name);
}
Buffer make_buffer() {
    GLuint name = 0;
    glGenBuffers(1, &name);
    return Buffer(name);
}
VertexArray make_vertex_array() {
    GLuint name = 0;
    glGenVertexArrays(1, &name);
    return VertexArray(name);
}

namespace {

GLuint compile(const std::string &name, GLenum stage, const std::vector<const char *> &sources) {
    std::vector<const char *> all{"#version 330 core\n"};
    all.insert(all.end(), sources.begin(), sources.end());
    GLuint shader = glCreateShader(stage);
    glShaderSource(shader, static_cast<GLsizei>(all.size()), all.data(), nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096] = {0};
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        glDeleteShader(shader);
        throw std::runtime_error(fmt::format("GL program {}: {} shader does not compile: {}", name,
                                             stage == GL_VERTEX_SHADER ? "vertex" : "fragment", log));
    }
    return shader;
}

}  // namespace

Program build_program(const std::string &name, const std::vector<const char *> &vertex_sources,
                      const std::vector<const char *> &fragment_sources,
                      const std::vector<const char *> &feedback_varyings) {
    GLuint vertex = compile(name, GL_VERTEX_SHADER, vertex_sources);
    GLuint fragment = 0;
    try {
        fragment = compile(name, GL_FRAGMENT_SHADER, fragment_sources);
    } catch (...) {
        glDeleteShader(vertex);
        throw;
    }
    Program program(glCreateProgram());
    glAttachShader(program.get(), vertex);
    glAttachShader(program.get(), fragment);
    if (!feedback_varyings.empty())
        glTransformFeedbackVaryings(program.get(), static_cast<GLsizei>(feedback_varyings.size()),
                                    feedback_varyings.data(), GL_INTERLEAVED_ATTRIBS);
    glLinkProgram(program.get());
    glDeleteShader(vertex);
    glDeleteShader(fragment);
    GLint ok = 0;
    glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096] = {0};
        glGetProgramInfoLog(program.get(), sizeof log, nullptr, log);
        throw std::runtime_error(fmt::format("GL program {} does not link: {}", name, log));
    }
    return program;
}

void check_gl(const std::string &what) {
    GLenum error = glGetError();
    if (error == GL_NO_ERROR) return;
    while (glGetError() != GL_NO_ERROR) {
    }
    if (error == GL_OUT_OF_MEMORY) throw std::runtime_error(fmt::format("GL: out of memory for {}", what));
    throw std::runtime_error(fmt::format("GL error 0x{:04X} in {}", error, what));
}

}  // namespace dvr::gl
