#!/usr/bin/env python3
"""Lag report (issue 12 item 3): per change of the ground truth, the lag to the decided change.

Reads the puppet's timeline.json (one object per frame: t, mode, motion, user_parts, raw_mode,
raw_motion) and a performer.tsv-style truth (t0, t1, mode, motion, user_parts, note). For every
truth boundary T where (mode, motion) changes, the lag is the time from T to the first frame
t >= T whose decided (mode, motion) equals the new segment's and stays so for --hold seconds
(or to the segment's end); "raw" is the same on the per-frame recogniser output (raw_mode,
raw_motion), so filter lag = decided - raw. A change not reached before the segment ends is
"missed". With --parts, HC segments must also match user_parts.

  scripts/lag-report.py build/demo/timeline.json data/demo/performer.tsv [--hold 0.3] [--parts]
  scripts/lag-report.py TIMELINE --first-recognised MODE [--motion M] [--want-parts P]
       (the spliced-arm case: time from the first frame recognised as anything but DM to the
        first frame in MODE/M/P)
Prints a table and the median; exit 0.
"""
import json
import statistics
import sys


def read_truth(path):
    rows = []
    with open(path) as f:
        for i, line in enumerate(f):
            c = line.rstrip("\n").split("\t")
            if i == 0 and c[0] == "t0":
                continue
            if len(c) < 4:
                continue
            parts = c[4] if len(c) > 4 else "-"
            rows.append((float(c[0]), float(c[1]), c[2], c[3], parts))
    return rows


def label(e, raw, parts):
    mode = e["raw_mode"] if raw else e["mode"]
    motion = e["raw_motion"] if raw else e["motion"]
    if mode == "DM":
        motion = "-"
    p = ",".join(e.get("user_parts", [])) if (parts and not raw and mode == "HC") else ""
    return (mode, motion, p)


def want(seg, parts):
    _, _, mode, motion, up = seg
    return (mode, "-" if mode == "DM" else motion, up if (parts and mode == "HC") else "")


def lag_at(tl, T, end, target, raw, parts, hold):
    n = len(tl)
    for k in range(n):
        t = tl[k]["t"]
        if t < T:
            continue
        if t >= end:
            return None
        if label(tl[k], raw, parts) != target:
            continue
        ok = True
        for q in range(k, n):
            tq = tl[q]["t"]
            if tq >= min(end, t + hold):
                break
            if label(tl[q], raw, parts) != target:
                ok = False
                break
        if ok:
            return t - T
    return None


def main(argv):
    hold, parts, first = 0.3, False, None
    args = []
    i = 1
    motion_want, parts_want = None, None
    while i < len(argv):
        a = argv[i]
        if a == "--hold":
            hold = float(argv[i + 1]); i += 2
        elif a == "--parts":
            parts = True; i += 1
        elif a == "--first-recognised":
            first = argv[i + 1]; i += 2
        elif a == "--motion":
            motion_want = argv[i + 1]; i += 2
        elif a == "--want-parts":
            parts_want = argv[i + 1]; i += 2
        else:
            args.append(a); i += 1
    with open(args[0]) as f:
        tl = json.load(f)
    if first:
        t_rec = next((e["t"] for e in tl if e["raw_mode"] != "DM"), None)

        def first_at(exact):
            for e in tl:
                if e["mode"] != first or (motion_want and e["motion"] != motion_want):
                    continue
                up = e.get("user_parts", [])
                if parts_want and (",".join(up) != parts_want if exact else not set(parts_want.split(",")) <= set(up)):
                    continue
                return e["t"]
            return None
        what = first + (" " + motion_want if motion_want else "")
        for exact in ([False, True] if parts_want else [True]):
            t_dec = first_at(exact)
            w = what + ((" parts = " if exact else " parts include ") + parts_want if parts_want else "")
            if t_rec is None or t_dec is None:
                print("first recognised frame %s, first %s frame: not reached" % (t_rec, w))
            else:
                print("first recognised frame %.2f s, first %s frame %.2f s: lag %.2f s" % (t_rec, w, t_dec, t_dec - t_rec))
        return 0
    truth = read_truth(args[1])
    lags, raws = [], []
    print("%7s  %-28s %-28s %9s %9s" % ("T (s)", "from", "to", "raw (s)", "lag (s)"))
    for a, b in zip(truth, truth[1:]):
        ta, tb = want(a, parts), want(b, parts)
        if ta[:2] == tb[:2] and (not parts or ta == tb):
            continue
        T = b[0]
        r = lag_at(tl, T, b[1], tb, True, parts, hold)
        d = lag_at(tl, T, b[1], tb, False, parts, hold)
        fmt = lambda x: "missed" if x is None else "%.2f" % x
        print("%7.2f  %-28s %-28s %9s %9s" % (T, " ".join(x for x in ta if x), " ".join(x for x in tb if x), fmt(r), fmt(d)))
        if d is not None:
            lags.append(d)
        if r is not None:
            raws.append(r)
    n = sum(1 for a, b in zip(truth, truth[1:]) if want(a, parts)[:2] != want(b, parts)[:2] or (parts and want(a, parts) != want(b, parts)))
    med = statistics.median(lags) if lags else float("nan")
    rmed = statistics.median(raws) if raws else float("nan")
    print("changes %d, reached %d (raw %d); median lag %.2f s (raw %.2f s), mean %.2f s, max %.2f s" % (
        n, len(lags), len(raws), med, rmed, statistics.mean(lags) if lags else float("nan"), max(lags) if lags else float("nan")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
