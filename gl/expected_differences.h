// The known differences of the GL hardware path (gl/expected_differences.txt, compiled in), one
// per line: `comparison | where and how much | cause`, optionally `| bound: Q <= V, Q >= V`
// naming measured quantities, so `dvrcompare verify` can tell an expected difference from an
// unexpected one.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dvr::gl {

struct DifferenceBound {
    std::string quantity;  // e.g. "max_abs_beyond_1px"
    bool at_most = true;   // true: quantity <= value; false: quantity >= value
    double value = 0.0;
};

struct ExpectedDifference {
    int line = 0;
    std::string comparison;  // e.g. "coherent_projection gl vs software"
    std::string where;
    std::string cause;
    std::vector<DifferenceBound> bounds;
};

// Parses the file's text (`where` names it in errors: InputError "<where>:<line>: ...").
// Lines starting with '#' and blank lines are skipped.
std::vector<ExpectedDifference> parse_expected_differences(const std::string &text, const std::string &where);

// gl/expected_differences.txt as compiled into the binary, parsed.
const std::vector<ExpectedDifference> &expected_differences();
const char *expected_differences_text();

// One comparison that was measured: its name (matched against ExpectedDifference::comparison)
// and its quantities. `differs` says whether anything differed at all (an identical result needs
// no line).
struct MeasuredDifference {
    std::string comparison;
    bool differs = false;
    std::map<std::string, double> quantities;
};

// Expected: some line names the comparison and every bound of every such line holds (a bound on
// a quantity that was not measured is skipped), or nothing differed. Otherwise unexpected, with
// the reasons (no line; which bound failed, with both numbers).
struct DifferenceVerdict {
    std::string comparison;
    bool expected = true;
    std::vector<int> lines;  // the matching lines of the file
    std::vector<std::string> causes;
    std::vector<std::string> reasons;
    nlohmann::json to_json() const;
};
std::vector<DifferenceVerdict> check_expected(const std::vector<MeasuredDifference> &measured,
                                              const std::vector<ExpectedDifference> &expected);

}  // namespace dvr::gl
