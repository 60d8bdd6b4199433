#!/usr/bin/python3
"""Figures 3.6 and 3.9-3.12 of the thesis from `dome statics --curves`.

usage: plot_statics.py COMPUTED.json ADJUSTED.json OUT_DIR
  COMPUTED.json: dome statics --curves (thesis's computed CoM, d = 0.1813 m)
  ADJUSTED.json: dome statics --com-d 0.2313 --curves (adjusted CoM, 140 N m)
Writes fig3_6_incline.png, fig3_9_kerb.png, fig3_10_kerb10_vs_d.png,
fig3_11_incline_adjusted.png, fig3_12_kerb_adjusted.png.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_io import save_figure  # noqa: E402


def band(ax, x, lo, hi, xlabel, title, torque=None):
    ax.plot(x, lo, "r-", label="minimum torque required")
    ax.plot(x, hi, "b-", label="maximum torque permissible")
    ok = [l <= h for l, h in zip(lo, hi)]
    ax.fill_between(x, lo, hi, where=ok, color="g", alpha=0.3, label="feasible")
    if torque is not None:
        ax.axhline(torque, color="k", ls="--", lw=1, label=f"motor torque {torque:g} N m")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("motor torque [N m]")
    ax.set_title(title)
    ax.set_ylim(0, max(max(hi), max(lo)) * 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def save(fig, out, name):
    save_figure(fig, os.path.join(out, name), dpi=120)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    computed = json.load(open(sys.argv[1]))
    adjusted = json.load(open(sys.argv[2]))
    out = sys.argv[3]
    os.makedirs(out, exist_ok=True)
    for curves, tag, torque in ((computed, "", None), (adjusted, "_adjusted", adjusted["input"]["torque_nm"])):
        r = curves["result"]
        inc, kerb = curves["incline"], curves["kerb"]
        fig, ax = plt.subplots(figsize=(6, 4))
        band(ax, inc["alpha_deg"], inc["tau_min"], inc["tau_max"], "incline [deg]",
             f"Incline: ceiling {r['incline_ceiling_deg']:.2f} deg at {r['incline_ceiling_torque_nm']:.2f} N m"
             + (f"; max {r['max_incline_deg']:.2f} deg" if torque else ""), torque)
        save(fig, out, "fig3_11_incline_adjusted.png" if tag else "fig3_6_incline.png")
        fig, ax = plt.subplots(figsize=(6, 4))
        band(ax, kerb["kerb_cm"], kerb["tau_min"], kerb["tau_max"], "kerb height [cm]",
             f"Kerb: ceiling {r['kerb_ceiling_cm']:.2f} cm" + (f"; max {r['max_kerb_cm']:.1f} cm" if torque else ""),
             torque)
        save(fig, out, "fig3_12_kerb_adjusted.png" if tag else "fig3_9_kerb.png")
    k10 = computed["kerb10_vs_d"]
    fig, ax = plt.subplots(figsize=(6, 4))
    band(ax, k10["d_cm"], k10["tau_min"], k10["tau_max"], "centre of mass ahead of the rear axle, d [cm]",
         f"10 cm kerb: d >= {computed['result']['kerb10_min_d_cm']:.2f} cm")
    save(fig, out, "fig3_10_kerb10_vs_d.png")


if __name__ == "__main__":
    main()
