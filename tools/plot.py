#!/usr/bin/python3
"""Charts of pltrack outputs, as PNG (matplotlib; scripts/install-deps.sh installs it).

usage:
  tools/plot.py tracks TRACKS.csv --out PLOT.png     line IDs over time coloured by state, and the lifetime histogram
  tools/plot.py evaluate QUALITY.json --out PLOT.png coverage and IDs per true line (pltrack evaluate's JSON)
  tools/plot.py bench TABLE --out PLOT.png [--column C]
      bar chart of a benchmark table: Google Benchmark JSON (--benchmark_format=json; default column
      real_time) or a CSV whose first column names the step (default column: the first numeric one)

Frames of events with the tracks drawn on them: `pltrack render`.
The tracks file is read row by row: memory grows with the number of IDs and state changes, not rows.
"""
import argparse
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

# The colours of `pltrack render` (render/image.hpp), so charts and frames agree.
STATE_COLOURS = {"ACTIVE": "#ff2828", "HIBERNATED": "#ffd700"}


def read_track_spans(path):
    """Per ID: [(start_s, end_s, state)], runs of one state; times from the first row.

    Rows come every check interval; a run ends where the state changes or a
    report is missing (the next row more than 1.5 intervals later)."""
    runs, last, t0, interval = {}, {}, None, None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t, ident, state = int(row["t_us"]), int(row["id"]), row["state"]
            if ident < 0:
                continue  # lines without an ID (INITIALIZING) have no row on the chart
            t0 = t if t0 is None else t0
            ts = (t - t0) / 1e6
            prev = last.get(ident)
            if prev is not None and ts > prev:
                interval = ts - prev if interval is None else min(interval, ts - prev)
            r = runs.setdefault(ident, [])
            if r and r[-1][2] == state and ts - prev <= 1.5 * (interval or float("inf")):
                r[-1][1] = ts
            else:
                r.append([ts, ts, state])
            last[ident] = ts
    pad = interval or 0.02  # a row stands for one check interval
    return {i: [(a, b + pad, s) for a, b, s in r] for i, r in runs.items()}


def plot_tracks(args):
    spans = read_track_spans(args.input)
    if not spans:
        sys.exit(f"{args.input}: no rows with an ID")
    fig, (ax, hx) = plt.subplots(1, 2, figsize=(12, 4.5), gridspec_kw={"width_ratios": [2.2, 1]})
    for ident, runs in spans.items():
        for state, colour in STATE_COLOURS.items():
            bars = [(a, b - a) for a, b, s in runs if s == state]
            if bars:
                ax.broken_barh(bars, (ident - 0.4, 0.8), color=colour, edgecolor="none")
    ax.set_xlabel("time since the first tracks row (s)")
    ax.set_ylabel("line ID")
    ax.set_title("line lifetimes by state")
    ax.legend(handles=[matplotlib.patches.Patch(color=c, label=s) for s, c in STATE_COLOURS.items()],
              loc="upper right", fontsize=8)
    if len(spans) <= 40:
        ax.set_yticks(sorted(spans))
    ax.invert_yaxis()
    life = [max(b for _, b, _ in r) - min(a for a, _, _ in r) for r in spans.values()]
    hx.hist(life, bins=min(40, max(5, len(life))), color=STATE_COLOURS["ACTIVE"])
    hx.set_xlabel("lifetime (s)")
    hx.set_ylabel("lines")
    hx.set_title(f"{len(life)} IDs, mean lifetime {sum(life) / len(life):.2f} s")
    save(fig, args.out)


def plot_evaluate(args):
    with open(args.input) as f:
        q = json.load(f)
    lines = q.get("lines")
    if not lines:
        sys.exit(f"{args.input}: no \"lines\" (is it the output of pltrack evaluate?)")
    names = [str(l["line"]) for l in lines]
    fig, (ax, ix) = plt.subplots(1, 2, figsize=(11, 4))
    ax.bar(names, [100 * l["coverage"] for l in lines], color=STATE_COLOURS["ACTIVE"])
    ax.set_ylim(0, 100)
    ax.set_xlabel("true line")
    ax.set_ylabel("coverage (% of visible check ticks)")
    ax.set_title(f"coverage per true line (all: {100 * q.get('coverage', 0):.1f} %)")
    ix.bar(names, [l["ids"] for l in lines], color=STATE_COLOURS["HIBERNATED"])
    ix.set_xlabel("true line")
    ix.set_ylabel("track IDs matched to it")
    ix.set_title(f"IDs per true line (mean {q.get('ids_per_true_line', 0):.2f})")
    save(fig, args.out)


def _is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def read_bench(path, column):
    with open(path) as f:
        text = f.read()
    if text.lstrip().startswith("{"):
        rows = [b for b in json.loads(text)["benchmarks"]
                if b.get("run_type") != "aggregate" or b.get("aggregate_name") == "mean"]
        key = column or "real_time"
        unit = rows[0].get("time_unit", "") if rows and key.endswith("_time") else ""
        return [r["name"] for r in rows], [float(r[key]) for r in rows], f"{key} ({unit})" if unit else key
    rows = [r for r in csv.reader(text.splitlines()) if r]
    header, body = rows[0], rows[1:]
    if column:
        ci = header.index(column)
    else:
        ci = next(i for i in range(1, len(header)) if body and all(_is_number(r[i]) for r in body))
    return [r[0] for r in body], [float(r[ci]) for r in body], header[ci]


def plot_bench(args):
    names, values, label = read_bench(args.input, args.column)
    if not names:
        sys.exit(f"{args.input}: no rows")
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(names) + 1.2))
    ax.barh(names, values, color="#468cff")
    ax.invert_yaxis()
    ax.set_xlabel(label)
    for y, v in enumerate(values):
        ax.text(v, y, f" {v:.4g}", va="center", fontsize=8)
    save(fig, args.out)


def save(fig, out):
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    for name, fn in (("tracks", plot_tracks), ("evaluate", plot_evaluate), ("bench", plot_bench)):
        p = sub.add_parser(name)
        p.add_argument("input")
        p.add_argument("--out", required=True)
        if name == "bench":
            p.add_argument("--column", default="")
        p.set_defaults(fn=fn)
    args = ap.parse_args()
    args.fn(args)


if __name__ == "__main__":
    main()
