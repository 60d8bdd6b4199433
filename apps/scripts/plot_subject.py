#!/usr/bin/env python3
"""Figures of `dome subject` (docs/SUBJECT.md).

--marks M.csv     (dome subject --marks-csv): thesis Fig. 4.17, desired
                  landmark directions against where the subject sees them under
                  the geometric settings, the optimised settings and exact mode.
--settings S.csv  (dome subject --sweep ... --table): optimal settings and
                  errors against eye level (the thesis's 0.5-1.4 m range).
Writes subject_marks.png and subject_settings.png into --out-dir.
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_io import save_figure  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(v):
    return float(v) if v not in ("", None) else math.nan


def plot_marks(path, out):
    rows = read(path)
    deg = 180.0 / math.pi
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.plot([num(r["desired_az"]) * deg for r in rows], [num(r["desired_el"]) * deg for r in rows], "k.",
            label="desired", markersize=6)
    for mode, style, colour in (("geometric", "o", "0.6"), ("optimised", "o", "tab:blue"), ("exact", "x", "tab:red")):
        xs = [num(r[mode + "_az"]) * deg for r in rows]
        ys = [num(r[mode + "_el"]) * deg for r in rows]
        ax.plot(xs, ys, style, mfc="none", color=colour, label=mode, markersize=7)
    ax.set_xlabel("azimuth [deg]")
    ax.set_ylabel("elevation [deg]")
    ax.set_title("Landmarks: desired and observed (cf. thesis Fig. 4.17)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_aspect("equal", adjustable="datalim")
    save_figure(fig, out)


def plot_settings(path, out):
    rows = read(path)
    eye = [num(r["eye_level_m"]) for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    for key, colour in (("EY", "tab:blue"), ("EZ", "tab:orange"), ("LY", "tab:green"), ("LZ", "tab:red")):
        a.plot(eye, [num(r[key]) for r in rows], "-o", color=colour, label=key + " optimised")
        a.plot(eye, [num(r[key + "_geometric"]) for r in rows], "--", color=colour, alpha=0.6, label=key + " geometric")
    a.set_xlabel("eye level [m]")
    a.set_ylabel("setting [dome radii]")
    a.set_title("Settings against eye level")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=7, ncol=2)
    truth = any(r.get("optimised_error_truth_rad") for r in rows)
    b.semilogy(eye, [num(r["geometric_error_rad"]) for r in rows], "-o", color="0.5", label="geometric (model)")
    b.semilogy(eye, [num(r["mean_error_rad"]) for r in rows], "-o", color="tab:blue", label="optimised (model)")
    if truth:
        b.semilogy(eye, [num(r["optimised_error_truth_rad"]) for r in rows], ":s", color="tab:blue",
                   label="optimised (truth)")
    b.semilogy(eye, [num(r["exact_error_rad"]) for r in rows], "-x", color="tab:red",
               label="exact (truth)" if truth else "exact (model)")
    b.set_xlabel("eye level [m]")
    b.set_ylabel("mean landmark error [rad]")
    b.set_title("Mean landmark error")
    b.grid(True, which="both", alpha=0.3)
    b.legend(fontsize=8)
    save_figure(fig, out)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--marks")
    p.add_argument("--settings")
    p.add_argument("--out-dir", required=True)
    a = p.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    if a.marks:
        plot_marks(a.marks, os.path.join(a.out_dir, "subject_marks.png"))
    if a.settings:
        plot_settings(a.settings, os.path.join(a.out_dir, "subject_settings.png"))


if __name__ == "__main__":
    main()
