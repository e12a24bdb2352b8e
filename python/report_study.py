"""The study folder a report reads: the manifest (study.json) that `semiactive study` writes, each run's
JSON metrics and CSV log, and the indices the report shows (which key, heading, scale and unit)."""
import json
import os

import numpy as np

CORNERS = ["fl", "fr", "rl", "rr"]
CORNER_NAMES = {"fl": "front left", "fr": "front right", "rl": "rear left", "rr": "rear right"}

# The metrics table: (JSON key, heading, scale from SI, unit of the scaled value).
COLUMNS = [
    ("heave_acceleration_rms", "RMS heave acc.", 1.0, "m/s^2"),
    ("heave_acceleration_wk_rms", "W_k RMS heave acc.", 1.0, "m/s^2"),
    ("heave_acceleration_peak", "peak heave acc.", 1.0, "m/s^2"),
    ("roll_rms", "RMS roll", 1e3, "mrad"),
    ("pitch_rms", "RMS pitch", 1e3, "mrad"),
    ("deflection_peak", "peak deflection", 1e3, "mm"),
    ("tyre_load_rms_ratio", "RMS tyre load / static", 1.0, "-"),
    ("dissipated_energy", "damper energy", 1.0, "J"),
    ("road_error_rms", "RMS road estimate error", 1e3, "mm"),
]
COLUMN_BY_KEY = {c[0]: c for c in COLUMNS}
# Indices where lower is better, with the words of the reading.
READING_INDICES = [
    ("heave_acceleration_wk_rms", "comfort (W_k-weighted RMS heave acceleration)"),
    ("roll_rms", "RMS roll"),
    ("pitch_rms", "RMS pitch"),
    ("tyre_load_rms_ratio", "road holding (RMS dynamic tyre load over static load)"),
    ("deflection_peak", "peak suspension deflection"),
]
TIMING = [
    ("controller_time_mean_us", "mean"),
    ("controller_time_p99_us", "p99"),
    ("controller_time_max_us", "max"),
]
HANDLING_LABEL = {
    "roll_rms": ("RMS roll", 1e3, "mrad"),
    "pitch_rms": ("RMS pitch", 1e3, "mrad"),
    "tyre_load_rms_ratio": ("RMS tyre load / static", 1.0, "-"),
}


def comfort_key(limit):
    """The metric the limit minimised (limit.json's objective): heave_acceleration_wk_rms (W_k, the
    default) or heave_acceleration_rms (flat)."""
    return limit["objective"].get("comfort_metric", "heave_acceleration_rms")


COMFORT_LABEL = {"heave_acceleration_rms": "RMS heave acc.", "heave_acceleration_wk_rms": "W_k RMS heave acc."}


def limit_at_passive(limit, front):
    """The limit's comfort (its objective's metric, comfort_key) at passive's road holding: interpolated on
    the front (front.json); when the whole front holds the road better than passive (it does not reach
    passive's tyre load ratio from below), its point of best comfort at a road holding no worse than
    passive's (limit.json's), an upper bound of the limit there. None when neither exists."""
    key = comfort_key(limit)
    at = front["at_passive_road_holding"][key]
    if at is not None:
        return float(at)
    if all(p["tyre_load_rms_ratio"] <= limit["passive"]["tyre_load_rms_ratio"] for p in front["points"]):
        return float(limit["metrics"][key])
    return None


class Study:
    def __init__(self, out):
        self.out = out
        with open(os.path.join(out, "study.json")) as f:
            self.manifest = json.load(f)
        self.config = self.manifest["study"]
        self.vehicle = self.manifest["vehicle"]
        self.scenarios = self.manifest["scenarios"]
        self.reference = self.config["reference"]
        self.controllers = self.config["controllers"]
        self.runs = {}  # (scenario, controller) -> {"json": dict, "csv": path}
        for r in self.manifest["runs"]:
            with open(os.path.join(out, r["json"])) as f:
                self.runs[(r["scenario"], r["controller"])] = {
                    "json": json.load(f),
                    "csv": os.path.join(out, r["csv"]),
                }
        self._csv = {}
        names = [s["name"] for s in self.scenarios]
        self.ts_scenario = self.config.get("time_series_scenario") or names[0]
        if self.ts_scenario not in names:
            raise SystemExit("study_report: time_series_scenario '%s' is not a scenario of the study" % self.ts_scenario)
        psd = self.config.get("psd_scenario") or ""
        if not psd:
            iso = [s["name"] for s in self.scenarios if any(seg["type"] == "iso" for seg in s["road"])]
            psd = iso[0] if iso else names[0]
        self.psd_scenario = psd
        # The clairvoyant limit of each scenario (study.json "limit", the study file's [limit] table):
        # scenario name -> {"entry": manifest entry, "limit": limit.json, "front": front.json}. Empty when
        # the study ran no limit.
        self.limits = {}
        for e in (self.manifest.get("limit") or {}).get("scenarios", []):
            with open(os.path.join(out, e["json"])) as f:
                lim = json.load(f)
            with open(os.path.join(out, e["front_json"])) as f:
                front = json.load(f)
            self.limits[e["scenario"]] = {"entry": e, "limit": lim, "front": front}

    def limit_gap(self, scenario):
        """The limit at passive's road holding on `scenario` and, per law run on it, the share of the gap
        from passive to that limit it closes on the limit's objective metric (comfort_key):
        (passive - law) / (passive - limit). Returns (passive metrics, limit comfort or None when the front
        does not reach passive's road holding, [(law, its metrics, share or None)]); see limit_at_passive."""
        lim = self.limits[scenario]
        passive = lim["limit"]["passive"]
        key = comfort_key(lim["limit"])
        at = limit_at_passive(lim["limit"], lim["front"])
        rows = []
        for ctrl in self.ran(scenario):
            m = self.metrics(scenario, ctrl)
            share = None
            if at is not None and passive[key] - at > 0.0:
                share = (passive[key] - m[key]) / (passive[key] - at)
            rows.append((ctrl, m, share))
        return passive, at, rows

    def metrics(self, scenario, controller):
        r = self.runs.get((scenario, controller))
        return r["json"]["metrics"] if r else None

    def value(self, scenario, controller, key):
        m = self.metrics(scenario, controller)
        return None if m is None else float(m[key])

    def ran(self, scenario):
        return [c for c in self.controllers if (scenario, c) in self.runs]

    def log(self, scenario, controller):
        """The CSV log as a dict of columns (cached)."""
        key = (scenario, controller)
        if key not in self._csv:
            path = self.runs[key]["csv"]
            with open(path) as f:
                header = f.readline().strip().split(",")
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
            self._csv[key] = {name: data[:, i] for i, name in enumerate(header)}
        return self._csv[key]
