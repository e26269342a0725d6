#!/usr/bin/python3
"""Renders a dvrcompare scene with VTK 9.1's ray cast mappers, for side-by-side speed and accuracy.

The scene is a *resolved* dvrcompare spec (`spec.resolved.json` of a render directory: every default
filled in, paths absolute). VTK is given the same volume (grid, spacing, origin), the same piecewise
linear transfer function (colour and the opacity of a slab of `opacity_unit_length`, which is VTK's
scalar opacity unit distance), the same camera (orthographic extent or perspective field of view, eye,
target, up, image size) and the same step (VTK's sample distance, never auto-adjusted, no jitter).
Both mappers interpolate the data trilinearly and classify after (dvrcompare's `"interpolation":
"data"`), composite front to back over a black, transparent background.

Mappers: `fixed_point` (vtkFixedPointVolumeRayCastMapper, CPU, all cores) and `gpu`
(vtkOpenGLGPUVolumeRayCastMapper; on this machine Mesa's llvmpipe). Each is timed render-only: one
warm-up frame (which uploads textures and compiles shaders), then N frames of the same view, and the
median, minimum and maximum are reported. The last frame is written as an 8-bit RGB PNG (row 0 at the
top, the colour premultiplied over black as VTK's framebuffer holds it; VTK's framebuffer alpha is not the
volume's opacity and is not written) and a JSON line/file with the times.

Usage (under xvfb-run, which VTK's X11 render window needs):
  vtk_render.py RESOLVED_SPEC MAPPER OUT_PREFIX [--repetitions N]
writes OUT_PREFIX.png and OUT_PREFIX.json: {"name", "mapper", "seconds", "seconds_min", "seconds_max",
"repetitions", "image", "renderer", "vtk_version", "step"}.
Neither the build nor the tests of dvrcompare need VTK: this script is for the side-by-side figures.
"""
import argparse
import gzip
import json
import os
import statistics
import struct
import sys
import time

import vtk
from vtk.util import numpy_support  # noqa: F401  (imports numpy; fails clearly if absent)
import numpy as np

NRRD_TYPES = {
    "short": np.int16, "int16": np.int16, "signed short": np.int16, "short int": np.int16,
    "ushort": np.uint16, "unsigned short": np.uint16, "uint16": np.uint16,
    "uchar": np.uint8, "unsigned char": np.uint8, "uint8": np.uint8,
    "char": np.int8, "signed char": np.int8, "int8": np.int8,
    "int": np.int32, "int32": np.int32, "uint": np.uint32, "unsigned int": np.uint32, "uint32": np.uint32,
    "float": np.float32, "double": np.float64,
}
NIFTI_TYPES = {2: np.uint8, 4: np.int16, 8: np.int32, 16: np.float32, 64: np.float64, 256: np.int8,
               512: np.uint16, 768: np.uint32}


def fail(message):
    print(f"vtk_render.py: {message}", file=sys.stderr)
    sys.exit(2)


