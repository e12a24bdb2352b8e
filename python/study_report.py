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
import json
import os
import sys

import numpy as np

from report_document import Doc, cell, fmt_change, fmt_value, md_table, num, write_whole
from report_figures import Figures
from report_study import (COLUMN_BY_KEY, COLUMNS, COMFORT_LABEL, HANDLING_LABEL, READING_INDICES, TIMING, Study,
                          comfort_key)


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


NO_LIMIT = ("This study ran no clairvoyant limit (its study file has no `[limit]` table, docs/limit.md): no "
            "share of the gap to the limit is given.")


def limit_section(study, doc):
    """The clairvoyant limit of each scenario: its runs, and per law the share of the gap from passive to
    the limit at passive's road holding it closes."""
    doc.h(2, "The clairvoyant limit")
    if not study.limits:
        doc.p(NO_LIMIT)
        return
    doc.p("The best any semi-active damping sequence could do on each scenario's run (docs/limit.md): the road "
          "known in advance, the true state, the scenario's car and damper (its lag included), the comfort metric "
          "of each table (the W_k RMS heave acceleration by default, the flat RMS with comfort_weighting = "
          "\"flat\") minimised with a weight on the mean squared tyre load ratio, swept over the front's "
          "points. The limit at passive's road holding is interpolated on the front at passive's RMS tyre load "
          "ratio; \"(bound)\": the whole front holds the road better than passive, and its point of best comfort "
          "stands for the limit there (the limit at passive's road holding is at most that). Run times are "
          "wall-clock on this machine (the starts' runs included).")
    rows = []
    for sc in study.scenarios:
        name = sc["name"]
        if name not in study.limits:
            continue
        lim = study.limits[name]
        e = lim["entry"]
        key = comfort_key(lim["limit"])
        passive, at, _ = study.limit_gap(name)
        interpolated = lim["front"]["at_passive_road_holding"][key] is not None
        rows.append([name, fmt_value(e["duration_s"]), lim["limit"]["damper"], fmt_value(lim["limit"]["time_constant"]),
                     str(len(lim["front"]["points"])), COMFORT_LABEL[key], fmt_value(passive[key]),
                     fmt_value(passive["tyre_load_rms_ratio"]),
                     "not reached" if at is None else
                     cell(at, passive[key]) + ("" if interpolated else " (bound)"),
                     fmt_value(e["wall_time_s"])])
    doc.table("limit runs", ["scenario", "duration [s]", "damper", "valve time constant [s]", "front points",
                             "comfort metric", "passive comfort [m/s^2]", "passive RMS tyre load / static [-]",
                             "limit comfort at passive's road holding [m/s^2]", "run time [s]"], rows)
    doc.p("Per law: the share of the gap from passive to the limit (at passive's road holding) it closes, "
          "(passive - law) / (passive - limit) on the limit's comfort metric; 100 % would be the limit, a "
          "negative share is worse comfort than passive. The law's road holding is given beside: a law whose "
          "tyre load ratio is above passive's buys part of its share with road holding.")
    for sc in study.scenarios:
        name = sc["name"]
        if name not in study.limits:
            continue
        passive, at, gap = study.limit_gap(name)
        key = comfort_key(study.limits[name]["limit"])
        rows = [[ctrl, fmt_value(m[key]), fmt_value(m["tyre_load_rms_ratio"]),
                 "n/a" if share is None else "%.1f %%" % (100.0 * share)] for ctrl, m, share in gap]
        doc.h(3, "%s: the share of the gap to the limit" % name)
        if at is None:
            doc.p("The limit front of %s does not reach passive's road holding (%s): no share is given." % (
                name, fmt_value(passive["tyre_load_rms_ratio"])))
        doc.table("limit gap scenario=%s" % name, ["controller", COMFORT_LABEL[key] + " [m/s^2]",
                                                    "RMS tyre load / static [-]", "share of the gap closed"], rows)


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

    limit_section(study, doc)

    doc.h(2, "Computation time against the sampling period")
    headers, rows = timing_table(study)
    doc.table("timing", headers, rows)

    doc.h(2, "Figures")
    for stem, caption in figs.made:
        doc.fig(stem, caption)

    write_whole(os.path.join(out, "report.md"), doc.markdown())
    write_whole(os.path.join(out, "report.html"), doc.html(figs.dir, "Semi-active suspension study: %s" % cfg["name"]))

    h_headers, h_rows = headline(study)
    summary = md_table("headline", h_headers, h_rows)
    durations = ", ".join("%s %s s" % (sc["name"], num(sc["duration_s"])) for sc in study.scenarios)
    write_whole(os.path.join(out, "summary.md"),
                "Changes against %s in brackets; estimation: %s; plant damper: %s; durations: %s. %s\n\n%s\n" % (
                    study.reference, cfg["estimation"], study.scenarios[0]["damper"], durations, load_note(cfg),
                    summary))

    tables = {b[1]: {"headers": b[2], "rows": b[3]} for b in doc.blocks if b[0] == "table"}
    tables["headline"] = {"headers": h_headers, "rows": h_rows}
    tables["figures"] = [stem for stem, _ in figs.made]
    write_whole(os.path.join(out, "tables.json"), json.dumps(tables, indent=1))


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
