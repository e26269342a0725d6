#!/usr/bin/python3
"""Writes the spec whose transfer function is the lookup table VTK 9.1's GPU ray cast mapper samples.

vtkOpenGLGPUVolumeRayCastMapper does not evaluate the piecewise linear transfer function per sample:
it samples it into 1D textures over the volume's scalar range and reads them with linear filtering
(vtkOpenGLVolumeLookupTable). The width is VTK's own estimate, the range over the smallest distance
between two control points (EstimateMinNumberOfSamples), raised to a power of two and to at least
1024; entry i holds the function at lo + i (hi - lo) / (width - 1), and the texture puts it at the
texel centre, scalar lo + (i + 0.5) (hi - lo) / width. Where a control point's neighbours are much
closer together than the range is wide, the table blurs the function over a texel: a narrow zero
of the opacity next to a lobe is no longer zero.

This script asks VTK itself for the width and the entries (vtkColorTransferFunction and
vtkPiecewiseFunction GetTable) and writes them as a dvrcompare transfer function, one control point
per texel centre, so that dvrcompare renders what VTK GPU's table means: its `reference` then
shows how much of VTK GPU's difference from the true reference is the table and how much the
sampling. The opacities stay those of a slab of `opacity_unit_length`, as in the given spec (VTK's
own per-step correction of its opacity table is the same power law, applied before rather than after
the interpolation between texels).

Usage: vtk_transfer_table.py RESOLVED_SPEC OUT_SPEC
  RESOLVED_SPEC: `spec.resolved.json` of a render directory (paths absolute).
Prints the table's width and scalar range.
"""
import json
import sys

import vtk

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from vtk_render import fail, load_volume, volume_property  # noqa: E402


def main():
    if len(sys.argv) != 3:
        fail("usage: vtk_transfer_table.py RESOLVED_SPEC OUT_SPEC")
    source, target = sys.argv[1:]
    spec = json.load(open(source))
    lo, hi = load_volume(spec["volume"]).GetScalarRange()
    prop = volume_property(spec["transfer_function"])
    color, opacity = prop.GetRGBTransferFunction(), prop.GetScalarOpacity()
    # vtkOpenGLVolumeLookupTable: the estimate, raised to a power of two, at least 1024.
    estimate = max(color.EstimateMinNumberOfSamples(lo, hi), opacity.EstimateMinNumberOfSamples(lo, hi))
    width = max(1024, vtk.vtkMath.NearestPowerOfTwo(estimate))
    rgb = [0.0] * (3 * width)
    alpha = [0.0] * width
    color.GetTable(lo, hi, width, rgb)
    opacity.GetTable(lo, hi, width, alpha)
    points = [[lo + (i + 0.5) * (hi - lo) / width, rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2], alpha[i]]
              for i in range(width)]
    spec["transfer_function"] = {"points": points,
                                 "opacity_unit_length": spec["transfer_function"]["opacity_unit_length"]}
    json.dump(spec, open(target, "w"))
    print(f"VTK GPU's table: {width} texels over the scalar range [{lo:g}, {hi:g}] "
          f"(one texel {(hi - lo) / width:g} wide); wrote {target}")


if __name__ == "__main__":
    main()
