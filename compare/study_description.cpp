// Every key of a study file, written once; the variant's algorithm keys are the spec's own.
#include "compare/study_description.h"

#include "core/spec_description.h"

namespace dvr {

using nlohmann::json;

namespace {

// Every key starts as its name, type and meaning.
constexpr auto key = &KeyDescription::make;

KeyDescription counted(std::string name, std::string meaning, int fallback, int low, int high) {
    KeyDescription k = key(std::move(name), KeyType::integer, std::move(meaning));
    k.default_value = fallback;
    k.range = NumberRange::between(low, high);
    return k;
}

// A grid axis: a non-empty list of values of the key (each value checked when the point's spec is read).
KeyDescription axis(const KeyDescription &of) {
    return key(of.name, KeyType::values, "Values to sweep; each point's spec is read and checked as a spec.");
}

DocumentDescription describe_study() {
    const KeyDescription &spec = spec_description().root;
    DocumentDescription d;
    d.schema_id = "urn:dvrcompare:study.schema.json";
    d.title = "The study file";
    d.generated_by = "dvrcompare schema study --markdown";
    d.summary =
        "A study file describes a speed/accuracy study (`dvrcompare study STUDY.json`): one scene, the "
        "reference it is measured against, and variants, each a preset with fixed keys and a grid of values "
        "swept over any algorithm or backend key and the thread count. The JSON Schema of this page is "
        "docs/study.schema.json (`dvrcompare schema study`). Keys that are absent take their defaults; a key "
        "not described here is an error naming the closest accepted one; `base` works as in specs "
        "(docs/spec.md).";
    d.root.type = KeyType::object;

    KeyDescription scene = key("scene", KeyType::string,
                               "The spec every variant starts from: a spec file, relative to this file, or an "
                               "inline spec object (docs/spec.md).");
    scene.required = true;
    scene.alternative_schema = json{{"type", "object"}};
    scene.alternative_text = "a spec object";

    KeyDescription reference = key("reference", KeyType::object, "The `reference` preset the variants are measured against.");
    {
        NumberRange open = NumberRange::between(0, 1);
        open.minimum_exclusive = open.maximum_exclusive = true;
        KeyDescription tolerance = key("tolerance", KeyType::number, "The reference's bound on the absolute error per channel.");
        tolerance.default_value = 1e-6;
        tolerance.range = open;
        KeyDescription check = key("check_factor", KeyType::number,
                                   "The reference's own error is estimated by rendering it again at tolerance times this.");
        check.default_value = 0.1;
        check.range = open;
        reference.members = {tolerance, check};
    }

    KeyDescription metrics = key("metrics", KeyType::object,
                                 "The data-level metrics compared between each point and the reference (spec "
                                 "`metrics` syntax; thresholds only).");
    metrics.members = {spec.member("metrics").member("threshold")};

    // A variant: its algorithm keys are the spec's (but the preset, which names the variant).
    KeyDescription variant = key("variants", KeyType::object_list, "The variants: each a preset, fixed keys and a grid.");
    variant.minimum_rows = 1;
    KeyDescription algorithm = key("algorithm", KeyType::object, "Algorithm keys fixed for every point of the variant.");
    // A variant's keys where they do not apply are not warned of (only the scene's are), so its
    // reference says nothing of warnings.
    auto unwarned = [](KeyDescription k) {
        k.used_only_when.clear();
        for (KeyDescription &m : k.members) m.used_only_when.clear();
        return k;
    };
    for (const KeyDescription &m : spec.member("algorithm").members)
        if (m.name != "preset") algorithm.members.push_back(unwarned(m));
    KeyDescription grid = key("grid", KeyType::object,
                              "Keys swept, each a non-empty list of values; the points are the Cartesian product "
                              "(the last key fastest).");
    for (const KeyDescription &m : algorithm.members) grid.members.push_back(axis(m));
    for (const KeyDescription &m : spec.member("backend").members)
        grid.members.push_back(axis(m.name == "name" ? [&] {
            KeyDescription b = unwarned(m);
            b.name = "backend";
            return b;
        }() : unwarned(m)));
    {
        KeyDescription threads = key("threads", KeyType::integer, "");
        grid.members.push_back(axis(threads));
    }
    KeyDescription preset = spec.member("algorithm").member("preset");
    preset.required = true;
    preset.default_value = nullptr;
    preset.meaning = "The variant's algorithm.";
    KeyDescription backend = unwarned(spec.member("backend"));
    backend.default_text = "the scene's";
    KeyDescription threads = key("threads", KeyType::integer, "Threads for this variant; -1: the study's.");
    threads.range = NumberRange::at_least(-1);
    threads.default_value = -1;
    variant.members = {key("name", KeyType::string, "Shown in tables and plots; default: the preset, with \" gl\" on the GL backend."),
                       preset, algorithm, backend, threads, grid};

    KeyDescription peers = key("peers", KeyType::string,
                               "A points file of other renderers ({\"peers\": [{name, seconds, image}]}), relative to "
                               "this file, scored and drawn beside the study's points.");
    KeyDescription error_channels =
        key("error_channels", KeyType::choice,
            "The channels of the error the study ranks by: rgba (rmse_rgba, premultiplied r, g, b, a) or rgb "
            "(rmse_rgb, the colour over black, what other renderers' 8-bit framebuffers hold).");
    error_channels.values = {"rgba", "rgb"};
    error_channels.default_value = "rgba";
    d.root.members = {key("base", KeyType::string, "Another study file this one is merged over, relative to this file."),
                      scene,
                      reference,
                      counted("warmup", "Untimed renders before the timed ones, per point.", 1, 0, 100),
                      counted("repetitions", "Timed renders per point.", 3, 1, 1000),
                      counted("threads", "Threads; 0: all cores.", 0, 0, 4096),
                      metrics,
                      variant,
                      peers,
                      error_channels};
    return d;
}

}  // namespace

const DocumentDescription &study_description() {
    static const DocumentDescription description = describe_study();
    return description;
}

}  // namespace dvr
