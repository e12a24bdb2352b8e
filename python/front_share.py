#!/usr/bin/env python3
"""Each law's W_k along its road-holding weight, at passive's road holding, and the share of the gap from
passive to the clairvoyant limit it closes (docs/mpc.md), from `semiactive sweep` and `semiactive study`
output.

Usage: front_share.py SWEEP_DIR [SWEEP_DIR ...] --limits LIMIT_DIR

SWEEP_DIR/results.csv holds one scenario's runs, a passive run among them. The runs of a controller that
differ only in its `tyre_load_weight` form its front; each front is interpolated linearly in the RMS
tyre load ratio at passive's value (passive's road holding; "-" where the front does not reach it).
LIMIT_DIR/<scenario>/limit.json is the limit of the same scenario and duration at passive's road holding
with the W_k objective:

    semiactive limit --scenario data/study/<scenario>.toml --duration D --match-passive --out LIMIT_DIR/<scenario>

The share of a point is (W_k passive - W_k) / (W_k passive - W_k limit). Every run's own point and share
are printed too. Markdown on stdout.
"""
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

COMFORT = "heave_acceleration_wk_rms"
HOLDING = "tyre_load_rms_ratio"


def interpolate(points, at):
    """y at x = at on the polyline through (x, y) sorted by x; None outside it."""
    points = sorted(points)
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        if x0 <= at <= x1 and x1 > x0:
            return y0 + (y1 - y0) * (at - x0) / (x1 - x0)
    return None


def limit_at(folder, scenario, duration, holding):
    path = Path(folder) / scenario / "limit.json"
    limit = json.loads(path.open().read())
    if limit["objective"]["comfort_weighting"] != "wk" or abs(limit["duration"] - duration) > 1e-9:
        raise SystemExit(f"{path}: not the W_k limit of a {duration} s run")
    m = limit["metrics"]
    if m[HOLDING] > holding * 1.01:
        raise SystemExit(f"{path}: its tyre load {m[HOLDING]:.4g} is not passive's {holding:.4g}")
    return m[COMFORT]


def settings_of(row):
    """The run's own settings (its controller's keys and the scenario's), the weight apart."""
    c = row["controller"]
    keys = [k for k in row if (k.startswith(f"controllers.{c}.") or k.split(".")[0] in ("control", "preview"))]
    weight = row.get(f"controllers.{c}.tyre_load_weight", "")
    rest = tuple((k.split(".", 2)[-1] if k.startswith("controllers.") else k, row[k])
                 for k in keys if row[k] != "" and not k.endswith(".tyre_load_weight"))
    return rest, weight


def main(argv):
    if "--limits" not in argv:
        raise SystemExit(__doc__)
    i = argv.index("--limits")
    folders, limits = argv[:i], argv[i + 1]
    for folder in folders:
        rows = [r for r in csv.DictReader((Path(folder) / "results.csv").open()) if not r.get("error")]
        scenario = rows[0]["scenario"]
        passive = [r for r in rows if r["controller"] == "passive"]
        if not passive:
            raise SystemExit(f"{folder}: no passive run")
        wp, hp = float(passive[0][COMFORT]), float(passive[0][HOLDING])
        wl = limit_at(limits, scenario, float(rows[0]["scenario.duration"]), hp)
        share = lambda w: 100.0 * (wp - w) / (wp - wl)  # noqa: E731
        print(f"### {scenario}: passive W_k {wp:.4f} at tyre load {hp:.4f}; limit {wl:.4f} at the same\n")
        print("| controller | settings | W_k / tyre load (share) at each tyre_load_weight | at passive's tyre load |")
        print("|---|---|---|---|")
        fronts = defaultdict(list)
        for r in rows:
            rest, weight = settings_of(r)
            fronts[(r["controller"], rest)].append((weight, float(r[COMFORT]), float(r[HOLDING])))
        for (controller, rest), points in fronts.items():
            points.sort(key=lambda p: p[2])
            each = "; ".join(f"{'[' + w + '] ' if w else ''}{c:.4f} / {h:.4f} ({share(c):.0f} %)" for w, c, h in points)
            at = interpolate([(h, c) for _, c, h in points], hp) if len(points) > 1 else None
            where = f"{at:.4f} ({share(at):.1f} %)" if at is not None else "-"
            print(f"| {controller} | {' '.join(f'{k}={v}' for k, v in rest)} | {each} | {where} |")
        print()


if __name__ == "__main__":
    main(sys.argv[1:])
