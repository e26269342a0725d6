#include "gl/expected_differences.h"

#include <fmt/format.h>
#include <gl/expected_differences_text.h>

#include <cstdlib>
#include <sstream>

#include "core/error.h"

namespace dvr::gl {

namespace {

std::string trim(const std::string &s) {
    std::size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string &s, char separator) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(s);
    while (std::getline(in, part, separator)) parts.push_back(trim(part));
    return parts;
}

DifferenceBound parse_bound(const std::string &text, const std::string &where) {
    for (const char *op : {"<=", ">="}) {
        std::size_t at = text.find(op);
        if (at == std::string::npos) continue;
        DifferenceBound bound;
        bound.quantity = trim(text.substr(0, at));
        bound.at_most = op[0] == '<';
        std::string number = trim(text.substr(at + 2));
        char *end = nullptr;
        bound.value = std::strtod(number.c_str(), &end);
        if (bound.quantity.empty() || number.empty() || *end != '\0')
            throw_input_error(where, "bound \"{}\" is not QUANTITY <= NUMBER or QUANTITY >= NUMBER", text);
        return bound;
    }
    throw_input_error(where, "bound \"{}\" has no <= or >=", text);
}

}  // namespace

std::vector<ExpectedDifference> parse_expected_differences(const std::string &text,
                                                           const std::string &where) {
    std::vector<ExpectedDifference> out;
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        const std::string here = fmt::format("{}:{}", where, number);
        std::vector<std::string> fields = split(t, '|');
        if (fields.size() < 3 || fields.size() > 4)
            throw_input_error(
                here, "expected `comparison | where and how much | cause [| bound: ...]`, got {} fields",
                fields.size());
        ExpectedDifference e;
        e.line = number;
        e.comparison = fields[0];
        e.where = fields[1];
        e.cause = fields[2];
        if (fields.size() == 4) {
            const std::string prefix = "bound:";
            if (fields[3].rfind(prefix, 0) != 0)
                throw_input_error(here, "the fourth field must start with \"bound:\"");
            for (const std::string &b : split(fields[3].substr(prefix.size()), ','))
                if (!b.empty()) e.bounds.push_back(parse_bound(b, here));
        }
        out.push_back(std::move(e));
    }
    return out;
}

const char *expected_differences_text() { return embedded::expected_differences; }

const std::vector<ExpectedDifference> &expected_differences() {
    static const std::vector<ExpectedDifference> parsed =
        parse_expected_differences(embedded::expected_differences, "gl/expected_differences.txt");
    return parsed;
}

nlohmann::json DifferenceVerdict::to_json() const {
    return {{"comparison", comparison},
            {"expected", expected},
            {"lines", lines},
            {"causes", causes},
            {"reasons", reasons}};
}

std::vector<DifferenceVerdict> check_expected(const std::vector<MeasuredDifference> &measured,
                                              const std::vector<ExpectedDifference> &expected) {
    std::vector<DifferenceVerdict> verdicts;
    for (const MeasuredDifference &m : measured) {
        DifferenceVerdict v;
        v.comparison = m.comparison;
        for (const ExpectedDifference &e : expected) {
            if (e.comparison != m.comparison) continue;
            v.lines.push_back(e.line);
            v.causes.push_back(e.cause);
            for (const DifferenceBound &b : e.bounds) {
                auto q = m.quantities.find(b.quantity);
                if (q == m.quantities.end()) continue;
                bool holds = b.at_most ? q->second <= b.value : q->second >= b.value;
                if (!holds)
                    v.reasons.push_back(fmt::format("{} = {:.6g}, expected {} {:.6g} (line {})", b.quantity,
                                                    q->second, b.at_most ? "<=" : ">=", b.value, e.line));
            }
        }
        if (m.differs && v.lines.empty())
            v.reasons.push_back("differs, and no line of gl/expected_differences.txt names this comparison");
        v.expected = v.reasons.empty();
        verdicts.push_back(std::move(v));
    }
    return verdicts;
}

}  // namespace dvr::gl
