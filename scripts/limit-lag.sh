#!/usr/bin/env bash
# The limit of each study scenario with and without the valve lag, and the share of the gap each law of the
# study closes against both (docs/limit.md, "The study's limits, with and without the valve lag").
#
#   scripts/limit-lag.sh [BUILD_DIR] [STUDY_OUT]     (defaults build, out/study)
#
# With the lag: the study's own limits (STUDY_OUT/limit/<scenario>/, from `semiactive study`). Without it:
# each scenario file of the study copied with its vehicle's damper.time_constant = 0 and the study's duration,
# its limit front run with the study's [limit] settings into out/limit-lag-free/<scenario>/. Prints the two
# markdown tables. LIMIT_LAG_SKIP_RUN=1: only the tables, from the runs already in out/limit-lag-free.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
study="${2:-$root/out/study}"
cli="$build/bin/semiactive"
out="$root/out/limit-lag-free"
[[ -f "$study/study.json" ]] || { echo "limit-lag: no $study/study.json (run semiactive study first)" >&2; exit 1; }
mkdir -p "$out"
# scenario file, duration, [limit] settings: from the study's manifest.
python3 - "$study/study.json" "$out" "$root" <<'PY' > "$out/runs.txt"
import json, pathlib, re, sys
manifest = json.loads(pathlib.Path(sys.argv[1]).read_text())
out, root = pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
files = {s["name"]: s for s in manifest["scenarios"]}
for e in manifest["limit"]["scenarios"]:
    sc = files[e["scenario"]]
    source = root / "data" / "study" / pathlib.Path(sc["file"]).name
    text = source.read_text()
    vehicle = (source.parent / re.search(r'^vehicle = "([^"]+)"', text, re.M).group(1)).resolve()
    lag_free = re.sub(r"^time_constant = .*$", "time_constant = 0.0", vehicle.read_text(), flags=re.M)
    (out / ("vehicle-" + vehicle.name)).write_text(lag_free)
    text = re.sub(r'^vehicle = "[^"]+"', 'vehicle = "%s"' % (out / ("vehicle-" + vehicle.name)), text, flags=re.M)
    text = re.sub(r"^duration = .*$", "duration = %r" % e["duration_s"], text, flags=re.M)
    (out / (e["scenario"] + ".toml")).write_text(text)
    starts = [s for s in e["starts"] if s != "passive"]
    print(e["scenario"], e["points"], e["max_iterations"], e["refined_starts"], e["comfort_weighting"], ",".join(starts))
PY
while read -r name points iterations refined weighting starts; do
  [[ "${LIMIT_LAG_SKIP_RUN:-0}" == 1 ]] && continue
  /usr/bin/time -f "%e %U %S" -o "$out/$name.time" "$cli" limit --scenario "$out/$name.toml" --front "$points" \
    --max-iterations "$iterations" --refined-starts "$refined" --comfort-weighting "$weighting" \
    --starts "$starts" --out "$out/$name" >"$out/$name.log" 2>&1
done <"$out/runs.txt"

python3 - "$study" "$out" <<'PY'
import json, pathlib, sys
study, lag_free = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
manifest = json.loads((study / "study.json").read_text())
runs = {(r["scenario"], r["controller"]): json.loads((study / r["json"]).read_text())["metrics"] for r in manifest["runs"]}
laws = manifest["study"]["controllers"]

def at_passive(lim, front):
    key = lim["objective"]["comfort_metric"]
    at = front["at_passive_road_holding"][key]
    if at is not None:
        return at, ""
    if all(p["tyre_load_rms_ratio"] <= lim["passive"]["tyre_load_rms_ratio"] for p in front["points"]):
        return lim["metrics"][key], " (bound)"
    return None, ""

rows, shares = [], {}
for e in manifest["limit"]["scenarios"]:
    n = e["scenario"]
    lim = json.loads((study / e["json"]).read_text())
    front = json.loads((study / e["front_json"]).read_text())
    lim0 = json.loads((lag_free / n / "limit.json").read_text())
    front0 = json.loads((lag_free / n / "front.json").read_text())
    wall, user, system = (float(v) for v in (lag_free / (n + ".time")).read_text().split()[-3:])
    key = lim["objective"]["comfort_metric"]
    p = lim["passive"][key]
    (a, b), (a0, b0) = at_passive(lim, front), at_passive(lim0, front0)
    if a is None or a0 is None:
        rows.append(f"| {n} | {e['duration_s']:g} s | {p:.4f} | front does not reach passive's road holding | | | |")
        continue
    rows.append(f"| {n} | {e['duration_s']:g} s | {p:.4f} / {lim['passive']['tyre_load_rms_ratio']:.4f} | "
                f"{a:.4f}, {100 * (a / p - 1):+.1f} %{b} | {a0:.4f}, {100 * (a0 / p - 1):+.1f} %{b0} | "
                f"{e['wall_time_s']:.0f} s | {wall:.0f} s / {user + system:.0f} s |")
    shares[n] = {law: ((p - runs[(n, law)][key]) / (p - a), (p - runs[(n, law)][key]) / (p - a0),
                       runs[(n, law)]["tyre_load_rms_ratio"]) for law in laws if (n, law) in runs}
print("| scenario | run | passive comfort / tyre ratio | limit, with the lag | limit, no lag | limit run with lag (wall) | without (wall / CPU) |")
print("|---|---|---|---:|---:|---:|---:|")
print("\n".join(rows))
print()
names = list(shares)
print("| law | " + " | ".join(names) + " |")
print("|---|" + "---:|" * len(names))
for law in laws:
    cells = []
    for n in names:
        v = shares[n].get(law)
        cells.append("not run" if v is None else f"{100 * v[0]:.0f} % / {100 * v[1]:.0f} % ({v[2]:.3f})")
    print(f"| {law} | " + " | ".join(cells) + " |")
PY
