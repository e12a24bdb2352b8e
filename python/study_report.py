#!/usr/bin/env python3
"""Figures and report of a `semiactive study` output folder.

Usage: study_report.py OUT_DIR

Reads OUT_DIR/study.json (the manifest written by `semiactive study`), the JSON metrics and CSV log of
every run (OUT_DIR/<scenario>/<controller>.json|.csv), and writes:

  OUT_DIR/figures/*.png and *.svg   the figures (road estimate, chassis, damper forces, force/rate, timing, PSD, comfort/handling, fronts)
  OUT_DIR/report.md                 the report (figures linked)
  OUT_DIR/report.html               the same, self-contained (figures embedded as base64 PNG)
  OUT_DIR/summary.md                the headline table (printed by `semiactive study`)
  OUT_DIR/tables.json               every number of the tables, as printed (for checks)

Every number in the tables is formatted once (fmt_value / fmt_change) and the same string goes into
the Markdown and the HTML. The reading of the results is generated from the numbers.
"""
import base64
import html
import json
import math
import os
import re
import sys

import numpy as np
import scipy.signal
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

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
# The laws of each family of the fronts figure (a sweep varies the parameter of its continuous member).
LAW_FAMILIES = [
    ("passive / soft / hard", ["passive", "soft", "hard"]),
    ("Skyhook", ["skyhook", "skyhook-continuous"]),
    ("Groundhook", ["groundhook", "groundhook-continuous"]),
    ("hybrid", ["hybrid"]),
    ("ADD / SH-ADD", ["add", "sh-add"]),
    ("LPV MPC", ["lpv-mpc"]),
]


def fmt_value(v):
    """A table value: 4 significant digits."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return "%.4g" % v


# Below this (SI units) a reference value is rounding noise; the C++ comparison table uses the same.
NEGLIGIBLE = 1e-12


def fmt_change(v, base):
    """The change against the reference, in percent of |reference|; empty when undefined or when the
    reference is rounding noise (below NEGLIGIBLE, e.g. the ~1e-20 rad roll of a symmetric road)."""
    if base is None or v is None or abs(base) <= NEGLIGIBLE:
        return ""
    return "%+.1f %%" % (100.0 * (v - base) / abs(base))


def num(v):
    """A number of the set-up text (not a table value)."""
    return "%.6g" % v


def cell(v, base):
    c = fmt_change(v, base)
    return fmt_value(v) + (" (" + c + ")" if c else "")


# --- Data ----------------------------------------------------------------------------------------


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


# --- Figures -------------------------------------------------------------------------------------

STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 110,
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.fontsize": 8,
    "legend.framealpha": 0.85,
    "lines.linewidth": 1.2,
}


FIXED_COLOURS = {"passive": "black", "clipped-mpc": "tab:blue", "lpv-mpc": "tab:red", "optimal-mpc": "tab:green"}
OTHER_COLOURS = ["tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray",
                 "gold", "navy", "teal"]


def colour(controller, controllers):
    """The same colour for a controller in every figure: fixed for the slides' three and optimal-mpc."""
    if controller in FIXED_COLOURS:
        return FIXED_COLOURS[controller]
    others = [c for c in controllers if c not in FIXED_COLOURS]
    i = others.index(controller) if controller in others else len(others)
    return OTHER_COLOURS[i % len(OTHER_COLOURS)]


