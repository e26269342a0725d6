#include "core/spec_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace dvr {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- KeyOrigins ---------------------------------------------------------------------------------

const std::string &KeyOrigins::file_of(const std::string &key_path) const {
    std::string path = key_path;
    for (;;) {
        auto it = files_.find(path);
        if (it != files_.end()) return it->second;
        std::size_t cut = path.find_last_of(".[");
        if (cut == std::string::npos || cut == 0) return default_file_;
        path.resize(cut);
    }
}

void KeyOrigins::erase_under(const std::string &key_path) {
    for (auto it = files_.lower_bound(key_path); it != files_.end();) {
        const std::string &k = it->first;
        if (k.compare(0, key_path.size(), key_path) != 0) break;
        if (k.size() == key_path.size() || k[key_path.size()] == '.' || k[key_path.size()] == '[')
            it = files_.erase(it);
        else
            ++it;
    }
}

// ---- JSON text ----------------------------------------------------------------------------------

namespace {

// Tracks the object/array nesting during parsing, to find keys given twice in one object.
struct NestingFrame {
    bool array = false;
    std::set<std::string> keys;  // objects: the keys seen so far
    std::string last_key;        // objects: the key whose value is being read
    std::size_t elements = 0;    // arrays: elements started so far
};

std::string nesting_path(const std::vector<NestingFrame> &frames, const std::string &key) {
    std::string path;
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
        if (frames[i].array)
            path += fmt::format("[{}]", frames[i].elements - 1);
        else
            path += (path.empty() ? "" : ".") + frames[i].last_key;
    }
    return path + (path.empty() ? "" : ".") + key;
}

}  // namespace

json parse_json_text(const std::string &text, const std::string &where) {
    // A spec nests a few levels; this bound keeps every recursive walk of the document (copying,
    // merging bases, reading keys) far from the stack's end (found by fuzzing: 100 000 nested
    // arrays overflowed the stack).
    constexpr std::size_t kMaxNesting = 256;
    std::vector<NestingFrame> frames;
    auto callback = [&](int, json::parse_event_t event, json &parsed) -> bool {
        auto element_started = [&] {
            if (!frames.empty() && frames.back().array) ++frames.back().elements;
        };
        auto check_depth = [&] {
            if (frames.size() > kMaxNesting)
                throw_input_error(where, "{}: nested deeper than {} levels of objects and arrays",
                                  frames.size() > 1 && !frames[0].array ? frames[0].last_key : "(top level)",
                                  kMaxNesting);
        };
        switch (event) {
            case json::parse_event_t::object_start:
                element_started();
                frames.push_back(NestingFrame{});
                check_depth();
                break;
            case json::parse_event_t::array_start:
                element_started();
                frames.push_back(NestingFrame{true, {}, {}, 0});
                check_depth();
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                if (!frames.empty()) frames.pop_back();
                break;
            case json::parse_event_t::key: {
                std::string key = parsed.get<std::string>();
                NestingFrame &frame = frames.back();
                if (!frame.keys.insert(key).second)
                    throw_input_error(where, "{}: key given twice", nesting_path(frames, key));
                frame.last_key = key;
                break;
            }
            case json::parse_event_t::value:
                element_started();
                break;
        }
        return true;
    };
    try {
        return json::parse(text, callback);
    } catch (const json::parse_error &e) {
        // nlohmann's message: "[json.exception.parse_error.101] parse error at line 3, column 14: ...".
        std::string message = e.what();
        std::size_t at = message.find("parse error at ");
        if (at != std::string::npos)
            message = message.substr(at + 15);
        else if (std::size_t bracket = message.find("] "); bracket != std::string::npos)
            message = message.substr(bracket + 2);
        throw InputError(where + ": " + message);
    } catch (const json::out_of_range &e) {
        // A number too large for a double: "[json.exception.out_of_range.406] number overflow parsing
        // '1e999'".
        std::string message = e.what();
        if (std::size_t bracket = message.find("] "); bracket != std::string::npos)
            message = message.substr(bracket + 2);
        throw InputError(where + ": " + message);
    }
}

// ---- base resolution ----------------------------------------------------------------------------

