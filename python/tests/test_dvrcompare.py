"""The dvrcompare Python module against the dvrcompare command: the same numbers, the same messages.

Run by ctest (test python_module) with PYTHONPATH at build/python and DVRCOMPARE_EXE the command.
"""
import json
import os
import subprocess

import numpy as np
import pytest

import dvrcompare

EXE = os.environ["DVRCOMPARE_EXE"]
SOURCE = os.environ.get("DVR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

TF = {"points": [[-1, 0.0, 0.2, 1.0, 0.0], [0, 0.1, 0.8, 0.3, 0.05], [1, 1.0, 0.9, 0.2, 0.6]],
      "opacity_unit_length": 1.0}


def scene(algorithm, volume=None, size=(40, 32), metrics=None):
    """A small scene: a 9 x 8 x 7 field seen obliquely, orthographic."""
    spec = {
        "transfer_function": TF,
        "view": {"projection": "orthographic", "eye": [-9, -6, -12], "target": [4.5, 3.5, 4],
                 "up": [0, 1, 0], "width": size[0], "height": size[1]},
        "algorithm": algorithm,
        "backend": "software",
    }
    if volume is not None:
        spec["volume"] = volume
    if metrics is not None:
        spec["metrics"] = metrics
    return spec


def field():
    """f(i, j, k): smooth, signed, not symmetric; shaped (nz, ny, nx) with i fastest, as files hold it."""
    k, j, i = np.meshgrid(np.arange(7), np.arange(8), np.arange(9), indexing="ij")
    return (np.sin(0.7 * i) * np.cos(0.5 * j) + 0.1 * k - 0.2).astype(np.float32)


def write_mha(path, values, spacing, origin):
    """A MetaImage file (header + float32 data) with numpy alone."""
    nz, ny, nx = values.shape
    header = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
              "CompressedData = False\nTransformMatrix = 1 0 0 0 1 0 0 0 1\n"
              f"Offset = {origin[0]!r} {origin[1]!r} {origin[2]!r}\n"
              f"ElementSpacing = {spacing[0]!r} {spacing[1]!r} {spacing[2]!r}\n"
              f"DimSize = {nx} {ny} {nz}\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n")
    with open(path, "wb") as out:
        out.write(header.encode())
        out.write(values.astype("<f4").tobytes())


def run(*args):
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)


def write_json(path, document):
    path.write_text(json.dumps(document))
    return path


SPACING = (1.0, 0.75, 1.25)
ORIGIN = (0.5, -0.25, 1.0)


def test_render_from_numpy_equals_render_from_file_bit_for_bit(tmp_path):
    values = field()
    write_mha(tmp_path / "f.mha", values, SPACING, ORIGIN)
    metrics = {"threshold": [{"condition": "a >= 0.3"}]}
    for algorithm in ({"preset": "raycast", "step": 0.3}, {"preset": "coherent_projection"},
                      {"preset": "splatting"}):
        from_file = dvrcompare.render(scene(algorithm, {"path": str(tmp_path / "f.mha")}, metrics=metrics))
        from_array = dvrcompare.render(scene(algorithm, metrics=metrics), volume=values, spacing=SPACING,
                                       origin=ORIGIN)
        image = from_array["image"]
        assert image.shape == (32, 40, 4) and image.dtype == np.float32
        assert from_file["image"].tobytes() == image.tobytes(), algorithm
        assert image[..., 3].max() > 0.1  # the scene is not empty
        assert from_file["layers"].keys() == from_array["layers"].keys()
        for name, layer in from_file["layers"].items():
            assert layer.shape == (32, 40)
            assert layer.tobytes() == from_array["layers"][name].tobytes(), name  # NaN where not reached, too
        # The resolved spec says the volume was an array, with its grid.
        volume = from_array["spec"]["volume"]
        assert volume["array"] == {"shape": [7, 8, 9], "dtype": "float32", "spacing": list(SPACING),
                                   "origin": list(ORIGIN)}


def test_arrays_share_the_renderers_buffers():
    result = dvrcompare.render(scene({"preset": "raycast"}), volume=field())
    image = result["image"]
    assert not image.flags["OWNDATA"] and image.base is not None  # a view of the moved buffer, not a copy
    assert image.flags["C_CONTIGUOUS"]


def test_integer_and_non_contiguous_arrays_are_the_same_volume():
    values = np.round(field() * 100).astype(np.int16)
    as_float = dvrcompare.render(scene({"preset": "raycast"}), volume=values.astype(np.float32))
    as_int = dvrcompare.render(scene({"preset": "raycast"}), volume=values)
    fortran = dvrcompare.render(scene({"preset": "raycast"}), volume=np.asfortranarray(values))
    assert as_float["image"].tobytes() == as_int["image"].tobytes() == fortran["image"].tobytes()
    assert as_int["spec"]["volume"]["array"]["dtype"] == "int16"


