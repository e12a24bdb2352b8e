"""semiactive: real-time control of the four semi-active dampers of a car, from Python.

The functions call the C++ library (the extension ``semiactive._core``); what they return is what the
``semiactive`` command writes for the same input. Errors of the library (a bad file, key or value) are
``ValueError`` with the message "file: key: reason".

    import semiactive
    scenario = semiactive.load_scenario("data/study/slides-bumps.toml", {"scenario.duration": 2.0})
    result = semiactive.simulate(scenario, "lpv-mpc")
    result.metrics["heave_acceleration_wk_rms"], result.log.to_pandas()
"""

import copy as _copy
import json as _json
import os as _os

import numpy as _np

from . import _install


def _use_installed_data():
    """An installed package reads the data installed beside it (share/semiactive/data of its prefix)
    unless SEMIACTIVE_DATA_DIR says otherwise: the library looks there through that variable, and so do
    the processes this one starts (Dask workers)."""
    if _install.DATA_FROM_MODULE is None or _os.environ.get("SEMIACTIVE_DATA_DIR"):
        return
    data = _os.path.normpath(_os.path.join(_os.path.dirname(_os.path.realpath(__file__)), _install.DATA_FROM_MODULE))
    if _os.path.isdir(data):
        _os.environ["SEMIACTIVE_DATA_DIR"] = data


_use_installed_data()

from . import _core  # noqa: E402
from ._core import AxleParameters, DamperParameters, Scenario, SweepPlan, Vehicle, load_scenario  # noqa: E402
from ._core import log_columns  # noqa: E402

__all__ = [
    "AxleParameters", "DamperParameters", "Log", "Scenario", "SimulationResult", "SweepPlan", "Vehicle",
    "controllers", "design_observer", "limit", "load_scenario", "log_columns", "model", "simulate", "solve_qp", "sweep",
]


def _vehicle_replace(self, changes=None, **keyword_changes):
    """A copy of the vehicle with changed values: ``v.replace(sprung_mass=1600)`` or, for the axles and the
    damper, dotted keys ``v.replace({"front.spring_stiffness": 3.2e4, "damper.c_max": 4000})``. The copy is
    checked (ValueError naming the field when a value is not physical)."""
    out = _copy.copy(self)
    items = dict(changes or {})
    items.update(keyword_changes)
    for key, value in items.items():
        target = out
        *parents, name = key.split(".")
        for parent in parents:
            target = getattr(target, parent)
        if not hasattr(target, name):
            raise ValueError(f"vehicle: {key}: unknown parameter")
        setattr(target, name, value)
        # An axle or damper attribute is returned by value: write the changed part back.
        if parents:
            holder = out
            for parent in parents[:-1]:
                holder = getattr(holder, parent)
            setattr(holder, parents[-1], target)
    out.validate()
    return out


Vehicle.replace = _vehicle_replace


def model(vehicle, ts=None, measurements="slides"):
    """The linear full-car model: continuous (A, B1, B2) and, at ``ts`` [s] (default 5 ms), discrete (Ad,
    B1d, B2d) matrices and the measurement matrices (C, D1, D2) of the measurement set ("slides" or
    "production"), as numpy arrays, with the state, road, input and output names: the keys and values of
    ``semiactive model --json``. ``vehicle`` is a Vehicle or a vehicle file."""
    if not isinstance(vehicle, Vehicle):
        vehicle = Vehicle.load(vehicle)
    return _core._model(vehicle, ts, measurements)


class Log(dict):
    """A closed-loop log: {column: float64 array} (SI units; controller time in microseconds)."""

    def to_pandas(self):
        """The log as a pandas DataFrame (columns in log order)."""
        import pandas
        return pandas.DataFrame(dict(self))


class SimulationResult:
    """The result of simulate(): ``metrics`` (the keys of the CLI's JSON ``metrics``), ``log`` (one row per
    control period), ``plant_log`` (one row per plant step, what the metrics are computed from), ``ts`` and
    ``plant_step`` [s]."""

    def __init__(self, raw):
        self.metrics = _json.loads(raw["metrics"])
        self.log = Log(raw["control"])
        self.plant_log = Log(raw["plant"])
        self.ts = raw["ts"]
        self.plant_step = raw["plant_step"]

    def __repr__(self):
        return f"<SimulationResult: {len(self.log['time'])} control periods, {len(self.metrics)} metrics>"


