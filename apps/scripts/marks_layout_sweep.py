#!/usr/bin/env python3
"""How the mark experiment depends on where the marks sit along their lines.

SPEC §5 says only "every 1.5 m"; this runs `dome marks experiment` for a
range of first-mark distances and records, for each, the positions labelled,
the most any matching could label (`positions_possible`), the marks in the
richest frame of the reference set (the thesis's had 60) and the accuracy
figures. Writes layout_sweep.csv and layout_sweep.png into OUT.

    apps/scripts/marks_layout_sweep.py build/bin/dome OUT [--from 0.6 --to 1.6 --step 0.05]

docs/MARKS.md ("Layout") shows the result and why the default is 1.4 m.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_io import save_figure  # noqa: E402

THESIS_POSITIONS = 3988
THESIS_RICHEST = 60
DEFAULT_FIRST_MARK = 1.4  # calib/corridor.h
FIELDS = ["first_mark_m", "positions", "positions_possible", "start_frame_marks", "mean_px", "p95_px", "max_px",
          "r2_x", "r2_y", "slope_x", "slope_y", "labelled_correct"]


def run(dome, first_mark):
    with tempfile.TemporaryDirectory() as out:
        p = subprocess.run([dome, "marks", "experiment", "--out", out, "--no-frames", "--json",
                            "--first-mark", f"{first_mark:.4f}"], capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"marks_layout_sweep: dome failed at first mark {first_mark:.4f} m: {p.stderr.strip()}")
        d = json.loads(p.stdout)
    d["first_mark_m"] = first_mark
    return d


def write_csv(path, rows):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(",".join(FIELDS) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.10g}" if isinstance(r[k], float) else str(r[k]) for k in FIELDS) + "\n")
    os.replace(tmp, path)


def plot(path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = [r["first_mark_m"] for r in rows]
    from matplotlib.ticker import MaxNLocator

    fig, ax = plt.subplots(figsize=(8, 5.4))
    ax.plot(x, [r["positions_possible"] for r in rows], "o-", color="0.6", label="possible (in a frame and in the reference frame)")
    ax.plot(x, [r["positions"] for r in rows], "o-", color="tab:blue", label="labelled positions")
    ax.axhline(THESIS_POSITIONS, color="tab:blue", ls="--", lw=1, label=f"thesis: {THESIS_POSITIONS} positions")
    rich = [r for r in rows if r["start_frame_marks"] == THESIS_RICHEST]
    for r in rich:
        ax.axvspan(r["first_mark_m"] - 0.5 * step_of(x), r["first_mark_m"] + 0.5 * step_of(x), color="tab:orange",
                   alpha=0.15, lw=0)
    ax.axvline(DEFAULT_FIRST_MARK, color="k", lw=0.8, ls=":")
    ax.text(DEFAULT_FIRST_MARK, ax.get_ylim()[0], " default", rotation=90, ha="right", va="bottom", fontsize=8)
    ax.set_xlabel("first mark's distance from the near end (m)")
    ax.set_ylabel("positions (80 frames)")
    ax2 = ax.twinx()
    ax2.plot(x, [r["start_frame_marks"] for r in rows], "s:", color="tab:orange", ms=4,
             label="marks in the richest reference-set frame")
    ax2.axhline(THESIS_RICHEST, color="tab:orange", ls="--", lw=1)
    ax2.set_ylabel("marks in the richest frame (thesis: 60, shaded)")
    ax2.yaxis.set_major_locator(MaxNLocator(integer=True))
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2,
              fontsize=8)
    ax.set_title("Mark experiment against the marks' layout along their lines")
    save_figure(fig, path)


def step_of(x):
    return (x[1] - x[0]) if len(x) > 1 else 0.05


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dome")
    ap.add_argument("out")
    ap.add_argument("--from", dest="lo", type=float, default=0.6)
    ap.add_argument("--to", dest="hi", type=float, default=1.6)
    ap.add_argument("--step", type=float, default=0.05)
    a = ap.parse_args()
    if not (a.step > 0 and a.hi >= a.lo):
        sys.exit("marks_layout_sweep: --step must be > 0 and --to >= --from")
    os.makedirs(a.out, exist_ok=True)
    n = int(round((a.hi - a.lo) / a.step)) + 1
    rows = []
    for i in range(n):
        fm = round(a.lo + i * a.step, 6)
        print(f"\rmarks_layout_sweep: {i + 1}/{n} first mark {fm:.3f} m", end="", file=sys.stderr, flush=True)
        rows.append(run(a.dome, fm))
    print(file=sys.stderr)
    write_csv(os.path.join(a.out, "layout_sweep.csv"), rows)
    plot(os.path.join(a.out, "layout_sweep.png"), rows)
    for r in rows:
        print(f"{r['first_mark_m']:.3f}  richest {r['start_frame_marks']:2d}  positions {r['positions']:4d} of "
              f"{r['positions_possible']:4d}  mean {r['mean_px']:.3f} px  R2 {r['r2_x']:.7f}/{r['r2_y']:.7f}  "
              f"true labels {100 * r['labelled_correct']:.2f} %")


if __name__ == "__main__":
    main()