def read_nrrd(path):
    """NRRD with an attached header, raw or gzip encoding, 3 axes, x fastest (what dvrcompare reads)."""
    raw = open(path, "rb").read()
    header, sep, data = raw.partition(b"\n\n")
    if not sep or not header.startswith(b"NRRD"):
        fail(f"{path}: not an NRRD file with an attached header")
    fields = {}
    for line in header.decode("latin-1").splitlines()[1:]:
        if line.startswith("#") or ": " not in line:
            continue
        key, value = line.split(": ", 1)
        fields[key.strip()] = value.strip()
    dtype = NRRD_TYPES.get(fields.get("type", ""))
    if dtype is None:
        fail(f"{path}: NRRD type {fields.get('type')!r} is not supported here")
    dims = [int(v) for v in fields["sizes"].split()]
    if len(dims) != 3:
        fail(f"{path}: expected a 3-dimensional NRRD")
    encoding = fields.get("encoding", "raw")
    if encoding in ("gzip", "gz"):
        data = gzip.decompress(data)
    elif encoding != "raw":
        fail(f"{path}: NRRD encoding {encoding!r} is not supported here")
    endian = "<" if fields.get("endian", "little") == "little" else ">"
    values = np.frombuffer(data, dtype=np.dtype(dtype).newbyteorder(endian), count=dims[0] * dims[1] * dims[2])
    spacing = [1.0, 1.0, 1.0]
    if "spacings" in fields:
        spacing = [abs(float(v)) for v in fields["spacings"].split()]
    elif "space directions" in fields:
        vectors = fields["space directions"].replace("(", " ").replace(")", " ").split()
        nums = [float(v) for v in " ".join(vectors).replace(",", " ").split()]
        spacing = [float(np.linalg.norm(nums[3 * a:3 * a + 3])) for a in range(3)]
    origin = [0.0, 0.0, 0.0]
    if "space origin" in fields:
        origin = [float(v) for v in fields["space origin"].strip("()").split(",")]
    return values.astype(values.dtype.newbyteorder("=")), dims, spacing, origin


def read_nifti(path):
    """NIfTI-1 (.nii or .nii.gz), 3 dimensions, scaled by scl_slope/scl_inter as dvrcompare does not:
    both read the stored values; spacing from pixdim, origin 0 (as dvrcompare's loader)."""
    raw = open(path, "rb").read()
    if path.endswith(".gz"):
        raw = gzip.decompress(raw)
    endian = "<" if struct.unpack("<i", raw[0:4])[0] == 348 else ">"
    dim = struct.unpack(endian + "8h", raw[40:56])
    datatype = struct.unpack(endian + "h", raw[70:72])[0]
    pixdim = struct.unpack(endian + "8f", raw[76:108])
    vox_offset = int(struct.unpack(endian + "f", raw[108:112])[0])
    if dim[0] < 3 or any(d > 1 for d in dim[4:dim[0] + 1]):
        fail(f"{path}: expected a 3-dimensional NIfTI-1 volume")
    dtype = NIFTI_TYPES.get(datatype)
    if dtype is None:
        fail(f"{path}: NIfTI datatype {datatype} is not supported here")
    dims = list(dim[1:4])
    values = np.frombuffer(raw, dtype=np.dtype(dtype).newbyteorder(endian), count=dims[0] * dims[1] * dims[2],
                           offset=vox_offset)
    return values.astype(values.dtype.newbyteorder("=")), dims, [abs(p) for p in pixdim[1:4]], [0.0, 0.0, 0.0]


def load_volume(volume_spec):
    path = volume_spec.get("path", "")
    if not path:
        fail("the spec's volume is a generator; VTK is given files only (render a file volume)")
    if path.endswith(".nrrd") or path.endswith(".nhdr"):
        values, dims, spacing, origin = read_nrrd(path)
    elif path.endswith(".nii") or path.endswith(".nii.gz"):
        values, dims, spacing, origin = read_nifti(path)
    else:
        fail(f"{path}: only NRRD and NIfTI volumes are read here")
    image = vtk.vtkImageData()
    image.SetDimensions(*dims)
    image.SetSpacing(*spacing)
    image.SetOrigin(*origin)
    array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=1)
    array.SetName("scalars")
    image.GetPointData().SetScalars(array)
    return image


def volume_property(tf):
    points = tf["points"]
    scalars = [p[0] for p in points]
    if len(set(scalars)) != len(scalars):
        fail("the transfer function has a step (two points at one scalar); VTK's piecewise functions cannot")
    color = vtk.vtkColorTransferFunction()
    opacity = vtk.vtkPiecewiseFunction()
    for s, r, g, b, o in points:
        color.AddRGBPoint(s, r, g, b)
        opacity.AddPoint(s, o)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(tf["opacity_unit_length"])
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOff()
    return prop


