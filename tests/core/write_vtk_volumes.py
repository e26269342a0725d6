"""Writes the closed-form test volume (f = i + 10 j + 100 k - 50 on 3 x 4 x 5 points, spacing
0.5 0.25 2, origin 1 2 3) with VTK's own writers, in every .vti mode and as MetaImage, into the
folder given. Used by tests/core/volume_io_vti_metaimage_test.cpp when python3-vtk9 is installed."""
import os
import sys

from vtkmodules.vtkCommonCore import VTK_SHORT
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkMetaImageWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

folder = sys.argv[1]
image = vtkImageData()
image.SetDimensions(3, 4, 5)
image.SetSpacing(0.5, 0.25, 2.0)
image.SetOrigin(1.0, 2.0, 3.0)
image.AllocateScalars(VTK_SHORT, 1)
scalars = image.GetPointData().GetScalars()
scalars.SetName("density")
for k in range(5):
    for j in range(4):
        for i in range(3):
            scalars.SetValue(i + 3 * (j + 4 * k), i + 10 * j + 100 * k - 50)


def vti(name, mode, compressed=False, encode=False, uint64=False):
    writer = vtkXMLImageDataWriter()
    writer.SetFileName(os.path.join(folder, name))
    writer.SetInputData(image)
    {"ascii": writer.SetDataModeToAscii, "binary": writer.SetDataModeToBinary,
     "appended": writer.SetDataModeToAppended}[mode]()
    writer.SetEncodeAppendedData(encode)
    if compressed:
        writer.SetCompressorTypeToZLib()
        writer.SetBlockSize(64)  # several blocks per array
    else:
        writer.SetCompressorTypeToNone()
    if uint64:
        writer.SetHeaderTypeToUInt64()
    else:
        writer.SetHeaderTypeToUInt32()
    assert writer.Write() == 1, name


vti("ascii.vti", "ascii")
vti("binary.vti", "binary", uint64=True)
vti("appended.vti", "appended")
vti("appended_zlib.vti", "appended", compressed=True, uint64=True)
vti("base64_zlib.vti", "appended", compressed=True, encode=True)


def meta(name, compressed):
    writer = vtkMetaImageWriter()
    writer.SetFileName(os.path.join(folder, name))
    writer.SetInputData(image)
    writer.SetCompression(compressed)
    writer.Write()


meta("image.mha", False)
meta("compressed.mha", True)
meta("image.mhd", False)
