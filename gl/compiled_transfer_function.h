// The transfer function compiled into a shader: its control points as constants of a GLSL
// tf_evaluate that chooses the piece by a chain of comparisons, in place of the binary search
// over two 1D textures (shaders/transfer_function.glsl). The same piece, the same float control
// points and the same arithmetic, so the same bits; no texture fetch per sample.
#pragma once

#include <string>

#include "core/transfer_function.h"

namespace dvr::gl {

// Transfer functions of at most this many control points are compiled in (a comparison per point
// and sample; beyond this the binary search's log2 n fetches cost less).
inline constexpr int kCompiledTransferFunctionPoints = 32;

// GLSL source that defines DVR_TF_COMPILED and `vec4 tf_evaluate(float f)` for the control points,
// to precede shaders/transfer_function.glsl.
std::string compiled_transfer_function(const TransferFunction &transfer_function);

}  // namespace dvr::gl
