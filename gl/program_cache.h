// ProgramCache: the GL programs a context has built, kept for the renderings that follow in the
// same context, keyed by their sources (defines, compiled transfer function and all), so a frame
// rendered again compiles and links nothing and llvmpipe's compiled shader variants stay warm.
// Each GlContext owns one; its programs go with the context.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gl/objects.h"

namespace dvr::gl {

class ProgramCache {
  public:
    // Programs kept at most; the least recently used goes first. Renderings with many transfer
    // functions (each compiled into its own ray-cast program) keep only the latest.
    static constexpr std::size_t kCapacity = 16;

    // The program of these sources (build_program's arguments), built on first use. The name
    // remains valid until kCapacity other programs have been asked for since its last use, or the
    // context goes. Build errors throw as build_program's.
    GLuint get(const std::string &name, const std::vector<const char *> &vertex_sources,
               const std::vector<const char *> &fragment_sources,
               const std::vector<const char *> &feedback_varyings = {});

    std::size_t size() const { return entries_.size(); }
    std::uint64_t builds() const { return builds_; }  // programs built so far (misses)

    // Deletes every program (the context must be current): the next renderings build theirs
    // again, as every rendering did before the cache (gl_bench measures both).
    void clear() { entries_.clear(); }

    ProgramCache() = default;
    ProgramCache(const ProgramCache &) = delete;
    ProgramCache &operator=(const ProgramCache &) = delete;
    // Deletes nothing: the cache goes with its context, which frees its programs (another context
    // may be current by then, and its names are not these).
    ~ProgramCache();

  private:
    struct Entry {
        std::string key;
        Program program;
        std::uint64_t last_use = 0;
    };
    std::vector<Entry> entries_;
    std::uint64_t clock_ = 0, builds_ = 0;
};

// The program cache of the current GlContext (throws std::logic_error when none is current).
ProgramCache &current_program_cache();

}  // namespace dvr::gl
