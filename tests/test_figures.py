#!/usr/bin/python3
"""Tests of scripts/figures.py's spectrum and peak tool on synthetic signals (ctest:
figures). The Hann-windowed, 4x zero-padded FFT of a record of length T locates a lone
sinusoid's peak to within half a padded bin (0.15 Hz for 1 s at dt 2e-4 s: 5001 samples
padded to 4 x 8192) of its frequency, with its amplitude
to the window's scalloping loss (under 1.5 % here); two components closer than 2/T (the
Hann main lobe) are not resolved, which is why the figures also list the matrix-pencil
identification. Also: the frequencies over time (synthetic 15 -> 16 Hz step) and
scripts/join_histories.py (a run and its continuation joined row by row)."""
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "scripts"))
import figures  # noqa: E402

failures = 0


def expect(condition, what):
    global failures
    print(("ok     " if condition else "FAILED ") + what)
    failures += 0 if condition else 1


dt, T = 2e-4, 1.0  # the missile's step and a 1 s run
padded_bin = 1.0 / (4 * 8192 * dt)  # 0.153 Hz
t = np.arange(0.0, T + dt / 2, dt)
signal = 1.0 * np.sin(2 * np.pi * 15.14 * t) + 0.3 * np.sin(2 * np.pi * 25.02 * t) \
    + 0.1 * np.sin(2 * np.pi * 4.98 * t) + 0.2  # the paper's three peaks and an offset
frequency, amplitude = figures.spectrum(t, signal, 0.0)
found = figures.peaks(frequency, amplitude)
expect(len(found) == 3, "three peaks found, got %d: %s" % (len(found), found))
for (f, a), (f_true, a_true) in zip(found, [(4.98, 0.1), (15.14, 1.0), (25.02, 0.3)]):
    expect(abs(f - f_true) < 0.5 * padded_bin,
           "peak at %.3f Hz, true %.2f Hz (within half a padded bin)" % (f, f_true))
    expect(abs(a - a_true) < 0.03 * a_true + 0.005, "amplitude %.4f, true %.2f" % (a, a_true))
close = np.sin(2 * np.pi * 15.0 * t) + np.sin(2 * np.pi * 15.5 * t)  # 0.5 Hz < 2 / T
expect(len(figures.peaks(*figures.spectrum(t, close, 0.0))) == 1,
       "components 0.5 Hz apart in a 1 s record are one peak (the stated resolution)")
later = figures.spectrum(t, signal, 0.5)[0]
expect(abs(later[1] - 1.0 / (4 * 4096 * dt)) < 1e-9, "the record from t = 0.5 s is padded to 4 x 4096")
expect(len(figures.spectrum(t[:5], signal[:5], 0.0)[0]) == 0, "a record of under 8 samples gives no spectrum")

# Frequencies over time: windows of a synthetic modal history whose frequency steps from
# 15 to 16 Hz at t = 0.5 s (damping 1 %), identified by `spinflex damping --from --to`
# (argv[1]: the spinflex binary). Windows on either side find their frequency to 1e-3
# relative (the matrix pencil on a clean signal does far better).
if len(sys.argv) > 1:
    import tempfile
    import h5py
    folder = tempfile.mkdtemp()
    decay = np.exp(-0.01 * 2 * np.pi * 15.0 * t)
    eta = np.where(t < 0.5, np.cos(2 * np.pi * 15.0 * t), np.cos(2 * np.pi * 16.0 * t)) * decay
    with h5py.File(os.path.join(folder, "synthetic_history.h5"), "w") as f:
        history = f.create_dataset("history", data=np.column_stack([np.arange(len(t)), t]))
        history.attrs["columns"] = np.bytes_("step,time")
        modal = f.create_group("modal")
        modal.create_dataset("displacement", data=eta[:, None])
        modal.attrs["mode_numbers"] = np.array([1.0])
        modal.attrs["frequencies_hz"] = np.array([15.0])
    run = figures.Run(folder)
    run.start = 0.0
    windows = figures.identify_windows(run, sys.argv[1], 0.1)
    expect(len(set(w[0] for w in windows)) == 19, "19 half-overlapping 0.1 s windows in 1 s, got %d"
           % len(set(w[0] for w in windows)))
    for centre, f_true in [(0.05, 15.0), (0.25, 15.0), (0.4, 15.0), (0.6, 16.0), (0.9, 16.0)]:
        near = [w for w in windows if abs(w[0] - centre) < 1e-9]
        best = max(near, key=lambda w: w[2]) if near else (centre, float("nan"), 0.0)
        expect(abs(best[1] - f_true) < 1e-3 * f_true,
               "window at %.2f s: %.4f Hz, true %.1f Hz" % (centre, best[1], f_true))

