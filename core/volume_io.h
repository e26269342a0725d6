// Volume loaders: NRRD (.nrrd, .nhdr; teem), NIfTI-1 (.nii, .nii.gz; nifti_clib for the header, the
// voxel bytes read and checked here), VTK XML image data (.vti), MetaImage (.mha, .mhd) and headerless
// raw files, plus the dispatch from a VolumeSpec.
// Every failure is one InputError naming the file and the cause.
#pragma once

#include <cstddef>
#include <string>

#include "core/spec.h"
#include "core/volume.h"

namespace dvr {

// What loading did besides producing the volume.
struct LoadReport {
    std::size_t non_finite_replaced = 0;  // NaN/Inf values set to 0 (NonFinitePolicy::zero only)
};

// Generator -> generate_volume; otherwise by the path's extension: .nrrd/.nhdr, .nii/.nii.gz, .vti,
// .mha/.mhd, .raw.
// The result has at least 2 points per axis (the cell model needs 8 points per cell), values as
// float32 with i fastest, source_type and source set, and the value range computed.
// Non-finite values are an error naming the first such grid point unless spec.non_finite is zero,
// in which case they become 0 and their count goes into *report.
Volume load_volume(const VolumeSpec &spec, LoadReport *report = nullptr);

// NRRD: 3D only; every scalar type teem reads (8- to 64-bit integers, float, double), any encoding
// and endianness teem supports. Origin = `space origin` (else 0); spacing = `spacings`, else the
// norms of `space directions`, else 1.
Volume load_nrrd(const std::string &path, NonFinitePolicy policy, LoadReport *report = nullptr);

// NIfTI-1, single file (.nii or .nii.gz): spacing = |pixdim|, origin 0, value = scl_slope * v +
// scl_inter when scl_slope != 0. The stream must hold exactly vox_offset + nvox * bytes-per-voxel
// bytes and (for gzip) pass its CRC check. Dimensions beyond the third must be 1.
Volume load_nifti(const std::string &path, NonFinitePolicy policy, LoadReport *report = nullptr);

// VTK XML image data (what ParaView and vtkXMLImageDataWriter save): one piece covering WholeExtent,
// Direction the identity; the point-data array named by PointData's Scalars attribute, else its only
// array, with one component; format ascii, binary (base64) or appended (raw or base64); header_type
// UInt32 or UInt64; either byte order; uncompressed or vtkZLibDataCompressor. Origin = Origin +
// (extent start) * Spacing. pugixml parses the XML (the raw appended bytes are cut off first).
Volume load_vti(const std::string &path, NonFinitePolicy policy, LoadReport *report = nullptr);

// MetaImage (ITK's MetaIO format): .mha (header and data in one file, ElementDataFile = LOCAL) or .mhd
// (ElementDataFile names a file beside it). NDims 3, one channel, ElementType MET_UCHAR ... MET_DOUBLE,
// binary (either byte order, CompressedData = zlib) or ASCII; Offset (or Position, Origin) the origin;
// ElementSpacing the spacing; TransformMatrix the identity; HeaderSize skipped in a separate data file
// (-1: the data ends the file).
Volume load_metaimage(const std::string &path, NonFinitePolicy policy, LoadReport *report = nullptr);

// Headerless raw: raw_dims, raw_type (uint8 ... float64), raw_endian (little, big), raw_spacing,
// raw_header_bytes skipped at the start. The file size must be header + product(dims) * type size.
Volume load_raw(const VolumeSpec &spec, LoadReport *report = nullptr);

// A volume from values in memory (the Python module's numpy arrays): dims.x * dims.y * dims.z values of
// `type` (uint8 ... float64) in host byte order, i fastest; the same checks and conversion as a file
// (`where` names the source in messages), source = where.
Volume volume_from_memory(const std::string &where, glm::ivec3 dims, const std::string &type, const void *values,
                          glm::dvec3 spacing, glm::dvec3 origin, NonFinitePolicy policy,
                          LoadReport *report = nullptr);

// Bytes per value of a type name (uint8 ... float64), 0 for an unknown name.
std::size_t scalar_type_size(const std::string &type);

}  // namespace dvr
