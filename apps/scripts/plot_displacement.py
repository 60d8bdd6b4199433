#!/usr/bin/python3
"""The sweet-spot displacement field: where the stitcher draws each reference pixel.
Left: arrows reference -> drawn pixel; right: displacement length in pixels.
Usage: plot_displacement.py grid.csv mapped.csv SETTINGS out.png"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from figure_io import save_figure
import numpy as np

grid_csv, mapped_csv, settings, out_png = sys.argv[1:5]
ref = np.loadtxt(grid_csv, delimiter=",", skiprows=1, ndmin=2)
mapped = np.loadtxt(mapped_csv, delimiter=",", skiprows=1, ndmin=2)
vis = mapped[:, 2] > 0.5
d = mapped[:, :2] - ref
length = np.hypot(d[:, 0], d[:, 1])

fig, axes = plt.subplots(1, 2, figsize=(13, 5.2), dpi=100)
for ax in axes:
    ax.add_patch(plt.Circle((512, 512), 512, fill=False, color="0.6", lw=1))
    ax.add_patch(plt.Rectangle((0, 0), 1024, 768, fill=False, color="0.3", lw=1))
    ax.set_xlim(-20, 1044)
    ax.set_ylim(788, -20)
    ax.set_aspect("equal")
    ax.set_xlabel("x (px)")
    ax.set_ylabel("y (px)")
coarse = vis & (np.mod(np.floor(ref[:, 0] / 32), 2) == 0) & (np.mod(np.floor(ref[:, 1] / 32), 2) == 0)
ax = axes[0]
ax.quiver(ref[coarse, 0], ref[coarse, 1], d[coarse, 0], d[coarse, 1], angles="xy", scale_units="xy", scale=1,
          width=0.003, color="tab:blue")
ax.plot(ref[~vis, 0], ref[~vis, 1], ".", ms=2, color="tab:red")
ax.set_title("reference pixel → drawn pixel (red: not drawn)")
ax = axes[1]
sc = ax.scatter(ref[vis, 0], ref[vis, 1], c=length[vis], s=9, marker="s", cmap="viridis")
fig.colorbar(sc, ax=ax, label="displacement (px)")
ax.set_title("displacement length at the reference pixel")
fig.suptitle(f"Sweet-spot model, EY, EZ, LY, LZ = {settings}")
save_figure(fig, out_png, dpi=100)
