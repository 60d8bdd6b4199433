#!/usr/bin/env python3
"""Heat maps of the simulated BCI study (`dome bci-study`).

    /usr/bin/python3 apps/scripts/plot_bci.py OUT/bci_cells.csv OUT/

writes OUT/bci_completion.png (fraction of runs that reached the end),
OUT/bci_progress.png (mean fraction of the track driven before the run ended:
a graded completion that still shows a gradient where no run completes),
OUT/bci_time.png, OUT/bci_collisions.png and OUT/bci_centre_distance.png:
error rate across, delay up, one panel per top speed.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_io import save_figure  # noqa: E402


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    out = sys.argv[2]
    speeds = sorted({float(r["speed_scale"]) for r in rows})
    errors = sorted({float(r["error_rate"]) for r in rows})
    delays = sorted({float(r["delay_s"]) for r in rows})
    metrics = [("completion", "completion (fraction of runs)", "RdYlGn", "bci_completion.png"),
               ("mean_progress", "progress (mean fraction of the track driven)", "RdYlGn", "bci_progress.png"),
               ("mean_time_s", "mean time to complete (s)", "viridis", "bci_time.png"),
               ("mean_collisions", "mean collisions per run", "magma_r", "bci_collisions.png"),
               ("mean_centre_distance_m", "mean distance from centre line (m)", "cividis", "bci_centre_distance.png")]
    for key, title, cmap, name in metrics:
        fig, axes = plt.subplots(1, len(speeds), figsize=(4.2 * len(speeds) + 1, 3.8), squeeze=False)
        for ax, speed in zip(axes[0], speeds):
            grid = [[math.nan] * len(errors) for _ in delays]
            for r in rows:
                if float(r["speed_scale"]) != speed:
                    continue
                v = float(r[key]) if r[key] not in ("", "nan") else math.nan
                grid[delays.index(float(r["delay_s"]))][errors.index(float(r["error_rate"]))] = v
            im = ax.imshow(grid, origin="lower", cmap=cmap, aspect="auto",
                           vmin=0 if key != "mean_time_s" else None, vmax=1 if key in ("completion", "mean_progress") else None)
            for i in range(len(delays)):
                for j in range(len(errors)):
                    if not math.isnan(grid[i][j]):
                        ax.text(j, i, f"{grid[i][j]:.2g}", ha="center", va="center", fontsize=8,
                                color="black")
            ax.set_xticks(range(len(errors)), [f"{e:g}" for e in errors])
            ax.set_yticks(range(len(delays)), [f"{d:g}" for d in delays])
            ax.set_xlabel("BCI error rate")
            ax.set_ylabel("BCI delay (s)")
            ax.set_title(f"top speed {speed:g} x 6 km/h")
            fig.colorbar(im, ax=ax)
        fig.suptitle(title)
        save_figure(fig, os.path.join(out, name))


if __name__ == "__main__":
    main()
