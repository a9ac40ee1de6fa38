#!/usr/bin/python3
"""Natural frequency versus spin rate (the paper's figure) from `spinflex modes --spin-sweep`.

usage: plot_modes.py MODES.h5 [-o FIGURE.png]

Draws the body-frame frequencies of every mode pair against the spin rate, with the
exact omega_n -+ Omega lines of an axisymmetric spinning beam dashed for comparison.
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("modes", help="HDF5 file written by spinflex modes --spin-sweep")
    parser.add_argument("-o", "--output", default="frequency_vs_spin.png", help="figure file (png, pdf, svg)")
    args = parser.parse_args()
    try:
        with h5py.File(args.modes, "r") as f:
            rates = f["/sweep/spin_rate_rad_per_s"][...]
            frequencies = f["/sweep/frequencies_hz"][...]
            natural = f["/modal/frequencies_hz"][...]
    except (OSError, KeyError) as error:
        sys.exit(f"plot_modes.py: {args.modes}: {error}")
    spin_hz = rates / (2 * np.pi)
    fig, ax = plt.subplots(figsize=(7, 5))
    for k in range(frequencies.shape[1]):
        ax.plot(rates, frequencies[:, k], "o", ms=2.5, color="C%d" % (k // 2))
    for f0 in np.unique(np.round(natural, 9)):
        ax.plot(rates, f0 - spin_hz, "--", lw=0.8, color="grey")
        ax.plot(rates, f0 + spin_hz, "--", lw=0.8, color="grey")
    ax.axvline(31.3, color="k", lw=0.6, ls=":")
    ax.set_xlabel("spin rate $\\Omega$ (rad/s)")
    ax.set_ylabel("natural frequency in the body frame (Hz)")
    ax.set_title("Natural frequency versus spin rate (dashed: $f_n \\mp \\Omega/2\\pi$)")
    ax.set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(args.output, dpi=150)
    print(f"plot_modes.py: wrote {args.output}")


if __name__ == "__main__":
    main()
