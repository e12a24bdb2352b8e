#!/usr/bin/env python3
"""Soak test: every controller through every fault class of a scenario's [[fault]] tables.

Writes one scenario per fault class (and one with all of them at once) from the shipped scenarios, with
the Kalman filter on noisy sensors (so that the sensor faults reach the controllers), runs
`semiactive compare` on each with every controller, and checks every run: exit status 0 (no NaN in the
results), no command outside [c_min, c_max] or not finite. Prints the totals: control steps, runs, faults,
commands outside, estimator resets, fallback steps.

  scripts/soak.py CLI OUT [--seconds S] [--controllers a,b,...] [--skip a,b,...] [--min-steps N]

--seconds: the length of each run (faults from 20 % to 70 % of it); --min-steps: fail unless at least that
many control steps were run.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

FAULTS = {
    "dropout-nan": ['type = "sensor-dropout"', 'sensor = "all"'],
    "dropout-held": ['type = "sensor-dropout"', "sensor = 4", "hold = true"],
    "stuck-sensor": ['type = "sensor-stuck"', "sensor = 0"],
    "spikes": ['type = "sensor-spikes"', "sensor = 1", "amplitude = 50.0", "rate = 20.0"],
    "bias-drift": ['type = "sensor-drift"', "sensor = 5", "drift = 0.02"],
    "damper-stuck-min": ['type = "damper-stuck"', 'corner = "fl"', 'at = "c_min"'],
    "damper-stuck-max": ['type = "damper-stuck"', 'corner = "rr"', 'at = "c_max"'],
    "slow-valve": ['type = "damper-slow"', 'corner = "rl"', "slowdown = 10.0"],
    "payload-plus30": ['type = "payload"', "mass_change = 0.3", "cog_shift = 0.1"],
    "payload-minus30": ['type = "payload"', "mass_change = -0.3", "cog_shift = -0.1"],
    "delay": ['type = "delay"'],
}
WHOLE_RUN = {"payload-plus30", "payload-minus30"}


def fault_table(name, lines, seconds):
    window = [] if name in WHOLE_RUN else [f"start = {0.2 * seconds}", f"end = {0.7 * seconds}"]
    return "[[fault]]\n" + "\n".join(lines + window) + "\n"


def scenario_text(base, name, faults, seconds, data):
    text = base.read_text()
    text = re.sub(r'name = "[^"]*"', f'name = "{name}"', text, count=1)
    text = re.sub(r"duration = [0-9.]+", f"duration = {seconds}", text, count=1)
    text = text.replace('"../vehicles/', f'"{data}/vehicles/').replace('"../roads/', f'"{data}/roads/')
    text = re.sub(r'estimation = "[^"]*"', 'estimation = "observer"\nobserver = "kalman"', text, count=1)
    text = re.sub(r"\[sensors\][^\[]*", "", text)
    text += "\n[sensors]\nacceleration_noise = 0.05\nposition_noise = 0.0005\nseed = 3\n"
    return text + "".join(faults)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("cli")
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--controllers", default="", help="comma-separated (default: every controller)")
    parser.add_argument("--skip", default="", help="comma-separated controllers left out")
    parser.add_argument("--min-steps", type=int, default=0)
    parser.add_argument("--data", type=pathlib.Path, default=pathlib.Path(__file__).resolve().parent.parent / "data")
    a = parser.parse_args()
    data = a.data.resolve()
    controllers = a.controllers
    if not controllers:
        listing = subprocess.run([a.cli, "list"], capture_output=True, text=True, check=True).stdout
        lines = listing.split("Controllers:\n", 1)[1].splitlines()
        skip = set(a.skip.split(","))
        controllers = ",".join(n for n in (line.split()[0] for line in lines if line.strip()) if n not in skip)
    a.out.mkdir(parents=True, exist_ok=True)
    cases = {name: [fault_table(name, lines, a.seconds)] for name, lines in FAULTS.items()}
    cases["all-faults"] = [fault_table(n, l, a.seconds) for n, l in FAULTS.items() if n != "payload-minus30"]
    totals = {"runs": 0, "steps": 0, "commands_outside_bounds": 0, "estimator_resets": 0, "fallback_steps": 0}
    failures = []
    for base_name in ["slides-bumps", "iso-c-50kmh"]:
        base = data / "scenarios" / f"{base_name}.toml"
        for case, faults in cases.items():
            name = f"soak-{base_name}-{case}"
            file = a.out / f"{name}.toml"
            file.write_text(scenario_text(base, name, faults, a.seconds, data))
            run = subprocess.run([a.cli, "compare", "--scenario", str(file), "--controllers", controllers,
                                  "--out", str(a.out / name)], capture_output=True, text=True)
            if run.returncode != 0:
                failures.append(f"{name}: exit {run.returncode}: {run.stderr.strip()[-400:]}")
                continue
            metrics = json.loads((a.out / name / "comparison.json").read_text())["metrics"]
            for controller, m in metrics.items():
                totals["runs"] += 1
                totals["steps"] += int(m["steps"])
                for key in ("commands_outside_bounds", "estimator_resets", "fallback_steps"):
                    totals[key] += int(m.get(key, 0))
                if m["commands_outside_bounds"] != 0:
                    failures.append(f"{name} / {controller}: {m['commands_outside_bounds']} commands outside")
    totals["fault_classes"] = len(FAULTS)
    totals["scenarios"] = 2 * len(cases)
    totals["failures"] = len(failures)
    print(json.dumps(totals, indent=2))
    for f in failures:
        print("FAILED:", f, file=sys.stderr)
    if totals["steps"] < a.min_steps:
        print(f"FAILED: {totals['steps']} control steps, fewer than {a.min_steps}", file=sys.stderr)
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