def simulate(scenario, controller, settings=None):
    """Runs one closed loop: ``scenario`` (a Scenario, or a scenario file), ``controller`` a name of
    controllers(), ``settings`` a dict of that law's settings (the keys of its [controllers.<name>] table,
    over the scenario's own). The GIL is released while it runs: threads run in parallel."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(_os.fspath(scenario))
    return SimulationResult(_core._simulate(scenario, controller, dict(settings or {})))


def limit(scenario, tyre_load_weight=0.0, front=0, match_passive=False, starts=None, refined_starts=1,
          max_iterations=40, comfort_weighting="wk"):
    """The clairvoyant limit of a run (docs/limit.md), as ``semiactive limit`` computes it: ``scenario`` a
    Scenario or a scenario file; ``tyre_load_weight`` lambda, or ``front`` N points of lambda (0, then 0.1 ..
    1000), or ``match_passive`` (the lambda whose limit holds the road as passive does); ``starts`` the laws
    whose sequences are starts (default: every real-time law); ``comfort_weighting`` "wk" (the W_k RMS heave
    acceleration, the default) or "flat" (the RMS). Returns {"commands": N x 4 array [N s/m],
    "limit": the dict of limit.json, "front": the dict of front.json or None}. The GIL is released."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(_os.fspath(scenario))
    raw = _core._limit(scenario, float(tyre_load_weight), int(front), bool(match_passive), list(starts or []),
                       int(refined_starts), int(max_iterations), str(comfort_weighting))
    return {
        "commands": raw["commands"],
        "limit": _json.loads(raw["limit"]),
        "front": _json.loads(raw["front"]) if raw["front"] else None,
    }


def controllers(vehicle=None, ts=0.005):
    """The control laws: {name: {"description": one line, "settings": {key: default}}}, the keys of each
    law's [controllers.<name>] table (and of ``simulate``'s ``settings``) with their defaults for
    ``vehicle`` (a Vehicle or a vehicle file; default data/vehicles/sedan.toml) at the control period
    ``ts`` [s]: the MPC presets scale with the car. A default of None: the key is read only when it is
    given (its default is in the law's header, include/semiactive/control/). The lists are what
    the library's reader of each law asks for, so they cannot drift from the keys it accepts; units and
    meanings are in docs/mpc.md and the laws' headers."""
    if vehicle is not None and not isinstance(vehicle, Vehicle):
        vehicle = Vehicle.load(_os.fspath(vehicle))
    return _core._controllers(vehicle, ts)


def _as_document(value):
    """Numpy arrays as nested lists, infinite bounds as None (ocp-qp/1 writes an infinite bound as null)."""
    if isinstance(value, _np.ndarray):
        return _as_document(value.tolist())
    if isinstance(value, dict):
        return {k: _as_document(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_as_document(v) for v in value]
    if isinstance(value, _np.generic):
        value = value.item()
    if isinstance(value, float) and not _np.isfinite(value):
        return None
    return value


def solve_qp(problem, mode="realtime", kappa=1e-2, iterations=0, tolerance=1e-8):
    """Solves a linear MPC QP with the FMPC solver, as ``semiactive qp solve``: ``problem`` is an ocp-qp/1
    file or the same document as a dict (numpy arrays or lists; inf or None for no bound). Returns the
    solution: status, iterations, objective, u (N x nu) and x ((N+1) x nx) as arrays, ..."""
    if isinstance(problem, (str, _os.PathLike)):
        text = _core._solve_qp_file(_os.fspath(problem), mode, kappa, iterations, tolerance)
    else:
        document = _as_document(dict(problem))
        document.setdefault("format", "ocp-qp/1")
        text = _core._solve_qp_json(_json.dumps(document), mode, kappa, iterations, tolerance)
    out = _json.loads(text)
    for key in ("u", "x"):
        if key in out:
            out[key] = _np.asarray(out[key], dtype=float)
    return out


def design_observer(vehicle, ts=0.005, measurements="slides", **settings):
    """The offline observer design (LMIs solved by CSDP, or Riccati) for a Vehicle or a vehicle file, as
    ``semiactive observer``: settings lambda, mu, radius, noise_accel, noise_position, method ("lmi",
    "riccati"), damping ("nominal", "robust", "scheduled"), schedule, interior_samples. Returns the gain
    file's content with the matrices as numpy arrays."""
    if not isinstance(vehicle, Vehicle):
        vehicle = Vehicle.load(vehicle)
    gain = _json.loads(_core._design_observer(vehicle, ts, measurements, settings))
    for key, value in gain.items():
        if isinstance(value, list) and value and isinstance(value[0], list) and isinstance(value[0][0], (int, float)):
            gain[key] = _np.asarray(value, dtype=float)
    return gain


def sweep(spec, out, client=None, executor=None, jobs=None, resume=False, progress=True):
    """Runs a sweep file (docs/sweep.md) into ``out``/results.csv, the rows the ``semiactive sweep`` command
    writes. ``executor``: "threads" (local threads, ``jobs`` of them) or "dask" (default when ``client``,
    a dask.distributed Client, is given; without a client a LocalCluster of ``jobs`` workers). Returns the
    summary (runs, skipped, dropped: the rows --resume dropped and ran again, done, failed,
    wall_time_s, results)."""
    from . import sweep_executors
    if executor is None:
        executor = "dask" if client is not None else "threads"
    spec = _os.fspath(spec)
    if executor == "threads":
        execute, concurrency = sweep_executors.thread_executor(spec, jobs, progress)
    elif executor == "dask":
        execute, concurrency = sweep_executors.dask_executor(spec, client, jobs, progress)
    else:
        raise ValueError(f"sweep: executor: must be \"threads\" or \"dask\", got {executor!r}")
    return _core._run_sweep(spec, _os.fspath(out), execute, concurrency, resume)
