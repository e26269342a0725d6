#!/usr/bin/env python3
"""The JSON Schema of a spec (docs/spec.schema.json) against the reader (core/spec.cpp).

Every example spec validates against the schema, and each bad spec below is refused by both the
schema and `dvrcompare render` (exit status 2, nothing written). The bad specs are the mistakes a
schema can state: unknown keys, types, ranges, accepted values, keys that apply only beside another
key's value, what a preset fixes, and what a backend refuses with a preset (the capability table rows
the spec file decides). Missing keys are left out, since a file may take them from a base, except in
the entries of a list, which replaces a base's list whole.

Usage: spec_schema_test.py SCHEMA DVRCOMPARE REPOSITORY_ROOT WORK_DIR
"""
import copy
import json
import pathlib
import shutil
import subprocess
import sys

import jsonschema

schema_path, exe, root, work = (pathlib.Path(a) for a in sys.argv[1:5])
schema = json.loads(schema_path.read_text())
jsonschema.Draft7Validator.check_schema(schema)
validator = jsonschema.Draft7Validator(schema)
failures = []

# Every example spec; the study files (examples/studies/) against the study file's schema.
examples = sorted(p for p in (root / "examples").rglob("*.json") if "studies" not in p.parts)
assert examples, "no example specs found"
for path in examples:
    errors = list(validator.iter_errors(json.loads(path.read_text())))
    if errors:
        failures.append(f"{path.relative_to(root)}: the schema refuses it: {errors[0].message}")
study_schema = json.loads((schema_path.parent / "study.schema.json").read_text())
jsonschema.Draft7Validator.check_schema(study_schema)
study_validator = jsonschema.Draft7Validator(study_schema)
studies = sorted((root / "examples" / "studies").glob("*.json"))
for path in studies:
    errors = list(study_validator.iter_errors(json.loads(path.read_text())))
    if errors:
        failures.append(f"{path.relative_to(root)}: the study schema refuses it: {errors[0].message}")
for name, study in {"unknown key": {"scene": "x.json", "variants": [{"preset": "raycast"}], "colour": 1},
                    "no variants": {"scene": "x.json", "variants": []},
                    "misspelt preset": {"scene": "x.json", "variants": [{"preset": "raycats"}]},
                    "unknown grid key": {"scene": "x.json", "variants": [{"preset": "raycast", "grid": {"stp": [1]}}]},
                    "repetitions 0": {"scene": "x.json", "repetitions": 0, "variants": [{"preset": "raycast"}]}}.items():
    if study_validator.is_valid(study):
        failures.append(f"bad study '{name}': the study schema accepts it")

GOOD = {
    "volume": {"generator": "ramp", "size": [4, 4, 4]},
    "transfer_function": {"points": [[0, 1, 1, 1, 0.2], [1, 1, 0.5, 0.2, 0.6]]},
    "view": {"width": 8, "height": 8, "eye": [1.5, 1.5, -10], "target": [1.5, 1.5, 1.5]},
    "algorithm": {"preset": "raycast"},
}


def variant(path, value):
    """GOOD with the dotted key `path` set to value (None deletes it)."""
    spec = copy.deepcopy(GOOD)
    *parents, last = path.split(".")
    node = spec
    for p in parents:
        node = node.setdefault(p, {})
    if value is None:
        node.pop(last, None)
    else:
        node[last] = value
    return spec


def both(*changes):
    spec = copy.deepcopy(GOOD)
    for path, value in changes:
        spec = _apply(spec, path, value)
    return spec


def _apply(spec, path, value):
    *parents, last = path.split(".")
    node = spec
    for p in parents:
        node = node.setdefault(p, {})
    node[last] = value
    return spec


