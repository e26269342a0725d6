// compare's and match's options for another renderer's image file, read into its conventions.
#include "apps/commands.h"
#include "io/foreign_image.h"

namespace dvr::cli {

ForeignImageConventions parse_image_conventions(const ImageConventionOptions &options) {
    ForeignImageConventions conventions;
    conventions.alpha = parse_alpha_convention(options.alpha, "--alpha");
    conventions.transfer = parse_transfer_curve(options.transfer, "--transfer");
    conventions.row_order = parse_row_order(options.row_order, "--row-order");
    if (!options.background.empty()) conventions.background = parse_background(options.background, "--background");
    return conventions;
}

}  // namespace dvr::cli
