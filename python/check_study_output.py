#!/usr/bin/env python3
"""Checks a `semiactive study` output folder (run by ctest, tests/study).

Usage: check_study_output.py OUT_DIR

- every run of the manifest has a non-empty CSV and JSON;
- every figure of the report (FIGURES) exists as a non-empty PNG and SVG, and report.md links it;
- report.md, report.html and summary.md exist and are non-empty; report.html embeds every figure;
- every metrics table of report.md has a row per run, and each number in it equals the JSON value
  (to the 4 printed significant digits) with the printed change against the reference recomputed from
  the JSON; the timing table's mean / p99 / max likewise; the HTML tables hold the same strings.
- with a limit (study.json "limit"): its files exist, the limit_fronts figure is shown, the limit's passive
  is the study's passive run, and each law's share of the gap to the limit in report.md equals
  (passive - law) / (passive - limit at passive's road holding) recomputed from the JSON files; without
  one, report.md says so and shows no limit figure.
Prints one line per failure and a closing "N passed, N failed" line; exits non-zero on any failure.
"""
import json
import os
import re
import sys
from html.parser import HTMLParser

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_study import COLUMNS, comfort_key, limit_at_passive  # noqa: E402  (label, key and scale of each column)

FIGURES = ["road_estimate", "chassis", "damper_forces", "force_vs_rate_rr", "timing", "psd_heave",
           "comfort_handling"]
CELL = re.compile(r"^\s*(?P<v>[-+0-9.eE]+|n/a)(?:\s+\((?P<c>[-+][0-9.]+) %\))?\s*$")


class Checks:
    def __init__(self):
        self.passed = 0
        self.failed = []

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failed.append(what)
            print("FAIL: " + what)


def nonempty(path):
    return os.path.isfile(path) and os.path.getsize(path) > 0


def md_tables(text):
    """{tag: (headers, rows)} of the tables marked `<!-- table: TAG -->` in the Markdown."""
    tables = {}
    lines = text.splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"^<!-- table: (.*) -->$", line)
        if not m:
            continue
        split = lambda s: [c.strip() for c in s.strip().strip("|").split("|")]  # noqa: E731
        headers = split(lines[i + 1])
        rows = []
        for row in lines[i + 3:]:
            if not row.startswith("|"):
                break
            rows.append(split(row))
        tables[m.group(1)] = (headers, rows)
    return tables