BAD = {
    "unknown top-level key": variant("colour", 1),
    "misspelt algorithm key": variant("algorithm.presett", "raycast"),
    "view.width not an integer": variant("view.width", "wide"),
    "view.width 2.5": variant("view.width", 2.5),
    "view.height 0": variant("view.height", 0),
    "view.width above 16384": variant("view.width", 20000),
    "view.fov_y 180": variant("view.fov_y", 180),
    "view.pixel_center 1": variant("view.pixel_center", 1),
    "view.eye of two numbers": variant("view.eye", [1, 2]),
    "algorithm.step negative": variant("algorithm.step", -0.25),
    "algorithm.sampling misspelt": variant("algorithm.sampling", "regualr"),
    "algorithm.early_termination 0": variant("algorithm.early_termination", 0),
    "algorithm.footprint_table_size 4": variant("algorithm.footprint_table_size", 4),
    "opacity 1.5": variant("transfer_function.points", [[0, 1, 1, 1, 1.5]]),
    "a point of four numbers": variant("transfer_function.points", [[0, 1, 1, 1]]),
    "no points": variant("transfer_function.points", []),
    "opacity_unit_length 0": variant("transfer_function.opacity_unit_length", 0),
    "coherent projection with regular sampling": both(
        ("algorithm.preset", "coherent_projection"), ("algorithm.sampling", "regular")),
    "raycast with polygon scan conversion": variant("algorithm.scan_conversion", "polygon"),
    "splatting on the cell model": both(("algorithm.preset", "splatting"), ("volume.data_model", "cell")),
    "path and generator": variant("volume.path", "x.nrrd"),
    "f_m on a ramp": variant("volume.f_m", 6),
    "axis 3": variant("volume.axis", 3),
    "size 1": variant("volume.size", [1, 4, 4]),
    "dims on a generator": variant("volume.dims", [4, 4, 4]),
    "unknown generator": variant("volume.generator", "sphere"),
    "dims on a .nrrd file": variant("volume", {"path": "x.nrrd", "dims": [4, 4, 4]}),
    "spacing on a .nrrd file": variant("volume", {"path": "x.nrrd", "spacing": [1, 1, 1]}),
    "size on a file": variant("volume", {"path": "x.nii.gz", "size": [4, 4, 4]}),
    "raw type misspelt": variant("volume", {"path": "x.raw", "dims": [4, 4, 4], "type": "float"}),
    "raw endian": variant("volume", {"path": "x.raw", "dims": [4, 4, 4], "type": "uint8", "endian": "middle"}),
    "raw header_bytes negative": variant(
        "volume", {"path": "x.raw", "dims": [4, 4, 4], "type": "uint8", "header_bytes": -1}),
    "non_finite misspelt": variant("volume.non_finite", "skip"),
    "backend unknown": variant("backend", "vulkan"),
    "backend framebuffer unknown": variant("backend", {"name": "software", "framebuffer": "rgba16"}),
    "backend gallium_driver unknown": variant("backend", {"name": "software", "gallium_driver": "swrast"}),
    "backend unknown key": variant("backend", {"name": "software", "threads": 2}),
    "negative pixel probe": variant("metrics", {"pixel_probe": [[-1, 0]]}),
    "pixel probe of three numbers": variant("metrics", {"pixel_probe": [[1, 2, 3]]}),
    "negative cell probe": variant("metrics", {"cell_probe": [[0, -1, 0]]}),
    "threshold unknown key": variant("metrics", {"threshold": [{"condition": "a >= 0.1", "at": 1}]}),
    "threshold on misspelt": variant("metrics", {"threshold": [{"condition": "a >= 0.1", "on": "samples"}]}),
    "vertex_records not a boolean": variant("metrics", {"vertex_records": "yes"}),
    "threshold without condition": variant("metrics", {"threshold": [{"on": "sample"}]}),
    # Rules across keys: the capability table (core/backend_capabilities.cpp).
    "gl renders no shear-warp": both(("algorithm.preset", "shear_warp"), ("backend", "gl")),
    "gl renders no reference": both(("algorithm.preset", "reference"), ("backend", {"name": "gl"})),
    "gl accumulates in float32": both(("algorithm.accumulator", "float64"), ("backend", "gl")),
    "gl texture slicing stops no pixel early": both(
        ("algorithm.preset", "volume_texture"), ("algorithm.early_termination", 0.99), ("backend", "gl")),
    "gl coherent projection stops no pixel early": both(
        ("algorithm.preset", "coherent_projection"), ("algorithm.early_termination", 0.99),
        ("backend", {"name": "gl", "context": "osmesa"})),
    "gl texture slicing from the entry": both(
        ("algorithm.preset", "volume_texture"), ("algorithm.sampling_origin", "entry"), ("backend", "gl")),
    "gl splatting in sheets": both(
        ("algorithm.preset", "splatting"), ("algorithm.splat_order", "sheet"), ("backend", "gl")),
    "shear-warp intermediate image with metrics": both(
        ("algorithm.preset", "shear_warp"), ("algorithm.intermediate_image", True),
        ("metrics", {"pixel_probe": [[1, 1]]})),
    "shear-warp intermediate image in perspective": both(
        ("algorithm.preset", "shear_warp"), ("algorithm.intermediate_image", True),
        ("view.projection", "perspective")),
}