def spec_files(tmp_path):
    values = field()
    write_mha(tmp_path / "f.mha", values, SPACING, ORIGIN)
    metrics = {"threshold": [{"condition": "a >= 0.2"}]}
    a = write_json(tmp_path / "a.json", scene({"preset": "raycast_cellface"}, {"path": "f.mha"}, metrics=metrics))
    b = write_json(tmp_path / "b.json", scene({"preset": "coherent_projection"}, {"path": "f.mha"}, metrics=metrics))
    return a, b


def test_compare_equals_the_commands_report(tmp_path):
    a, b = spec_files(tmp_path)
    done = run("compare", a, b, "-o", tmp_path / "out")
    assert done.returncode == 1, done.stderr  # the images differ
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    module = dvrcompare.compare(str(a), str(b))
    assert module["image_metrics"] == report["image_metrics"]  # every figure, exactly
    assert [l["name"] for l in module["layers"]] == [l["name"] for l in report["layers"]]
    for mine, theirs in zip(module["layers"], report["layers"]):
        assert mine["difference"] == theirs["difference"] and mine["correlation"] == theirs["correlation"]
    assert module["layer_differences"]["threshold0_cells"].shape == (32, 40)
    # Render results compare as well as specs do.
    ra, rb = dvrcompare.render(str(a)), dvrcompare.render(str(b))
    assert dvrcompare.compare(ra, rb)["image_metrics"] == report["image_metrics"]


def test_compare_with_an_image_file(tmp_path):
    a, _ = spec_files(tmp_path)
    assert run("render", a, "-o", tmp_path / "r").returncode == 0
    report = dvrcompare.compare(str(a), str(tmp_path / "r" / "image.exr"))
    assert all(c["mse"] == 0 for c in report["image_metrics"]["channels"].values())
    assert report["b"]["foreign_image"]["conventions"]["alpha"] == "file"
    # image.png is the premultiplied colour over black in 8 bits, without alpha: over a black background
    # it differs from the float rendering only by rounding, at most half an 8-bit step.
    over_black = dvrcompare.compare(str(a), str(tmp_path / "r" / "image.png"), background=(0, 0, 0))
    for channel in "rgb":
        assert over_black["image_metrics"]["channels"][channel]["max_abs_difference"] <= 0.5 / 255 + 1e-7


def test_probe_equals_the_commands_probe_json(tmp_path):
    a, _ = spec_files(tmp_path)
    assert run("probe", a, "--pixel", "20,16", "-o", tmp_path / "p").returncode == 0
    command = json.loads((tmp_path / "p" / "probe.json").read_text())
    module = dvrcompare.probe(str(a), pixel=(20, 16))
    assert module["pixel_probe"] == command["pixel_probe"]
    assert list(module["rendered_pixel"]) == command["rendered_pixel"]
    cell = dvrcompare.probe(str(a), cell=(4, 4, 3))
    assert cell["cell_probe"]["pixel_count"] > 0
    assert cell["data_probe"]["absolute"].shape == (32, 40)


def test_bad_input_raises_value_error_with_the_commands_message(tmp_path):
    bad = write_json(tmp_path / "bad.json", scene({"preset": "raycast", "sampling": "regualr"},
                                                  {"generator": "ramp"}))
    done = run("render", bad, "-o", tmp_path / "never")
    assert done.returncode == 2
    message = done.stderr.strip().removeprefix("dvrcompare: ")
    assert "regualr" in message and "\n" not in message
    with pytest.raises(ValueError) as error:
        dvrcompare.render(str(bad))
    assert str(error.value) == message
    assert not (tmp_path / "never").exists()
    # The same spec as a dict names the key the same way, without the file.
    with pytest.raises(ValueError, match=r"algorithm.sampling: \"regualr\" is not one of"):
        dvrcompare.render(json.loads(bad.read_text()))
    missing = tmp_path / "missing.mha"
    done = run("info", missing)
    with pytest.raises(ValueError) as error:
        dvrcompare.render(scene({"preset": "raycast"}, {"path": str(missing)}))
    assert str(error.value) == done.stderr.strip().removeprefix("dvrcompare: ")
    with pytest.raises(ValueError, match="expected 3, shaped"):
        dvrcompare.render(scene({"preset": "raycast"}), volume=np.zeros((4, 4)))
    with pytest.raises(ValueError, match="volume.path: the volume is given as an array"):
        dvrcompare.render(scene({"preset": "raycast"}, {"path": "x.nrrd"}), volume=field())
    with pytest.raises(ValueError, match="at least 2 points per axis"):
        dvrcompare.render(scene({"preset": "raycast"}), volume=np.zeros((1, 4, 4), np.float32))
    with pytest.raises(ValueError, match="give exactly one of"):
        dvrcompare.probe(scene({"preset": "raycast"}), volume=field())


