#!/usr/bin/python3
"""The paper's figures from coupled runs' HDF5 results, as PNG plus a markdown summary.

usage: scripts/figures.py RESULT_DIR [RESULT_DIR ...] [-o OUT] [--from SECONDS] [--pairs]
                          [--spinflex BUILD/spinflex] [--modes-file MODES.h5] [--window S]

Each RESULT_DIR holds one coupled run (its CASE_history.h5, and CASE_surface_*.h5 when
the run wrote wall snapshots). Written to OUT (default: RESULT_DIR/figures of the first):
  histories_RUN.png      eta_1..N of each run against time, one panel per mode
  mode_J.png             eta_J of every run on one figure (with and without spin)
  pair_P.png             (--pairs) the pair eta_(2P-1), eta_2P of each run on one panel
  spectrum_pair_P.png /  amplitude spectra (Hann window) of each pair (--pairs) or each
  spectrum_RUN.png       run's modes, the peaks marked and listed
  forces.png             force and moment coefficients (body frame) against time
  modes_vs_spin.png      (--modes-file, from `spinflex modes CASE --spin-sweep ...`) the
                         natural frequencies of the structure against the spin rate with
                         the frequencies identified in the runs overlaid (Campbell style)
  gyroscopic.png         (--modes-file with a spin) the G~ pattern
  frequencies_over_time_RUN.png
                         the frequencies identified in sliding windows (--window, half
                         overlapping) against time, the structure's natural frequencies at
                         the run's spin (from --modes-file, else the non-spinning ones) as lines
  wall_RUN.png           side views of the deformed wall coloured by Cp at a few snapshots
  summary.md             peaks, identified frequencies and damping ratios, per run
The identification is `spinflex damping` (matrix pencil), run when --spinflex (default
build/spinflex next to this script) exists. Debian's python3-h5py, numpy, matplotlib.
"""
import argparse
import glob
import os
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


class Run:
    def __init__(self, directory):
        histories = [p for p in sorted(glob.glob(os.path.join(directory, "*_history.h5")))
                     if "/modal" in h5py.File(p, "r")]
        if not histories:
            sys.exit("figures.py: no coupled history (*_history.h5 with /modal) in " + directory)
        self.path = histories[0]
        self.directory = directory
        with h5py.File(self.path, "r") as f:
            self.columns = f["/history"].attrs["columns"].decode().split(",")
            self.history = f["/history"][...]
            self.eta = f["/modal/displacement"][...]
            self.modes = [int(m) for m in f["/modal"].attrs["mode_numbers"]]
            self.frequencies = f["/modal"].attrs["frequencies_hz"]
            self.spin = float(f["/modal"].attrs.get("spin_rate_rad_per_s", 0.0))
            self.case = f.attrs["case"].decode() if "case" in f.attrs else os.path.basename(directory)
            self.case_file = f.attrs["case_file"].decode() if "case_file" in f.attrs else ""
        self.t = self.column("time")
        self.label = "%s (%s)" % (self.case, "spin %.4g rad/s" % self.spin if self.spin else "no spin")
        self.identified = []

    def column(self, name):
        return self.history[:, self.columns.index(name)]


def spectrum(t, y, start):
    keep = t >= start
    t, y = t[keep], y[keep] - np.mean(y[keep])
    n = len(y)
    if n < 8:
        return np.array([]), np.array([])
    dt = (t[-1] - t[0]) / (n - 1)
    window = np.hanning(n)
    padded = 4 * int(2 ** np.ceil(np.log2(n)))
    amplitude = 2 * np.abs(np.fft.rfft(y * window, padded)) / window.sum()
    return np.fft.rfftfreq(padded, dt), amplitude


def peaks(frequency, amplitude, fraction=0.05, count=6):
    if len(amplitude) < 3:
        return []
    inner = (amplitude[1:-1] > amplitude[:-2]) & (amplitude[1:-1] >= amplitude[2:])
    index = np.where(inner & (amplitude[1:-1] > fraction * amplitude.max()))[0] + 1
    index = index[np.argsort(-amplitude[index])][:count]
    return sorted((frequency[i], amplitude[i]) for i in index)


