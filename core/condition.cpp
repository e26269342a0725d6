#include "core/condition.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "core/error.h"

namespace dvr {

// Recursive-descent parser into a small tree, then code generation into Condition's flat program.
class ConditionCompiler {
  public:
    ConditionCompiler(const std::string &text, const std::string &where) : text_(text), where_(where) {}

    Condition compile() {
        skip_space();
        if (pos_ == text_.size()) fail(pos_, "empty condition; expected e.g. a >= 0.5");
        int root = parse_disjunction(0);
        skip_space();
        if (pos_ < text_.size()) {
            if (text_[pos_] == ')') fail(pos_, "')' without a matching '('");
            fail(pos_, "expected && or || or the end");
        }
        Condition condition;
        condition.program_.resize(leaf_count_);
        generate(root, Condition::kTrue, Condition::kFalse, condition.program_);
        condition.text_ = print(root, false);
        return condition;
    }

  private:
    enum class Kind { comparison, conjunction, disjunction };
    struct Node {
        Kind kind = Kind::comparison;
        std::vector<int> children;  // conjunction, disjunction
        int leaf = 0;               // comparison: its index in the program (left to right)
        std::uint8_t channel = 0;
        Condition::Op op = Condition::Op::ge;
        double value = 0.0;
    };
    // Deeper nesting than this is certainly a mistake, and it bounds the recursion.
    static constexpr int kMaxDepth = 64;

    [[noreturn]] void fail(std::size_t position, const std::string &problem) const {
        throw_input_error(where_, "\"{}\": {} at character {}", text_, problem, position + 1);
    }

    void skip_space() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    bool accept(std::string_view token) {
        skip_space();
        if (text_.compare(pos_, token.size(), token) != 0) return false;
        pos_ += token.size();
        return true;
    }

    int add(Node node) {
        nodes_.push_back(std::move(node));
        return static_cast<int>(nodes_.size()) - 1;
    }
    // Appends `child` to a node of `kind`, splicing in a child of the same kind (from parentheses).
    void append(Node &parent, int child) {
        if (nodes_[child].kind == parent.kind)
            parent.children.insert(parent.children.end(), nodes_[child].children.begin(),
                                   nodes_[child].children.end());
        else
            parent.children.push_back(child);
    }

    int parse_disjunction(int depth) {
        int first = parse_conjunction(depth);
        if (!peek_operator("||")) return first;
        Node node;
        node.kind = Kind::disjunction;
        append(node, first);
        while (peek_operator("||")) {
            pos_ += 2;
            append(node, parse_conjunction(depth));
        }
        return add(std::move(node));
    }

    int parse_conjunction(int depth) {
        int first = parse_primary(depth);
        if (!peek_operator("&&")) return first;
        Node node;
        node.kind = Kind::conjunction;
        append(node, first);
        while (peek_operator("&&")) {
            pos_ += 2;
            append(node, parse_primary(depth));
        }
        return add(std::move(node));
    }

    // True when the next token is `op`; a lone '&' or '|' is an error here.
    bool peek_operator(std::string_view op) {
        skip_space();
        if (pos_ >= text_.size()) return false;
        if (text_.compare(pos_, 2, op) == 0) return true;
        char c = text_[pos_];
        if ((c == '&' || c == '|') && text_.compare(pos_, 2, "&&") != 0 && text_.compare(pos_, 2, "||") != 0)
            fail(pos_, fmt::format("'{}' is not an operator; expected && or ||", c));
        return false;
    }

    int parse_primary(int depth) {
        skip_space();
        if (pos_ >= text_.size()) fail(pos_, "unexpected end; expected a comparison such as a >= 0.5 or '('");
        if (text_[pos_] == '(') {
            std::size_t open = pos_;
            if (depth + 1 > kMaxDepth) fail(pos_, fmt::format("more than {} nested parentheses", kMaxDepth));
            ++pos_;
            int inner = parse_disjunction(depth + 1);
            if (!accept(")")) {
                skip_space();
                if (pos_ >= text_.size()) fail(open, "'(' is never closed");
                fail(pos_, "expected && or || or ')'");
            }
            return inner;
        }
        return parse_comparison();
    }

    int parse_comparison() {
        Node node;
        node.kind = Kind::comparison;
        node.channel = parse_channel();
        node.op = parse_op();
        node.value = parse_number();
        node.leaf = leaf_count_++;
        return add(std::move(node));
    }

