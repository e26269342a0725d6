// The spec's description (core/spec_description.h) and the reader agree: every fixed default it
// states is what spec.resolved.json holds for a spec that leaves the key out, every key the resolved
// spec writes is described, and the reader refuses a value just outside each described range.
#include "core/spec_description.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/spec.h"

namespace dvr {
namespace {

using nlohmann::json;

json minimal_spec(const std::string &generator) {
    return json::parse(R"({"volume": {"generator": ")" + generator + R"("},
        "transfer_function": {"points": [[0, 1, 1, 1, 0.5]]},
        "view": {"eye": [0, 0, -10], "target": [0, 0, 0]}})");
}

// The resolved value of every described member of `object` whose default is fixed equals it.
void expect_defaults(const KeyDescription &object, const json &resolved, const std::string &path) {
    for (const KeyDescription &member : object.members) {
        if (member.default_value.is_null() || !resolved.contains(member.name)) continue;
        SCOPED_TRACE(path + member.name);
        const json &value = resolved.at(member.name);
        if (member.default_value.is_number()) {
            ASSERT_TRUE(value.is_number());
            EXPECT_EQ(value.get<double>(), member.default_value.get<double>());  // the same literal
        } else {
            EXPECT_EQ(value, member.default_value);
        }
    }
}

TEST(SpecDescription, FixedDefaultsAreTheResolvedSpecsDefaults) {
    const KeyDescription &root = spec_description().root;
    for (const char *generator : {"constant", "ramp", "marschner_lobb", "molecule", "corners"}) {
        json resolved = to_json(parse_spec(minimal_spec(generator), "spec.json", "."));
        for (const char *object : {"volume", "transfer_function", "view", "algorithm", "backend", "metrics"})
            expect_defaults(root.member(object), resolved.at(object), std::string(object) + ".");
    }
    // The generator keys' defaults show only with their generators: each was seen above.
}

TEST(SpecDescription, EveryResolvedKeyIsDescribed) {
    const KeyDescription &root = spec_description().root;
    json resolved = to_json(parse_spec(minimal_spec("molecule"), "spec.json", "."));
    for (const auto &[object, members] : resolved.items()) {
        const KeyDescription &d = root.member(object);  // throws if not described
        for (const auto &[key, value] : members.items()) EXPECT_NO_THROW(d.member(key)) << object << "." << key;
    }
}

// For each described number key with a range, a value just outside it is refused naming the key.
TEST(SpecDescription, ReaderRefusesValuesOutsideTheDescribedRanges) {
    const KeyDescription &root = spec_description().root;
    int checked = 0;
    for (const char *object : {"view", "algorithm", "transfer_function"}) {
        for (const KeyDescription &member : root.member(object).members) {
            if (member.type != KeyType::number && member.type != KeyType::integer) continue;
            if (!member.range.minimum) continue;
            // Below an inclusive minimum by one unit of an integer key or 1e-3 of a number; at an
            // exclusive one.
            double outside = *member.range.minimum;
            if (!member.range.minimum_exclusive) outside -= member.type == KeyType::integer ? 1.0 : 1e-3;
            json spec = minimal_spec("ramp");
            spec[object][member.name] = outside;
            if (member.type == KeyType::integer) spec[object][member.name] = static_cast<long long>(outside);
            SCOPED_TRACE(std::string(object) + "." + member.name);
            try {
                parse_spec(spec, "spec.json", ".");
                ADD_FAILURE() << "accepted " << outside;
            } catch (const InputError &e) {
                EXPECT_NE(std::string(e.what()).find(std::string(object) + "." + member.name), std::string::npos)
                    << e.what();
                EXPECT_NE(std::string(e.what()).find(member.range.text(member.type == KeyType::integer)),
                          std::string::npos)
                    << e.what();
            }
            ++checked;
        }
    }
    EXPECT_GE(checked, 8);
}

TEST(SpecDescription, RangeText) {
    EXPECT_EQ(NumberRange::above(0, "world units").text(), "> 0 (world units)");
    EXPECT_EQ(NumberRange::at_least(0).text(), ">= 0");
    EXPECT_EQ(NumberRange::between(1, 16384, "pixels").text(true), "in 1..16384 pixels");
    NumberRange open = NumberRange::between(0, 180, "degrees");
    open.minimum_exclusive = open.maximum_exclusive = true;
    EXPECT_EQ(open.text(), "in (0, 180) degrees");
    EXPECT_FALSE(open.contains(0.0));
    EXPECT_TRUE(open.contains(1e-9));
    EXPECT_FALSE(open.contains(180.0));
}

TEST(SpecDescription, SchemaRefusesUnknownKeysEverywhere) {
    json schema = to_json_schema(spec_description());
    EXPECT_EQ(schema["additionalProperties"], false);
    EXPECT_EQ(schema["properties"]["view"]["type"], json::array({"object", "null"}));
    EXPECT_EQ(schema["properties"]["view"]["additionalProperties"], false);
    EXPECT_EQ(schema["properties"]["view"]["properties"]["width"]["default"], 256);
}

}  // namespace
}  // namespace dvr
