// DocumentDescription to JSON Schema and to Markdown.
#include "core/document_description.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace dvr {

KeyDescription KeyDescription::make(std::string name, KeyType type, std::string meaning) {
    KeyDescription k;
    k.name = std::move(name);
    k.type = type;
    k.meaning = std::move(meaning);
    return k;
}

using nlohmann::json;

const char *to_string(KeyType type) {
    switch (type) {
        case KeyType::object: return "object";
        case KeyType::object_list: return "list of objects";
        case KeyType::number: return "number";
        case KeyType::integer: return "integer";
        case KeyType::boolean: return "boolean";
        case KeyType::string: return "string";
        case KeyType::choice: return "string";
        case KeyType::number_triple: return "[x, y, z] numbers";
        case KeyType::integer_triple: return "[i, j, k] integers";
        case KeyType::rows: return "list of rows";
        case KeyType::values: return "non-empty list of values";
    }
    return "?";
}

// ---- ranges -------------------------------------------------------------------------------------

NumberRange NumberRange::above(double bound, std::string unit) {
    NumberRange r;
    r.minimum = bound;
    r.minimum_exclusive = true;
    r.unit = std::move(unit);
    return r;
}

NumberRange NumberRange::at_least(double bound, std::string unit) {
    NumberRange r;
    r.minimum = bound;
    r.unit = std::move(unit);
    return r;
}

NumberRange NumberRange::between(double low, double high, std::string unit) {
    NumberRange r;
    r.minimum = low;
    r.maximum = high;
    r.unit = std::move(unit);
    return r;
}

bool NumberRange::contains(double value) const {
    if (minimum && (minimum_exclusive ? !(value > *minimum) : !(value >= *minimum))) return false;
    if (maximum && (maximum_exclusive ? !(value < *maximum) : !(value <= *maximum))) return false;
    return true;
}

namespace {

std::string number_text(double v) { return fmt::format("{}", v); }

}  // namespace

std::string NumberRange::text(bool integers) const {
    std::string out;
    if (minimum && maximum) {
        if (integers && !minimum_exclusive && !maximum_exclusive)
            out = fmt::format("in {}..{}", number_text(*minimum), number_text(*maximum));
        else
            out = fmt::format("in {}{}, {}{}", minimum_exclusive ? "(" : "[", number_text(*minimum),
                              number_text(*maximum), maximum_exclusive ? ")" : "]");
        return unit.empty() ? out : out + " " + unit;
    }
    if (minimum) out = fmt::format("{} {}", minimum_exclusive ? ">" : ">=", number_text(*minimum));
    if (maximum) out = fmt::format("{} {}", maximum_exclusive ? "<" : "<=", number_text(*maximum));
    return unit.empty() || out.empty() ? out : out + " (" + unit + ")";
}

// ---- keys ---------------------------------------------------------------------------------------

const KeyDescription &KeyDescription::member(std::string_view key) const {
    for (const KeyDescription &m : members)
        if (m.name == key) return m;
    throw std::logic_error(fmt::format("the description of \"{}\" has no member \"{}\"", name, key));
}

std::vector<std::string> KeyDescription::member_names() const {
    std::vector<std::string> names;
    for (const KeyDescription &m : members) names.push_back(m.name);
    return names;
}

// ---- JSON Schema --------------------------------------------------------------------------------