def identify(run, spinflex, start):
    if not spinflex or not os.path.exists(spinflex):
        return
    output = os.path.join(run.directory, "identified.h5")
    done = subprocess.run([spinflex, "damping", run.path, "--from", repr(start), "-o", output],
                          capture_output=True, text=True)
    if done.returncode != 0:
        print("figures.py: spinflex damping failed for %s: %s" % (run.path, done.stderr.strip()))
        return
    with h5py.File(output, "r") as f:
        table = f["/components"][...]
        run.residual = float(f.attrs["relative_residual"])
    for row in np.atleast_2d(table):
        run.identified.append((row[0], row[1], row[2:]))


def identify_windows(run, spinflex, width):
    """(window centre, frequency, largest amplitude) of the components `spinflex damping`
    finds in windows of `width` seconds, half overlapping, from run.start on."""
    found = []
    if not spinflex or not os.path.exists(spinflex):
        return found
    output = os.path.join(run.directory, "identified_window.h5")
    start = run.start
    while start + width <= run.t[-1] + 1e-9:
        done = subprocess.run([spinflex, "damping", run.path, "--from", repr(start), "--to",
                               repr(start + width), "-o", output], capture_output=True, text=True)
        if done.returncode == 0:
            with h5py.File(output, "r") as f:
                for row in np.atleast_2d(f["/components"][...]):
                    found.append((start + width / 2, row[0], np.abs(row[2:]).max()))
        start += width / 2
    if os.path.exists(output):
        os.remove(output)
    return found


def structural_frequencies(run, modes_file):
    """The structure's natural frequencies at the run's spin rate (interpolated in the
    sweep of the modes file), else the non-spinning ones of the run's model."""
    if modes_file:
        with h5py.File(modes_file, "r") as f:
            rates = f["/sweep/spin_rate_rad_per_s"][...]
            frequencies = f["/sweep/frequencies_hz"][...]
        if rates.min() <= run.spin <= rates.max():
            return [np.interp(run.spin, rates, frequencies[:, k]) for k in range(frequencies.shape[1])]
    return list(run.frequencies)


def plot_frequencies_over_time(run, out, spinflex, width, modes_file):
    found = identify_windows(run, spinflex, width)
    if not found:
        return None
    figure, axis = plt.subplots(figsize=(8, 5))
    largest = max(f[2] for f in found)
    kept = [f for f in found if f[2] > 0.02 * largest]
    top = 1.15 * max(f[1] for f in kept)
    for k, frequency in enumerate(structural_frequencies(run, modes_file)):
        if frequency < top:
            axis.axhline(frequency, color="gray", lw=0.8, ls="-",
                         label="structure at this spin" if k == 0 else None)
    if run.spin:
        axis.axhline(run.spin / (2 * np.pi), color="gray", lw=0.8, ls="--", label="spin frequency")
    sizes = 8 + 60 * np.array([f[2] for f in kept]) / largest
    axis.scatter([f[0] for f in kept], [f[1] for f in kept], s=sizes, facecolors="none",
                 edgecolors="C3", label="identified in %.3g s windows (size: amplitude)" % width)
    axis.set_xlabel("time (window centre), s")
    axis.set_ylabel("frequency, Hz (body frame)")
    axis.set_ylim(0, top)
    axis.set_title(run.label + ": frequencies over time", fontsize=10)
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8, loc="upper right")
    return save(figure, out, "frequencies_over_time_%s.png" % run.case)


def save(figure, out, name):
    path = os.path.join(out, name)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def plot_histories(run, out):
    n = run.eta.shape[1]
    figure, axes = plt.subplots(n, 1, figsize=(8, 1.6 * n + 1), sharex=True, squeeze=False)
    for j in range(n):
        axes[j, 0].plot(run.t, run.eta[:, j], lw=0.8)
        axes[j, 0].set_ylabel("$\\eta_{%d}$" % run.modes[j])
        axes[j, 0].grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time, s")
    axes[0, 0].set_title(run.label + ": generalized displacements")
    return save(figure, out, "histories_%s.png" % run.case)


