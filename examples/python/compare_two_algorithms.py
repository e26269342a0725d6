"""Two algorithms of the paper's Table 1 on the bundled CT, their difference, and the data-level
reason for it: the number of cells each needs to reach an opacity threshold.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/compare_two_algorithms.py [OUT.png]

Runs as a script or cell by cell in a notebook. matplotlib is optional: without it the figures are
printed instead of drawn.
"""
import os
import sys

import numpy as np

import dvrcompare

HERE = os.path.dirname(os.path.abspath(__file__))
SPECS = os.path.join(HERE, "..", "specs")

# %% Render: a spec file, with a threshold metric added (a dict works as well as a path).
metrics = {"threshold": [{"condition": "a >= 0.3"}]}
scenes = {}
for preset in ("raycast_cellface", "coherent_projection"):
    spec = {"base": os.path.join(SPECS, f"stent_{preset}.json"), "metrics": metrics,
            "view": {"width": 256, "height": 256}}
    scenes[preset] = dvrcompare.render(spec)
a, b = scenes["raycast_cellface"], scenes["coherent_projection"]
print("rendered", a["image"].shape, "in", a["stats"]["seconds"], "s and", b["stats"]["seconds"], "s")

# %% Compare: the numbers of report.json, and the A - B difference of every metric layer.
report = dvrcompare.compare(a, b)
for channel, m in report["image_metrics"]["channels"].items():
    print(f"{channel}: RMSE {m['rmse']:.3e}  max |A-B| {m['max_abs_difference']:.3e} at {m['max_location']}")
cells = report["layer_differences"]["threshold0_cells"]
stats = next(l for l in report["layers"] if l["name"] == "threshold0_cells")["difference"]["statistics"]
print(f"cells to reach a >= 0.3, A - B: average {stats['average']:.3f}, min {stats['minimum']}, "
      f"max {stats['maximum']}")

# %% A pixel probe where the images differ most: which cells contributed, and how much.
x, y = report["image_metrics"]["channels"]["a"]["max_location"]
probe = dvrcompare.probe({"base": os.path.join(SPECS, "stent_raycast_cellface.json"),
                          "view": {"width": 256, "height": 256}}, pixel=(x, y))
print(f"pixel ({x}, {y}): {len(probe['pixel_probe']['cells'])} contributing cells")

# %% Draw (when matplotlib is installed).
try:
    import matplotlib
    if len(sys.argv) > 1:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure")
    sys.exit(0)

# Only the part of the picture the volume covers, the same crop in every panel.
covered = np.argwhere((a["image"][..., 3] > 0.01) | (b["image"][..., 3] > 0.01))
(top, left), (bottom, right) = covered.min(axis=0) - 4, covered.max(axis=0) + 5
crop = (slice(max(top, 0), bottom), slice(max(left, 0), right))
extent = (crop[1].start - 0.5, crop[1].stop - 0.5, crop[0].stop - 0.5, crop[0].start - 0.5)

figure, axes = plt.subplots(1, 4, figsize=(16, 4.4))
for axis, (title, image) in zip(axes, [("ray casting, cell faces", a["image"]),
                                       ("coherent projection", b["image"])]):
    axis.imshow(np.clip(image[crop][..., :3], 0, 1), extent=extent)  # premultiplied colour over black
    axis.set_title(title)
difference = np.abs(a["image"] - b["image"])[..., :3].max(axis=2)[crop]
scale = np.percentile(difference[difference > 0], 99)
shown = axes[2].imshow(difference, cmap="magma", vmax=scale, extent=extent)
axes[2].set_title(f"|A - B|, scale to {scale:.3f} (max {difference.max():.3f})")
figure.colorbar(shown, ax=axes[2], fraction=0.046)
diverging = plt.get_cmap("RdBu_r").copy()
diverging.set_bad("black")  # not reached by one of the two
defined = np.abs(cells[np.isfinite(cells)])
limit = max(np.percentile(defined[defined > 0], 95), 1) if (defined > 0).any() else 1
shown = axes[3].imshow(cells[crop], cmap=diverging, vmin=-limit, vmax=limit, extent=extent)
axes[3].set_title(f"cells to a >= 0.3, A - B (extremes {np.nanmin(cells):g}, {np.nanmax(cells):g})")
figure.colorbar(shown, ax=axes[3], fraction=0.046)
axes[3].plot([x], [y], "+", color="lime", markersize=16, markeredgewidth=2)  # the probed pixel
for axis in axes:
    axis.set_xticks([])
    axis.set_yticks([])
figure.tight_layout()
if len(sys.argv) > 1:
    figure.savefig(sys.argv[1], dpi=80)
    print("wrote", sys.argv[1])
else:
    plt.show()
