#!/usr/bin/env python3
"""Measures the closed-loop runs per second of `semiactive sweep` on this machine: the threads executor
(the command, 1 and 2 threads), Dask (a LocalCluster of 1 and 2 single-threaded worker processes, started
once and reused, as a standing cluster would be), the per-task overhead of Dask, and the runs and run
times of the study's tuning sweeps (data/sweeps/tuning-*.toml), from which BENCHMARKS.md works out what a
cluster of many machines would do. Each figure is measured --repeats times (the machine may be shared:
the load average is printed with each).

    PYTHONPATH=build/python /usr/bin/python3 scripts/sweep-throughput.py [--repeats 3] [--build build]
        [--out out/sweep-throughput] [--no-tuning]

Prints a Markdown report on stdout (progress on stderr) and writes it to OUT/report.md.
"""

import argparse
import csv
import os
import pathlib
import re
import shutil
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]


def log(*args):
    print(*args, file=sys.stderr, flush=True)


def load():
    return "%.1f" % os.getloadavg()[0]


def cpu():
    """The CPU model and counts, from lscpu."""
    text = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    fields = dict(line.split(":", 1) for line in text.splitlines() if ":" in line)
    get = lambda k: fields.get(k, "?").strip()
    return (f"{get('Model name')}, {get('CPU(s)')} logical CPUs ({get('Thread(s) per core')} thread(s) per "
            f"core, {get('Core(s) per socket')} core(s) per socket), {os.cpu_count()} usable here")


def write_sweep(folder, name, text):
    path = folder / f"{name}.toml"
    path.write_text(text)
    return path


def cli_threads(cli, spec, out, jobs):
    """`semiactive sweep` on threads: the execution time it prints ("N runs in T s")."""
    shutil.rmtree(out, ignore_errors=True)
    done = subprocess.run([cli, "sweep", "--config", str(spec), "--out", str(out), "--jobs", str(jobs)],
                          capture_output=True, text=True, check=True)
    match = re.search(r"(\d+) runs in ([0-9.]+) s \((\d+) failed", done.stdout)
    runs, seconds, failed = int(match.group(1)), float(match.group(2)), int(match.group(3))
    assert failed == 0, done.stdout
    return runs, seconds


def dask_sweep(semiactive, client, spec, out):
    """semiactive.sweep on a running cluster: the execution time (the set-up checks before it excluded,
    as for the command)."""
    shutil.rmtree(out, ignore_errors=True)
    summary = semiactive.sweep(str(spec), str(out), client=client, progress=False)
    assert summary["failed"] == 0, summary
    return summary["done"], summary["wall_time_s"]


def run_times(results):
    """The runs' own wall times (the results' wall_time_s column) [s]."""
    with open(results, newline="") as f:
        return [float(row["wall_time_s"]) for row in csv.DictReader(f)]