namespace {

using PathKeys = std::vector<std::vector<std::string>>;

std::string read_text_file(const std::string &path, const std::string &where) {
    // Only regular files: a device or a FIFO named as a spec or a base ("/dev/zero", "/dev/stdin")
    // would be read until memory runs out, or block for ever; a directory reads as empty text.
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) throw_input_error(where, "cannot open \"{}\": file not found", path);
    if (!fs::is_regular_file(status)) throw_input_error(where, "\"{}\" is not a regular file", path);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw_input_error(where, "cannot open \"{}\"", path);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) throw_input_error(where, "cannot read \"{}\"", path);
    return buffer.str();
}

// A file that is not JSON at all (an image or a volume given where a spec belongs) is named as what
// it is, rather than reported as a syntax error at line 1.
void check_looks_like_json(const std::string &text, const std::string &name) {
    struct Signature {
        std::string bytes;
        const char *what;
    };
    static const Signature signatures[] = {
        {"\x89PNG", "a PNG image"},        {"NRRD", "a NRRD volume"},          {"\x1f\x8b", "a gzip file (.nii.gz?)"},
        {"\x76\x2f\x31\x01", "an OpenEXR image"}, {"\xff\xd8\xff", "a JPEG image"}, {"GIF8", "a GIF image"},
        {"<", "an HTML or XML file"}};
    for (const Signature &s : signatures)
        if (text.compare(0, s.bytes.size(), s.bytes) == 0)
            throw_input_error(name, "not a JSON spec: the file is {}; a spec is a JSON object (docs/spec.md)", s.what);
    // NIfTI-1 holds its magic at byte 344.
    if (text.size() >= 348 && (text.compare(344, 4, std::string("n+1\0", 4)) == 0 ||
                               text.compare(344, 4, std::string("ni1\0", 4)) == 0))
        throw_input_error(name, "not a JSON spec: the file is a NIfTI volume; a spec is a JSON object (docs/spec.md)");
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && text[first] != '{' && text.find('\0') != std::string::npos)
        throw_input_error(name, "not a JSON spec: the file is binary; a spec is a JSON object (docs/spec.md)");
}

std::string canonical_key(const std::string &path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    return ec ? fs::absolute(path).lexically_normal().string() : p.string();
}

// Merges `overlay` into `target`: objects key by key (recursively), arrays and scalars replace,
// null deletes. Records the keys `overlay` supplied as coming from `file`.
void merge_into(json &target, const json &overlay, const std::string &prefix, const std::string &file,
                KeyOrigins &origins) {
    for (auto it = overlay.begin(); it != overlay.end(); ++it) {
        std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
        const json &value = it.value();
        if (value.is_null()) {
            target.erase(it.key());
            origins.erase_under(path);
        } else if (value.is_object()) {
            json &slot = target[it.key()];
            if (!slot.is_object()) {
                slot = json::object();
                origins.erase_under(path);
            }
            origins.set(path, file);
            merge_into(slot, value, path, file, origins);
        } else {
            target[it.key()] = value;
            origins.erase_under(path);
            origins.set(path, file);
        }
    }
}

void make_paths_absolute(json &document, const std::string &directory, const PathKeys &path_keys) {
    for (const std::vector<std::string> &keys : path_keys) {
        json *node = &document;
        for (const std::string &k : keys) {
            if (!node->is_object() || !node->contains(k)) {
                node = nullptr;
                break;
            }
            node = &(*node)[k];
        }
        if (!node || !node->is_string()) continue;
        std::string value = node->get<std::string>();
        if (value.empty() || fs::path(value).is_absolute()) continue;
        *node =
            (fs::absolute(fs::path(directory.empty() ? "." : directory)) / value).lexically_normal().string();
    }
}

SpecDocument load_document(const std::string &path, const std::string &name, const PathKeys &path_keys,
                           std::vector<std::string> &chain, const std::string &where_included);