class Figures:
    def __init__(self, study):
        self.s = study
        self.dir = os.path.join(study.out, "figures")
        os.makedirs(self.dir, exist_ok=True)
        self.made = []  # (file stem, caption)
        plt.rcParams.update(STYLE)

    def save(self, fig, stem, caption):
        fig.tight_layout()
        fig.savefig(os.path.join(self.dir, stem + ".png"))
        fig.savefig(os.path.join(self.dir, stem + ".svg"))
        plt.close(fig)
        self.made.append((stem, caption))

    def c(self, controller):
        return colour(controller, self.s.controllers)

    def time_series_controllers(self):
        sc = self.s.ts_scenario
        wanted = [c for c in self.s.config["time_series"] if (sc, c) in self.s.runs]
        return wanted or self.s.ran(sc)[:3]

    def road_estimate(self):
        sc = self.s.ts_scenario
        ran = self.s.ran(sc)
        ctrl = self.s.config.get("road_estimate_controller")
        if ctrl not in ran:
            ctrl = ran[-1]
        log = self.s.log(sc, ctrl)
        fig, axes = plt.subplots(2, 2, figsize=(9, 5.5), sharex=True, sharey=True)
        for ax, corner in zip(axes.flat, CORNERS):
            ax.plot(log["time"], 1e3 * log["z_r_" + corner], color="black", label="road z_r")
            ax.plot(log["time"], 1e3 * log["z_r_hat_" + corner], color="tab:orange", linestyle="--", label="estimate")
            ax.set_title(CORNER_NAMES[corner])
            ax.set_ylabel("road height [mm]")
            ax.legend(loc="upper right")
        for ax in axes[1]:
            ax.set_xlabel("time [s]")
        est = self.s.config["estimation"]
        fig.suptitle("Road under each wheel and its estimate (%s, %s, %s)" % (sc, ctrl, est))
        self.save(fig, "road_estimate", "Road profile under each wheel and its estimate (%s; run of %s; estimation: %s)."
                  % (sc, ctrl, est))

    def chassis(self):
        sc = self.s.ts_scenario
        fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True)
        for ctrl in self.time_series_controllers():
            log = self.s.log(sc, ctrl)
            kw = dict(color=self.c(ctrl), label=ctrl)
            axes[0].plot(log["time"], 1e3 * log["z_s"], **kw)
            axes[1].plot(log["time"], log["heave_acceleration"], **kw)
            axes[2].plot(log["time"], 1e3 * log["theta"], **kw)
        axes[0].set_ylabel("chassis displacement z_s [mm]")
        axes[1].set_ylabel("heave acceleration [m/s^2]")
        axes[2].set_ylabel("roll angle theta [mrad]")
        axes[2].set_xlabel("time [s]")
        for ax in axes:
            ax.legend(loc="upper right", ncol=3)
        axes[0].set_title("Chassis response on %s" % sc)
        self.save(fig, "chassis", "Chassis displacement, heave acceleration and roll angle against time on %s (%s)."
                  % (sc, ", ".join(self.time_series_controllers())))

    def damper_forces(self):
        sc = self.s.ts_scenario
        fig, axes = plt.subplots(2, 2, figsize=(9, 5.5), sharex=True, sharey=True)
        for ax, corner in zip(axes.flat, CORNERS):
            for ctrl in self.time_series_controllers():
                log = self.s.log(sc, ctrl)
                ax.plot(log["time"], log["damper_force_" + corner], color=self.c(ctrl), label=ctrl)
            ax.set_title(CORNER_NAMES[corner])
            ax.set_ylabel("damper force [N]")
            ax.legend(loc="upper right")
        for ax in axes[1]:
            ax.set_xlabel("time [s]")
        fig.suptitle("Damper forces per corner on %s" % sc)
        self.save(fig, "damper_forces", "Damper force of each corner against time on %s." % sc)

    def force_vs_rate(self):
        sc = self.s.ts_scenario
        ran = self.s.ran(sc)
        cmin, cmax = self.s.vehicle["damper"]["c_min"], self.s.vehicle["damper"]["c_max"]
        n = len(ran)
        cols = min(4, n)
        rows = int(math.ceil(n / cols))
        fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols + 0.8, 2.5 * rows + 0.6), sharex=True, sharey=True,
                                 squeeze=False)
        vmax = max(np.max(np.abs(self.s.log(sc, c)["deflection_rate_rr"])) for c in ran) * 1.05 or 0.1
        v = np.linspace(-vmax, vmax, 201)
        for ax, ctrl in zip(axes.flat, ran):
            log = self.s.log(sc, ctrl)
            ax.fill_between(v, cmin * v, cmax * v, color="0.85", label="c_min..c_max sector")
            ax.plot(v, cmin * v, color="0.5", linewidth=0.8)
            ax.plot(v, cmax * v, color="0.5", linewidth=0.8)
            ax.plot(log["deflection_rate_rr"], log["damper_force_rr"], ".", markersize=1.5, color=self.c(ctrl),
                    label=ctrl)
            ax.set_title(ctrl)
            ax.legend(loc="upper left", fontsize=7, markerscale=4)
        for ax in axes.flat[n:]:
            ax.set_visible(False)
        for i, ax in enumerate(axes.flat[:n]):
            if i + cols >= n:  # nothing below it: the lowest panel of its column
                ax.xaxis.set_tick_params(labelbottom=True)
                ax.set_xlabel("deflection rate [m/s]")
        for ax in axes[:, 0]:
            ax.set_ylabel("damper force [N]")
        ymax = max(np.max(np.abs(self.s.log(sc, c)["damper_force_rr"])) for c in ran) * 1.1 or 1.0
        axes[0, 0].set_xlim(-vmax, vmax)
        axes[0, 0].set_ylim(-ymax, ymax)
        fig.suptitle("Rear-right damper force against deflection rate on %s (c_min = %g, c_max = %g N s/m)"
                     % (sc, cmin, cmax))
        self.save(fig, "force_vs_rate_rr", "Rear-right damper force against its deflection rate on %s, one panel per "
                  "controller, with the dissipative sector between c_min and c_max (grey)." % sc)

    def timing(self):
        sc = self.s.ts_scenario
        ran = self.s.ran(sc)
        budget = 1e6 * float(self.s.scenarios[0]["ts"])
        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
        all_t = []
        for ctrl in ran:
            log = self.s.log(sc, ctrl)
            t = np.maximum(log["controller_time_us"], 1e-2)
            all_t.append(t)
            a.plot(log["time"], t, color=self.c(ctrl), label=ctrl, linewidth=0.7)
        lo = max(min(np.min(t) for t in all_t), 1e-2)
        hi = max(max(np.max(t) for t in all_t), budget) * 1.5
        bins = np.logspace(math.log10(lo), math.log10(hi), 60)
        for ctrl, t in zip(ran, all_t):
            b.hist(t, bins=bins, histtype="step", color=self.c(ctrl), label=ctrl)
        a.axhline(budget, color="red", linestyle="--", label="budget Ts = %g ms" % (budget / 1e3))
        b.axvline(budget, color="red", linestyle="--", label="budget Ts = %g ms" % (budget / 1e3))
        a.set_yscale("log")
        a.set_xlabel("time [s]")
        a.set_ylabel("computation time per step [us]")
        a.set_title("Control step time on %s" % sc)
        b.set_xscale("log")
        b.set_yscale("log")
        b.set_xlabel("computation time per step [us]")
        b.set_ylabel("number of steps")
        b.set_title("Histogram of the step time")
        a.legend(loc="upper right", ncol=2, fontsize=7)
        b.legend(loc="upper right", ncol=2, fontsize=7)
        self.save(fig, "timing", "Computation time of every control step against the %g ms budget on %s: trace and "
                  "histogram (log scales)." % (budget / 1e3, sc))

    def psd(self):
        sc = self.s.psd_scenario
        ran = self.s.ran(sc)
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for ctrl in ran:
            log = self.s.log(sc, ctrl)
            fs = 1.0 / float(np.median(np.diff(log["time"])))
            f, p = welch(log["heave_acceleration"], fs)
            keep = f > 0
            ax.loglog(f[keep], p[keep], color=self.c(ctrl), label=ctrl,
                      linewidth=2.0 if ctrl == "passive" else 1.0)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("PSD of heave acceleration [(m/s^2)^2/Hz]")
        ax.set_title("Heave acceleration spectrum on %s (Welch)" % sc)
        ax.set_xlim(0.3, None)
        ax.legend(loc="lower left", ncol=2)
        self.save(fig, "psd_heave", "Power spectral density of the heave acceleration on %s (Welch, Hann window), "
                  "passive against the controllers." % sc)

    def comfort_handling(self):
        n = len(self.s.scenarios)
        fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 4.0), squeeze=False)
        for ax, sc in zip(axes[0], self.s.scenarios):
            name = sc["name"]
            hk = sc["handling"]
            label, scale, unit = HANDLING_LABEL[hk]
            for ctrl in self.s.ran(name):
                x = self.s.value(name, ctrl, "heave_acceleration_wk_rms")
                y = scale * self.s.value(name, ctrl, hk)
                ax.plot([x], [y], "o", color=self.c(ctrl), label=ctrl)
                ax.annotate(ctrl, (x, y), textcoords="offset points", xytext=(4, 3), fontsize=7)
            ax.set_xlabel("W_k RMS heave acceleration [m/s^2]")
            ax.set_ylabel("%s [%s]" % (label, unit))
            ax.set_title(name)
        axes[0, -1].legend(loc="best", fontsize=7)
        fig.suptitle("Comfort against handling (lower-left is better)")
        self.save(fig, "comfort_handling", "Comfort (ISO 2631-1 W_k-weighted RMS heave acceleration) against handling "
                  "(the handling index of each scenario) for every controller.")

    def fronts(self):
        """The comfort/handling fronts of each law family from the study's front sweeps (study.json "fronts")."""
        sweeps = self.s.manifest.get("fronts") or []
        if not sweeps:
            return
        from sweep_fronts import pareto_mask, read_results
        panels = []  # (scenario name, handling key, rows)
        for sw in sweeps:
            folder = os.path.join(self.s.out, sw["dir"])
            with open(os.path.join(folder, "sweep.json")) as f:
                meta = json.load(f)
            rows = [r for r in read_results(folder) if not r["error"]]
            for sc in meta["scenarios"]:
                panels.append((sc["name"], sc["handling"], [r for r in rows if r["scenario_file"] == sc["label"]]))
        fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 4.2), squeeze=False)
        for ax, (name, hk, rows) in zip(axes[0], panels):
            label, scale, unit = HANDLING_LABEL[hk]
            for i, (family, members) in enumerate(LAW_FAMILIES):
                mine = [r for r in rows if r["controller"] in members]
                if not mine:
                    continue
                pts = np.array([[float(r["heave_acceleration_wk_rms"]), scale * float(r[hk])] for r in mine])
                col = plt.cm.tab10(i % 10)
                ax.scatter(pts[:, 0], pts[:, 1], s=10, alpha=0.35, color=col)
                front = pts[pareto_mask(pts)]
                front = front[np.argsort(front[:, 0])]
                ax.plot(front[:, 0], front[:, 1], "-o", ms=3, lw=1.3, color=col, label="%s (%d)" % (family, len(mine)))
            ax.set_xlabel("W_k RMS heave acceleration [m/s^2]")
            ax.set_ylabel("%s [%s]" % (label, unit))
            ax.set_title(name)
            ax.legend(fontsize=7)
        fig.suptitle("Comfort/handling fronts of each law family (parameter sweeps; lower-left is better)")
        self.save(fig, "fronts", "Pareto fronts of each family of laws along its parameters (the sweep files of "
                  "the study's `fronts` key, run with the study): every run a dot, each family's non-dominated "
                  "runs joined. lpv-mpc's points are its presets (with and without road preview) and its "
                  "attitude and road-holding weights.")

    def all(self):
        self.road_estimate()
        self.chassis()
        self.damper_forces()
        self.force_vs_rate()
        self.timing()
        self.psd()
        self.comfort_handling()
        self.fronts()


