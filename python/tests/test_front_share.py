"""python/front_share.py: a law's front along its tyre-load weight interpolated at passive's tyre load, and
the share of the gap to the limit, on a sweep and a limit written here (numbers worked out by hand)."""

import csv
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def write_sweep(folder, rows):
    folder.mkdir(parents=True)
    keys = ["run", "scenario", "scenario.duration", "controller", "controllers.nmpc.tyre_load_weight",
            "heave_acceleration_wk_rms", "tyre_load_rms_ratio", "error"]
    with (folder / "results.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        for i, r in enumerate(rows):
            w.writerow({"run": i, "scenario": "road", "scenario.duration": 10.0, "error": "", **r})


def write_limit(folder, wk, tyre, weighting="wk", duration=10.0):
    (folder / "road").mkdir(parents=True)
    (folder / "road" / "limit.json").write_text(json.dumps({
        "duration": duration, "objective": {"comfort_weighting": weighting},
        "metrics": {"heave_acceleration_wk_rms": wk, "tyre_load_rms_ratio": tyre}}))


def run(*args):
    return subprocess.run([sys.executable, str(ROOT / "python" / "front_share.py"), *map(str, args)],
                          capture_output=True, text=True, timeout=60)


def test_interpolates_the_front_at_passives_tyre_load_and_gives_the_share(tmp_path):
    # passive 0.40 at 0.20; the limit 0.20 at the same: the gap is 0.20. The front passes 0.30 at 0.22 and
    # 0.34 at 0.18: at 0.20 it is 0.32, 40 % of the gap.
    write_sweep(tmp_path / "sweep", [
        {"controller": "passive", "controllers.nmpc.tyre_load_weight": "",
         "heave_acceleration_wk_rms": 0.40, "tyre_load_rms_ratio": 0.20},
        {"controller": "nmpc", "controllers.nmpc.tyre_load_weight": 1.0,
         "heave_acceleration_wk_rms": 0.30, "tyre_load_rms_ratio": 0.22},
        {"controller": "nmpc", "controllers.nmpc.tyre_load_weight": 3.0,
         "heave_acceleration_wk_rms": 0.34, "tyre_load_rms_ratio": 0.18}])
    write_limit(tmp_path / "limits", 0.20, 0.2005)
    done = run(tmp_path / "sweep", "--limits", tmp_path / "limits")
    assert done.returncode == 0, done.stderr
    assert "limit 0.2000" in done.stdout
    nmpc = [line for line in done.stdout.splitlines() if line.startswith("| nmpc")]
    assert len(nmpc) == 1
    assert "0.3200 (40.0 %)" in nmpc[0]
    assert "[1.0] 0.3000 / 0.2200 (50 %)" in nmpc[0]


def test_refuses_a_limit_that_is_not_the_wk_limit_at_passives_road_holding(tmp_path):
    write_sweep(tmp_path / "sweep", [
        {"controller": "passive", "controllers.nmpc.tyre_load_weight": "",
         "heave_acceleration_wk_rms": 0.40, "tyre_load_rms_ratio": 0.20}])
    write_limit(tmp_path / "flat", 0.20, 0.20, weighting="flat")
    assert "not the W_k limit" in run(tmp_path / "sweep", "--limits", tmp_path / "flat").stderr
    write_limit(tmp_path / "loose", 0.20, 0.25)
    assert "is not passive's" in run(tmp_path / "sweep", "--limits", tmp_path / "loose").stderr
