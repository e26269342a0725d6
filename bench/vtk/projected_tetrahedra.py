#!/usr/bin/python3
"""VTK 9.1's projected tetrahedra mapper on examples/specs/stent_bench.json's work: the CT volume
(data/ct_stent.nrrd) as tetrahedra (5 per cell, vtkDataSetTriangleFilter), the same transfer function
(colour and the opacity per unit length, VTK's scalar opacity unit distance 1), an orthographic view
down -z filling 512 x 512. Prints the tetrahedron count and the seconds per frame (the first frame,
which sorts and uploads, and the mean of the next ones). Run under xvfb-run (scripts/vtk_side_by_side.sh). Arguments: [volume] [frames] [png of the last frame].
"""
import gzip
import sys
import time

import vtk


def read_gzip_nrrd(path):
    """The bundled NRRD files: text header, 'encoding: gzip', int16 little endian, x fastest (VTK 9.1's
    vtkNrrdReader does not read gzip encoding)."""
    raw = open(path, "rb").read()
    header, _, data = raw.partition(b"\n\n")
    fields = dict(line.split(": ", 1) for line in header.decode().splitlines()[1:] if ": " in line and not line.startswith("#"))
    if fields.get("type") not in ("short", "int16") or fields.get("encoding") != "gzip":
        raise SystemExit(f"{path}: expected a gzip int16 NRRD")
    nx, ny, nz = (int(v) for v in fields["sizes"].split())
    values = gzip.decompress(data)
    array = vtk.vtkShortArray()
    array.SetNumberOfComponents(1)
    array.SetNumberOfTuples(nx * ny * nz)
    array.SetVoidArray(values, nx * ny * nz, 1)
    image = vtk.vtkImageData()
    image.SetDimensions(nx, ny, nz)
    image.SetSpacing(1.0, 1.0, 1.0)
    image.GetPointData().SetScalars(array)
    image._keep = values  # the array points into these bytes
    return image

source = sys.argv[1] if len(sys.argv) > 1 else "data/ct_stent.nrrd"
frames = int(sys.argv[2]) if len(sys.argv) > 2 else 3

image = read_gzip_nrrd(source)
print(f"volume {image.GetDimensions()} range {image.GetScalarRange()}", flush=True)

start = time.perf_counter()
tetra = vtk.vtkDataSetTriangleFilter()
tetra.SetInputData(image)
tetra.Update()
grid = tetra.GetOutput()
print(f"tetrahedra {grid.GetNumberOfCells()} (made in {time.perf_counter() - start:.2f} s)", flush=True)

# examples/specs/stent_raycast.json's transfer function
points = [(0, 0.0, 0.0, 0.0, 0.0), (300, 0.9, 0.5, 0.3, 0.0), (800, 0.9, 0.6, 0.4, 0.05),
          (1400, 1.0, 1.0, 0.9, 0.4), (2000, 1.0, 1.0, 1.0, 0.9)]
color = vtk.vtkColorTransferFunction()
opacity = vtk.vtkPiecewiseFunction()
for s, r, g, b, o in points:
    color.AddRGBPoint(s, r, g, b)
    opacity.AddPoint(s, o)
prop = vtk.vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(1.0)
prop.SetInterpolationTypeToLinear()

mapper = vtk.vtkProjectedTetrahedraMapper()
mapper.SetInputData(grid)
volume = vtk.vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)

renderer = vtk.vtkRenderer()
renderer.AddVolume(volume)
renderer.SetBackground(0, 0, 0)
window = vtk.vtkRenderWindow()
window.SetOffScreenRendering(1)
window.AddRenderer(renderer)
window.SetSize(512, 512)
camera = renderer.GetActiveCamera()
camera.ParallelProjectionOn()
camera.SetPosition(63.5, 63.5, 527.5)
camera.SetFocalPoint(63.5, 63.5, 127.5)
camera.SetViewUp(0, 1, 0)
camera.SetParallelScale(64.0)  # half the view height: stent_bench's extent 128
renderer.ResetCameraClippingRange()

start = time.perf_counter()
window.Render()
first = time.perf_counter() - start
times = []
for _ in range(frames):
    camera.Azimuth(0.001)  # a new frame, the same view to the eye
    start = time.perf_counter()
    window.Render()
    times.append(time.perf_counter() - start)
renderer_line = [l for l in window.ReportCapabilities().splitlines() if "renderer string" in l]
print(renderer_line[0].strip() if renderer_line else "renderer: unknown")
if len(sys.argv) > 3:  # the last frame, to look at
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(sys.argv[3])
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
print(f"vtkProjectedTetrahedraMapper 512x512: first frame {first:.2f} s, then {sum(times) / len(times):.2f} s per frame")