def welch(x, fs, seconds=2.5):
    """One-sided PSD by Welch's method (scipy.signal.welch): Hann window of about `seconds` (a power of two
    of samples), 50 % overlap, each segment's mean removed."""
    x = np.asarray(x, dtype=float)
    n = int(min(len(x), 2 ** int(round(math.log2(max(seconds * fs, 16))))))
    return scipy.signal.welch(x, fs, window="hann", nperseg=n, noverlap=n // 2, detrend="constant",
                              scaling="density")


# --- Document: blocks rendered to Markdown and HTML from the same strings -------------------------


class Doc:
    def __init__(self):
        self.blocks = []

    def h(self, level, text):
        self.blocks.append(("h", level, text))

    def p(self, text):
        self.blocks.append(("p", text))

    def ul(self, items):
        self.blocks.append(("ul", items))

    def table(self, tag, headers, rows):
        self.blocks.append(("table", tag, headers, rows))

    def fig(self, stem, caption):
        self.blocks.append(("fig", stem, caption))

    def markdown(self):
        out = []
        for b in self.blocks:
            if b[0] == "h":
                out.append("#" * b[1] + " " + b[2])
            elif b[0] == "p":
                out.append(b[1])
            elif b[0] == "ul":
                out.append("\n".join("- " + i for i in b[1]))
            elif b[0] == "table":
                out.append(md_table(b[1], b[2], b[3]))
            elif b[0] == "fig":
                out.append("![%s](figures/%s.png)\n\n*%s* ([SVG](figures/%s.svg))" % (b[1], b[1], b[2], b[1]))
        return "\n\n".join(out) + "\n"

    def html(self, figdir, title):
        parts = []
        for b in self.blocks:
            if b[0] == "h":
                parts.append("<h%d>%s</h%d>" % (b[1], html.escape(b[2]), b[1]))
            elif b[0] == "p":
                parts.append("<p>%s</p>" % inline_html(b[1]))
            elif b[0] == "ul":
                parts.append("<ul>" + "".join("<li>%s</li>" % inline_html(i) for i in b[1]) + "</ul>")
            elif b[0] == "table":
                _, tag, headers, rows = b
                t = ['<table data-table="%s">' % html.escape(tag), "<thead><tr>"]
                t += ["<th>%s</th>" % html.escape(h) for h in headers]
                t.append("</tr></thead><tbody>")
                for r in rows:
                    t.append("<tr>" + "".join("<td>%s</td>" % html.escape(c) for c in r) + "</tr>")
                t.append("</tbody></table>")
                parts.append("".join(t))
            elif b[0] == "fig":
                with open(os.path.join(figdir, b[1] + ".png"), "rb") as f:
                    data = base64.b64encode(f.read()).decode("ascii")
                parts.append('<figure><img alt="%s" src="data:image/png;base64,%s"><figcaption>%s</figcaption></figure>'
                             % (html.escape(b[1]), data, html.escape(b[2])))
        css = ("body{font-family:sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222}"
               "table{border-collapse:collapse;margin:1em 0;font-size:0.85em}"
               "th,td{border:1px solid #bbb;padding:0.25em 0.5em}td{text-align:right}"
               "td:first-child,td:nth-child(2){text-align:left}th{background:#eee}"
               "img{max-width:100%}figure{margin:1.5em 0}figcaption{font-style:italic;font-size:0.9em}"
               "code{background:#f3f3f3;padding:0 0.2em}")
        return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>%s</title><style>%s</style>"
                "</head><body>\n%s\n</body></html>\n" % (html.escape(title), css, "\n".join(parts)))


