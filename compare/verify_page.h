// verify.html: a plain self-contained page of a verification: the summary lines, the images (the
// difference scaled to what it shows, and where it lies against the polygon edges), the verdicts
// against the list of expected differences, and a link to verify.json (not printed).
#pragma once

#include <string>

#include "compare/verify_job.h"

namespace dvr {

std::string verify_page_html(const VerifyResult &result);

}  // namespace dvr
