// Which presets each backend renders, and with which options: one table, checked once when a spec is
// resolved against its volume (resolve_with_volume), so every refusal names the spec file and the key.
// The renderers assume a spec that passed it.
#pragma once

#include "core/spec.h"
#include "core/volume.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dvr {

// One thing a backend cannot do: for `backend` (and `presets`, all when empty), a spec for which
// `refuses` holds is refused at `key` with `reason`.
struct CapabilityRule {
    BackendName backend;
    std::vector<Preset> presets;
    std::string key;  // "algorithm.early_termination"
    std::function<bool(const RenderSpec &, const Volume &)> refuses;
    std::function<std::string(const RenderSpec &, const Volume &)> reason;
    std::string summary;  // when it refuses, in words, for the reference page
    // The rule in JSON Schema, on the spec file's root, where a schema can say it: when the file names
    // the backend and a preset of `presets` (docs/spec.schema.json builds that condition) and also
    // matches `schema_when` (null: no further condition), it must match `schema_requires`. Null
    // `schema_requires`: the rule depends on the volume file, or another rule of the schema states it.
    nlohmann::json schema_when = nullptr, schema_requires = nullptr;
};

// Every rule, both backends; a Markdown rendering of it is part of docs/spec.md.
const std::vector<CapabilityRule> &capability_table();

// The presets `backend` renders.
std::vector<Preset> presets_rendered_by(BackendName backend);

// Throws InputError "<spec file>: <key>: <reason>" for the first rule the spec breaks.
void check_capabilities(const RenderSpec &spec, const Volume &volume);

// The table in words, for the reference page: one line per rule.
std::string capability_markdown();

}  // namespace dvr