def inline_html(text):
    """Escapes text; `code` spans become <code>, **bold** <strong>."""
    parts = text.split("`")
    out = "".join(("<code>%s</code>" if i % 2 else "%s") % html.escape(p) for i, p in enumerate(parts))
    return re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", out)


def md_table(tag, headers, rows):
    lines = ["<!-- table: %s -->" % tag,
             "| " + " | ".join(headers) + " |",
             "|" + "|".join(["---"] + ["---:"] * (len(headers) - 1)) + "|"]
    for r in rows:
        lines.append("| " + " | ".join(r) + " |")
    return "\n".join(lines)


# --- Report --------------------------------------------------------------------------------------


def metrics_table(study, scenario):
    headers = ["controller"] + ["%s [%s]" % (label, unit) for _, label, _, unit in COLUMNS]
    rows = []
    for ctrl in study.ran(scenario):
        row = [ctrl]
        for key, _, scale, _ in COLUMNS:
            v = study.value(scenario, ctrl, key)
            base = study.value(scenario, study.reference, key) if ctrl != study.reference else None
            row.append(cell(scale * v, None if base is None else scale * base))
        rows.append(row)
    return headers, rows


def over_budget(study, scenario, ctrl, budget_us):
    t = study.log(scenario, ctrl)["controller_time_us"]
    return int(np.sum(t > budget_us)), len(t)