def spread(values, fmt="%.2f"):
    """median (min-max) of the repeats."""
    values = sorted(values)
    if len(values) == 1:
        return fmt % values[0]
    return f"{fmt % statistics.median(values)} ({fmt % values[0]}-{fmt % values[-1]})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--build", default=str(ROOT / "build"))
    parser.add_argument("--out", default=str(ROOT / "out" / "sweep-throughput"))
    parser.add_argument("--samples", type=int, default=16, help="Monte Carlo samples of the workload (x3 runs)")
    parser.add_argument("--tiny", type=int, default=200, help="one-period runs for the per-task overhead")
    parser.add_argument("--no-tuning", action="store_true", help="skip timing the tuning sweeps")
    args = parser.parse_args()

    import semiactive
    from distributed import Client, LocalCluster

    cli = str(pathlib.Path(args.build) / "bin" / "semiactive")
    out = pathlib.Path(args.out)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    scenario = ROOT / "data" / "scenarios" / "iso-c-50kmh-payload.toml"
    example = (ROOT / "data" / "sweeps" / "example.toml").read_text()
    # The workload: the example sweep (4 s runs: passive, sh-add, lpv-mpc) with more samples.
    workload = write_sweep(out, "workload", example.replace(
        '"../scenarios/iso-c-50kmh-payload.toml"', f'"{scenario}"').replace(
        "samples = 8", f"samples = {args.samples}"))
    # The per-task overhead: runs of one control period of the passive car (almost no work per task).
    tiny = write_sweep(out, "tiny", f"""
[sweep]
scenarios = ["{scenario}"]
controllers = ["passive"]
[grid]
"scenario.duration" = [0.005]
"sensors.seed" = {list(range(1, args.tiny + 1))}
""")

    report = ["# Sweep throughput", "", f"CPU: {cpu()}.", f"Load average at the start: {load()}.", ""]
    rows = []

    def measure(label, workers, fn):
        rates, loads = [], []
        for r in range(args.repeats):
            runs, seconds = fn(r)
            rates.append(runs / seconds)
            loads.append(float(load()))
            log(f"{label} x{workers} #{r + 1}: {runs} runs in {seconds:.2f} s = {runs / seconds:.2f} runs/s "
                f"(load {loads[-1]:.1f})")
        return runs, rates, loads

    times = {}
    for jobs in (1, 2):
        runs, rates, loads = measure("threads", jobs, lambda r: cli_threads(cli, workload, out / "threads", jobs))
        times[("threads", jobs)] = run_times(out / "threads" / "results.csv")
        rows.append(("threads (`semiactive sweep --jobs %d`)" % jobs, jobs, runs, rates, loads))
        if jobs == 1:
            tiny_runs, tiny_rates, _ = measure("threads tiny", 1, lambda r: cli_threads(cli, tiny, out / "tiny", 1))
            times[("tiny-threads", 1)] = [tiny_runs / x for x in tiny_rates]

    startup, warmup = {}, {}
    for workers in (1, 2):
        start = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
        startup[workers] = time.perf_counter() - start
        # The first task of each worker imports the module and expands the sweep file: timed apart.
        start = time.perf_counter()
        dask_sweep(semiactive, client, workload, out / "dask-first")
        first = time.perf_counter() - start
        log(f"dask x{workers}: LocalCluster started in {startup[workers]:.2f} s, first sweep {first:.2f} s")
        runs, rates, loads = measure("dask", workers, lambda r: dask_sweep(semiactive, client, workload, out / "dask"))
        # What the first sweep on fresh workers costs more than the next ones (each worker imports the module
        # and expands the sweep file once); the set-up checks are in both.
        warmup[workers] = max(0.0, first - runs / statistics.median(rates))
        rows.append((f"Dask, LocalCluster of {workers} worker process(es), reused", workers, runs, rates, loads))
        if workers == 1:
            tiny_runs, tiny_rates, _ = measure("dask tiny", 1, lambda r: dask_sweep(semiactive, client, tiny,
                                                                                      out / "tiny-dask"))
            times[("tiny-dask", 1)] = [tiny_runs / x for x in tiny_rates]
            # A task that does nothing: the scheduler's and the worker's round trip alone.
            noop = []
            for r in range(args.repeats):
                start = time.perf_counter()
                futures = client.map(abs, range(-args.tiny, 0), pure=False)
                client.gather(futures)
                noop.append((time.perf_counter() - start) / args.tiny)
            times["noop"] = noop
        client.close()
        cluster.close()

    report += ["## Closed-loop runs per second", "",
               f"Workload: data/sweeps/example.toml with samples = {args.samples} ({rows[0][2]} runs of 4 s of the "
               "class C road at 50 km/h, ER damper, observer, noisy sensors; passive, sh-add and lpv-mpc "
               "in equal numbers); execution time of the runs (the set-up checks of every run before it "
               f"excluded); median (min-max) of {args.repeats} repeats.", "",
               "| executor | workers | runs | runs/s | load average during |", "|---|---|---|---|---|"]
    for label, workers, runs, rates, loads in rows:
        report.append(f"| {label} | {workers} | {runs} | {spread(rates)} | {spread(loads, '%.1f')} |")
    own = times[("threads", 1)]
    report += ["", f"The runs' own times (threads, 1 job): mean {statistics.mean(own):.3f} s, "
               f"longest {max(own):.3f} s, sum {sum(own):.2f} s.",
               f"Starting a LocalCluster: {startup[1]:.2f} s (1 worker), {startup[2]:.2f} s (2 workers); the first "
               f"sweep on fresh workers took {warmup[1]:.2f} s (1 worker), {warmup[2]:.2f} s (2 workers) more than "
               "the median of the next ones (each worker imports the module and expands the sweep file once).", ""]

    tiny_threads = times[("tiny-threads", 1)]
    tiny_dask = times[("tiny-dask", 1)]
    per_task = [(d - t) / args.tiny for d in tiny_dask for t in tiny_threads]  # every pair of repeats
    report += ["## Per-task overhead of Dask", "",
               f"{args.tiny} runs of one control period (passive car: almost no work per task), one worker "
               "against one thread:", "",
               f"- threads, 1 job: {spread(tiny_threads)} s for the {args.tiny} runs",
               f"- Dask, 1 worker: {spread(tiny_dask)} s",
               f"- overhead per task ((Dask - threads) / runs, every pair of repeats): "
               f"{spread([1e3 * x for x in per_task], '%.1f')} ms",
               f"- a task that does nothing (`client.map(abs, ...)`): {spread([1e3 * x for x in times['noop']], '%.2f')} "
               "ms per task", ""]

    if not args.no_tuning:
        report += ["## The study's tuning sweeps", "", "| sweep | runs | sum of run times [s] | mean [s] | longest [s] | "
                   "wall on 2 threads [s] |", "|---|---|---|---|---|---|"]
        total_runs, total_time, longest = 0, 0.0, 0.0
        for spec in sorted((ROOT / "data" / "sweeps").glob("tuning-*.toml")):
            runs, seconds = cli_threads(cli, spec, out / spec.stem, 2)
            t = run_times(out / spec.stem / "results.csv")
            total_runs += runs
            total_time += sum(t)
            longest = max(longest, max(t))
            log(f"{spec.name}: {runs} runs in {seconds:.1f} s on 2 threads (sum of runs {sum(t):.1f} s)")
            report.append(f"| {spec.name} | {runs} | {sum(t):.1f} | {statistics.mean(t):.3f} | {max(t):.3f} | "
                          f"{seconds:.1f} |")
        report += [f"| all | {total_runs} | {total_time:.1f} | {total_time / total_runs:.3f} | {longest:.3f} | |", ""]
        # On paper: M machines of this one's cores, one single-threaded worker per core, a standing cluster
        # (its start not counted), the scheduler handing out the tasks one after the other at the measured
        # per-task overhead (an upper bound: it was measured with scheduler, worker and client sharing these
        # two loaded cores), the first-sweep warm-up of each worker, and the runs' times as measured here.
        cores = os.cpu_count()
        overhead = statistics.median(per_task)
        report += ["## On paper: the tuning sweeps on a cluster", "",
                   f"T = warm-up + max(sum of run times / workers, longest run) + runs x per-task overhead, with "
                   f"{cores} single-threaded workers per machine, the warm-up {warmup[2]:.2f} s, the per-task "
                   f"overhead {1e3 * overhead:.1f} ms (both measured above) and the run times of the table above:", "",
                   "| sweep | runs | machines | workers | T [s] | this machine, 2 threads [s] |", "|---|---|---|---|---|---|"]
        for label, factor in (("the tuning sweeps", 1), ("x 100 Monte Carlo road seeds", 100)):
            runs, busy = total_runs * factor, total_time * factor
            for machines in (1, 100):
                workers = machines * cores
                t = warmup[2] + max(busy / workers, longest) + runs * overhead
                report.append(f"| {label} | {runs} | {machines} | {workers} | {t:.0f} | {busy / cores:.0f} |")
        report.append("")
    report.append(f"Load average at the end: {load()}.")
    text = "\n".join(report) + "\n"
    (out / "report.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
