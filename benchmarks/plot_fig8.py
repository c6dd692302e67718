#!/usr/bin/env python3
"""Turns puppetry-bench's Google Benchmark JSON into the paper's Fig. 8 (Sect. 6.2.1) and a table.

    plot_fig8.py BUILD/bench/bench.json [more.json ...] --svg BUILD/bench/fig8.svg --md BUILD/bench/fig8.md \
        [--machine "CPU model"]

Several JSON files are merged, a case in a later file replacing the same case in an earlier one
(e.g. a full run, then a re-run of a few cases with --benchmark_filter).

Draws time per query vs number of combinations (log-log), one line per search (BM_BaselineSearch,
BM_ExhaustiveSearch, BM_MaskSearch over N), with the paper's three points marked (its fps turned
into time per frame: whole-frame time of the paper's application on its 2017 Intel i7, not a
search time), writes a markdown table of every case, and prints the issue-6 figures: MaskSearch
vs ExhaustiveSearch at 2^14, both vs the baseline at 472, ExhaustiveSearch's combinations per
second, MaskSearch's fitted growth exponent, and the per-frame update in us and as a share of a
60 Hz frame. Python 3 standard library only.

Times are medians over the repetitions (the `_median` aggregates, or the median of the plain
runs when no aggregates were written) of CPU time per iteration (one thread: the search's own
cost, not the time the loaded machine spent on other processes).
"""

import argparse
import json
import math
import re
import statistics
import sys
from collections import defaultdict

# The paper's Fig. 8 / Sect. 6.2.1 points: combinations -> frames per second (whole application).
PAPER_POINTS = [(472, 104.0), (8192, 22.0), (16384, 9.0)]
SEARCHES = [
    ("BM_BaselineSearch", "baseline (Algorithm 1 as written)", "#d62728"),
    ("BM_ExhaustiveSearch", "ExhaustiveSearch", "#1f77b4"),
    ("BM_MaskSearch", "MaskSearch", "#2ca02c"),
]
UNIT_TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
FRAME_60HZ_US = 1e6 / 60.0


def load(path):
    """run_name -> dict(time_us=median cpu time, real_us=median real time, counters=..., label)."""
    with open(path) as f:
        doc = json.load(f)
    runs = defaultdict(list)
    medians = {}
    for b in doc.get("benchmarks", []):
        name = b.get("run_name") or b["name"]
        scale = UNIT_TO_US.get(b.get("time_unit", "ns"), 1e-3)
        rec = {
            "time_us": b["cpu_time"] * scale,
            "real_us": b["real_time"] * scale,
            "label": b.get("label", ""),
            "counters": {k: v for k, v in b.items() if isinstance(v, (int, float)) and k not in (
                "cpu_time", "real_time", "iterations", "repetitions", "repetition_index", "threads",
                "family_index", "per_family_instance_index")},
            "error": b.get("error_message") if b.get("error_occurred") else None,
        }
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = rec
        else:
            runs[name].append(rec)
    out = dict(medians)
    for name, rs in runs.items():
        if name in out:
            continue
        ok = [r for r in rs if not r["error"]]
        if not ok:
            out[name] = rs[0]
            continue
        rec = dict(ok[0])
        rec["time_us"] = statistics.median(r["time_us"] for r in ok)
        rec["real_us"] = statistics.median(r["real_us"] for r in ok)
        out[name] = rec
    return doc.get("context", {}), out


def series(results, family):
    """[(N, rec)] for names family/N, sorted by N."""
    pat = re.compile("^" + re.escape(family) + r"/(\d+)$")
    pts = []
    for name, rec in results.items():
        m = pat.match(name)
        if m and not rec.get("error"):
            pts.append((int(m.group(1)), rec))
    return sorted(pts, key=lambda p: p[0])


