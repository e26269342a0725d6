#include "gl/program_cache.h"

#include <algorithm>
#include <stdexcept>

#include "gl/context.h"

namespace dvr::gl {

namespace {

// Every source in order, each ended by a NUL (no source holds one), and the stage boundaries.
std::string cache_key(const std::string &name, const std::vector<const char *> &vertex_sources,
                      const std::vector<const char *> &fragment_sources,
                      const std::vector<const char *> &feedback_varyings) {
    std::string key = name;
    key.push_back('\0');
    for (const auto *list : {&vertex_sources, &fragment_sources, &feedback_varyings}) {
        key.push_back('\1');
        for (const char *source : *list) {
            key += source;
            key.push_back('\0');
        }
    }
    return key;
}

}  // namespace

GLuint ProgramCache::get(const std::string &name, const std::vector<const char *> &vertex_sources,
                         const std::vector<const char *> &fragment_sources,
                         const std::vector<const char *> &feedback_varyings) {
    std::string key = cache_key(name, vertex_sources, fragment_sources, feedback_varyings);
    ++clock_;
    for (Entry &e : entries_)
        if (e.key == key) {
            e.last_use = clock_;
            return e.program.get();
        }
    Program program = build_program(name, vertex_sources, fragment_sources, feedback_varyings);
    ++builds_;
    if (entries_.size() >= kCapacity) {
        auto oldest = std::min_element(entries_.begin(), entries_.end(),
                                       [](const Entry &a, const Entry &b) { return a.last_use < b.last_use; });
        entries_.erase(oldest);  // deletes its program (the context is current: a rendering asks)
    }
    entries_.push_back(Entry{std::move(key), std::move(program), clock_});
    return entries_.back().program.get();
}

ProgramCache::~ProgramCache() {
    for (Entry &e : entries_) (void)e.program.release();
}

ProgramCache &current_program_cache() {
    GlContext *context = GlContext::current();
    if (!context) throw std::logic_error("a GL program was asked for with no GlContext current");
    return context->programs();
}

}  // namespace dvr::gl
