"""The Dask driver of ``semiactive sweep --executor dask`` (started by the command, which reads its
stdout): runs the sweep's runs listed in TASKS (JSON: sweep_file, indices) on a Dask cluster, one task per
run, and prints one JSON line per finished run (index, scenario_name, metrics, wall_time_s, error) as it
finishes; the command writes the rows of DIR/results.csv. Progress (tqdm) on stderr when it is a terminal.

    python3 -m semiactive.dask_driver TASKS [--scheduler tcp://HOST:PORT] [--workers N]

Without --scheduler, a LocalCluster of N single-threaded worker processes on this machine.
"""

import argparse
import json
import signal
import sys

from semiactive import sweep_executors as executors


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tasks", help="JSON file: {sweep_file, indices}")
    parser.add_argument("--scheduler", help="address of the Dask scheduler (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: CPUs)")
    args = parser.parse_args()
    # The command stops the driver with SIGTERM (on an error, or when it is interrupted): exit through the
    # finally clauses, so that a LocalCluster's worker processes are stopped too.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    with open(args.tasks, encoding="utf-8") as f:
        tasks = json.load(f)

    client = None
    if args.scheduler:
        from distributed import Client
        client = Client(args.scheduler, timeout="30s")

    def report(result):
        metrics = result["metrics"]
        line = {"index": result["index"], "scenario_name": result["scenario_name"],
                "metrics": json.loads(metrics) if metrics is not None else None,
                "wall_time_s": result["wall_time_s"], "error": result["error"]}
        # Python writes floats in the shortest form that reads back the same: the C++ side gets the bits.
        sys.stdout.write(json.dumps(line, allow_nan=True) + "\n")
        sys.stdout.flush()

    execute, _ = executors.dask_executor(tasks["sweep_file"], client, args.workers)
    try:
        execute(tasks["indices"], report)
    finally:
        if client is not None:
            client.close()


if __name__ == "__main__":
    main()
