#!/usr/bin/env python3
"""Comfort/handling fronts of a `semiactive sweep` output folder.

Usage: sweep_fronts.py OUT_DIR

Reads OUT_DIR/results.csv (one row per run) and OUT_DIR/sweep.json (the scenarios and the handling index
of each: roll_rms on bumps, tyre_load_rms_ratio on random roads) and draws OUT_DIR/fronts.png and .svg:
a panel per scenario, x the W_k-weighted RMS heave acceleration (comfort), y the handling index, a colour
per controller, every successful run a point, and each controller's Pareto-optimal points (no other run of
that controller is at least as good on both axes and better on one) joined by a line. Lower is better on
both axes. Failed runs (a non-empty error column) are counted in the panel's title, not drawn.
"""
import csv
import json
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COMFORT = "heave_acceleration_wk_rms"
LABELS = {
    "heave_acceleration_wk_rms": "W_k RMS heave acceleration [m/s²]",
    "roll_rms": "RMS roll [mrad]",
    "tyre_load_rms_ratio": "RMS dynamic tyre load / static [-]",
}
SCALE = {"roll_rms": 1e3}


def pareto_mask(points):
    """True for the points no other point dominates (both coordinates to be minimised)."""
    n = len(points)
    mask = np.ones(n, dtype=bool)
    for i in range(n):
        others = np.delete(points, i, axis=0)
        if len(others) == 0:
            continue
        dominated = np.all(others <= points[i], axis=1) & np.any(others < points[i], axis=1)
        mask[i] = not dominated.any()
    return mask


def read_results(out_dir):
    with open(os.path.join(out_dir, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    out_dir = argv[1]
    with open(os.path.join(out_dir, "sweep.json")) as f:
        manifest = json.load(f)
    rows = read_results(out_dir)
    scenarios = manifest["scenarios"]
    controllers = manifest["controllers"]
    colours = {c: plt.cm.tab10(i % 10) for i, c in enumerate(controllers)}

    columns = min(len(scenarios), 3)
    lines = math.ceil(len(scenarios) / columns)
    fig, axes = plt.subplots(lines, columns, figsize=(5.2 * columns, 4.2 * lines), squeeze=False)
    for panel, scenario in enumerate(scenarios):
        ax = axes[panel // columns][panel % columns]
        handling = scenario["handling"]
        scale = SCALE.get(handling, 1.0)
        mine = [r for r in rows if r["scenario_file"] == scenario["label"]]
        failed = sum(1 for r in mine if r["error"])
        for controller in controllers:
            ok = [r for r in mine if r["controller"] == controller and not r["error"]]
            if not ok:
                continue
            points = np.array([[float(r[COMFORT]), float(r[handling]) * scale] for r in ok])
            ax.scatter(points[:, 0], points[:, 1], s=14, alpha=0.45, color=colours[controller])
            front = points[pareto_mask(points)]
            front = front[np.argsort(front[:, 0])]
            ax.plot(front[:, 0], front[:, 1], "-o", ms=4, lw=1.4, color=colours[controller],
                    label=f"{controller} ({len(ok)} runs)")
        title = scenario["name"] + (f"  ({failed} failed runs)" if failed else "")
        ax.set_title(title)
        ax.set_xlabel(LABELS[COMFORT])
        ax.set_ylabel(LABELS.get(handling, handling))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for panel in range(len(scenarios), lines * columns):
        axes[panel // columns][panel % columns].axis("off")
    # On two lines when one panel is too narrow for the whole title.
    sep = ": " if columns > 1 else ":\n"
    fig.suptitle(f"sweep {manifest['name']}{sep}comfort / handling fronts (lower is better on both)")
    fig.tight_layout()
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, "fronts." + ext)
        fig.savefig(path, dpi=130)
        print("wrote " + path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