def plot_modes(runs, out):
    paths = []
    for j, mode in enumerate(runs[0].modes):
        figure, axis = plt.subplots(figsize=(8, 3.2))
        for run in runs:
            if j < run.eta.shape[1]:
                axis.plot(run.t, run.eta[:, j], lw=0.8, label=run.label)
        axis.set_xlabel("time, s")
        axis.set_ylabel("$\\eta_{%d}$" % mode)
        axis.set_title("generalized displacement of mode %d (%.2f Hz)" % (mode, runs[0].frequencies[j]))
        axis.grid(alpha=0.3)
        axis.legend(fontsize=8)
        paths.append(save(figure, out, "mode_%d.png" % mode))
    return paths


def run_panels(runs):
    """One panel per run, stacked: the figure and the list of axes."""
    figure, axes = plt.subplots(len(runs), 1, figsize=(8, 2.6 * len(runs) + 0.5), squeeze=False)
    return figure, list(axes[:, 0])


def finish_panel(axis, title, ylabel):
    axis.set_title(title, fontsize=9)
    axis.set_ylabel(ylabel)
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8, loc="upper right")


def plot_pairs(runs, out, start):
    paths, listed = [], {}
    pairs = runs[0].eta.shape[1] // 2
    for p in range(pairs):
        figure, axes = run_panels(runs)
        for axis, run in zip(axes, runs):
            for j in (2 * p, 2 * p + 1):
                axis.plot(run.t, run.eta[:, j], lw=0.8, label="$\\eta_{%d}$" % run.modes[j])
            finish_panel(axis, run.label, "$\\eta$")
        axes[-1].set_xlabel("time, s")
        paths.append(save(figure, out, "pair_%d.png" % (p + 1)))
        figure, axes = run_panels(runs)
        for axis, run in zip(axes, runs):
            for j in (2 * p, 2 * p + 1):
                f, a = spectrum(run.t, run.eta[:, j], start)
                axis.plot(f, a, lw=0.8, label="$\\eta_{%d}$" % run.modes[j])
                found = peaks(f, a)
                listed[(run.case, run.modes[j])] = found
                for frequency, amplitude in found:
                    axis.plot(frequency, amplitude, "v", ms=5, color="k")
                    axis.annotate("%.2f" % frequency, (frequency, amplitude), fontsize=7,
                                  xytext=(2, 4), textcoords="offset points")
            axis.set_xlim(0, 2.5 * max(run.frequencies[2 * p:2 * p + 2]))
            finish_panel(axis, run.label, "amplitude")
        axes[-1].set_xlabel("frequency, Hz")
        paths.append(save(figure, out, "spectrum_pair_%d.png" % (p + 1)))
    return paths, listed


def plot_spectra(run, out, start):
    listed = {}
    figure, axis = plt.subplots(figsize=(8, 3.6))
    for j in range(run.eta.shape[1]):
        f, a = spectrum(run.t, run.eta[:, j], start)
        axis.semilogy(f, a + 1e-300, lw=0.8, label="$\\eta_{%d}$" % run.modes[j])
        listed[(run.case, run.modes[j])] = peaks(f, a)
    axis.set_xlim(0, 1.5 * max(run.frequencies))
    axis.set_xlabel("frequency, Hz")
    axis.set_ylabel("amplitude")
    axis.set_title(run.label + ": amplitude spectra from t = %.3g s" % start, fontsize=9)
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    return save(figure, out, "spectrum_%s.png" % run.case), listed


def plot_forces(runs, out):
    figure, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for run in runs:
        for axis, name, label in zip(axes, ["cz_body", "cy_body", "cmy_body"],
                                     ["$C_z$ (body)", "$C_y$ (body)", "$C_{m,y}$ (body)"]):
            axis.plot(run.t, run.column(name), lw=0.8, label=run.label)
            axis.set_ylabel(label)
            axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time, s")
    axes[0].set_title("force and moment coefficients, body frame")
    return save(figure, out, "forces.png")