class HtmlTables(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tables, self.images = {}, 0
        self._tag, self._row, self._cell = None, None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self._tag = a.get("data-table")
            self.tables[self._tag] = []
        elif tag == "tr" and self._tag is not None:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = ""
        elif tag == "img" and a.get("src", "").startswith("data:image/png;base64,") and len(a["src"]) > 1000:
            self.images += 1

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[self._tag].append(self._row)
            self._row = None
        elif tag == "table":
            self._tag = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def close(printed, true, rel=5.001e-4):
    """A value printed with 4 significant digits equals the true one to half its last digit."""
    return abs(printed - true) <= rel * abs(true) + 1e-12


def check_limit(c, out, manifest, runs, md, tables):
    limit = manifest.get("limit")
    if not limit:
        c.check("ran no clairvoyant limit" in md, "report.md says the study ran no limit")
        c.check("figures/limit_fronts.png" not in md, "report.md shows no limit figure without a limit")
        return
    for fig in ("limit_fronts",):
        for ext in ("png", "svg"):
            c.check(nonempty(os.path.join(out, "figures", fig + "." + ext)), "figure %s.%s non-empty" % (fig, ext))
        c.check("figures/%s.png" % fig in md, "report.md shows figure " + fig)
    scenarios = [sc["name"] for sc in manifest["scenarios"]]
    c.check(sorted(e["scenario"] for e in limit["scenarios"]) == sorted(scenarios), "a limit per scenario")
    c.check("limit runs" in tables and len(tables["limit runs"][1]) == len(limit["scenarios"]),
            "report.md has the limit runs table, a row per limit")
    for e in limit["scenarios"]:
        name = e["scenario"]
        for key in ("json", "front_json", "commands"):
            c.check(nonempty(os.path.join(out, e[key])), "limit file written and non-empty: " + e[key])
        c.check(e["wall_time_s"] > 0.0, "%s: the limit's run time is recorded" % name)
        with open(os.path.join(out, e["json"])) as f:
            lim = json.load(f)
        with open(os.path.join(out, e["front_json"])) as f:
            front = json.load(f)
        passive = lim["passive"]
        c.check(abs(lim["duration"] - next(sc["duration_s"] for sc in manifest["scenarios"] if sc["name"] == name))
                < 1e-12, "%s: the limit ran the study's duration" % name)
        study_passive = runs.get((name, "passive"))
        if study_passive is not None:
            for key in ("heave_acceleration_rms", "tyre_load_rms_ratio"):
                c.check(abs(float(study_passive[key]) - float(passive[key])) <= 1e-12 * abs(float(passive[key])),
                        "%s: the limit's passive %s equals the study's passive run" % (name, key))
        at = limit_at_passive(lim, front)
        key = comfort_key(lim)
        if at is not None:
            c.check(at <= float(passive[key]) * (1.0 + 1e-9),
                    "%s: the limit at passive's road holding is no worse than passive" % name)
        tag = "limit gap scenario=" + name
        c.check(tag in tables, "report.md has the limit gap table of " + name)
        if tag not in tables:
            continue
        headers, rows = tables[tag]
        c.check(sorted(r[0] for r in rows) == sorted(ctrl for (s, ctrl) in runs if s == name),
                "%s: a limit gap row per run" % name)
        for row in rows:
            m = runs.get((name, row[0]))
            if m is None:
                continue
            where = "%s / %s" % (name, row[0])
            c.check(close(float(row[1]), float(m[key])), "gap table comfort equals JSON: " + where)
            c.check(close(float(row[2]), float(m["tyre_load_rms_ratio"])), "gap table tyre load equals JSON: " + where)
            gap = float(passive[key]) - at if at is not None else 0.0
            if gap <= 0.0:
                c.check(row[3] == "n/a", "share n/a without a limit below passive: " + where)
                continue
            share = 100.0 * (float(passive[key]) - float(m[key])) / gap
            mm = re.match(r"^([-+0-9.]+) %$", row[3])
            c.check(mm is not None and abs(float(mm.group(1)) - share) <= 0.05 + 1e-9,
                    "share of the gap equals the JSON's (%.3f %%): %s = '%s'" % (share, where, row[3]))


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    out = argv[1]
    c = Checks()
    with open(os.path.join(out, "study.json")) as f:
        manifest = json.load(f)
    reference = manifest["study"]["reference"]
    runs = {}
    for r in manifest["runs"]:
        c.check(nonempty(os.path.join(out, r["csv"])), "CSV written and non-empty: " + r["csv"])
        c.check(nonempty(os.path.join(out, r["json"])), "JSON written and non-empty: " + r["json"])
        with open(os.path.join(out, r["json"])) as f:
            runs[(r["scenario"], r["controller"])] = json.load(f)["metrics"]
    c.check(len(runs) > 0, "the study has runs")

    for name in ("report.md", "report.html", "summary.md", "study.json"):
        c.check(nonempty(os.path.join(out, name)), name + " written and non-empty")
    with open(os.path.join(out, "report.md")) as f:
        md = f.read()
    with open(os.path.join(out, "report.html")) as f:
        page = f.read()
    for fig in FIGURES:
        for ext in ("png", "svg"):
            c.check(nonempty(os.path.join(out, "figures", fig + "." + ext)), "figure %s.%s non-empty" % (fig, ext))
        c.check("figures/%s.png" % fig in md, "report.md shows figure " + fig)
    parser = HtmlTables()
    parser.feed(page)
    c.check(parser.images >= len(FIGURES), "report.html embeds every figure (%d of %d)" % (parser.images, len(FIGURES)))

    tables = md_tables(md)
    # Metrics tables: every number against the JSON.
    labels = {"%s [%s]" % (label, unit): (key, scale) for key, label, scale, unit in COLUMNS}
    for sc in manifest["scenarios"]:
        name = sc["name"]
        tag = "metrics scenario=" + name
        c.check(tag in tables, "report.md has the metrics table of " + name)
        if tag not in tables:
            continue
        headers, rows = tables[tag]
        expected = sorted(ctrl for (s, ctrl) in runs if s == name)
        c.check(sorted(r[0] for r in rows) == expected, "%s: a row per run (%s)" % (name, ", ".join(expected)))
        for row in rows:
            m = runs.get((name, row[0]))
            if m is None:
                continue
            base = runs.get((name, reference))
            for h, text in zip(headers[1:], row[1:]):
                key, scale = labels[h]
                where = "%s / %s / %s = '%s'" % (name, row[0], h, text)
                mm = CELL.match(text)
                c.check(mm is not None, "cell parses: " + where)
                if mm is None:
                    continue
                true = scale * float(m[key])
                c.check(close(float(mm.group("v")), true), "value equals the JSON (%.6g): %s" % (true, where))
                # The report prints no change against a reference that is rounding noise (<= 1e-12, SI).
                if row[0] != reference and base is not None and abs(float(base[key])) > 1e-12:
                    change = 100.0 * (float(m[key]) - float(base[key])) / abs(float(base[key]))
                    c.check(mm.group("c") is not None and abs(float(mm.group("c")) - change) <= 0.05 + 1e-9,
                            "change equals the JSON's (%+.3f %%): %s" % (change, where))
    # Timing table.
    c.check("timing" in tables, "report.md has the timing table")
    if "timing" in tables:
        headers, rows = tables["timing"]
        c.check(len(rows) == len(runs), "timing table: a row per run")
        keys = {"mean [us]": "controller_time_mean_us", "p99 [us]": "controller_time_p99_us",
                "max [us]": "controller_time_max_us"}
        for row in rows:
            m = runs.get((row[1], row[0]))
            c.check(m is not None, "timing row names a run: %s / %s" % (row[1], row[0]))
            if m is None:
                continue
            for h, text in zip(headers, row):
                if h in keys:
                    c.check(close(float(text), float(m[keys[h]])), "timing %s / %s / %s = %s equals the JSON (%.6g)"
                            % (row[1], row[0], h, text, float(m[keys[h]])))
    check_limit(c, out, manifest, runs, md, tables)
    # The HTML tables hold the same strings as the Markdown ones.
    for tag, (headers, rows) in tables.items():
        c.check(parser.tables.get(tag) == [headers] + rows, "report.html table '%s' equals report.md's" % tag)

    print("%d passed, %d failed" % (c.passed, len(c.failed)))
    return 0 if not c.failed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
