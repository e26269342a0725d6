// Condition: a threshold condition on an RGBA value, e.g. "r >= 0.2 && a >= 0.1" (docs/rendering-model.md, threshold
// metrics). Parsed once and compiled to a flat list of comparisons with short-circuit jumps, so that
// evaluating it (once per composite step per pixel) is a short loop with no call per node.
//
// Grammar:  condition  := conjunction ("||" conjunction)*
//           conjunction := primary ("&&" primary)*          (&& binds tighter than ||)
//           primary     := "(" condition ")" | channel operator number
//           channel     := r | g | b | a                    operator := >= | > | <= | < | == | !=
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace dvr {

class Condition {
  public:
    // The empty condition, which holds for no RGBA.
    Condition() = default;

    // Parses `text`; an error names `where` (e.g. "spec.json: metrics.threshold[0].condition"), the
    // text and the 1-based character position of the problem.
    static Condition parse(const std::string &text, const std::string &where);

    // Evaluates on float RGBA: each number is rounded to the nearest float once, at parse time, and
    // compared in float (the precision of the compositor's accumulator).
    bool operator()(const glm::vec4 &rgba) const {
        if (program_.empty()) return false;
        std::int32_t pc = 0;
        for (;;) {
            const Comparison &c = program_[pc];
            pc = holds(rgba[c.channel], c.op, c.value) ? c.on_true : c.on_false;
            if (pc < 0) return pc == kTrue;
        }
    }
    // The same in double against the number as written (for float64 accumulators).
    bool operator()(const glm::dvec4 &rgba) const {
        if (program_.empty()) return false;
        std::int32_t pc = 0;
        for (;;) {
            const Comparison &c = program_[pc];
            pc = holds(rgba[c.channel], c.op, c.value_double) ? c.on_true : c.on_false;
            if (pc < 0) return pc == kTrue;
        }
    }

    // Canonical text: single spaces, shortest numbers, only the parentheses precedence needs.
    // parse(to_string()) gives the same condition.
    const std::string &to_string() const { return text_; }
    bool empty() const { return program_.empty(); }
    // Number of comparisons in the program.
    std::size_t size() const { return program_.size(); }

  private:
    enum class Op : std::uint8_t { ge, gt, le, lt, eq, ne };
    // One comparison `rgba[channel] op value`; then jump to on_true or on_false: the index of the
    // next comparison, or kTrue / kFalse to stop. Jumps only go forward, so evaluation ends.
    struct Comparison {
        float value = 0.0f;
        double value_double = 0.0;
        std::uint8_t channel = 0;
        Op op = Op::ge;
        std::int32_t on_true = 0;
        std::int32_t on_false = 0;
    };
    static constexpr std::int32_t kFalse = -1;
    static constexpr std::int32_t kTrue = -2;

    template <typename Real>
    static bool holds(Real x, Op op, Real value) {
        switch (op) {
            case Op::ge:
                return x >= value;
            case Op::gt:
                return x > value;
            case Op::le:
                return x <= value;
            case Op::lt:
                return x < value;
            case Op::eq:
                return x == value;
            case Op::ne:
                return x != value;
        }
        return false;
    }

    friend class ConditionCompiler;
    std::vector<Comparison> program_;
    std::string text_;
};

}  // namespace dvr
