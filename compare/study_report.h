// The outputs of a study: study.json (everything), study.csv (a row a point), pareto.svg (error
// against median time on log-log axes, the front drawn and its points named, each point's time
// spread as a bar), order_<n>.svg (error against step with the fitted order, per variant sweeping
// the step), and a self-contained study.html with the plots, the tables and, per point, thumbnails of
// its image and of its difference to the reference.
#pragma once

#include "compare/study.h"

#include <string>

namespace dvr {

std::string study_csv(const StudyResult &result);
std::string pareto_svg(const StudyResult &result);
// Empty when the variant does not sweep the step.
std::string order_svg(const StudyResult &result, std::size_t variant);
std::string study_html(const StudyResult &result);

// Writes the directory whole or not at all (compare/output_directory.h, marker study.json).
void write_study_directory(const std::string &dir, const StudyResult &result);

}  // namespace dvr
