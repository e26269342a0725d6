// Threshold conditions: each operator's truth table, && over ||, parentheses, canonical text, random
// expressions against an independent tree evaluator, and an error with a position for every malformed form.
#include "core/condition.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>

#include "core/error.h"

namespace dvr {
namespace {

const std::string kWhere = "spec.json: metrics.threshold[0].condition";

bool eval(const std::string &text, glm::vec4 rgba) { return Condition::parse(text, kWhere)(rgba); }

TEST(Condition, EachOperatorOnBothSidesOfItsNumber) {
    struct Case {
        const char *op;
        bool below, equal, above;
    };
    const Case cases[] = {{">=", false, true, true}, {">", false, false, true},  {"<=", true, true, false},
                          {"<", true, false, false}, {"==", false, true, false}, {"!=", true, false, true}};
    for (const Case &c : cases) {
        Condition cond = Condition::parse(std::string("a ") + c.op + " 0.5", kWhere);
        EXPECT_EQ(cond(glm::vec4(0, 0, 0, 0.25f)), c.below) << c.op;
        EXPECT_EQ(cond(glm::vec4(0, 0, 0, 0.5f)), c.equal) << c.op;
        EXPECT_EQ(cond(glm::vec4(0, 0, 0, 0.75f)), c.above) << c.op;
    }
}

TEST(Condition, EachChannelReadsItsOwnComponent) {
    const char *channels[] = {"r", "g", "b", "a"};
    for (int c = 0; c < 4; ++c) {
        glm::vec4 rgba(0.0f);
        rgba[c] = 1.0f;
        for (int d = 0; d < 4; ++d)
            EXPECT_EQ(eval(std::string(channels[d]) + " > 0.5", rgba), c == d) << channels[d] << " on " << c;
    }
}

// Truth table over the 8 combinations of three comparisons, each true when its channel is 1.
void expect_truth_table(const std::string &text, const std::function<bool(bool, bool, bool)> &oracle) {
    for (int bits = 0; bits < 8; ++bits) {
        bool x = bits & 1, y = bits & 2, z = bits & 4;
        glm::vec4 rgba(x ? 1.0f : 0.0f, y ? 1.0f : 0.0f, z ? 1.0f : 0.0f, 0.0f);
        EXPECT_EQ(eval(text, rgba), oracle(x, y, z)) << text << " at r=" << x << " g=" << y << " b=" << z;
    }
}

TEST(Condition, AndBindsTighterThanOr) {
    expect_truth_table("r > 0.5 || g > 0.5 && b > 0.5", [](bool r, bool g, bool b) { return r || (g && b); });
    expect_truth_table("r > 0.5 && g > 0.5 || b > 0.5", [](bool r, bool g, bool b) { return (r && g) || b; });
    expect_truth_table("r > 0.5 && g > 0.5 && b > 0.5", [](bool r, bool g, bool b) { return r && g && b; });
    expect_truth_table("r > 0.5 || g > 0.5 || b > 0.5", [](bool r, bool g, bool b) { return r || g || b; });
}

TEST(Condition, ParenthesesOverridePrecedence) {
    expect_truth_table("(r > 0.5 || g > 0.5) && b > 0.5",
                       [](bool r, bool g, bool b) { return (r || g) && b; });
    expect_truth_table("r > 0.5 && (g > 0.5 || b > 0.5)",
                       [](bool r, bool g, bool b) { return r && (g || b); });
    expect_truth_table("((r > 0.5))", [](bool r, bool, bool) { return r; });
    expect_truth_table("(r>0.5||(g>0.5&&(b>0.5)))", [](bool r, bool g, bool b) { return r || (g && b); });
}

TEST(Condition, CanonicalTextKeepsOnlyNeededParentheses) {
    EXPECT_EQ(Condition::parse("a>=0.11", kWhere).to_string(), "a >= 0.11");
    EXPECT_EQ(Condition::parse("  r >= 0.2&&a>=.1 ", kWhere).to_string(), "r >= 0.2 && a >= 0.1");
    EXPECT_EQ(Condition::parse("(r > 1e-3 || g < 2) && (b == +0.5)", kWhere).to_string(),
              "(r > 0.001 || g < 2) && b == 0.5");
    EXPECT_EQ(Condition::parse("r > 0 || (g > 0 || b > 0)", kWhere).to_string(), "r > 0 || g > 0 || b > 0");
    EXPECT_EQ(Condition::parse("(r > 0 && g > 0) || b > 0", kWhere).to_string(), "r > 0 && g > 0 || b > 0");
    EXPECT_EQ(Condition::parse("a != -2.5", kWhere).to_string(), "a != -2.5");
    EXPECT_EQ(Condition::parse("a >= 0.11", kWhere).size(), 1u);
    EXPECT_EQ(Condition::parse("a >= 0.1 && (r < 1 || g < 1)", kWhere).size(), 3u);
}

TEST(Condition, NumbersCompareInFloatForFloatRgbaAndInDoubleForDouble) {
    Condition c = Condition::parse("a >= 0.11", kWhere);
    // 0.11f is below the double 0.11; the float comparison uses the number rounded to float.
    EXPECT_TRUE(c(glm::vec4(0, 0, 0, 0.11f)));
    EXPECT_FALSE(c(glm::dvec4(0, 0, 0, double(0.11f))));
    EXPECT_TRUE(c(glm::dvec4(0, 0, 0, 0.11)));
    EXPECT_FALSE(c(glm::vec4(0, 0, 0, 0.1099f)));
}

TEST(Condition, EmptyConditionNeverHolds) {
    Condition c;
    EXPECT_TRUE(c.empty());
    EXPECT_FALSE(c(glm::vec4(1.0f)));
}

// Random expressions with a fixed seed: the compiled program against direct evaluation of the tree.
struct RandomExpression {
    std::string text;
    std::function<bool(const glm::vec4 &)> evaluate;
};

RandomExpression random_expression(std::mt19937 &rng, int depth) {
    std::uniform_int_distribution<int> pick(0, 5);
    int kind = depth <= 0 ? 0 : pick(rng) % 3;
    if (kind == 0) {
        const char *channels[] = {"r", "g", "b", "a"};
        const char *ops[] = {">=", ">", "<=", "<", "==", "!="};
        int c = pick(rng) % 4, o = pick(rng);
        float value = float(pick(rng) % 5) * 0.25f;  // 0, 0.25 ... 1: exact in float, hits equality
        std::string text = fmt::format("{} {} {}", channels[c], ops[o], value);
        return {text, [c, o, value](const glm::vec4 &v) {
                    float x = v[c];
                    switch (o) {
                        case 0:
                            return x >= value;
                        case 1:
                            return x > value;
                        case 2:
                            return x <= value;
                        case 3:
                            return x < value;
                        case 4:
                            return x == value;
                        default:
                            return x != value;
                    }
                }};
    }
    RandomExpression a = random_expression(rng, depth - 1), b = random_expression(rng, depth - 1);
    std::string op = kind == 1 ? " && " : " || ";
    auto ea = a.evaluate, eb = b.evaluate;
    std::function<bool(const glm::vec4 &)> f;
    if (kind == 1)
        f = [ea, eb](const glm::vec4 &v) { return ea(v) && eb(v); };
    else
        f = [ea, eb](const glm::vec4 &v) { return ea(v) || eb(v); };
    return {"(" + a.text + op + b.text + ")", f};
}

TEST(Condition, RandomExpressionsMatchTreeEvaluation) {
    std::mt19937 rng(20240611);
    std::uniform_int_distribution<int> quarter(0, 4);
    for (int n = 0; n < 300; ++n) {
        RandomExpression e = random_expression(rng, 4);
        Condition c = Condition::parse(e.text, kWhere);
        Condition canonical = Condition::parse(c.to_string(), kWhere);
        EXPECT_EQ(canonical.to_string(), c.to_string());
        for (int s = 0; s < 40; ++s) {
            glm::vec4 v(quarter(rng) * 0.25f, quarter(rng) * 0.25f, quarter(rng) * 0.25f,
                        quarter(rng) * 0.25f);
            ASSERT_EQ(c(v), e.evaluate(v)) << e.text;
            ASSERT_EQ(canonical(v), e.evaluate(v)) << c.to_string();
        }
    }
}

TEST(Condition, MalformedFormsNameWhereTextAndPosition) {
    struct Case {
        std::string text;
        int position;       // 1-based character of the problem
        const char *words;  // part of the explanation
    };
    const Case cases[] = {
        {"", 1, "empty"},
        {"   ", 4, "empty"},
        {"a", 2, "operator"},
        {"a >=", 5, "number"},
        {"a >= x", 6, "number"},
        {"x >= 1", 1, "not a channel"},
        {"alpha >= 1", 1, "not a channel"},
        {">= 1", 1, "channel"},
        {"a >> 1", 3, "operator"},
        {"a = 1", 3, "'='"},
        {"a => 1", 3, "'='"},
        {"a === 1", 3, "operator"},
        {"a >= 1 &", 8, "'&'"},
        {"a >= 1 | b > 0", 8, "'|'"},
        {"a >= 1 &&", 10, "end"},
        {"a >= 1 && || b > 0", 11, "channel"},
        {"(a >= 1", 1, "never closed"},
        {"(a >= 1 b", 9, "')'"},
        {"a >= 1)", 7, "')'"},
        {"()", 2, "')'"},
        {"a >= 1 b >= 1", 8, "&& or ||"},
        {"a >= 1e", 7, "exponent"},
        {"a >= 1.2.3", 9, "malformed number"},
        {"a >= 1x", 7, "malformed number"},
        {"a >= .", 6, "number"},
        {"a >= -", 6, "number"},
        {"a >= 1e999", 6, "finite"},
        {std::string(65, '(') + "a > 0" + std::string(65, ')'), 65, "nested"},
    };
    for (const Case &c : cases) {
        try {
            Condition::parse(c.text, kWhere);
            ADD_FAILURE() << "no error for \"" << c.text << "\"";
        } catch (const InputError &e) {
            std::string m = e.what();
            EXPECT_EQ(m.rfind(kWhere + ": \"" + c.text + "\": ", 0), 0u) << m;
            EXPECT_NE(m.find(fmt::format("at character {}", c.position)), std::string::npos) << m;
            EXPECT_NE(m.find(c.words), std::string::npos) << m;
        }
    }
}

TEST(Condition, DeepButAllowedNestingParses) {
    std::string text = std::string(64, '(') + "a > 0" + std::string(64, ')');
    EXPECT_TRUE(eval(text, glm::vec4(0, 0, 0, 1)));
}

}  // namespace
}  // namespace dvr
