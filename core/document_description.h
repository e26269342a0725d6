// DocumentDescription: what the keys of a JSON input document are (type, range, default, accepted
// values, meaning, where each applies), written once in code. A document's reader takes its accepted
// keys, defaults and range checks from it; to_json_schema and to_markdown turn it into the JSON Schema
// and the reference page (docs/spec.schema.json, docs/spec.md), so the three cannot disagree.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dvr {

enum class KeyType {
    object,          // members described below
    object_list,     // an array of objects, each with the members described below
    number,          // a finite number
    integer,         // an integer (256.0 counts as 256)
    boolean,
    string,
    choice,          // a string, one of `values`
    number_triple,   // [x, y, z] numbers
    integer_triple,  // [i, j, k] integers
    rows,            // an array of rows, each a fixed number of numbers (`columns`)
    values,          // a non-empty array of values of any type (checked where they are used)
};
const char *to_string(KeyType type);

// An interval of numbers, with a unit for messages: "> 0 (world units)", "in 1..16384 pixels".
struct NumberRange {
    std::optional<double> minimum, maximum;
    bool minimum_exclusive = false, maximum_exclusive = false;
    std::string unit;  // "world units", "pixels", "degrees" or ""

    static NumberRange above(double bound, std::string unit = "");    // > bound
    static NumberRange at_least(double bound, std::string unit = "");  // >= bound
    static NumberRange between(double low, double high, std::string unit = "");  // [low, high]

    bool empty() const { return !minimum && !maximum; }
    bool contains(double value) const;
    // The range in words, as messages print it: "> 0", ">= 0", "in 1..16384 pixels" (integers),
    // "in (0, 180) degrees", "in [0, 1)".
    std::string text(bool integers = false) const;
};

// One column of a `rows` key.
struct RowColumn {
    std::string name;
    NumberRange range;
    bool integer = false;
};

// A key applies only when the sibling key `sibling` is present and holds one of `values` or a string
// ending in one of `suffixes` (case-insensitive); `text` says so in words ("generator ramp").
struct AppliesWhen {
    std::string sibling;
    std::vector<std::string> values;
    std::vector<std::string> suffixes;
    std::string text;
};

// A key that does something only when another key of the document (a dotted path from the root, read
// at its resolved value) holds one of `values`, e.g. view.extent only with view.projection
// orthographic. Elsewhere it is accepted (a resolved document lists every key) but ignored: given
// with a value other than its default, the reader warns. `text` names the case in words ("an
// orthographic view").
struct UsedOnlyWhen {
    std::string key;
    std::vector<std::string> values;
    std::string text;
};

struct KeyDescription {
    std::string name;
    KeyType type = KeyType::object;
    std::string meaning;
    nlohmann::json default_value;  // the fixed default, or null where it depends on other keys
    std::string default_text;      // the default in words where it is not one fixed value
    NumberRange range;             // number, integer, and each element of a triple
    std::vector<std::string> values;   // choice: the accepted strings
    std::vector<RowColumn> columns;    // rows: one entry per number of a row
    std::size_t minimum_rows = 0;      // rows, object_list
    bool required = false;             // in a complete document (the file or one of its bases)
    std::vector<AppliesWhen> applies_when;  // all must hold (empty: always applies)
    std::vector<std::string> excluded_by;   // siblings whose presence makes this key an error
    std::vector<UsedOnlyWhen> used_only_when;  // all must hold for the key to be used (empty: always)
    std::string shorthand;   // object: may also be given as a string, the value of this member
    std::string grammar;     // string: the grammar its text follows, for the reference page
    std::vector<KeyDescription> members;  // object, object_list
    // object: exactly one of these members is given (in a complete document).
    std::vector<std::string> exactly_one_of;
    // Another form the key may take, as a JSON Schema (e.g. an inline spec object beside a file
    // name); null when none.
    nlohmann::json alternative_schema;
    std::string alternative_text;  // that form in words, for the reference page

    // The member called `name`; a name not described is a programming error (std::logic_error).
    const KeyDescription &member(std::string_view name) const;

    // A key with its name, type and meaning; the rest is set by the describing code.
    static KeyDescription make(std::string name, KeyType type, std::string meaning);
    std::vector<std::string> member_names() const;
};

// A rule across keys that no single key states (e.g. what a preset fixes), in words and as a JSON
// Schema fragment applied to the document's root (null where a schema cannot say it). A rule with no
// text is one the reference page states elsewhere (a table of its own).
struct DocumentRule {
    std::string text;
    nlohmann::json schema;
};

struct DocumentDescription {
    std::string schema_id;  // the schema's $id, e.g. "https://dvrcompare/spec.schema.json"
    std::string title;      // "dvrcompare spec"
    std::string summary;    // a paragraph of Markdown that opens the reference page
    KeyDescription root;    // type object
    std::vector<DocumentRule> rules;
    // Further sections of the reference page, in order: a title and its Markdown body.
    std::vector<std::pair<std::string, std::string>> sections;
    // The command that writes the reference page, for its "generated by" line.
    std::string generated_by;
};

// A JSON Schema (draft-07) of the document: types, ranges, accepted values, unknown keys refused,
// keys that apply only beside another key's value, and the rules that have a schema. Absent or null
// keys take their defaults (null also deletes a base's value), so every key also accepts null. Required
// keys are not required of the document, since a file may take them from a base or be one, but they
// are of each element of a list of objects (a list replaces a base's list whole).
nlohmann::json to_json_schema(const DocumentDescription &description);

// The reference page: every key with its type, default, range or accepted values and meaning.
std::string to_markdown(const DocumentDescription &description);

}  // namespace dvr
