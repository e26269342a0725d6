// The description of a spec file: every key of a rendering's JSON spec, with its type, range, default,
// accepted values and meaning. core/spec.cpp reads specs by it (accepted keys, defaults, ranges);
// `dvrcompare schema spec` writes it as a JSON Schema (docs/spec.schema.json) and as the reference
// page (docs/spec.md).
#pragma once

#include "core/document_description.h"

namespace dvr {

const DocumentDescription &spec_description();

}  // namespace dvr
