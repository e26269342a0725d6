// Reading spec files: JSON with syntax errors that name file, line and column; `base` inheritance
// merged key by key; relative paths resolved against the file that holds them; the file each key came
// from, for messages. KeyReader reads one spec object's keys with their types and defaults, and
// rejects keys it does not know, suggesting the closest accepted one.
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace dvr {

// Which spec file supplied each key: dotted key path ("algorithm.step") -> file name for messages.
class KeyOrigins {
  public:
    explicit KeyOrigins(std::string default_file = "spec") : default_file_(std::move(default_file)) {}
    // The file of the longest recorded prefix of key_path ("metrics.threshold[1].on" looks up
    // "metrics.threshold[1].on", then "metrics.threshold[1]", "metrics.threshold", "metrics").
    const std::string &file_of(const std::string &key_path) const;
    void set(const std::string &key_path, const std::string &file) { files_[key_path] = file; }
    // Forgets key_path and every key below it.
    void erase_under(const std::string &key_path);
    const std::string &default_file() const { return default_file_; }
    void set_default_file(std::string file) { default_file_ = std::move(file); }

  private:
    std::string default_file_;
    std::map<std::string, std::string> files_;
};

// A spec after `base` resolution: one JSON object with no `base` key and no nulls.
struct SpecDocument {
    nlohmann::json json;
    KeyOrigins origins;
};

// Parses JSON text; a syntax error reads "<where>: line L, column C: <what>"; a key given twice in
// one object is an error that names it.
nlohmann::json parse_json_text(const std::string &text, const std::string &where);

// Resolves a spec document held by the file `name` (for messages) in `directory`: each key path of
// path_keys that holds a relative path is made absolute against `directory`; `base` (relative to
// `directory`) is loaded recursively and this document merged over it (objects key by key, arrays
// and scalars replace, null deletes); a cycle of bases is an error.
SpecDocument resolve_spec_document(nlohmann::json document, const std::string &name,
                                   const std::string &directory,
                                   const std::vector<std::vector<std::string>> &path_keys);
// Reads the file at `path` and resolves it as above.
SpecDocument load_spec_document(const std::string &path,
                                const std::vector<std::vector<std::string>> &path_keys);

// The candidate closest to `word` (edit distance with transpositions), or "" if none is close.
std::string closest_match(const std::string &word, const std::vector<std::string> &candidates);

// A JSON value shortened for a message.
std::string describe_value(const nlohmann::json &value);

// Reads the keys of one JSON object of a spec. A key that is absent or null takes the default.
// Every read names a key from `accepted` (a programming error otherwise); check_unknown() rejects
// the keys present in the object that are not accepted.
class KeyReader {
  public:
    // `object` must outlive the reader; key_path is "" for the top level.
    KeyReader(const nlohmann::json &object, std::string key_path, const KeyOrigins &origins,
              std::vector<std::string> accepted);

    const std::string &key_path() const { return key_path_; }
    // "algorithm.step" for key "step" of the reader at "algorithm".
    std::string path_of(const std::string &key) const;
    // "stent.json: algorithm.step": the file that supplied the key, and its path.
    std::string location(const std::string &key) const;
    // The location of this object itself ("stent.json: algorithm").
    std::string location() const;
    // The file that supplied the key (a base's name when it came from a base), and the file read.
    const std::string &file_of(const std::string &key) const { return origins_.file_of(path_of(key)); }
    const std::string &document_file() const { return origins_.default_file(); }

    // Present and not null.
    bool has(const std::string &key) const;
    // The value, or nullptr when absent or null.
    const nlohmann::json *find(const std::string &key) const;
    [[noreturn]] void fail_type(const std::string &key, const char *expected) const;
    [[noreturn]] void fail_missing(const std::string &key) const;

    double number(const std::string &key, double fallback) const;
    std::optional<double> optional_number(const std::string &key) const;
    long long integer(const std::string &key, long long fallback) const;
    bool boolean(const std::string &key, bool fallback) const;
    std::string string(const std::string &key, const std::string &fallback) const;
    std::optional<std::string> optional_string(const std::string &key) const;
    glm::dvec3 vec3(const std::string &key, const glm::dvec3 &fallback) const;
    glm::ivec3 ivec3(const std::string &key, const glm::ivec3 &fallback) const;
    // A list of rows of `width` numbers; an absent key gives an empty list.
    std::vector<std::vector<double>> number_rows(const std::string &key, std::size_t width) const;
    // A list of rows of `width` integers; an absent key gives an empty list.
    std::vector<std::vector<long long>> integer_rows(const std::string &key, std::size_t width) const;

    // The object at key (an empty object when absent or null).
    KeyReader object(const std::string &key, std::vector<std::string> accepted) const;
    // The number of elements of the array at key (0 when absent or null); a non-array is an error.
    std::size_t array_size(const std::string &key) const;
    // Element `index` of the array at key, which must be an object.
    KeyReader element(const std::string &key, std::size_t index, std::vector<std::string> accepted) const;

    // Throws for the first key of the object that is not accepted, naming it, the closest accepted
    // key and all of them.
    void check_unknown() const;

  private:
    const nlohmann::json &require_accepted(const std::string &key) const;
    static double as_number(const nlohmann::json &value, bool &ok);
    static long long as_integer(const nlohmann::json &value, bool &ok);

    const nlohmann::json &object_;
    std::string key_path_;
    const KeyOrigins &origins_;
    std::vector<std::string> accepted_;
};

}  // namespace dvr