SpecDocument resolve_document(json document, const std::string &name, const std::string &directory,
                              const PathKeys &path_keys, std::vector<std::string> &chain) {
    if (!document.is_object())
        throw_input_error(name, "a spec is a JSON object, got {}", describe_value(document));
    make_paths_absolute(document, directory, path_keys);

    SpecDocument result{json::object(), KeyOrigins(name)};
    if (auto base = document.find("base"); base != document.end()) {
        if (!base->is_null()) {
            if (!base->is_string() || base->get<std::string>().empty())
                throw_input_error(name + ": base", "expected a spec file name, got {}",
                                  describe_value(*base));
            fs::path relative = base->get<std::string>();
            fs::path file =
                relative.is_absolute() ? relative : fs::path(directory.empty() ? "." : directory) / relative;
            std::string base_name =
                relative.is_absolute()
                    ? relative.string()
                    : (fs::path(name).parent_path() / relative).lexically_normal().string();
            result = load_document(file.string(), base_name, path_keys, chain, name + ": base");
            result.origins.set_default_file(name);
        }
        document.erase("base");
    }
    merge_into(result.json, document, "", name, result.origins);
    return result;
}

SpecDocument load_document(const std::string &path, const std::string &name, const PathKeys &path_keys,
                           std::vector<std::string> &chain, const std::string &where_included) {
    if (path.empty()) throw_input_error(where_included, "empty spec file name");
    std::string key = canonical_key(path);
    if (std::find(chain.begin(), chain.end(), key) != chain.end()) {
        std::string cycle;
        for (auto it = std::find(chain.begin(), chain.end(), key); it != chain.end(); ++it)
            cycle += fs::path(*it).filename().string() + " -> ";
        throw_input_error(where_included, "\"{}\" is part of a cycle of bases: {}{}", name, cycle,
                          fs::path(key).filename().string());
    }
    std::string text = read_text_file(path, where_included);
    check_looks_like_json(text, name);
    chain.push_back(key);
    json document = parse_json_text(text, name);
    std::string directory = fs::path(path).parent_path().string();
    SpecDocument result = resolve_document(std::move(document), name, directory, path_keys, chain);
    chain.pop_back();
    return result;
}

}  // namespace

SpecDocument resolve_spec_document(json document, const std::string &name, const std::string &directory,
                                   const PathKeys &path_keys) {
    std::vector<std::string> chain;
    return resolve_document(std::move(document), name, directory, path_keys, chain);
}

SpecDocument load_spec_document(const std::string &path, const PathKeys &path_keys) {
    std::vector<std::string> chain;
    return load_document(path, path, path_keys, chain, path);
}

// ---- messages -----------------------------------------------------------------------------------

