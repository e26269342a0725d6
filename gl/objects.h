// Owning handles for GL objects (textures, framebuffers, buffers, vertex arrays, programs): each
// deletes its name when it goes; the context that made it must be current then.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gl/gl_api.h"

namespace dvr::gl {

template <void (*Delete)(GLuint)>
class Handle {
  public:
    Handle() = default;
    explicit Handle(GLuint name) : name_(name) {}
    Handle(Handle &&other) noexcept : name_(std::exchange(other.name_, 0)) {}
    Handle &operator=(Handle &&other) noexcept {
        if (this != &other) {
            reset();
            name_ = std::exchange(other.name_, 0);
        }
        return *this;
    }
    ~Handle() { reset(); }
    GLuint get() const { return name_; }
    // Gives the name up without deleting it (for an object that goes with its context).
    GLuint release() { return std::exchange(name_, 0); }
    void reset() {
        if (name_) Delete(name_);
        name_ = 0;
    }

  private:
    GLuint name_ = 0;
};

void delete_texture(GLuint name);
void delete_framebuffer(GLuint name);
void delete_buffer(GLuint name);
void delete_vertex_array(GLuint name);
void delete_program(GLuint name);

using Texture = Handle<delete_texture>;
using FramebufferObject = Handle<delete_framebuffer>;
using Buffer = Handle<delete_buffer>;
using VertexArray = Handle<delete_vertex_array>;
using Program = Handle<delete_program>;

Texture make_texture();
FramebufferObject make_framebuffer();
Buffer make_buffer();
VertexArray make_vertex_array();

// Compiles and links a program from "#version 330 core" followed by the concatenated sources of
// each stage. `feedback_varyings` (vertex shader outputs) are captured interleaved by transform
// feedback when it is active. Throws std::runtime_error with the info log and `name` on failure.
Program build_program(const std::string &name, const std::vector<const char *> &vertex_sources,
                      const std::vector<const char *> &fragment_sources,
                      const std::vector<const char *> &feedback_varyings = {});

// Throws std::runtime_error naming `what` if glGetError reports an error (GL_OUT_OF_MEMORY is
// reported as an allocation failure of `what`).
void check_gl(const std::string &what);

}  // namespace dvr::gl