def plot_modes_file(path, runs, out):
    paths = []
    with h5py.File(path, "r") as f:
        rates = f["/sweep/spin_rate_rad_per_s"][...]
        frequencies = f["/sweep/frequencies_hz"][...]
        gyroscopic = f["/gyroscopic/matrix"][...] if "/gyroscopic/matrix" in f else None
        spin = float(f["/gyroscopic"].attrs["spin_rate_rad_per_s"]) if gyroscopic is not None else 0.0
    figure, axis = plt.subplots(figsize=(7, 5))
    for k in range(frequencies.shape[1]):
        axis.plot(rates, frequencies[:, k], lw=0.9, color="C0")
    for run in runs:
        if run.identified:
            axis.plot([run.spin] * len(run.identified), [c[0] for c in run.identified], "o",
                      mfc="none", label="identified in " + run.label)
    axis.plot(rates, rates / (2 * np.pi), "--", color="gray", lw=0.8, label="spin frequency")
    axis.set_xlabel("spin rate, rad/s")
    axis.set_ylabel("frequency, Hz (body frame)")
    axis.set_title("natural frequencies against the spin rate")
    axis.set_ylim(0, None)
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    paths.append(save(figure, out, "modes_vs_spin.png"))
    if gyroscopic is not None:
        figure, axis = plt.subplots(figsize=(5.2, 4.5))
        limit = np.abs(gyroscopic).max()
        image = axis.imshow(gyroscopic, cmap="RdBu_r", vmin=-limit, vmax=limit)
        n = gyroscopic.shape[0]
        axis.set_xticks(range(n), [str(k + 1) for k in range(n)])
        axis.set_yticks(range(n), [str(k + 1) for k in range(n)])
        axis.set_xlabel("mode k")
        axis.set_ylabel("mode j")
        axis.set_title("$\\tilde G_{jk} = -2\\omega\\cdot h_{jk}$ at %.4g rad/s (N s/m)" % spin,
                       fontsize=10)
        figure.colorbar(image)
        paths.append(save(figure, out, "gyroscopic.png"))
    return paths