namespace {

void add_range(json &schema, const NumberRange &range) {
    if (range.minimum) schema[range.minimum_exclusive ? "exclusiveMinimum" : "minimum"] = *range.minimum;
    if (range.maximum) schema[range.maximum_exclusive ? "exclusiveMaximum" : "maximum"] = *range.maximum;
}

json scalar_schema(bool integer, const NumberRange &range) {
    json s = {{"type", integer ? "integer" : "number"}};
    add_range(s, range);
    return s;
}

json or_null(json schema) {
    if (schema.contains("type")) {
        json type = schema["type"];
        schema["type"] = json::array({type, "null"});
        if (schema.contains("enum")) schema["enum"].push_back(nullptr);
        return schema;
    }
    return json{{"anyOf", json::array({schema, {{"type", "null"}}})}};
}

std::string suffix_pattern(const std::vector<std::string> &suffixes) {
    std::string alternatives;
    for (const std::string &s : suffixes) {
        std::string escaped;
        for (char c : s) {
            if (c == '.') escaped += "\\.";
            else if (std::isalpha(static_cast<unsigned char>(c)))
                escaped += fmt::format("[{}{}]", char(std::tolower(c)), char(std::toupper(c)));
            else escaped += c;
        }
        alternatives += (alternatives.empty() ? "" : "|") + escaped;
    }
    return "(" + alternatives + ")$";
}

json key_schema(const KeyDescription &key);

json not_null() { return json{{"not", json{{"type", "null"}}}}; }

// The sibling `when` names is present, not null, and holds one of its values or suffixes: `matching`
// true; or present, not null and something else: false.
json sibling_holds(const AppliesWhen &when, bool matching) {
    json alternatives = json::array();
    if (!when.values.empty()) alternatives.push_back({{"enum", when.values}});
    if (!when.suffixes.empty())
        alternatives.push_back({{"type", "string"}, {"pattern", suffix_pattern(when.suffixes)}});
    json sibling = json::object();
    sibling["allOf"] = json::array(
        {not_null(), matching ? json{{"anyOf", alternatives}} : json{{"not", json{{"anyOf", alternatives}}}}});
    json condition = json::object();
    condition["required"] = json::array({when.sibling});
    condition["properties"][when.sibling] = sibling;
    return condition;
}

// The member `name` is present and not null.
json present(const std::string &name) {
    json s = json::object();
    s["required"] = json::array({name});
    s["properties"][name] = not_null();
    return s;
}

// What a complete object holds: its required members (present and not null; those that apply only
// beside a sibling's value, when the sibling holds it), one of each `exactly_one_of`, and the same of
// its object members. The empty schema when it requires nothing. (On a value that is not an object,
// "required" holds trivially: a shorthand string passes.)
json completeness(const KeyDescription &object) {
    json all_of = json::array();
    json required = json::array();
    json properties = json::object();
    for (const KeyDescription &m : object.members) {
        if (m.required && m.applies_when.empty()) {
            required.push_back(m.name);
            properties[m.name] = not_null();
        }
        if (m.required && !m.applies_when.empty()) {
            json condition = json::object();
            condition["allOf"] = json::array();
            for (const AppliesWhen &when : m.applies_when) condition["allOf"].push_back(sibling_holds(when, true));
            all_of.push_back(json{{"if", condition}, {"then", present(m.name)}});
        }
        if (m.type == KeyType::object) {
            json inner = completeness(m);
            if (!inner.empty())
                properties[m.name] = properties.contains(m.name) ? json{{"allOf", {properties[m.name], inner}}} : inner;
        }
    }
    if (object.exactly_one_of.size() >= 2) {
        json any_of = json::array();
        for (const std::string &name : object.exactly_one_of) any_of.push_back(present(name));
        all_of.push_back(json{{"anyOf", any_of}});
    }
    json s = json::object();
    if (!required.empty()) s["required"] = required;
    if (!properties.empty()) s["properties"] = properties;
    if (!all_of.empty()) s["allOf"] = all_of;
    return s;
}

json object_schema(const KeyDescription &key) {
    json s = {{"type", "object"}, {"additionalProperties", false}};
    json properties = json::object();
    for (const KeyDescription &m : key.members) properties[m.name] = or_null(key_schema(m));
    s["properties"] = properties;
    json all_of = json::array();
    for (const KeyDescription &m : key.members) {
        // "m absent or null": the form a key that does not apply must take.
        json absent = json::object();
        absent["properties"][m.name] = json{{"type", "null"}};
        for (const AppliesWhen &when : m.applies_when)
            all_of.push_back(json{{"if", sibling_holds(when, false)}, {"then", absent}});
        for (const std::string &other : m.excluded_by) {
            json condition = json::object();
            condition["required"] = json::array({other});
            condition["properties"][other] = not_null();
            all_of.push_back(json{{"if", condition}, {"then", absent}});
        }
    }
    if (key.exactly_one_of.size() >= 2) {
        // Not two of them at once (the reader's message); "at least one" is left to the reader,
        // since a base may supply it.
        json pairs = json::array();
        for (std::size_t i = 0; i < key.exactly_one_of.size(); ++i)
            for (std::size_t j = i + 1; j < key.exactly_one_of.size(); ++j) {
                const std::string &a = key.exactly_one_of[i], &b = key.exactly_one_of[j];
                json both = json::object();
                both["required"] = json::array({a, b});
                both["properties"][a] = not_null();
                both["properties"][b] = not_null();
                pairs.push_back(both);
            }
        all_of.push_back(json{{"not", json{{"anyOf", pairs}}}});
    }
    if (!all_of.empty()) s["allOf"] = all_of;
    return s;
}

json key_schema(const KeyDescription &key) {
    json s;
    switch (key.type) {
        case KeyType::object:
            s = object_schema(key);
            if (!key.shorthand.empty()) {
                json text = key_schema(key.member(key.shorthand));
                s = json{{"anyOf", json::array({text, s})}};
            }
            break;
        case KeyType::object_list: {
            // A list replaces a base's list whole, so each element is complete on its own.
            json item = object_schema(key);
            json complete = completeness(key);
            if (!complete.empty()) item["allOf"].push_back(complete);
            s = {{"type", "array"}, {"items", item}};
            if (key.minimum_rows > 0) s["minItems"] = key.minimum_rows;
            break;
        }
        case KeyType::number: s = scalar_schema(false, key.range); break;
        case KeyType::integer: s = scalar_schema(true, key.range); break;
        case KeyType::boolean: s = {{"type", "boolean"}}; break;
        case KeyType::string: s = {{"type", "string"}}; break;
        case KeyType::choice: s = {{"type", "string"}, {"enum", key.values}}; break;
        case KeyType::number_triple:
        case KeyType::integer_triple: {
            json item = scalar_schema(key.type == KeyType::integer_triple, key.range);
            s = {{"type", "array"}, {"items", item}, {"minItems", 3}, {"maxItems", 3}};
            break;
        }
        case KeyType::values: s = {{"type", "array"}, {"minItems", 1}}; break;
        case KeyType::rows: {
            json columns = json::array();
            for (const RowColumn &c : key.columns) {
                json column = scalar_schema(c.integer, c.range);
                column["title"] = c.name;
                columns.push_back(column);
            }
            json row = {{"type", "array"},
                        {"items", columns},
                        {"additionalItems", false},
                        {"minItems", key.columns.size()},
                        {"maxItems", key.columns.size()}};
            s = {{"type", "array"}, {"items", row}};
            if (key.minimum_rows > 0) s["minItems"] = key.minimum_rows;
            break;
        }
    }
    if (!key.alternative_schema.is_null()) s = json{{"anyOf", json::array({s, key.alternative_schema})}};
    if (!key.meaning.empty()) s["description"] = key.meaning;
    if (!key.default_value.is_null()) s["default"] = key.default_value;
    return s;
}

}  // namespace

