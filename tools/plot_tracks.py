#!/usr/bin/python3
"""Overlay tracked lines on the events around given times.

usage: tools/plot_tracks.py EVENTS.txt TRACKS.csv OUT.png [--width W --height H] [--times t1,t2,...]
Events: text "t x y p" (seconds). Tracks: pltrack tracks CSV. Each panel shows
the events of the 20 ms before a track time and the lines reported then.
"""
import argparse
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("events")
    ap.add_argument("tracks")
    ap.add_argument("out")
    ap.add_argument("--width", type=int, default=346)
    ap.add_argument("--height", type=int, default=260)
    ap.add_argument("--times", default="")
    ap.add_argument("--window-us", type=int, default=20000)
    a = ap.parse_args()

    rows = np.genfromtxt(a.tracks, delimiter=",", names=True, dtype=None, encoding=None)
    rows = np.atleast_1d(rows)
    times = sorted(set(int(t) for t in rows["t_us"])) if len(rows) else []
    if a.times:
        want = [int(x) for x in a.times.split(",")]
    else:
        want = times[:: max(1, len(times) // 6)][:6]
    ev = []
    with open(a.events) as f:
        for line in f:
            s = line.split()
            if len(s) != 4 or s[0].startswith("#"):
                continue
            sec, _, frac = s[0].partition(".")
            t = int(sec) * 1000000 + int((frac + "000000")[:6])
            ev.append((t, int(s[1]), int(s[2]), int(s[3])))
    ev = np.array(ev, dtype=np.int64)
    n = len(want)
    cols = min(3, n)
    fig, axes = plt.subplots((n + cols - 1) // cols, cols, figsize=(5 * cols, 4 * ((n + cols - 1) // cols)), squeeze=False)
    for ax, t in zip(axes.flat, want):
        sel = ev[(ev[:, 0] > t - a.window_us) & (ev[:, 0] <= t)]
        ax.scatter(sel[:, 1], sel[:, 2], s=0.3, c=np.where(sel[:, 3] > 0, "tab:red", "tab:blue"))
        for r in rows[rows["t_us"] == t]:
            dx, dy = math.cos(r["theta_rad"]), math.sin(r["theta_rad"])
            h = r["length_px"] / 2
            ax.plot([r["x"] - h * dx, r["x"] + h * dx], [r["y"] - h * dy, r["y"] + h * dy], "k-", lw=2)
            ax.text(r["x"], r["y"], str(r["id"]), color="green", fontsize=12, weight="bold")
        ax.set_xlim(0, a.width)
        ax.set_ylim(a.height, 0)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t} us")
    for ax in axes.flat[n:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(a.out, dpi=80)


if __name__ == "__main__":
    main()
