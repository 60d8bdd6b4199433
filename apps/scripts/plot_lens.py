#!/usr/bin/python3
"""Figures of a lens calibration (thesis Figs. 4.12-4.15) as PNG.

Usage: plot_lens.py READINGS.csv FIELD.csv OUTDIR
  READINGS.csv  from `dome lens fit --readings-out`
  FIELD.csv     from `dome lens eval` (no --setup) on a regular pixel grid
Writes lens_readings.png (4.12), lens_registration.png (4.13),
lens_distortion.png (4.14) and lens_repredicted.png (4.15) into OUTDIR.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_io import save_figure  # noqa: E402


def read(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f)]
    return rows


def col(rows, name):
    return [float(r[name]) for r in rows]


def main():
    readings, field, out = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(out, exist_ok=True)
    rows = read(readings)
    setups = sorted(set(r["setup"] for r in rows), key=lambda s: [r["setup"] for r in rows].index(s))
    colours = ["tab:blue", "tab:green", "tab:orange", "tab:red"]

    # Fig. 4.12: the theodolite readings.
    fig, ax = plt.subplots(figsize=(7, 5))
    for k, s in enumerate(setups):
        rs = [r for r in rows if r["setup"] == s]
        ax.scatter(col(rs, "azimuth_deg"), col(rs, "elevation_deg"), s=8, c=colours[k % 4], label=s)
        bad = [r for r in rs if r["outlier"] == "1"]
        if bad:
            ax.scatter(col(bad, "azimuth_deg"), col(bad, "elevation_deg"), s=60, facecolors="none",
                       edgecolors="red", label=s + " outlier")
    ax.set_xlabel("azimuth (deg)")
    ax.set_ylabel("elevation (deg)")
    ax.set_title("Theodolite readings of the grid intersections (cf. thesis Fig. 4.12)")
    ax.legend()
    save_figure(fig, os.path.join(out, "lens_readings.png"))

    # Fig. 4.13: measured (a, b) against the frame positions, and residuals before/after the LWM.
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.5))
    ax = axes[0]
    ax.scatter(col(rows, "ideal_a"), col(rows, "ideal_b"), s=6, c="tab:red", label="frame position (u, v)")
    for k, s in enumerate(setups):
        rs = [r for r in rows if r["setup"] == s]
        ax.scatter(col(rs, "a"), col(rs, "b"), s=6, c=colours[k % 4], label="measured (a, b), " + s)
    ax.add_patch(plt.Circle((0, 0), 1.0, fill=False, ls="--", color="grey"))
    ax.set_aspect("equal")
    ax.set_title("(a) measured positions vs frame positions")
    ax.legend(fontsize=8)
    ax = axes[1]
    good = [r for r in rows if r["outlier"] == "0"]
    before = [1e3 * math.hypot(float(r["a"]) - float(r["ideal_a"]), float(r["b"]) - float(r["ideal_b"])) * math.pi / 2
              for r in good]
    bins = [10 ** (-2.5 + 0.1 * k) for k in range(56)]
    ax.hist(before, bins=bins, alpha=0.6, label="ideal lens (mrad)")
    ax.hist(col(good, "residual_mrad"), bins=bins, alpha=0.6, label="parametric lens")
    ax.hist(col(good, "lwm_residual_mrad"), bins=bins, alpha=0.6, label="after LWM registration")
    ax.set_xscale("log")
    ax.set_xlabel("error (mrad)")
    ax.set_title("(b) registration error")
    ax.legend()
    save_figure(fig, os.path.join(out, "lens_registration.png"))

    # Fig. 4.14: the distortion as a vector field and a warped checkerboard.
    fr = [r for r in read(field) if r["valid"] == "1"]
    xs, ys = col(fr, "x_px"), col(fr, "y_px")
    cx, cy, rad = 512.0, 512.0, 512.0
    us = [(x - cx) / rad for x in xs]
    vs = [(cy - y) / rad for y in ys]
    a = [2 * float(r["alpha_deg"]) / 180 * math.cos(math.radians(float(r["beta_deg"]))) for r in fr]
    b = [2 * float(r["alpha_deg"]) / 180 * math.sin(math.radians(float(r["beta_deg"]))) for r in fr]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.5))
    ax = axes[0]
    ax.quiver(us, vs, [p - q for p, q in zip(a, us)], [p - q for p, q in zip(b, vs)], angles="xy", scale_units="xy",
              scale=0.5, width=0.002)
    ax.set_aspect("equal")
    ax.set_title("(a) distortion (a, b) - (u, v), arrows x2")
    ax = axes[1]
    step = sorted(set(xs))[1] - sorted(set(xs))[0] if len(set(xs)) > 1 else 1
    for k, (u, v, p, q, x, y) in enumerate(zip(us, vs, a, b, xs, ys)):
        cell = (int(x // (4 * step)) + int(y // (4 * step))) % 2
        ax.scatter([p], [q], s=4, c="black" if cell else "lightgrey")
    ax.set_aspect("equal")
    ax.set_title("(b) warped checkerboard: where the lens puts it")
    save_figure(fig, os.path.join(out, "lens_distortion.png"))

    # Fig. 4.15: re-predicted against read angles.
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for k, s in enumerate(setups):
        rs = [r for r in good if r["setup"] == s and r["pred_azimuth_deg"] != ""]
        daz = [3600 * (float(r["pred_azimuth_deg"]) - float(r["azimuth_deg"])) for r in rs]
        de = [3600 * (float(r["pred_elevation_deg"]) - float(r["elevation_deg"])) for r in rs]
        axes[0].scatter(col(rs, "azimuth_deg"), daz, s=6, c=colours[k % 4], label=s)
        axes[1].scatter(col(rs, "elevation_deg"), de, s=6, c=colours[k % 4], label=s)
    axes[0].set_xlabel("read azimuth (deg)")
    axes[0].set_ylabel("re-predicted - read (arcsec)")
    axes[1].set_xlabel("read elevation (deg)")
    axes[1].set_ylabel("re-predicted - read (arcsec)")
    for ax in axes:
        ax.legend()
    fig.suptitle("Re-predicted theodolite angles (cf. thesis Fig. 4.15: 0°8'50\" az, 0°5'42\" el)")
    save_figure(fig, os.path.join(out, "lens_repredicted.png"))


if __name__ == "__main__":
    main()