def timing_table(study):
    headers = ["controller", "scenario", "mean [us]", "p99 [us]", "max [us]", "max / Ts [%]", "steps over Ts",
               "within Ts"]
    rows = []
    for ctrl in study.controllers:
        for sc in study.scenarios:
            name = sc["name"]
            m = study.metrics(name, ctrl)
            if m is None:
                continue
            budget = float(m["sampling_period_us"])
            over, n = over_budget(study, name, ctrl, budget)
            verdict = ("always" if m["controller_time_max_us"] <= budget else
                       "p99 only" if m["controller_time_p99_us"] <= budget else "no")
            rows.append([ctrl, name] + [fmt_value(float(m[k])) for k, _ in TIMING]
                        + ["%.1f" % (100.0 * m["controller_time_max_us"] / budget), "%d / %d" % (over, n), verdict])
    return headers, rows


def headline(study):
    """The headline table: per scenario, comfort and its handling index with the change against passive,
    and the worst p99 / max step time of each controller."""
    headers = ["controller"]
    for sc in study.scenarios:
        label, _, unit = HANDLING_LABEL[sc["handling"]]
        headers += ["%s: W_k RMS [m/s^2]" % sc["name"], "%s: %s [%s]" % (sc["name"], label, unit)]
    headers += ["step time p99 / max [us]"]
    rows = []
    for ctrl in study.controllers:
        row = [ctrl]
        p99, tmax = [], []
        for sc in study.scenarios:
            name = sc["name"]
            for key in ("heave_acceleration_wk_rms", sc["handling"]):
                scale = HANDLING_LABEL[key][1] if key in HANDLING_LABEL else 1.0
                v = study.value(name, ctrl, key)
                if v is None:
                    row.append("not run")
                    continue
                base = study.value(name, study.reference, key) if ctrl != study.reference else None
                row.append(cell(scale * v, None if base is None else scale * base))
            m = study.metrics(name, ctrl)
            if m is not None:
                p99.append(float(m["controller_time_p99_us"]))
                tmax.append(float(m["controller_time_max_us"]))
        row.append("%s / %s" % (fmt_value(max(p99)), fmt_value(max(tmax))) if p99 else "not run")
        rows.append(row)
    return headers, rows