GOOD_TOO = {
    "the base scene": GOOD,
    "nulls take the defaults": variant("view.fov_y", None) | {"metrics": {"vertex_records": None}},
    "restating what the preset fixes": both(("algorithm.sampling", "regular"), ("volume.data_model", "cell")),
    "backend as a string": variant("backend", "software"),
    "an integer written 8.0": variant("view.width", 8.0),
    "a file that takes its keys from a base": {"base": "base.json", "view": {"width": 4}},
    "the ideal shear-warp in perspective, with metrics": both(
        ("algorithm.preset", "shear_warp"), ("view.projection", "perspective"),
        ("metrics", {"pixel_probe": [[1, 1]]})),
    "the intermediate image without metrics": both(
        ("algorithm.preset", "shear_warp"), ("algorithm.intermediate_image", True)),
    "software splatting in sheets": both(("algorithm.preset", "splatting"), ("algorithm.splat_order", "sheet")),
    "software texture slicing from the entry": both(
        ("algorithm.preset", "volume_texture"), ("algorithm.sampling_origin", "entry")),
}

# What a backend refuses with one preset it accepts with another; the reader's side of these needs
# an OpenGL context (tests/gl/ renders them), so here the schema alone is checked.
GOOD_SCHEMA_ONLY = {
    "gl ray casting stops early": both(("algorithm.early_termination", 0.99), ("backend", "gl")),
    "gl texture slicing from the eye": both(
        ("algorithm.preset", "volume_texture"), ("algorithm.sampling_origin", "eye"), ("backend", "gl")),
    "gl splatting voxel by voxel": both(
        ("algorithm.preset", "splatting"), ("algorithm.splat_order", "voxel"), ("backend", {"name": "gl"})),
}


def render(name, spec):
    case = work / name.replace(" ", "_").replace(".", "_")
    shutil.rmtree(case, ignore_errors=True)
    case.mkdir(parents=True)
    (case / "spec.json").write_text(json.dumps(spec))
    (case / "base.json").write_text(json.dumps(GOOD))
    run = subprocess.run([str(exe), "render", str(case / "spec.json"), "-o", str(case / "out"), "-j", "1"],
                         capture_output=True, text=True)
    return run.returncode, run.stderr.strip(), (case / "out").exists()


for name, spec in BAD.items():
    if validator.is_valid(spec):
        failures.append(f"bad spec '{name}': the schema accepts it")
    status, err, written = render(name, spec)
    if status != 2 or written:
        failures.append(f"bad spec '{name}': the reader gave status {status} (written: {written}): {err}")

for name, spec in GOOD_TOO.items():
    errors = list(validator.iter_errors(spec))
    if errors:
        failures.append(f"good spec '{name}': the schema refuses it: {errors[0].message}")
    status, err, _ = render(name, spec)
    if status != 0:
        failures.append(f"good spec '{name}': the reader refuses it: {err}")

for name, spec in GOOD_SCHEMA_ONLY.items():
    errors = list(validator.iter_errors(spec))
    if errors:
        failures.append(f"good spec '{name}': the schema refuses it: {errors[0].message}")

for f in failures:
    print(f)
print(f"{len(examples)} example specs, {len(BAD)} bad and {len(GOOD_TOO) + len(GOOD_SCHEMA_ONLY)} good specs checked; "
      f"{len(failures)} failures")
sys.exit(1 if failures else 0)