@pytest.mark.parametrize("hidden, expect", [
    ({"preset": "coherent_projection", "polygonalization": "tri_diag_13"}, "polygonalization tri_diag_13"),
    ({"preset": "shear_warp"}, "shear_warp"),
    ({"preset": "raycast", "step": 1.0}, "raycast, step 1 (2 x)"),
    # (raycast with sampling_origin eye is volume_texture with data interpolation under an orthographic
    # view: the same samples, the same image, so the matcher may name either.)
    ({"preset": "raycast_cellface", "cell_face_rule": "preintegrated"}, "cell_face_rule preintegrated"),
])
def test_match_recovers_a_hidden_setting(tmp_path, hidden, expect):
    values = field()
    image = dvrcompare.render(scene(hidden), volume=values)["image"]
    np.save(tmp_path / "unused.npy", image)  # (the module takes the array itself)
    write_mha(tmp_path / "f.mha", values, (1, 1, 1), (0, 0, 0))
    found = dvrcompare.match(scene({"preset": "raycast"}, {"path": str(tmp_path / "f.mha")}), image)
    nearest = found["candidates"][0]
    assert expect in nearest["label"], [c["label"] for c in found["candidates"][:4]]
    assert nearest["rmse"] == 0.0  # the same rendering, bit for bit
    assert found["candidates"][1]["rmse"] > 0.0


def test_study_and_tune_follow_their_commands(tmp_path):
    spec = write_json(tmp_path / "s.json", {"base": os.path.join(SOURCE, "examples", "specs", "paper_fig3.json"),
                                            "view": {"width": 24, "height": 20},
                                            "algorithm": {"preset": "raycast", "step": 0.2}})
    result = dvrcompare.study(str(spec), steps=[0.2, 0.1], tolerance=1e-4, repetitions=1)
    errors = [p["error"]["rmse"] for p in result["points"]]
    assert len(errors) == 2 and errors[1] < errors[0]  # a finer step is nearer the reference
    with pytest.raises(ValueError, match="give the bound"):
        dvrcompare.tune(str(spec))
    done = run("study", spec, "--steps", "0,0.1", "-o", tmp_path / "never")
    with pytest.raises(ValueError) as error:
        dvrcompare.study(str(spec), steps=[0, 0.1])
    assert str(error.value) == done.stderr.strip().removeprefix("dvrcompare: ")


def test_verify_equals_the_commands_verify_json(tmp_path):
    # Coherent projection on EGL (llvmpipe): every part (a) to (e) is measured.
    spec = write_json(tmp_path / "cp.json", scene({"preset": "coherent_projection"}, {"generator": "ramp"},
                                                  size=(24, 20)))
    spec_doc = json.loads(spec.read_text())
    spec_doc["backend"] = {"name": "gl", "context": "egl", "framebuffer": "rgba32f"}
    spec.write_text(json.dumps(spec_doc))
    done = run("verify", spec, "-o", tmp_path / "v")
    assert done.returncode in (0, 1), done.stderr
    command = json.loads((tmp_path / "v" / "verify.json").read_text())
    module = dvrcompare.verify(str(spec))
    # The same procedure on the same scene: the same measurements and verdicts, bit for bit (both
    # render with the same driver in a fresh context).
    for key in ("passed", "vertex_records", "image", "triangulation", "framebuffer", "expected_differences",
                "unexpected", "notes"):
        assert module[key] == command[key], key
    assert module["gl_image"].shape == (20, 24, 4) and module["software_image"].dtype == np.float32
    assert (done.returncode == 0) == module["passed"]
    assert module["summary"] == [line for line in done.stdout.splitlines()
                                 if line.startswith("(") or line.startswith("UNEXPECTED") or line.startswith("every ")]
    with pytest.raises(ValueError, match="algorithm.preset"):
        dvrcompare.verify(scene({"preset": "shear_warp"}, {"generator": "ramp"}))


def test_a_key_that_does_not_apply_is_a_python_warning(tmp_path):
    # The spec reader's warning line, as the command prints it after "dvrcompare: warning: ".
    spec = scene({"preset": "raycast"}, {"generator": "ramp"})
    spec["view"]["fov_y"] = 20  # an orthographic view has no field of view
    with pytest.warns(UserWarning, match=r"view\.fov_y \(20\) does not apply"):
        dvrcompare.render(spec)