    std::uint8_t parse_channel() {
        skip_space();
        std::size_t start = pos_;
        while (pos_ < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
            ++pos_;
        std::string name = text_.substr(start, pos_ - start);
        static const char *const channels[] = {"r", "g", "b", "a"};
        for (std::uint8_t c = 0; c < 4; ++c)
            if (name == channels[c]) return c;
        if (name.empty()) {
            if (start < text_.size() && text_[start] == ')')
                fail(start, "')' where a comparison was expected");
            fail(start, "expected a channel r, g, b or a");
        }
        fail(start, fmt::format("\"{}\" is not a channel; expected r, g, b or a", name));
    }

    Condition::Op parse_op() {
        skip_space();
        std::size_t start = pos_;
        // Two-character operators first, so that ">=" is not read as ">".
        static const struct {
            const char *text;
            Condition::Op op;
        } ops[] = {{">=", Condition::Op::ge}, {"<=", Condition::Op::le}, {"==", Condition::Op::eq},
                   {"!=", Condition::Op::ne}, {">", Condition::Op::gt},  {"<", Condition::Op::lt}};
        for (const auto &o : ops)
            if (accept(o.text)) {
                // ">>", "<<", "===", "=>" and the like.
                if (pos_ < text_.size() &&
                    std::string_view("<>=!").find(text_[pos_]) != std::string_view::npos)
                    fail(start, "malformed comparison operator; expected >=, >, <=, <, == or !=");
                return o.op;
            }
        if (pos_ < text_.size() && text_[pos_] == '=')
            fail(start, "'=' is not an operator; expected >=, >, <=, <, == or !=");
        fail(start, "expected a comparison operator >=, >, <=, <, == or !=");
    }

    double parse_number() {
        skip_space();
        std::size_t start = pos_, p = pos_;
        auto digit = [&](std::size_t i) {
            return i < text_.size() && std::isdigit(static_cast<unsigned char>(text_[i]));
        };
        if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
        std::size_t mantissa = p;
        while (digit(p)) ++p;
        bool integer_digits = p > mantissa;
        bool fraction_digits = false;
        if (p < text_.size() && text_[p] == '.') {
            ++p;
            while (digit(p)) {
                ++p;
                fraction_digits = true;
            }
        }
        if (!integer_digits && !fraction_digits) fail(start, "expected a number");
        if (p < text_.size() && (text_[p] == 'e' || text_[p] == 'E')) {
            std::size_t e = p + 1;
            if (e < text_.size() && (text_[e] == '+' || text_[e] == '-')) ++e;
            if (!digit(e)) fail(p, "malformed exponent");
            p = e;
            while (digit(p)) ++p;
        }
        std::string token = text_.substr(start, p - start);
        double value = std::strtod(token.c_str(), nullptr);
        if (!std::isfinite(value)) fail(start, fmt::format("{} is not a finite number", token));
        if (p < text_.size() && (std::isalpha(static_cast<unsigned char>(text_[p])) || text_[p] == '.'))
            fail(p, "malformed number");
        pos_ = p;
        return value;
    }

    int first_leaf(int node) const {
        while (nodes_[node].kind != Kind::comparison) node = nodes_[node].children.front();
        return nodes_[node].leaf;
    }

    // Short-circuit code generation: a node jumps to on_true when it holds, on_false otherwise.
    void generate(int index, std::int32_t on_true, std::int32_t on_false,
                  std::vector<Condition::Comparison> &program) const {
        const Node &node = nodes_[index];
        if (node.kind == Kind::comparison) {
            Condition::Comparison &c = program[node.leaf];
            c.channel = node.channel;
            c.op = node.op;
            c.value_double = node.value;
            c.value = static_cast<float>(node.value);
            c.on_true = on_true;
            c.on_false = on_false;
            return;
        }
        std::size_t n = node.children.size();
        for (std::size_t i = 0; i < n; ++i) {
            if (i + 1 == n) {
                generate(node.children[i], on_true, on_false, program);
                break;
            }
            std::int32_t next = first_leaf(node.children[i + 1]);
            if (node.kind == Kind::conjunction)
                generate(node.children[i], next, on_false, program);
            else
                generate(node.children[i], on_true, next, program);
        }
    }

    std::string print(int index, bool inside_conjunction) const {
        const Node &node = nodes_[index];
        if (node.kind == Kind::comparison) {
            static const char *const channels[] = {"r", "g", "b", "a"};
            static const char *const ops[] = {">=", ">", "<=", "<", "==", "!="};
            return fmt::format("{} {} {}", channels[node.channel], ops[static_cast<int>(node.op)],
                               node.value);
        }
        bool conjunction = node.kind == Kind::conjunction;
        std::string out;
        for (std::size_t i = 0; i < node.children.size(); ++i) {
            if (i) out += conjunction ? " && " : " || ";
            out += print(node.children[i], conjunction);
        }
        return inside_conjunction && !conjunction ? "(" + out + ")" : out;
    }

    const std::string &text_;
    const std::string &where_;
    std::size_t pos_ = 0;
    std::vector<Node> nodes_;
    std::int32_t leaf_count_ = 0;
};

Condition Condition::parse(const std::string &text, const std::string &where) {
    return ConditionCompiler(text, where).compile();
}

}  // namespace dvr
