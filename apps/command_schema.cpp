// dvrcompare schema: the description of an input document (core/spec_description.h) as a JSON
// Schema, or as its Markdown reference page; docs/spec.schema.json and docs/spec.md are its output.
#include "apps/commands.h"
#include "compare/study_description.h"
#include "core/document_description.h"
#include "core/error.h"
#include "core/spec_description.h"

#include <cstdio>

namespace dvr::cli {

int schema(const SchemaOptions &options) {
    const DocumentDescription *description = nullptr;
    if (options.document == "spec") description = &spec_description();
    if (options.document == "study") description = &study_description();
    if (!description) throw_input_error("schema", "\"{}\" is not one of spec, study", options.document);
    const std::string text =
        options.markdown ? to_markdown(*description) : to_json_schema(*description).dump(2) + "\n";
    std::fwrite(text.data(), 1, text.size(), stdout);
    return 0;
}

}  // namespace dvr::cli
