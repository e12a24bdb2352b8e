#!/usr/bin/env python3
"""Checks that two study folders (`semiactive study --out A`, then `--out B`) hold the same results: every
run's metrics bit for bit, every table of the report (tables.json) but its step-time table and columns, and every front
sweep's results. What is measured with a clock (step times, wall times, load averages) is left out: it is
the machine's, not the study's.

    scripts/study-identity.py BEFORE AFTER      exit 0 when identical, 1 with the differences listed
"""
import csv
import json
import os
import sys

TIMED_METRICS = ("controller_time_",)
TIMED_COLUMNS = ("wall_time_s",)
TIMED_HEADERS = ("[us]", "run time [s]")  # the report's step-time columns and the limit's wall time


def load(path):
    with open(path) as f:
        return json.load(f)


def untimed(metrics):
    return {k: v for k, v in metrics.items() if not k.startswith(TIMED_METRICS)}


def differences(a, b, where, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if key not in a or key not in b:
                out.append("%s.%s: only in %s" % (where, key, "the first" if key in a else "the second"))
            else:
                differences(a[key], b[key], "%s.%s" % (where, key), out)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            differences(x, y, "%s[%d]" % (where, i), out)
    elif a != b:
        out.append("%s: %r != %r" % (where, a, b))


def untimed_tables(tables):
    """The report's tables without the step-time table and without the columns a clock measures (step times
    "... [us]", the limit's "run time [s]")."""
    tables.pop("timing", None)
    for t in tables.values():
        if isinstance(t, dict) and "headers" in t:
            keep = [i for i, h in enumerate(t["headers"]) if not any(m in h for m in TIMED_HEADERS)]
            t["headers"] = [t["headers"][i] for i in keep]
            t["rows"] = [[row[i] for i in keep] for row in t["rows"]]
    return tables


def sweep_rows(folder):
    with open(os.path.join(folder, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    keep = lambda k: not k.startswith(TIMED_METRICS) and k not in TIMED_COLUMNS
    return {r["run_id"]: {k: v for k, v in r.items() if keep(k)} for r in rows}


def compare(first, second):
    out = []
    ma, mb = load(os.path.join(first, "study.json")), load(os.path.join(second, "study.json"))
    runs_a = {(r["scenario"], r["controller"]): r for r in ma["runs"]}
    runs_b = {(r["scenario"], r["controller"]): r for r in mb["runs"]}
    differences(sorted(runs_a), sorted(runs_b), "runs", out)
    for key in sorted(set(runs_a) & set(runs_b)):
        a = untimed(load(os.path.join(first, runs_a[key]["json"]))["metrics"])
        b = untimed(load(os.path.join(second, runs_b[key]["json"]))["metrics"])
        differences(a, b, "%s/%s" % key, out)
    ta, tb = untimed_tables(load(os.path.join(first, "tables.json"))), untimed_tables(
        load(os.path.join(second, "tables.json")))
    differences(ta, tb, "tables", out)
    for sweep in ma.get("fronts") or []:
        differences(sweep_rows(os.path.join(first, sweep["dir"])), sweep_rows(os.path.join(second, sweep["dir"])),
                    sweep["dir"], out)
    return out, len(runs_a), sum(len(sweep_rows(os.path.join(first, s["dir"]))) for s in ma.get("fronts") or [])


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out, runs, sweep_runs = compare(argv[1], argv[2])
    if out:
        print("study-identity: %d difference(s):" % len(out))
        for line in out[:50]:
            print("  " + line)
        return 1
    print("study-identity: identical: %d runs (metrics bit for bit), the report's tables but timing, %d front "
          "sweep runs" % (runs, sweep_runs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