def fit_loglog(xs, ys):
    """Least-squares slope of log y vs log x."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx if sxx > 0 else float("nan")


def fit_linear(xs, ys):
    """(slope, intercept) of y vs x."""
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((a - mx) ** 2 for a in xs)
    slope = sum((a - mx) * (b - my) for a, b in zip(xs, ys)) / sxx
    return slope, my - slope * mx


def fmt_us(t):
    if t is None:
        return "—"
    if t >= 1e5:
        return "%.0f" % t
    if t >= 100:
        return "%.1f" % t
    if t >= 1:
        return "%.2f" % t
    return "%.3f" % t


def svg_plot(results, machine, path):
    W, H = 760, 520
    L, R, T, B = 80, 230, 50, 70
    pw, ph = W - L - R, H - T - B
    lines = [(fam, label, color, series(results, fam)) for fam, label, color in SEARCHES]
    paper = [(n, 1e6 / fps) for n, fps in PAPER_POINTS]
    xs = [n for _, _, _, pts in lines for n, _ in pts] + [n for n, _ in paper]
    ys = [r["time_us"] for _, _, _, pts in lines for _, r in pts] + [t for _, t in paper]
    if not xs:
        xs, ys = [32, 2 ** 20], [0.01, 1e5]
    x0, x1 = math.log10(min(xs)) - 0.15, math.log10(max(xs)) + 0.15
    y0, y1 = math.floor(math.log10(min(ys)) - 0.1), math.ceil(math.log10(max(ys)) + 0.1)

    def X(n):
        return L + (math.log10(n) - x0) / (x1 - x0) * pw

    def Y(t):
        return T + ph - (math.log10(t) - y0) / (y1 - y0) * ph

    o = []
    o.append('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d" '
             'font-family="Helvetica, Arial, sans-serif" font-size="12">' % (W, H, W, H))
    o.append('<rect width="100%" height="100%" fill="white"/>')
    o.append('<text x="%d" y="22" font-size="15" font-weight="bold">Intention search: time per query vs '
             'number of combinations (cf. paper Fig. 8)</text>' % L)
    o.append('<text x="%d" y="38" fill="#555">puppetry-bench, median CPU time per query, one core: %s</text>'
             % (L, esc(machine)))
    # grid and ticks
    for e in range(math.ceil(x0), math.floor(x1) + 1):
        x = X(10 ** e)
        o.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#ddd"/>' % (x, T, x, T + ph))
        o.append('<text x="%.1f" y="%d" text-anchor="middle">10<tspan dy="-6" font-size="9">%d</tspan></text>'
                 % (x, T + ph + 18, e))
    for e in range(y0, y1 + 1):
        y = Y(10 ** e)
        o.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (L, y, L + pw, y))
        o.append('<text x="%d" y="%.1f" text-anchor="end">%s</text>' % (L - 6, y + 4, tick_label(e)))
    for k in (5, 10, 15, 20):
        n = 2 ** k
        if x0 <= math.log10(n) <= x1:
            o.append('<text x="%.1f" y="%d" text-anchor="middle" fill="#888" font-size="10">2<tspan dy="-5" '
                     'font-size="8">%d</tspan></text>' % (X(n), T + ph + 32, k))
    o.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#333"/>' % (L, T, pw, ph))
    o.append('<text x="%.1f" y="%d" text-anchor="middle">number of combinations in the table</text>'
             % (L + pw / 2, H - 18))
    o.append('<text transform="translate(20,%.1f) rotate(-90)" text-anchor="middle">time per query</text>'
             % (T + ph / 2))
    # 60 Hz frame budget
    if 10 ** y0 <= FRAME_60HZ_US <= 10 ** y1:
        y = Y(FRAME_60HZ_US)
        o.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#999" stroke-dasharray="6,4"/>' % (L, y, L + pw, y))
        o.append('<text x="%d" y="%.1f" fill="#777" font-size="10">60 Hz frame (16.7 ms)</text>' % (L + 4, y - 4))
    # lines
    ly = T + 10
    for fam, label, color, pts in lines:
        if not pts:
            continue
        sweep = [(n, r) for n, r in pts if n & (n - 1) == 0]
        other = [(n, r) for n, r in pts if n & (n - 1) != 0]
        o.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>'
                 % (color, " ".join("%.1f,%.1f" % (X(n), Y(r["time_us"])) for n, r in sweep)))
        for n, r in sweep:
            o.append('<circle cx="%.1f" cy="%.1f" r="3" fill="%s"><title>%s/%d: %s us</title></circle>'
                     % (X(n), Y(r["time_us"]), color, fam, n, fmt_us(r["time_us"])))
        for n, r in other:
            o.append('<rect x="%.1f" y="%.1f" width="8" height="8" fill="white" stroke="%s" stroke-width="2">'
                     '<title>%s/%d (%s): %s us</title></rect>'
                     % (X(n) - 4, Y(r["time_us"]) - 4, color, fam, n, esc(r["label"]), fmt_us(r["time_us"])))
        o.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="%s" stroke-width="2"/>' % (L + pw + 12, ly, L + pw + 36, ly, color))
        o.append('<text x="%d" y="%d">%s</text>' % (L + pw + 42, ly + 4, esc(label)))
        ly += 20
    # the paper's points
    for n, t in paper:
        x, y = X(n), Y(t)
        o.append('<path d="M%.1f,%.1f l6,6 l-6,6 l-6,-6 z" fill="#ff7f0e" stroke="#333" stroke-width="0.5">'
                 '<title>paper: %d combinations, %.0f ms per frame</title></path>' % (x, y - 6, n, t / 1e3))
        o.append('<text x="%.1f" y="%.1f" font-size="10" fill="#b35900">%d fps</text>'
                 % (x + 8, y - 6, round(1e6 / t)))
    o.append('<circle cx="%d" cy="%d" r="3" fill="#555"/>' % (L + pw + 24, ly))
    o.append('<text x="%d" y="%d">1 motion, 5..20 joints</text>' % (L + pw + 42, ly + 4))
    ly += 20
    o.append('<rect x="%d" y="%d" width="8" height="8" fill="white" stroke="#555" stroke-width="2"/>' % (L + pw + 20, ly - 4))
    o.append('<text x="%d" y="%d">paper\u2019s 9 motions (472)</text>' % (L + pw + 42, ly + 4))
    ly += 24
    o.append('<path d="M%d,%d l6,6 l-6,6 l-6,-6 z" fill="#ff7f0e" stroke="#333" stroke-width="0.5"/>' % (L + pw + 24, ly - 6))
    o.append('<text x="%d" y="%d">paper, 1/fps</text>' % (L + pw + 42, ly + 4))
    for i, s in enumerate(["(whole-frame time of the", "paper's application on a", "2017 Intel i7: 104, 22 and",
                           "9 fps at 472, 8192 and", "16384 combinations; not", "a search time alone)"]):
        o.append('<text x="%d" y="%d" font-size="10" fill="#555">%s</text>' % (L + pw + 42, ly + 20 + 13 * i, s))
    o.append('</svg>')
    with open(path, "w") as f:
        f.write("\n".join(o) + "\n")


def tick_label(e):
    t = 10.0 ** e  # microseconds
    if t < 1:
        return "%g ns" % (t * 1e3)
    if t < 1e3:
        return "%g µs" % t
    if t < 1e6:
        return "%g ms" % (t / 1e3)
    return "%g s" % (t / 1e6)


def esc(s):
    return str(s).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def figures(results):
    """The issue-6 done-when figures, as (key, text, value) lines."""
    out = []
    base = dict(series(results, "BM_BaselineSearch"))
    exh = dict(series(results, "BM_ExhaustiveSearch"))
    mask = dict(series(results, "BM_MaskSearch"))
    n14 = 2 ** 14
    if n14 in mask and n14 in exh:
        r = exh[n14]["time_us"] / mask[n14]["time_us"]
        out.append(("mask_vs_exhaustive_2^14", "MaskSearch vs ExhaustiveSearch at 2^14 = 16384 combinations: "
                    "%.0fx faster (%s us vs %s us; target >= 100x)" % (r, fmt_us(mask[n14]["time_us"]),
                                                                     fmt_us(exh[n14]["time_us"])), r))
    pts = [n for n in (472, 8192, 2 ** 14) if n in mask and n in exh]
    if pts:
        out.append(("exhaustive_over_mask", "ExhaustiveSearch / MaskSearch time: " + ", ".join(
            "%.1fx at %d" % (exh[n]["time_us"] / mask[n]["time_us"], n) for n in pts) + " (same run)", None))
    for fam, d in (("ExhaustiveSearch", exh), ("MaskSearch", mask)):
        if 472 in d and 472 in base:
            r = base[472]["time_us"] / d[472]["time_us"]
            out.append(("%s_vs_baseline_472" % fam, "%s vs baseline at 472 combinations: %.1fx faster "
                        "(%s us vs %s us; target >= 10x)" % (fam, r, fmt_us(d[472]["time_us"]),
                                                             fmt_us(base[472]["time_us"])), r))
    for fam, d in (("Baseline", base), ("ExhaustiveSearch", exh)):
        if d:
            rates = [(n, n / (r["time_us"] * 1e-6)) for n, r in d.items()]
            big = [x for x in rates if x[0] >= 2 ** 10] or rates
            lo = min(big, key=lambda x: x[1])
            nmax = max(d)
            out.append(("%s_combinations_per_s" % fam, "%s visits %.3g combinations/s at N = %d; lowest %.3g at N = %d "
                        "(over N >= 1024; target >= 1e8 for ExhaustiveSearch)" % (
                            fam, nmax / (d[nmax]["time_us"] * 1e-6), nmax, lo[1], lo[0]), lo[1]))
    pow2 = sorted((n, r["time_us"]) for n, r in mask.items() if n >= 32 and n & (n - 1) == 0)
    if len(pow2) >= 3:
        ns, ts = [p[0] for p in pow2], [p[1] for p in pow2]
        mus = [math.log2(n) for n in ns]
        e_n = fit_loglog(ns, ts)
        e_mu = fit_loglog(mus, ts)
        slope, icpt = fit_linear(mus, ts)
        growth = ts[-1] / ts[0]
        jr = mus[-1] / mus[0]
        out.append(("mask_exponent_vs_N", "MaskSearch growth from 2^%d to 2^%d combinations: time x%.2f while the "
                    "active joints grow x%.1f (%d -> %d); fitted t ~ N^%.3f, t ~ joints^%.2f "
                    "(<= 1 is at most linear in the joints); linear fit %.4f us + %.4f us per joint" % (
                        mus[0], mus[-1], growth, jr, mus[0], mus[-1], e_n, e_mu, icpt, slope), e_n))
        out.append(("mask_exponent_vs_joints", "", e_mu))
    if exh:
        pow2e = sorted((n, r["time_us"]) for n, r in exh.items() if n >= 32 and n & (n - 1) == 0)
        if len(pow2e) >= 3:
            out.append(("exhaustive_exponent_vs_N", "ExhaustiveSearch fitted t ~ N^%.3f" % fit_loglog(
                [p[0] for p in pow2e], [p[1] for p in pow2e]), None))
    for name, rec in sorted(results.items()):
        if name.startswith("BM_Update"):
            t = rec["time_us"]
            out.append(("update:" + name, "%s: %s us per frame (median), %.3f %% of a 60 Hz frame (aim < 20 us)" % (
                name, fmt_us(t), 100.0 * t / FRAME_60HZ_US), t))
    return out


def markdown(results, machine, figs, path):
    o = ["# puppetry-bench results", "", "Machine: %s. Median CPU time of the repetitions, one thread." % machine, ""]
    o.append("## Fig. 8: intention search vs table size")
    o.append("")
    base = dict(series(results, "BM_BaselineSearch"))
    exh = dict(series(results, "BM_ExhaustiveSearch"))
    mask = dict(series(results, "BM_MaskSearch"))
    o.append("| combinations | table | baseline µs | ExhaustiveSearch µs | MaskSearch µs | exhaustive / mask | "
             "baseline / exhaustive | paper ms/frame |")
    o.append("|---:|---|---:|---:|---:|---:|---:|---:|")
    paper = dict(PAPER_POINTS)
    for n in sorted(set(base) | set(exh) | set(mask)):
        label = next((d[n]["label"] for d in (base, exh, mask) if n in d and d[n]["label"]), "")
        b, e, m = (d[n]["time_us"] if n in d else None for d in (base, exh, mask))
        o.append("| %d | %s | %s | %s | %s | %s | %s | %s |" % (
            n, label, fmt_us(b), fmt_us(e), fmt_us(m),
            "%.0f" % (e / m) if e and m else "—", "%.1f" % (b / e) if b and e else "—",
            "%.1f (%g fps)" % (1e3 / paper[n], paper[n]) if n in paper else ""))
    o.append("")
    o.append("Table labels: `paper` = the paper's 9 motions (5 active joints for idle/walk/run, 7 for the jumps) "
             "on 15 tracker joints; `MxK/J` = M motions with K active joints each on J recogniser joints. "
             "The paper's column is 1/fps of its whole application on a 2017 Intel i7 (Sect. 6.2.1), not a search time.")
    o.extend(knn_section(results))
    o.extend(simple_section(results, "Feature extraction (one window)", ("BM_PaperFeatures", "BM_HeadingFeatures")))
    o.extend(simple_section(results, "Per frame", ("BM_RecogniserPush", "BM_Update")))
    o.extend(simple_section(results, "ASF/AMC parsing", ("BM_Asf", "BM_Amc"), bytes_rate=True))
    o.append("")
    o.append("## Figures (issue 6)")
    o.append("")
    for key, text, _ in figs:
        if text:
            o.append("- " + text)
    o.append("")
    o.append("## Every case")
    o.append("")
    o.append("| case | median CPU µs | median real µs | counters |")
    o.append("|---|---:|---:|---|")
    for name, rec in sorted(results.items(), key=lambda kv: natural_key(kv[0])):
        if rec.get("error"):
            o.append("| %s | skipped | | %s |" % (name, esc(rec["error"])))
            continue
        cs = ", ".join("%s=%s" % (k, fmt_counter(v)) for k, v in sorted(rec["counters"].items()))
        if rec["label"]:
            cs = (rec["label"] + "; " + cs) if cs else rec["label"]
        o.append("| %s | %s | %s | %s |" % (name, fmt_us(rec["time_us"]), fmt_us(rec["real_us"]), cs))
    o.append("")
    with open(path, "w") as f:
        f.write("\n".join(o))


def knn_section(results):
    """FlannSearch vs brute force: one row per (dims, n), one column per engine."""
    engines = [("BM_BruteForceKnn", "BruteForceKnn"), ("BM_FlannKdTreeSingle", "FLANN single kd-tree (exact)"),
               ("BM_FlannKdTreeExact", "FLANN kd-tree, checks -1 (exact)"), ("BM_FlannKdTreeApprox", "FLANN 4 trees, 64 checks"),
               ("BM_FlannLinear", "FLANN linear")]
    pat = re.compile(r"^(BM_\w+)/dims:(\d+)/n:(\d+)$")
    cells, keys = {}, set()
    for name, rec in results.items():
        m = pat.match(name)
        if m and not rec.get("error"):
            k = (int(m.group(2)), int(m.group(3)))
            keys.add(k)
            cells[(m.group(1), k)] = rec
    if not keys:
        return []
    o = ["", "## k-NN: FlannSearch vs brute force (k = 9, synthetic clustered data)", "",
         "µs per query (median); recall of the exact 9 nearest and index build time in parentheses where not exact / not trivial.", "",
         "| dims | windows | " + " | ".join(e[1] for e in engines) + " |", "|---:|---:|" + "---:|" * len(engines)]
    for k in sorted(keys):
        row = []
        for fam, _ in engines:
            r = cells.get((fam, k))
            if not r:
                row.append("—")
                continue
            t = fmt_us(r["time_us"])
            extra = []
            rc = r["counters"].get("recall")
            if rc is not None and rc < 0.9995:
                extra.append("recall %.2f" % rc)
            b = r["counters"].get("build_s")
            if b is not None and b >= 0.05:
                extra.append("build %.2g s" % b)
            row.append(t + (" (" + ", ".join(extra) + ")" if extra else ""))
        o.append("| %d | %d | %s |" % (k[0], k[1], " | ".join(row)))
    return o


def simple_section(results, title, prefixes, bytes_rate=False):
    rows = [(n, r) for n, r in sorted(results.items(), key=lambda kv: natural_key(kv[0])) if n.startswith(prefixes)]
    if not rows:
        return []
    o = ["", "## " + title, "", "| case | median CPU µs | %s |" % ("MB/s" if bytes_rate else "note"), "|---|---:|---|"]
    for n, r in rows:
        if r.get("error"):
            o.append("| %s | skipped | %s |" % (n, esc(r["error"])))
            continue
        if bytes_rate:
            bps = r["counters"].get("bytes_per_second")
            note = "%.0f" % (bps / 1e6) if bps else ""
        else:
            note = r["label"]
            if n.startswith("BM_Update"):
                note = "%.3f %% of a 60 Hz frame; %s" % (100.0 * r["time_us"] / FRAME_60HZ_US, r["label"])
        o.append("| %s | %s | %s |" % (n, fmt_us(r["time_us"]), esc(note)))
    return o


def fmt_counter(v):
    if isinstance(v, float) and (abs(v) >= 1e5 or (v != 0 and abs(v) < 1e-2)):
        return "%.3g" % v
    if isinstance(v, float):
        return "%.4g" % v
    return str(v)


def natural_key(s):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", s)]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("json", nargs="+")
    ap.add_argument("--svg", default=None)
    ap.add_argument("--md", default=None)
    ap.add_argument("--machine", default=None, help="CPU model (default: from the JSON context)")
    a = ap.parse_args(argv)
    context, results = {}, {}
    for path in a.json:
        c, r = load(path)
        context = context or c
        results.update(r)
    machine = a.machine or "%s, %s CPUs at %s MHz" % (context.get("host_name", "?"), context.get("num_cpus", "?"),
                                                      context.get("mhz_per_cpu", "?"))
    figs = figures(results)
    if a.svg:
        svg_plot(results, machine, a.svg)
        print("plot_fig8: wrote", a.svg)
    if a.md:
        markdown(results, machine, figs, a.md)
        print("plot_fig8: wrote", a.md)
    print("machine:", machine)
    for _, text, _ in figs:
        if text:
            print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