def pct(v, base):
    return 100.0 * (v - base) / abs(base) if base else float("nan")


def reading(study):
    """Sentences generated from the numbers: who wins which index, by how much."""
    ref = study.reference
    items = []
    for sc in study.scenarios:
        name = sc["name"]
        ran = study.ran(name)
        if ref not in ran:
            items.append("%s: no %s run, no changes computed." % (name, ref))
            continue
        words = []
        for key, what in READING_INDICES:
            _, label, scale, unit = COLUMN_BY_KEY[key]
            vals = {c: study.value(name, c, key) for c in ran}
            best = min(vals, key=vals.get)
            worst = max(vals, key=vals.get)
            b = vals[ref]
            if best == ref:
                closest = min((c for c in ran if c != ref), key=vals.get, default=ref)
                words.append("%s: no controller beats %s (%s %s); the closest is %s (%s)" % (
                    what, ref, fmt_value(scale * b), unit, closest,
                    fmt_change(scale * vals[closest], scale * b) or "equal"))
            else:
                text = "%s: best %s, %s %s (%s against %s)" % (
                    what, best, fmt_value(scale * vals[best]), unit, fmt_change(scale * vals[best], scale * b), ref)
                if worst != ref:
                    text += ", worst %s (%s)" % (worst, fmt_change(scale * vals[worst], scale * b))
                words.append(text)
        items.append("**%s**: " % name + "; ".join(words) + ".")
        # The MPCs against each other.
        wk = {c: study.value(name, c, "heave_acceleration_wk_rms") for c in ran}
        hk = sc["handling"]
        hv = {c: study.value(name, c, hk) for c in ran}
        hl = HANDLING_LABEL[hk][0]
        if "lpv-mpc" in wk and "clipped-mpc" in wk:
            items.append("%s: lpv-mpc against clipped-mpc: W_k RMS %s, %s %s." % (
                name, fmt_change(wk["lpv-mpc"], wk["clipped-mpc"]), hl, fmt_change(hv["lpv-mpc"], hv["clipped-mpc"])))
        if "lpv-mpc" in wk and "optimal-mpc" in wk:
            items.append("%s: lpv-mpc against optimal-mpc (the non-convex yardstick): W_k RMS %s, %s %s." % (
                name, fmt_change(wk["lpv-mpc"], wk["optimal-mpc"]), hl, fmt_change(hv["lpv-mpc"], hv["optimal-mpc"])))
        # Trade-offs: better comfort, worse handling.
        trade = [c for c in ran if c != ref and wk[c] < wk[ref] and hv[c] > hv[ref]]
        both = [c for c in ran if c != ref and wk[c] < wk[ref] and hv[c] <= hv[ref]]
        if both:
            items.append("%s: better than %s on both comfort and %s: %s." % (name, ref, hl, ", ".join(both)))
        if trade:
            items.append("%s: better comfort but worse %s than %s: %s." % (name, hl, ref, ", ".join(trade)))
        clamps = [c for c in ran if study.metrics(name, c)["commands_outside_bounds"] > 0]
        falls = [c for c in ran if study.metrics(name, c)["fallback_steps"] > 0]
        if clamps:
            items.append("%s: commands outside [c_min, c_max] clamped by the plant: %s." % (name, ", ".join(
                "%s (%d corner-steps)" % (c, study.metrics(name, c)["commands_outside_bounds"]) for c in clamps)))
        if falls:
            items.append("%s: steps where the controller fell back to nominal damping: %s." % (name, ", ".join(
                "%s (%d)" % (c, study.metrics(name, c)["fallback_steps"]) for c in falls)))
    # Timing.
    late, p99late = [], []
    for ctrl in study.controllers:
        ms = [study.metrics(sc["name"], ctrl) for sc in study.scenarios]
        ms = [m for m in ms if m is not None]
        if not ms:
            continue
        tmax = max(m["controller_time_max_us"] for m in ms)
        tp99 = max(m["controller_time_p99_us"] for m in ms)
        budget = ms[0]["sampling_period_us"]
        if tp99 > budget:
            p99late.append("%s (p99 %s us)" % (ctrl, fmt_value(tp99)))
        elif tmax > budget:
            late.append("%s (max %s us)" % (ctrl, fmt_value(tmax)))
    if p99late:
        items.append("Timing: over the %s ms budget in more than 1 %% of the steps: %s." % (
            fmt_value(study.metrics(study.scenarios[0]["name"], study.controllers[0])["sampling_period_us"] / 1e3),
            ", ".join(p99late)))
    if late:
        items.append("Timing: within the budget at p99 but not always (max over it): %s." % ", ".join(late))
    if not late and not p99late:
        items.append("Timing: every controller stayed within the sampling period at every step.")
    return items


