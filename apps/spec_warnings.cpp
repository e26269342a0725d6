// The spec reader's warnings on stderr, shared by every command that reads specs.
#include <cstdio>
#include <set>

#include "apps/commands.h"

namespace dvr::cli {

void print_spec_warnings(const std::vector<std::string> &warnings) {
    // Two specs of one command (compare A B, a study's variants) often share a base: one line each.
    static std::set<std::string> printed;
    for (const std::string &w : warnings)
        if (printed.insert(w).second) std::fprintf(stderr, "dvrcompare: warning: %s\n", w.c_str());
}

}  // namespace dvr::cli
