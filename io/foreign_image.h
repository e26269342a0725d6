// Images other renderers made (VTK, ParaView, a GPU ray caster), read in any format OpenImageIO reads,
// and brought to the project's convention (float RGBA, associated alpha over a transparent background,
// row 0 at the top) by conventions the user states. OpenImageIO is loaded on the first read (the
// dvr_oiio_reader module, io/oiio_reader.cpp), so a program that never reads a foreign image does not
// load it: Debian's build pulls in about 260 shared libraries and 0.4 s of start-up.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "core/image.h"

namespace dvr {

// How the file's alpha relates to its colour. `file`: what the format declares (OpenImageIO's
// oiio:UnassociatedAlpha: PNG, TGA and TIFF with unassociated extra samples are straight; EXR, HDR and
// TIFF with associated samples are premultiplied).
enum class AlphaConvention { file, premultiplied, straight };
// How stored values map to intensity: `linear` (values are intensities, as renderers write their
// framebuffers, and as dvrcompare writes image.png) or `srgb` (the sRGB curve, decoded here; alpha
// is always linear).
enum class TransferCurve { linear, srgb };
// Which stored row is the top of the picture: `top` (image files) or `bottom` (a glReadPixels dump).
enum class RowOrder { top, bottom };

const char *to_string(AlphaConvention);
const char *to_string(TransferCurve);
const char *to_string(RowOrder);

struct ForeignImageConventions {
    AlphaConvention alpha = AlphaConvention::file;
    // The colour the image was composited over. Given: the file's colour is taken as that composite
    // (its alpha, if any, is not used), and the base's image is composited over the same colour
    // before the comparison (alpha 1 on both sides). Not given: the file must have an alpha channel.
    std::optional<glm::dvec3> background;
    TransferCurve transfer = TransferCurve::linear;
    RowOrder row_order = RowOrder::top;
    nlohmann::json to_json() const;
};

// Parses the command-line spellings ("premultiplied", "0,0,0", ...); InputError naming `option`.
AlphaConvention parse_alpha_convention(const std::string &text, const std::string &option);
TransferCurve parse_transfer_curve(const std::string &text, const std::string &option);
RowOrder parse_row_order(const std::string &text, const std::string &option);
glm::dvec3 parse_background(const std::string &text, const std::string &option);

struct ForeignImage {
    Image image;                      // the project's convention (see above)
    nlohmann::json description;       // file, format, channels, stored type, the conventions applied
};

// InputError naming the file: not found, unreadable (or the reader module cannot be loaded), not 1 to
// 4 channels (grey, grey + alpha, RGB, RGBA; more are an error naming the channels), or without alpha
// when no background is given.
ForeignImage read_foreign_image(const std::string &path, const ForeignImageConventions &conventions);

// The reading the study's peers use (they state their conventions in the peers file): values as
// stored, 8- and 16-bit integers scaled to [0, 1], straight alpha multiplied in (as OpenImageIO
// delivers it by default), grey becomes r = g = b, a missing alpha is 1.
Image read_foreign_image(const std::string &path);

// C + (1 - a) * background with alpha 1: the picture a viewer shows over that colour.
Image composite_over(const Image &image, const glm::dvec3 &background);

}  // namespace dvr
