#!/usr/bin/python3
"""Figures of `dome marks experiment` / `dome marks validate` (thesis Figs. 4.5-4.9).

usage: plot_marks.py DIR   (reads DIR/positions.csv, writes DIR/trajectories_*.png and DIR/regression.png)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_io import save_figure  # noqa: E402

NAMES = ["EY", "EZ", "LY", "LZ"]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    with open(os.path.join(d, "positions.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("positions.csv has no rows")
    for r in rows:
        for k in ["EY", "EZ", "LY", "LZ", "x_px", "y_px", "pred_x_px", "pred_y_px"]:
            r[k] = float(r[k])
    starts = [(0.0, 0.0, 0.0, 0.0), (0.43, -0.28, 0.0, -0.6)]
    for si, start in enumerate(starts):
        for vi, name in enumerate(NAMES):
            # Frames of this one-variable sweep: all other settings at the start.
            sel = [r for r in rows if all(abs(r[NAMES[k]] - start[k]) < 1e-6 for k in range(4) if k != vi)]
            if not sel:
                continue
            fig, ax = plt.subplots(figsize=(8, 6))
            labels = sorted({r["label"] for r in sel})
            for lab in labels:
                tr = sorted([r for r in sel if r["label"] == lab], key=lambda r: r[name])
                ax.plot([r["x_px"] for r in tr], [r["y_px"] for r in tr], "b.-", ms=3, lw=0.6)
                ax.plot([r["pred_x_px"] for r in tr], [r["pred_y_px"] for r in tr], "r+", ms=4)
            ax.set_xlim(0, 1024)
            ax.set_ylim(768, 0)
            ax.set_aspect("equal")
            ax.set_title(f"{name} swept by ±0.5 around {start}: measured (blue) and predicted (red +)")
            ax.set_xlabel("x (px)")
            ax.set_ylabel("y (px)")
            save_figure(fig, os.path.join(d, f"trajectories_{si}_{name}.png"), dpi=100)
    fig, axes = plt.subplots(1, 2, figsize=(10, 5))
    for ax, m, p in [(axes[0], "x_px", "pred_x_px"), (axes[1], "y_px", "pred_y_px")]:
        ax.plot([r[p] for r in rows], [r[m] for r in rows], ".", ms=2)
        lo = min(min(r[p] for r in rows), min(r[m] for r in rows))
        hi = max(max(r[p] for r in rows), max(r[m] for r in rows))
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.5)
        ax.set_xlabel("predicted " + m)
        ax.set_ylabel("measured " + m)
    fig.suptitle(f"Measured against predicted mark positions ({len(rows)} positions; thesis Fig. 4.9)")
    save_figure(fig, os.path.join(d, "regression.png"), dpi=100)


if __name__ == "__main__":
    main()
