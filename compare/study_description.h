// The description of a study file (`dvrcompare study STUDY.json`): every key with its type, range,
// default and meaning, in the form of core/document_description.h. compare/study_file.cpp reads by
// it (accepted keys, ranges); `dvrcompare schema study` writes it as docs/study.schema.json and
// docs/study.md.
#pragma once

#include "core/document_description.h"

namespace dvr {

const DocumentDescription &study_description();

}  // namespace dvr