def make_mapper(name, step):
    if name == "fixed_point":
        mapper = vtk.vtkFixedPointVolumeRayCastMapper()
        mapper.SetSampleDistance(step)
        mapper.SetInteractiveSampleDistance(step)
        mapper.SetImageSampleDistance(1.0)
        mapper.SetMinimumImageSampleDistance(1.0)
        mapper.SetMaximumImageSampleDistance(1.0)
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetLockSampleDistanceToInputSpacing(0)
        return mapper, "VTK fixed-point ray cast"
    if name == "gpu":
        mapper = vtk.vtkOpenGLGPUVolumeRayCastMapper()
        mapper.SetSampleDistance(step)
        mapper.SetImageSampleDistance(1.0)
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetLockSampleDistanceToInputSpacing(0)
        mapper.SetUseJittering(0)
        return mapper, "VTK GPU ray cast"
    fail(f"mapper {name!r} is not one of fixed_point, gpu")


def set_camera(camera, view, volume_box):
    camera.SetPosition(*view["eye"])
    camera.SetFocalPoint(*view["target"])
    camera.SetViewUp(*view["up"])
    if view["projection"] == "orthographic":
        camera.ParallelProjectionOn()
        camera.SetParallelScale(view["extent"] / 2.0)
    else:
        camera.ParallelProjectionOff()
        camera.SetViewAngle(view["fov_y"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("resolved_spec")
    parser.add_argument("mapper", choices=["fixed_point", "gpu"])
    parser.add_argument("out_prefix")
    parser.add_argument("--repetitions", type=int, default=5)
    args = parser.parse_args()
    spec = json.load(open(args.resolved_spec))
    view = spec["view"]
    if abs(view.get("pixel_center", 0.5) - 0.5) > 0:
        fail("VTK samples pixel centres at +0.5; the spec's view.pixel_center differs")
    step = spec["algorithm"]["step"]

    image = load_volume(spec["volume"])
    mapper, label = make_mapper(args.mapper, step)
    mapper.SetInputData(image)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property(spec["transfer_function"]))

    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(0, 0, 0)
    renderer.SetBackgroundAlpha(0.0)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetAlphaBitPlanes(1)
    window.SetMultiSamples(0)
    window.AddRenderer(renderer)
    window.SetSize(view["width"], view["height"])
    set_camera(renderer.GetActiveCamera(), view, image.GetBounds())
    renderer.ResetCameraClippingRange()

    window.Render()  # warm-up: uploads, shader compilation, the fixed-point mapper's tables
    times = []
    for _ in range(max(1, args.repetitions)):
        start = time.perf_counter()
        window.Render()
        times.append(time.perf_counter() - start)

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    # Colour only: the framebuffer's colour is premultiplied over black already, and a PNG with an
    # alpha channel would be read as straight alpha (and premultiplied a second time).
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(args.out_prefix + ".png")
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()

    renderer_line = [l for l in window.ReportCapabilities().splitlines() if "renderer string" in l]
    result = {
        "name": label,
        "mapper": args.mapper,
        "seconds": statistics.median(times),
        "seconds_min": min(times),
        "seconds_max": max(times),
        "repetitions": len(times),
        "image": os.path.abspath(args.out_prefix + ".png"),
        "renderer": renderer_line[0].split(":", 1)[-1].strip() if renderer_line else "unknown",
        "vtk_version": vtk.vtkVersion.GetVTKVersion(),
        "step": step,
        # VTK's framebuffer alpha is what its blending left there, not the volume's accumulated opacity
        # (checked against dvrcompare: the colour agrees to 0.3/255 on the GPU mapper, the alpha does
        # not): compare the colour alone.
        "image_conventions": {"premultiplied": True, "background": [0, 0, 0], "transfer": "linear",
                              "row_order": "top_down", "alpha": False},
    }
    with open(args.out_prefix + ".json", "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
