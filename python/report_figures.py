"""The figures of a study report (PNG and SVG in OUT_DIR/figures): road estimate, chassis, damper
forces, force against deflection rate, step time, heave PSD (Welch), comfort/handling and the law
families' fronts, each with its caption; a controller keeps its colour in every figure."""
import json
import math
import os

import numpy as np
import scipy.signal
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from report_study import CORNERS, CORNER_NAMES, HANDLING_LABEL, comfort_key, limit_at_passive  # noqa: E402

# The laws of each family of the fronts figure (a sweep varies the parameter of its continuous member).
LAW_FAMILIES = [
    ("passive / soft / hard", ["passive", "soft", "hard"]),
    ("Skyhook", ["skyhook", "skyhook-continuous"]),
    ("Groundhook", ["groundhook", "groundhook-continuous"]),
    ("hybrid", ["hybrid"]),
    ("ADD / SH-ADD", ["add", "sh-add"]),
    ("LPV MPC", ["lpv-mpc"]),
]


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

    def limit_fronts(self):
        """Per scenario with a limit: the limit front (W_k and flat RMS heave acceleration, one of them the
        limit's objective, against the RMS tyre load ratio, the road holding the limit reports) beside every
        law's point of the study's runs."""
        names = [sc["name"] for sc in self.s.scenarios if sc["name"] in self.s.limits]
        if not names:
            return
        keys = [("heave_acceleration_wk_rms", "W_k RMS heave acceleration [m/s^2]"),
                ("heave_acceleration_rms", "RMS heave acceleration [m/s^2]")]
        fig, axes = plt.subplots(2, len(names), figsize=(4.4 * len(names), 7.6), squeeze=False)
        for col, name in enumerate(names):
            lim = self.s.limits[name]
            pts = sorted(lim["front"]["points"], key=lambda p: p["tyre_load_rms_ratio"])
            at = lim["front"]["at_passive_road_holding"]
            for row, (key, ylabel) in enumerate(keys):
                ax = axes[row, col]
                ax.plot([p["tyre_load_rms_ratio"] for p in pts], [p[key] for p in pts], "-s", ms=4, lw=1.5,
                        color="black", alpha=0.6, label="limit front (%d points)" % len(pts))
                bound = limit_at_passive(lim["limit"], lim["front"])
                if key == comfort_key(lim["limit"]) and bound is not None:
                    ax.plot([at["tyre_load_rms_ratio"]], [bound], "*", ms=12, color="gold", markeredgecolor="black",
                            label="limit at passive's road holding" + ("" if at[key] is not None else " (bound)"))
                for ctrl in self.s.ran(name):
                    x = self.s.value(name, ctrl, "tyre_load_rms_ratio")
                    y = self.s.value(name, ctrl, key)
                    ax.plot([x], [y], "o", color=self.c(ctrl), label=ctrl)
                    ax.annotate(ctrl, (x, y), textcoords="offset points", xytext=(4, 3), fontsize=7)
                ax.set_xlabel("RMS tyre load / static [-]")
                ax.set_ylabel(ylabel)
                ax.set_title(name)
        axes[0, -1].legend(loc="best", fontsize=6, framealpha=0.6)
        fig.suptitle("The clairvoyant limit's front beside every law (lower-left is better)")
        self.save(fig, "limit_fronts", "The clairvoyant limit (docs/limit.md: the whole road known, the true "
                  "state, its comfort metric (W_k RMS unless the study's [limit] says comfort_weighting = \"flat\") minimised with a road-holding weight swept) against the "
                  "largest corner's RMS dynamic tyre load ratio, and every law's run of the study. The limit is "
                  "computed on the study's duration of each scenario; on the bump scenario too the road holding "
                  "is the tyre load ratio (what the limit reports), not the roll of the scenario's chart.")

    def all(self):
        self.road_estimate()
        self.chassis()
        self.damper_forces()
        self.force_vs_rate()
        self.timing()
        self.psd()
        self.comfort_handling()
        self.fronts()
        self.limit_fronts()


def welch(x, fs, seconds=2.5):
    """One-sided PSD by Welch's method (scipy.signal.welch): Hann window of about `seconds` (a power of two
    of samples), 50 % overlap, each segment's mean removed."""
    x = np.asarray(x, dtype=float)
    n = int(min(len(x), 2 ** int(round(math.log2(max(seconds * fs, 16))))))
    return scipy.signal.welch(x, fs, window="hann", nperseg=n, noverlap=n // 2, detrend="constant",
                              scaling="density")