# scripts/join_histories.py: a run to step 99 and its continuation from the checkpoint at
# step 59 (rows 60..149, slightly other values: a rerun) join to rows 0..149, the first
# run's up to 59 and the continuation's after.
import join_histories  # noqa: E402
with tempfile.TemporaryDirectory() as folder:
    def write(name, steps, offset):
        path = os.path.join(folder, name)
        with h5py.File(path, "w") as f:
            f.attrs["time_step_s"] = 2e-4
            f.attrs["case"] = np.bytes_(name)
            history = f.create_dataset("history", data=np.column_stack([steps, steps * 2e-4]),
                                       maxshape=(None, 2))
            history.attrs["columns"] = np.bytes_("step,time")
            modal = f.create_group("modal")
            modal.create_dataset("displacement", data=np.column_stack([steps + offset, -steps]))
            modal.attrs["mode_numbers"] = np.array([1.0, 2.0])
        return path
    first = write("first.h5", np.arange(0.0, 100.0), 0.0)
    second = write("second.h5", np.arange(60.0, 150.0), 0.5)
    out = os.path.join(folder, "joined.h5")
    join_histories.join(first, second, out, "joined")
    with h5py.File(out, "r") as f:
        steps, eta = f["history"][:, 0], f["modal/displacement"][:, 0]
        expect(np.array_equal(steps, np.arange(0.0, 150.0)), "joined steps 0..149 in order")
        expect(np.array_equal(eta[:60], np.arange(0.0, 60.0)) and
               np.array_equal(eta[60:], np.arange(60.0, 150.0) + 0.5),
               "the first run's rows before the continuation's first step, then the continuation's")
        expect(f.attrs["case"] == b"joined" and f.attrs["time_step_s"] == 2e-4 and
               "first.h5" in f.attrs["note"], "the continuation's attributes, the case name "
               "given and a note naming both")
        expect(list(f["modal"].attrs["mode_numbers"]) == [1.0, 2.0], "the modal attributes kept")
    gap = write("gap.h5", np.arange(0.0, 40.0), 0.0)
    try:
        join_histories.join(gap, second, out)
        expect(False, "a first run that ends before the continuation's start is refused")
    except SystemExit as error:
        expect("does not reach step 59" in str(error),
               "a first run that ends before the continuation's start is refused: %s" % error)

# scripts/agard_mode_shapes.py: both interpolants hold the grid values, and the shapes as
# interpolated are nearly mass-orthonormal for a uniform wing of the mass-ratio mass (the
# file's normalization, 0.1129848 kg per mode, is a published number; inches left
# unconverted would be 1550x off, a shape not clamped or misread some percent).
import agard_mode_shapes as shapes_check  # noqa: E402
grid_file = os.path.join(os.path.dirname(__file__), "..", "cases", "agard445", "445.6-modes.dat")
grid_points, grid_raw = shapes_check.read_grid(grid_file)
grid_shapes = shapes_check.clamp_root(grid_points, grid_raw)
largest = np.abs(grid_shapes).max()
grid_spline = shapes_check.ThinPlateSpline(grid_points, grid_shapes)
spline_values = grid_spline(grid_points)
expect(np.abs(spline_values - grid_shapes).max() < 1e-9 * largest,
       "the thin-plate spline holds the 121 grid values")
bilinear_values = shapes_check.bilinear(grid_points, grid_shapes, grid_points)
expect(np.abs(bilinear_values - grid_shapes).max() < 1e-12 * largest,
       "the bilinear interpolant holds the 121 grid values")
queries, area, thickness = shapes_check.planform_samples(grid_points, 61, 61)
expect(abs(area.sum() - 0.5 * (0.5587 + 0.3682) * 0.762) < 1e-9, "the planform area 0.35315 m^2")
mass = shapes_check.generalized_masses(
    grid_spline(queries),
    shapes_check.sample_masses(area, thickness)) / shapes_check.GENERALIZED_MASS_KG
expect(np.all(np.abs(np.diag(mass) - 1) < 0.06) and
       np.abs(mass - np.diag(np.diag(mass))).max() < 0.08,
       "generalized masses of a uniform wing within 6 %% of the file's, off-diagonal under "
       "8 %%: diagonal %s, largest off-diagonal %.3f" %
       (np.round(np.diag(mass), 4), np.abs(mass - np.diag(np.diag(mass))).max()))
print("figures: %d failed" % failures)
sys.exit(1 if failures else 0)
