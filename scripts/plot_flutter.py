#!/usr/bin/python3
"""The flutter search's table (`spinflex flutter`: OUTPUT/CASE_flutter.h5) as a figure:
damping ratio and frequency ratio omega/omega_alpha of the flutter mode against the speed
index, the interpolated flutter point, the paper's (Li & Ye 2019: V_f 0.342) and the
experiment's (AGARD R-765: V_f 0.3700, omega_f/omega_alpha 0.4225).

usage: scripts/plot_flutter.py TABLE.h5 [TABLE.h5 ...] [-o figure.png] [--labels A,B,...]
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

EXPERIMENT = (0.3700, 0.4225)
PAPER = 0.342


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("tables", nargs="+")
    parser.add_argument("-o", "--output", default="flutter.png")
    parser.add_argument("--labels", help="one label per table, comma-separated")
    args = parser.parse_args()
    labels = args.labels.split(",") if args.labels else args.tables
    figure, (damping, ratio) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for k, (path, label) in enumerate(zip(args.tables, labels)):
        with h5py.File(path, "r") as f:
            points = f["/points"][...]
            found = bool(f.attrs.get("found", 0))
            star = float(f.attrs["flutter_speed_index"]) if found else None
            star_ratio = float(f.attrs["flutter_frequency_ratio"]) if found else None
        order = np.argsort(points[:, 0])
        colour = "C%d" % k
        damping.plot(points[order, 0], points[order, 2], "o-", color=colour, label=label)
        ratio.plot(points[order, 0], points[order, 3], "o-", color=colour, label=label)
        if found:
            damping.plot(star, 0.0, "*", ms=14, color=colour)
            ratio.plot(star, star_ratio, "*", ms=14, color=colour)
            # one label line per table, stacked, so that close points stay readable
            damping.annotate("$V_f^*$ = %.4f" % star, (star, 0.0), xytext=(6, 8 + 16 * k),
                             textcoords="offset points", color=colour)
    damping.axhline(0.0, color="k", lw=0.7)
    for axis in (damping, ratio):
        axis.axvline(EXPERIMENT[0], color="gray", ls="--", lw=0.9, label="experiment 0.3700")
        axis.axvline(PAPER, color="gray", ls=":", lw=0.9, label="Li & Ye 0.342")
        axis.grid(alpha=0.3)
    ratio.plot(EXPERIMENT[0], EXPERIMENT[1], "s", color="gray", label="experiment 0.4225")
    damping.set_ylabel("damping ratio of the flutter mode")
    ratio.set_ylabel("$\\omega / \\omega_\\alpha$")
    ratio.set_xlabel("speed index $V_f$")
    damping.set_title("AGARD 445.6, M = 0.901: flutter search")
    damping.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(args.output, dpi=110)
    print("plot_flutter.py: wrote " + args.output)


if __name__ == "__main__":
    main()