namespace {

std::string lower(std::string s) {
    for (char &c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Optimal string alignment distance: insertions, deletions, substitutions and adjacent
// transpositions ("stpe" is 1 from "step").
std::size_t edit_distance(const std::string &a, const std::string &b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
        for (std::size_t j = 1; j <= b.size(); ++j) {
            std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

}  // namespace

std::string closest_match(const std::string &word, const std::vector<std::string> &candidates) {
    std::string w = lower(word), best;
    std::size_t best_distance = std::numeric_limits<std::size_t>::max();
    for (const std::string &c : candidates) {
        std::string lc = lower(c);
        std::size_t d = edit_distance(w, lc);
        // A prefix ("interp" for "interpolation") is close whatever its length.
        if (lc.size() > w.size() && w.size() >= 3 && lc.compare(0, w.size(), w) == 0)
            d = std::min<std::size_t>(d, 1);
        if (d < best_distance) {
            best_distance = d;
            best = c;
        }
    }
    std::size_t allowed = std::max<std::size_t>(2, w.size() / 3);
    return best_distance <= allowed ? best : std::string();
}

std::string describe_value(const json &value) {
    if (value.is_number_float()) {
        double v = value.get<double>();
        if (std::isnan(v)) return "NaN";
        if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    }
    std::string text = value.dump();
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    return text;
}

// ---- KeyReader ----------------------------------------------------------------------------------

KeyReader::KeyReader(const json &object, std::string key_path, const KeyOrigins &origins,
                     std::vector<std::string> accepted)
    : object_(object), key_path_(std::move(key_path)), origins_(origins), accepted_(std::move(accepted)) {}

std::string KeyReader::path_of(const std::string &key) const {
    return key_path_.empty() ? key : key_path_ + "." + key;
}

std::string KeyReader::location(const std::string &key) const {
    std::string path = path_of(key);
    return origins_.file_of(path) + ": " + path;
}

std::string KeyReader::location() const {
    if (key_path_.empty()) return origins_.default_file();
    return origins_.file_of(key_path_) + ": " + key_path_;
}

const json &KeyReader::require_accepted(const std::string &key) const {
    if (std::find(accepted_.begin(), accepted_.end(), key) == accepted_.end())
        throw std::logic_error("KeyReader: " + path_of(key) + " is read but not among the accepted keys");
    static const json null_value;
    auto it = object_.find(key);
    return it == object_.end() ? null_value : *it;
}

bool KeyReader::has(const std::string &key) const { return find(key) != nullptr; }

const json *KeyReader::find(const std::string &key) const {
    const json &value = require_accepted(key);
    return value.is_null() ? nullptr : &value;
}

void KeyReader::fail_type(const std::string &key, const char *expected) const {
    const json *value = find(key);
    throw_input_error(location(key), "expected {}, got {}", expected,
                      value ? describe_value(*value) : "nothing");
}

void KeyReader::fail_missing(const std::string &key) const {
    throw_input_error(location(key), "required key is missing");
}

double KeyReader::as_number(const json &value, bool &ok) {
    ok = value.is_number();
    if (!ok) return 0.0;
    double v = value.get<double>();
    ok = std::isfinite(v);
    return v;
}

long long KeyReader::as_integer(const json &value, bool &ok) {
    ok = true;
    if (value.is_number_unsigned()) {
        auto v = value.get<std::uint64_t>();
        ok = v <= static_cast<std::uint64_t>(std::numeric_limits<long long>::max());
        return ok ? static_cast<long long>(v) : 0;
    }
    if (value.is_number_integer()) return value.get<long long>();
    if (value.is_number_float()) {
        // 256.0 is the integer 256; 2^53 bounds the doubles that hold integers exactly.
        double v = value.get<double>();
        ok = std::isfinite(v) && std::floor(v) == v && std::fabs(v) <= 9007199254740992.0;
        return ok ? static_cast<long long>(v) : 0;
    }
    ok = false;
    return 0;
}

double KeyReader::number(const std::string &key, double fallback) const {
    return optional_number(key).value_or(fallback);
}

std::optional<double> KeyReader::optional_number(const std::string &key) const {
    const json *value = find(key);
    if (!value) return std::nullopt;
    bool ok = false;
    double v = as_number(*value, ok);
    if (!ok) fail_type(key, value->is_number() ? "a finite number" : "a number");
    return v;
}

long long KeyReader::integer(const std::string &key, long long fallback) const {
    const json *value = find(key);
    if (!value) return fallback;
    bool ok = false;
    long long v = as_integer(*value, ok);
    if (!ok) fail_type(key, "an integer");
    return v;
}

bool KeyReader::boolean(const std::string &key, bool fallback) const {
    const json *value = find(key);
    if (!value) return fallback;
    if (!value->is_boolean()) fail_type(key, "true or false");
    return value->get<bool>();
}

std::string KeyReader::string(const std::string &key, const std::string &fallback) const {
    return optional_string(key).value_or(fallback);
}

std::optional<std::string> KeyReader::optional_string(const std::string &key) const {
    const json *value = find(key);
    if (!value) return std::nullopt;
    if (!value->is_string()) fail_type(key, "a string");
    return value->get<std::string>();
}

glm::dvec3 KeyReader::vec3(const std::string &key, const glm::dvec3 &fallback) const {
    const json *value = find(key);
    if (!value) return fallback;
    if (!value->is_array() || value->size() != 3) fail_type(key, "an array of 3 numbers");
    glm::dvec3 v;
    for (int a = 0; a < 3; ++a) {
        bool ok = false;
        v[a] = as_number((*value)[a], ok);
        if (!ok) fail_type(key, "an array of 3 finite numbers");
    }
    return v;
}

glm::ivec3 KeyReader::ivec3(const std::string &key, const glm::ivec3 &fallback) const {
    const json *value = find(key);
    if (!value) return fallback;
    if (!value->is_array() || value->size() != 3) fail_type(key, "an array of 3 integers");
    glm::ivec3 v;
    for (int a = 0; a < 3; ++a) {
        bool ok = false;
        long long x = as_integer((*value)[a], ok);
        if (!ok || x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
            fail_type(key, "an array of 3 integers");
        v[a] = static_cast<int>(x);
    }
    return v;
}

std::vector<std::vector<double>> KeyReader::number_rows(const std::string &key, std::size_t width) const {
    std::vector<std::vector<double>> rows;
    const json *value = find(key);
    if (!value) return rows;
    if (!value->is_array()) fail_type(key, fmt::format("an array of rows of {} numbers", width).c_str());
    for (std::size_t i = 0; i < value->size(); ++i) {
        const json &row = (*value)[i];
        std::string where = fmt::format("{}[{}]", location(key), i);
        if (!row.is_array() || row.size() != width)
            throw_input_error(where, "expected an array of {} numbers, got {}", width, describe_value(row));
        std::vector<double> numbers(width);
        for (std::size_t a = 0; a < width; ++a) {
            bool ok = false;
            numbers[a] = as_number(row[a], ok);
            if (!ok)
                throw_input_error(where, "expected an array of {} finite numbers, got {}", width,
                                  describe_value(row));
        }
        rows.push_back(std::move(numbers));
    }
    return rows;
}

std::vector<std::vector<long long>> KeyReader::integer_rows(const std::string &key, std::size_t width) const {
    std::vector<std::vector<long long>> rows;
    const json *value = find(key);
    if (!value) return rows;
    if (!value->is_array()) fail_type(key, fmt::format("an array of rows of {} integers", width).c_str());
    for (std::size_t i = 0; i < value->size(); ++i) {
        const json &row = (*value)[i];
        std::string where = fmt::format("{}[{}]", location(key), i);
        if (!row.is_array() || row.size() != width)
            throw_input_error(where, "expected an array of {} integers, got {}", width, describe_value(row));
        std::vector<long long> numbers(width);
        for (std::size_t a = 0; a < width; ++a) {
            bool ok = false;
            numbers[a] = as_integer(row[a], ok);
            if (!ok || numbers[a] < std::numeric_limits<int>::min() ||
                numbers[a] > std::numeric_limits<int>::max())
                throw_input_error(where, "expected an array of {} integers, got {}", width,
                                  describe_value(row));
        }
        rows.push_back(std::move(numbers));
    }
    return rows;
}

KeyReader KeyReader::object(const std::string &key, std::vector<std::string> accepted) const {
    static const json empty_object = json::object();
    const json *value = find(key);
    if (!value) return KeyReader(empty_object, path_of(key), origins_, std::move(accepted));
    if (!value->is_object()) fail_type(key, "an object");
    return KeyReader(*value, path_of(key), origins_, std::move(accepted));
}

std::size_t KeyReader::array_size(const std::string &key) const {
    const json *value = find(key);
    if (!value) return 0;
    if (!value->is_array()) fail_type(key, "an array");
    return value->size();
}

KeyReader KeyReader::element(const std::string &key, std::size_t index,
                             std::vector<std::string> accepted) const {
    const json &value = find(key)->at(index);
    std::string path = fmt::format("{}[{}]", path_of(key), index);
    if (!value.is_object())
        throw_input_error(origins_.file_of(path) + ": " + path, "expected an object, got {}",
                          describe_value(value));
    return KeyReader(value, path, origins_, std::move(accepted));
}

void KeyReader::check_unknown() const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
        if (std::find(accepted_.begin(), accepted_.end(), it.key()) != accepted_.end()) continue;
        std::string accepted;
        for (const std::string &a : accepted_) accepted += (accepted.empty() ? "" : ", ") + a;
        std::string suggestion = closest_match(it.key(), accepted_);
        throw_input_error(location(it.key()), "unknown key{} (accepted keys here: {})",
                          suggestion.empty() ? "" : "; did you mean " + suggestion + "?", accepted);
    }
}

}  // namespace dvr
