#!/usr/bin/env python3
"""The tuning presets against the classic laws, from `semiactive sweep` results (docs/tuning.md).

    python3 python/preset_table.py out/tuning/slides-bumps out/tuning/iso-c-50kmh out/tuning/iso-a-100kmh

For each sweep folder (one scenario each): W_k RMS heave acceleration and the scenario's handling index
(sweep.json) of every classic law at its shipped settings and of lpv-mpc's presets with each road
preview, and for each classic law which preset matches or beats it on both (or by how much the best
preset misses). Markdown on stdout.
"""
import csv
import json
import sys
from pathlib import Path

CLASSIC = ["passive", "soft", "hard", "skyhook", "groundhook", "add", "sh-add"]
PRESETS = ["comfort", "balanced", "handling", "grip", "firm"]
PREVIEWS = ["none", "wheelbase", "look-ahead"]
SHIPPED_SH_ADD_ALPHA = 10.053096491487338  # rad/s, classic_laws.hpp
# (roll_weight, tyre_load_weight) of each preset: control/mpc_settings.cpp, tuning_preset().
SHIPPED_WEIGHTS = {"comfort": (0.01, 0.0), "balanced": (0.01, 0.1), "handling": (2.0, 1.0), "grip": (0.1, 0.03),
                   "firm": (0.1, 0.03)}


def load(folder):
    folder = Path(folder)
    meta = json.loads((folder / "sweep.json").read_text())
    handling = meta["scenarios"][0]["handling"]
    rows = list(csv.DictReader((folder / "results.csv").open()))
    return meta["scenarios"][0]["name"], handling, rows


def point(row, handling):
    return float(row["heave_acceleration_wk_rms"]), float(row[handling])


def main(folders):
    for folder in folders:
        name, handling, rows = load(folder)
        scale, unit = (1e3, "mrad") if handling == "roll_rms" else (1.0, "-")
        classic = {}
        for r in rows:
            c = r["controller"]
            if c in CLASSIC and c != "sh-add":
                classic[c] = point(r, handling)
            elif c == "sh-add" and abs(float(r["controllers.sh-add.alpha"]) - SHIPPED_SH_ADD_ALPHA) < 1e-9:
                classic[c] = point(r, handling)
        presets = {}
        for r in rows:
            if r["controller"] != "lpv-mpc":
                continue
            key = (r["controllers.lpv-mpc.tuning"], r["controllers.lpv-mpc.preview"])
            shipped = SHIPPED_WEIGHTS[key[0]]
            if (float(r["controllers.lpv-mpc.roll_weight"]), float(r["controllers.lpv-mpc.tyre_load_weight"])) == shipped:
                presets.setdefault(key, point(r, handling))
        if not presets:
            # A table without the presets would read as if they were not swept: stop instead.
            raise SystemExit(f"{folder}: no lpv-mpc run at a preset's shipped weights {SHIPPED_WEIGHTS}")
        print(f"### {name} (handling: {handling})\n")
        print(f"| controller | W_k RMS [m/s^2] | {handling} [{unit}] |")
        print("|---|---:|---:|")
        for c in CLASSIC:
            if c in classic:
                print(f"| {c} | {classic[c][0]:.4f} | {classic[c][1] * scale:.4g} |")
        for p in PREVIEWS:
            for t in PRESETS:
                if (t, p) in presets:
                    w, h = presets[(t, p)]
                    print(f"| lpv-mpc {t}, preview {p} | {w:.4f} | {h * scale:.4g} |")
        print()
        for p in PREVIEWS:
            cand = {t: presets[(t, p)] for t in PRESETS if (t, p) in presets}
            if not cand:
                continue
            verdicts = []
            for c in CLASSIC:
                if c not in classic:
                    continue
                cw, ch = classic[c]
                winners = [t for t, (w, h) in cand.items() if w <= cw and h <= ch]
                if winners:
                    verdicts.append(f"{c}: {'/'.join(winners)}")
                else:
                    # The preset nearest to dominating: the smallest of its two relative shortfalls' maximum.
                    best = min(cand.items(), key=lambda kv: max(kv[1][0] / cw - 1, kv[1][1] / ch - 1))
                    t, (w, h) = best
                    verdicts.append(f"{c}: **none** (nearest {t}: W_k {100 * (w / cw - 1):+.1f} %, "
                                    f"handling {100 * (h / ch - 1):+.1f} %)")
            dominated_by = [c for c in classic if ("balanced", p) in presets and
                            classic[c][0] <= presets[("balanced", p)][0] and classic[c][1] <= presets[("balanced", p)][1]
                            and classic[c] != presets[("balanced", p)]]
            print(f"- preview {p}: matched or beaten by a preset on both: " + "; ".join(verdicts) +
                  f". Balanced dominated by: {', '.join(dominated_by) if dominated_by else 'none'}.")
        gains = []
        for t in PRESETS:
            if (t, "none") in presets and (t, "look-ahead") in presets:
                (w0, h0), (w1, h1) = presets[(t, "none")], presets[(t, "look-ahead")]
                gains.append(f"{t} W_k {100 * (w1 / w0 - 1):+.1f} %, {handling} {100 * (h1 / h0 - 1):+.1f} %")
        if gains:
            print("- look-ahead preview against none: " + "; ".join(gains) + ".")
        print()


if __name__ == "__main__":
    main(sys.argv[1:])
