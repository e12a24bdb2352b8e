"""The report as blocks (headings, paragraphs, lists, tables, figures) rendered to Markdown and to
self-contained HTML from the same strings, the number formats of its tables, and files written whole."""
import base64
import html
import math
import os
import re
import tempfile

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


def write_whole(path, text):
    """Writes `text` to `path` through a temporary file in the same folder, renamed over it: a reader
    sees the old file or the new one, never half of one."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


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
