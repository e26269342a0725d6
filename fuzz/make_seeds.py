#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into OUT/<target>/ from the bundled data and specs.

The bundled volumes are large (up to 7 MB); a fuzzer mutates small inputs faster, so each seed keeps
a file's real header (fields, comments, encodings) with the grid cut to a few points and the first
voxel values of the real data.
Usage: fuzz/make_seeds.py OUT
"""
import gzip
import pathlib
import re
import struct
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = pathlib.Path(sys.argv[1])
NRRD_TYPE_SIZE = {"short": 2, "float": 4}


def put(target, name, data):
    d = OUT / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def nrrd_seeds():
    for path in sorted((ROOT / "data").glob("*.nrrd")):
        raw = path.read_bytes()
        head, _, body = raw.partition(b"\n\n")
        fields = head.decode("ascii").split("\n")
        values = gzip.decompress(body) if "encoding: gzip" in fields else body
        type_name = next(f.split(": ")[1] for f in fields if f.startswith("type: "))
        for dims in ((2, 2, 2), (3, 2, 4)):
            count = dims[0] * dims[1] * dims[2]
            data = values[: count * NRRD_TYPE_SIZE[type_name]]
            for encoding in ("raw", "gzip", "ascii"):
                lines = []
                for f in fields:
                    if f.startswith("sizes: "):
                        f = "sizes: %d %d %d" % dims
                    if f.startswith("encoding: "):
                        f = "encoding: " + encoding
                    lines.append(f)
                if encoding == "raw":
                    payload = data
                elif encoding == "gzip":
                    payload = gzip.compress(data, mtime=0)
                else:
                    fmt = "<%dh" % count if type_name == "short" else "<%df" % count
                    payload = " ".join(str(v) for v in struct.unpack(fmt, data)).encode() + b"\n"
                name = "%s_%dx%dx%d_%s.nrrd" % (path.stem, *dims, encoding)
                put("nrrd", name, ("\n".join(lines) + "\n\n").encode() + payload)
    # space directions and origin instead of spacings
    put("nrrd", "space_directions.nrrd",
        b"NRRD0005\ntype: uchar\ndimension: 3\nspace: right-anterior-superior\nsizes: 2 2 2\n"
        b"space directions: (1,0,0) (0,2,0) (0,0,0.5)\nspace origin: (10,20,30)\nencoding: raw\n\n"
        + bytes(range(8)))


def nifti_seeds():
    raw = gzip.decompress((ROOT / "data" / "mri_head_ch2.nii.gz").read_bytes())
    header = bytearray(raw[:352])  # 348-byte header and the 4-byte extension flag
    offset = int(struct.unpack_from("<f", header, 108)[0])
    bytes_per_voxel = struct.unpack_from("<h", header, 72)[0] // 8
    for dims in ((2, 2, 2), (4, 3, 2)):
        h = bytearray(header)
        struct.pack_into("<8h", h, 40, 3, *dims, 1, 1, 1, 1)
        struct.pack_into("<f", h, 108, 352.0)
        count = dims[0] * dims[1] * dims[2]
        middle = offset + len(raw[offset:]) // 2
        data = bytes(h) + raw[middle: middle + count * bytes_per_voxel]
        put("nifti", "mri_head_%dx%dx%d.nii" % dims, data)
        put("nifti", "mri_head_%dx%dx%d.nii.gz" % dims, gzip.compress(data, mtime=0))


def raw_seeds():
    # 7 key bytes (dims x, y, z; type index; endian/policy bits; header bytes + 2; spacing indices),
    # then the file, for each scalar type (sizes from fuzz_raw.cpp's table).
    sizes = [1, 1, 2, 2, 4, 4, 8, 8, 4, 8]
    ct = gzip.decompress((ROOT / "data" / "ct_stent.nrrd").read_bytes().partition(b"\n\n")[2])
    for index, size in enumerate(sizes):
        dims = (2, 3, 2)
        count = dims[0] * dims[1] * dims[2]
        keys = bytes([dims[0], dims[1], dims[2], index, 0, 2, 0])
        put("raw", "type%d.bin" % index, keys + ct[: count * size])
    put("raw", "big_endian_header.bin", bytes([2, 2, 2, 3, 1, 2 + 4, 9]) + b"HDR!" + ct[:16])


def spec_seeds():
    specs = sorted((ROOT / "examples" / "specs").glob("*.json"))
    texts = {p.name: p.read_text() for p in specs}
    for name, text in texts.items():
        m = re.search(r'"base"\s*:\s*"([^"]+)"', text)
        if not m:
            put("spec", name, text.encode())
            continue
        # a base chain, rewritten to the fuzz target's file names spec0.json, spec1.json, ...
        chain = [text]
        while m and m.group(1) in texts and len(chain) < 4:
            chain.append(texts[m.group(1)])
            m = re.search(r'"base"\s*:\s*"([^"]+)"', chain[-1])
        for n in range(len(chain) - 1):
            chain[n] = re.sub(r'"base"\s*:\s*"[^"]+"', '"base": "spec%d.json"' % (n + 1), chain[n])
        put("spec", name, "\n//--\n".join(chain).encode())
    put("spec", "generator.json", b'{"volume": {"generator": "marschner_lobb", "size": [6, 6, 6]}, '
        b'"metrics": {"pixel_probe": [[1, 1]], "data_probe": [[2, 2, 2]]}, "view": {"width": 8, "height": 8}}')


def study_seeds():
    # each example study with its scene spec (and that spec's base chain) as study1.json, ...
    specs = {p.name: p.read_text() for p in (ROOT / "examples" / "specs").glob("*.json")}
    for path in sorted((ROOT / "examples" / "studies").glob("*.json")):
        text = path.read_text()
        m = re.search(r'"scene"\s*:\s*"(?:\.\./specs/)?([^"]+)"', text)
        chain = [text]
        name = m.group(1) if m else None
        while name in specs and len(chain) < 4:
            chain.append(specs[name])
            b = re.search(r'"base"\s*:\s*"([^"]+)"', chain[-1])
            name = b.group(1) if b else None
        chain[0] = re.sub(r'"scene"\s*:\s*"[^"]+"', '"scene": "study1.json"', chain[0])
        for n in range(1, len(chain) - 1):
            chain[n] = re.sub(r'"base"\s*:\s*"[^"]+"', '"base": "study%d.json"' % (n + 1), chain[n])
        put("study", path.name, "\n//--\n".join(chain).encode())


def condition_seeds():
    for n, text in enumerate(["a >= 0.1", "r >= 0.2 && a >= 0.1", "(r > 0.5 || g < 0.25) && b == 1",
                              "a != 0 || (r <= 1e-3 && (g >= 0.5 || b > 0.75))", "(((a > 0)))"]):
        put("condition", "condition%d.txt" % n, text.encode())
    for p in sorted((ROOT / "examples" / "specs").glob("*.json")):
        for n, m in enumerate(re.finditer(r'"condition"\s*:\s*"([^"]+)"', p.read_text())):
            put("condition", "%s_%d.txt" % (p.stem, n), m.group(1).encode())


nrrd_seeds()
nifti_seeds()
raw_seeds()
spec_seeds()
study_seeds()
condition_seeds()