json to_json_schema(const DocumentDescription &description) {
    json s = key_schema(description.root);
    json out = {{"$schema", "http://json-schema.org/draft-07/schema#"},
                {"$id", description.schema_id},
                {"title", description.title}};
    out.update(s);
    if (!description.summary.empty()) out["description"] = description.summary;
    json all_of = out.value("allOf", json::array());
    for (const DocumentRule &rule : description.rules)
        if (!rule.schema.is_null()) all_of.push_back(rule.schema);
    if (!all_of.empty()) out["allOf"] = all_of;
    return out;
}

// ---- Markdown -----------------------------------------------------------------------------------

namespace {

std::string cell(std::string text) {
    std::string out;
    for (char c : text) {
        if (c == '|') out += "\\|";
        else if (c == '\n') out += ' ';
        else out += c;
    }
    return out;
}

std::string code(const std::string &text) { return "`" + text + "`"; }

// A default as a reader writes it: "little", 1, [0, 1, 0].
std::string value_text(const json &value) {
    if (value.is_string()) return value.get<std::string>();
    if (value.is_number_float()) return number_text(value.get<double>());
    if (value.is_array()) {
        std::string out;
        for (const json &v : value) out += (out.empty() ? "" : ", ") + value_text(v);
        return "[" + out + "]";
    }
    return value.dump();
}

std::string type_text(const KeyDescription &key) {
    switch (key.type) {
        case KeyType::rows: {
            std::string names;
            for (const RowColumn &c : key.columns) names += (names.empty() ? "" : ", ") + c.name;
            return "list of [" + names + "]";
        }
        case KeyType::object:
            if (!key.shorthand.empty()) return "object, or a string: its " + code(key.shorthand);
            return "object";
        default: return key.alternative_text.empty() ? to_string(key.type)
                                                     : std::string(to_string(key.type)) + ", or " + key.alternative_text;
    }
}

std::string range_text(const KeyDescription &key) {
    std::string out;
    if (key.type == KeyType::choice) {
        for (const std::string &v : key.values) out += (out.empty() ? "" : ", ") + code(v);
        return "one of " + out;
    }
    if (key.type == KeyType::rows) {
        for (const RowColumn &c : key.columns)
            if (!c.range.empty())
                out += (out.empty() ? "" : "; ") + c.name + " " + c.range.text(c.integer);
        if (key.minimum_rows > 0)
            out += (out.empty() ? "" : "; ") + fmt::format("at least {} row{}", key.minimum_rows,
                                                           key.minimum_rows == 1 ? "" : "s");
        return out;
    }
    if (key.type == KeyType::object_list && key.minimum_rows > 0)
        return fmt::format("at least {}", key.minimum_rows);
    bool integers = key.type == KeyType::integer || key.type == KeyType::integer_triple;
    out = key.range.text(integers);
    if (!out.empty() && (key.type == KeyType::number_triple || key.type == KeyType::integer_triple))
        out = "each " + out;
    return out;
}

std::string default_text(const KeyDescription &key) {
    if (key.required) return "required";
    if (!key.default_text.empty()) return key.default_text;
    if (key.default_value.is_null()) return "";
    return code(value_text(key.default_value));
}

std::string meaning_text(const KeyDescription &key) {
    std::string out = key.meaning;
    for (const AppliesWhen &when : key.applies_when) out += " Only with " + when.text + ".";
    for (const std::string &other : key.excluded_by) out += " Not with " + code(other) + ".";
    if (!key.used_only_when.empty()) {
        std::string cases;
        for (const UsedOnlyWhen &when : key.used_only_when) cases += (cases.empty() ? "" : " and ") + when.text;
        out += " Used only with " + cases + "; elsewhere a value other than the default is ignored, with a warning.";
    }
    if (!key.exactly_one_of.empty()) {
        std::string names;
        for (const std::string &n : key.exactly_one_of) names += (names.empty() ? "" : " or ") + code(n);
        out += " Give exactly one of " + names + ".";
    }
    return out;
}

void write_table(std::string &out, const KeyDescription &object, const std::string &prefix) {
    out += "| key | type | default | range or values | meaning |\n|---|---|---|---|---|\n";
    for (const KeyDescription &m : object.members)
        out += fmt::format("| {} | {} | {} | {} | {} |\n", code(prefix + m.name), cell(type_text(m)),
                           cell(default_text(m)), cell(range_text(m)), cell(meaning_text(m)));
}

void write_object(std::string &out, const KeyDescription &object, const std::string &path) {
    const std::string prefix = path.empty() ? "" : path + ".";
    out += fmt::format("\n## {}\n\n", path.empty() ? "Top level" : code(path));
    if (!path.empty() && !object.meaning.empty()) out += meaning_text(object) + "\n\n";
    write_table(out, object, prefix);
    for (const KeyDescription &m : object.members)
        if (!m.grammar.empty())
            out += fmt::format("\n{} follows this grammar:\n\n```\n{}\n```\n", code(prefix + m.name), m.grammar);
    for (const KeyDescription &m : object.members)
        if (m.type == KeyType::object || m.type == KeyType::object_list)
            write_object(out, m, prefix + m.name + (m.type == KeyType::object_list ? "[]" : ""));
}

}  // namespace

std::string to_markdown(const DocumentDescription &description) {
    std::string out = fmt::format("# {}\n\n", description.title);
    if (!description.generated_by.empty())
        out += fmt::format("<!-- Generated by `{}`; do not edit (a test checks it is current). -->\n\n",
                           description.generated_by);
    out += description.summary + "\n";
    write_object(out, description.root, "");
    bool any_rule = false;
    for (const DocumentRule &rule : description.rules) {
        if (rule.text.empty()) continue;
        if (!any_rule) out += "\n## Rules across keys\n\n";
        any_rule = true;
        out += "- " + rule.text + "\n";
    }
    for (const auto &[title, body] : description.sections) out += fmt::format("\n## {}\n\n{}\n", title, body);
    return out;
}

}  // namespace dvr