def load_note(cfg):
    """How busy the machine was: the step times are only as good as that."""
    start, end, cores = cfg.get("load_average_start", -1), cfg.get("load_average_end", -1), cfg.get("cores", 0)
    if start < 0 or not cores:
        return ""
    text = "Load average %s at the start, %s at the end of the runs, on %d cores" % (num(start), num(end), cores)
    if max(start, end) > cores:
        text += ": the machine was busier than its cores, so the step times (the maxima and p99 above all) are " \
                "inflated by preemption."
    else:
        text += "."
    return text


def write_report(study, figs):
    out = study.out
    cfg = study.config
    v = study.vehicle
    b = v["body"]
    doc = Doc()
    doc.h(1, "Semi-active suspension study: %s" % cfg["name"])
    if cfg.get("description"):
        doc.p(cfg["description"])
    doc.p("Generated by `semiactive study` and `python/study_report.py` from the runs in this folder "
          "(study file `%s`). Every number below is read from the runs' JSON files." % cfg["config_file"])

    doc.h(2, "Set-up")
    sc0 = study.scenarios[0]
    er = sc0["er_damper"]
    items = [
        "Vehicle: %s (%s): sprung mass %s kg, roll inertia %s kg m^2, pitch inertia %s kg m^2, l_f %s m, l_r %s m, "
        "half tracks %s / %s m." % (v["vehicle"]["name"], v["vehicle"]["source"], num(b["sprung_mass"]),
                                    num(b["roll_inertia"]), num(b["pitch_inertia"]), num(b["cog_to_front_axle"]),
                                    num(b["cog_to_rear_axle"]), num(b["front_half_track"]),
                                    num(b["rear_half_track"])),
        "Suspension: springs %s / %s N/m, nominal (passive) damping %s / %s N s/m front / rear; tyres %s N/m; "
        "semi-active range c_min = %s, c_max = %s N s/m, valve time constant %s s." % (
            num(v["front"]["spring_stiffness"]), num(v["rear"]["spring_stiffness"]),
            num(v["front"]["nominal_damping"]), num(v["rear"]["nominal_damping"]),
            num(v["front"]["tyre_stiffness"]), num(v["damper"]["c_min"]), num(v["damper"]["c_max"]),
            num(v["damper"]["time_constant"])),
        "Plant damper: %s%s." % (sc0["damper"], " (nonlinear electro-rheological damper, F = c0 v + k0 x + fc d "
                                 "tanh(c1 v + k1 x), projected on the dissipative set; c0 = %s N s/m, fc = %s N, "
                                 "c1 = %s s/m, k1 = %s 1/m)" % (num(er["c0"]), num(er["fc"]),
                                                                num(er["c1"]), num(er["k1"]))
                                 if sc0["damper"] == "er" else ""),
        "Sensors (%s set): accelerometer noise %s m/s^2, displacement noise %s m (standard deviations); control "
        "period %s s, plant step %s s (RK4)." % (sc0["measurements"], num(sc0["acceleration_noise"]),
                                                num(sc0["position_noise"]), num(sc0["ts"]),
                                                num(sc0["plant_step"])),
        "Estimation: %s." % cfg["estimation_note"],
        "Runs: %d at a time on this machine; the step times are wall-clock times of the controller's "
        "`compute`, measured in those runs. %s" % (cfg["jobs"], load_note(cfg)),
    ]
    if cfg["skipped_controllers"]:
        items.append("Requested but not in this program (skipped): %s." % ", ".join(cfg["skipped_controllers"]))
    doc.ul(items)

    doc.h(2, "Scenarios")
    rows = []
    for sc in study.scenarios:
        dur = fmt_value(sc["duration_s"])
        if abs(sc["duration_s"] - sc["file_duration_s"]) > 1e-9:
            dur += " (of %s in the file)" % fmt_value(sc["file_duration_s"])
        excl = ", ".join(sc["excluded"]) or "-"
        if sc["excluded"] and sc["exclude_reason"]:
            excl += ": " + sc["exclude_reason"]
        rows.append([sc["name"], sc["description"], fmt_value(sc["speed_kmh"]), dur, excl])
    doc.table("scenarios", ["scenario", "road", "speed [km/h]", "duration [s]", "not run"], rows)

    doc.h(2, "Results")
    doc.p("Each cell: the value, and in brackets its change against %s. Lower is better for every index except "
          "the damper energy, which is only reported." % study.reference)
    for sc in study.scenarios:
        doc.h(3, "%s" % sc["name"])
        headers, rows = metrics_table(study, sc["name"])
        doc.table("metrics scenario=%s" % sc["name"], headers, rows)

    doc.h(2, "Reading")
    doc.ul(reading(study))

    doc.h(2, "Computation time against the sampling period")
    headers, rows = timing_table(study)
    doc.table("timing", headers, rows)

    doc.h(2, "Figures")
    for stem, caption in figs.made:
        doc.fig(stem, caption)

    md = doc.markdown()
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(md)
    with open(os.path.join(out, "report.html"), "w") as f:
        f.write(doc.html(figs.dir, "Semi-active suspension study: %s" % cfg["name"]))

    h_headers, h_rows = headline(study)
    summary = md_table("headline", h_headers, h_rows)
    with open(os.path.join(out, "summary.md"), "w") as f:
        durations = ", ".join("%s %s s" % (sc["name"], num(sc["duration_s"])) for sc in study.scenarios)
        f.write("Changes against %s in brackets; estimation: %s; plant damper: %s; durations: %s. %s\n\n%s\n" % (
            study.reference, cfg["estimation"], study.scenarios[0]["damper"], durations, load_note(cfg), summary))

    tables = {b[1]: {"headers": b[2], "rows": b[3]} for b in doc.blocks if b[0] == "table"}
    tables["headline"] = {"headers": h_headers, "rows": h_rows}
    tables["figures"] = [stem for stem, _ in figs.made]
    with open(os.path.join(out, "tables.json"), "w") as f:
        json.dump(tables, f, indent=1)


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    study = Study(argv[1])
    figs = Figures(study)
    figs.all()
    write_report(study, figs)
    sys.stderr.write("study_report: wrote %d figures, report.md and report.html in %s\n" % (len(figs.made), study.out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
