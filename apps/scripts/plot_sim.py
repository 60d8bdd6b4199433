#!/usr/bin/python3
"""Trajectory and maps of a run (thesis Figs. 5.4, 5.6, 5.7).

usage: plot_sim.py RUN.csv MAPS.json OUT_DIR
  RUN.csv:   a run log (dome sim --log)
  MAPS.json: dome metrics --log RUN.csv --world W --maps MAPS.json
Writes trajectory.png (path over the world, touches marked), time_map.png
(seconds spent per cell), collision_map.png (touches per cell).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_io import save_figure  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402


def draw_world(ax, world):
    for w in world["walls"]:
        pts = w["points"] + ([w["points"][0]] if w.get("closed") else [])
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "k-", lw=1)
    for o in world.get("obstacles", []):
        if "circle" in o:
            x, y, r = o["circle"]
            ax.add_patch(Circle((x, y), r, color="orange"))
        else:
            ax.add_patch(Polygon(o["polygon"], closed=True, color="grey"))
    for z in world.get("zones", []):
        ax.add_patch(Polygon(z["polygon"], closed=True, fill=False, ls=":", ec="purple"))
    if world.get("centre_line"):
        c = world["centre_line"]
        ax.plot([p[0] for p in c], [p[1] for p in c], "g--", lw=0.6, label="centre line")
    b = world["bounds"]
    ax.set_xlim(b[0] - 0.5, b[2] + 0.5)
    ax.set_ylim(b[1] - 0.5, b[3] + 0.5)
    ax.set_aspect("equal")


def save(fig, out, name):
    save_figure(fig, os.path.join(out, name), dpi=120)


def heat(maps, key, title, label, out, name):
    nx, ny, cell = maps["nx"], maps["ny"], maps["cell_m"]
    ox, oy = maps["origin"]
    grid = [[maps[key][j * nx + i] for i in range(nx)] for j in range(ny)]
    fig, ax = plt.subplots(figsize=(7, 6))
    im = ax.imshow(grid, origin="lower", extent=(ox, ox + nx * cell, oy, oy + ny * cell), cmap="hot_r")
    draw_world(ax, maps["world"])
    fig.colorbar(im, ax=ax, label=label)
    ax.set_title(title)
    save(fig, out, name)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    maps = json.load(open(sys.argv[2]))
    out = sys.argv[3]
    os.makedirs(out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 6))
    draw_world(ax, maps["world"])
    ax.plot([float(r["x"]) for r in rows], [float(r["y"]) for r in rows], "b-", lw=1, label="path")
    touches = [r for r in rows if r["event"].startswith("touch:")]
    for r in touches:
        where = r["event"].rsplit("@", 1)[-1].split(";")
        ax.plot(float(where[0]), float(where[1]), "rx")
    m = maps["metrics"]
    ax.set_title(f"{len(touches)} touches, {m['time_s']:.1f} s, {m['path_length_m']:.1f} m")
    ax.legend(fontsize=8)
    save(fig, out, "trajectory.png")
    heat(maps, "time_s", "Time spent per place", "seconds", out, "time_map.png")
    heat(maps, "collisions", "Collisions per place", "touches", out, "collision_map.png")


if __name__ == "__main__":
    main()