def plot_wall(run, out, count=4):
    """Views of the deformed, rotated wall at a few snapshots coloured by Cp: from +y (the
    x-z plane, the longitudinal bending) and from +z (the x-y plane, the lateral one)."""
    files = sorted(glob.glob(os.path.join(run.directory, "*_surface_*.h5")))
    if not files:
        return None
    chosen = [files[int(round(k))] for k in np.linspace(0, len(files) - 1, min(count, len(files)))]
    figure, axes = plt.subplots(len(chosen), 2, figsize=(14, 1.8 * len(chosen) + 0.8), squeeze=False)
    for row, path in enumerate(chosen):
        with h5py.File(path, "r") as f:
            nodes = f["/mesh/nodes"][...]
            topology = f["/surface/topology"][...]
            cp = np.asarray(f["/surface/pressure_coefficient"][...]).ravel()
            time = float(f.attrs["time"])
        faces, k = [], 0
        while k < len(topology):
            size = 3 if topology[k] == 4 else 4
            faces.append(topology[k + 1:k + 1 + size])
            k += 1 + size
        used = nodes[np.unique(np.concatenate(faces))]
        for column, (seen, depth_axis, name) in enumerate([((0, 2), 1, "z"), ((0, 1), 2, "y")]):
            axis = axes[row, column]
            # Painter's order: the faces farthest from the viewer first.
            depth = np.array([nodes[face, depth_axis].mean() for face in faces])
            order = np.argsort(depth)
            polygons = PolyCollection([nodes[faces[i]][:, list(seen)] for i in order],
                                      array=cp[order], cmap="viridis", linewidths=0)
            axis.add_collection(polygons)
            axis.set_xlim(used[:, 0].min() - 0.05, used[:, 0].max() + 0.05)
            axis.set_ylim(used[:, seen[1]].min() - 0.05, used[:, seen[1]].max() + 0.05)
            axis.set_aspect("equal")
            axis.set_ylabel(name + ", m")
            axis.set_title("t = %.4f s, seen from +%s" % (time, "yz"[column]), fontsize=9)
            if column == 1:
                figure.colorbar(polygons, ax=axis, label="$C_p$", fraction=0.03, pad=0.01)
    for column in range(2):
        axes[-1, column].set_xlabel("x, m")
    figure.suptitle(run.label + ": the deformed wall coloured by $C_p$", fontsize=10)
    return save(figure, out, "wall_%s.png" % run.case)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="result folders of coupled runs")
    parser.add_argument("-o", "--output", help="folder of the figures (default RESULT/figures)")
    parser.add_argument("--from", dest="start", type=float, default=None,
                        help="spectra and identification from this time on, s (default: a tenth "
                             "of each run)")
    parser.add_argument("--pairs", action="store_true", help="the modes come in pairs (the missile)")
    parser.add_argument("--spinflex", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                          "..", "build", "spinflex"))
    parser.add_argument("--modes-file", help="HDF5 of `spinflex modes CASE --spin-sweep ... -o`")
    parser.add_argument("--window", type=float, default=0.1,
                        help="length of the identification windows of the frequencies over "
                             "time, s (default 0.1)")
    args = parser.parse_args()
    runs = [Run(directory) for directory in args.results]
    out = args.output or os.path.join(args.results[0], "figures")
    os.makedirs(out, exist_ok=True)
    written, listed = [], {}
    for run in runs:
        start = args.start if args.start is not None else 0.1 * run.t[-1]
        run.start = start
        identify(run, args.spinflex, start)
        written.append(plot_histories(run, out))
        if not args.pairs:
            path, found = plot_spectra(run, out, start)
            written.append(path)
            listed.update(found)
        wall = plot_wall(run, out)
        if wall:
            written.append(wall)
        over_time = plot_frequencies_over_time(run, out, args.spinflex, args.window,
                                               args.modes_file)
        if over_time:
            written.append(over_time)
    written += plot_modes(runs, out)
    if args.pairs:
        paths, found = plot_pairs(runs, out, min(run.start for run in runs))
        written += paths
        listed.update(found)
    written.append(plot_forces(runs, out))
    if args.modes_file:
        written += plot_modes_file(args.modes_file, runs, out)
    with open(os.path.join(out, "summary.md"), "w") as summary:
        summary.write("# Coupled runs: summary\n\n")
        for run in runs:
            summary.write("## %s\n\n%s, %d steps to t = %.4f s; spectra and identification from "
                          "t = %.4g s.\n\n" % (run.label, run.path, len(run.t) - 1, run.t[-1],
                                                run.start))
            summary.write("| mode | structural frequency, Hz | spectrum peaks, Hz (amplitude) |\n"
                          "| --- | --- | --- |\n")
            for j, mode in enumerate(run.modes):
                found = listed.get((run.case, mode), [])
                summary.write("| %d | %.3f | %s |\n" % (mode, run.frequencies[j], ", ".join(
                    "%.2f (%.2e)" % p for p in found)))
            if run.identified:
                summary.write("\nIdentified (`spinflex damping`, fit residual %.1e):\n\n"
                              "| frequency, Hz | damping ratio | largest amplitude (mode) |\n"
                              "| --- | --- | --- |\n" % run.residual)
                for frequency, damping, amplitudes in run.identified:
                    j = int(np.argmax(amplitudes))
                    summary.write("| %.4f | %+.5f | %.3e (%d) |\n" % (frequency, damping,
                                                                     amplitudes[j], run.modes[j]))
            summary.write("\n")
        summary.write("Figures: " + ", ".join(os.path.basename(p) for p in written) + "\n")
    print("figures.py: %d figures and summary.md in %s" % (len(written), out))


if __name__ == "__main__":
    main()
