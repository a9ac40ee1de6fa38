#!/usr/bin/python3
"""How well the AGARD 445.6 mode shapes survive their interpolation from the 11 x 11
structural grid to the wing surface: an independent check (numpy, not the solver's C++)
of the two interpolants spinflex offers (structure.grid.interpolation: thin_plate_spline,
the default, and bilinear in chord fraction and span), at the tip and the root above all.

Prints, per mode:
  - leave-one-out error of the thin-plate spline: each grid point of the tip row, the
    row next to the root and the interior left out in turn and predicted from the other
    120 (relative to the mode's largest |dz|): the interpolation error where there are no
    data, measured where there are;
  - the largest difference between the two interpolants on the planform, and where;
  - the generalized mass matrix of the interpolated shapes for a wing of uniform density
    (mass from the mass ratio: 1.8667 kg; thickness of the NACA 65A004 section), against
    the file's normalization 0.1129848 kg: whether the shapes, as interpolated, are the
    mass-orthonormal modes of a plausible structure; and how much the tip region and the
    root clamp (the root row's non-zero leading/trailing-edge values set to zero) weigh.
With -o, a figure of the thin-plate-spline minus bilinear difference on the planform.

usage: scripts/agard_mode_shapes.py [cases/agard445/445.6-modes.dat] [-o FIGURE.png]
"""
import argparse
import pathlib

import numpy as np

METRE_PER_INCH = 0.0254
GENERALIZED_MASS_KG = 0.1129848  # 1 lbf s^2/in with metre displacements (README)
WING_MASS_KG = 1.866668  # rho mu V_cone at mu = 143.92 (cases/agard445/flutter_coarse.yaml)
SEMISPAN_M = 0.762
# NACA 65A004 half-thickness y_t/c (AGARD R-765 set, cases/agard445/README.md)
THICKNESS_X = np.array([0, .005, .0075, .0125, .025, .05, .075, .10, .15, .20, .25, .30, .35,
                        .40, .45, .50, .55, .60, .65, .70, .75, .80, .85, .90, .95, 1.0])
THICKNESS_Y = np.array([0, .00304, .00368, .00469, .00647, .00875, .01059, .01213, .01459,
                        .01645, .01788, .01892, .01962, .01997, .01996, .01954, .01868,
                        .01743, .01586, .01402, .01195, .00967, .00729, .00490, .00250,
                        .00009])
ROWS = COLUMNS = 11


def read_grid(path, modes=4):
    """Points (n x 2, m) and dz shapes (modes x n, m) as the file has them (not clamped)."""
    lines = pathlib.Path(path).read_text().splitlines()
    count = int(lines[1])
    points, shapes, row = None, [], 2
    for _ in range(modes):
        row += 1  # the ZONE line
        data = np.array([[float(v) for v in lines[row + k].split()] for k in range(count)])
        row += count
        points = data[:, :2] * METRE_PER_INCH
        shapes.append(data[:, 5] * METRE_PER_INCH)
    return points, np.array(shapes)


def clamp_root(points, shapes):
    clamped = shapes.copy()
    clamped[:, np.abs(points[:, 1]) < 1e-12] = 0.0
    return clamped


class ThinPlateSpline:
    def __init__(self, centres, values):
        self.centres = centres
        n = len(centres)
        matrix = np.zeros((n + 3, n + 3))
        matrix[:n, :n] = self.kernel(centres)
        matrix[:n, n] = 1.0
        matrix[:n, n + 1:] = centres
        matrix[n, :n] = 1.0
        matrix[n + 1:, :n] = centres.T
        right = np.zeros((n + 3, values.shape[0]))
        right[:n] = values.T
        self.weights = np.linalg.solve(matrix, right)

    def kernel(self, points):
        r2 = ((points[:, None, :] - self.centres[None, :, :]) ** 2).sum(axis=2)
        with np.errstate(divide="ignore", invalid="ignore"):
            k = 0.5 * r2 * np.log(r2)
        return np.where(r2 > 0, k, 0.0)

    def __call__(self, points):
        basis = np.hstack([self.kernel(points), np.ones((len(points), 1)), points])
        return (basis @ self.weights).T  # modes x points


def bilinear(points, shapes, queries):
    """Piecewise linear in chord fraction along each row, linear in span between rows."""
    grid = points.reshape(ROWS, COLUMNS, 2)
    values = shapes.reshape(len(shapes), ROWS, COLUMNS)
    span = grid[:, 0, 1]
    result = np.zeros((len(shapes), len(queries)))
    for q, (x, y) in enumerate(queries):
        j = int(np.clip(np.searchsorted(span, y) - 1, 0, ROWS - 2))
        t = float(np.clip((y - span[j]) / (span[j + 1] - span[j]), 0, 1))
        leading = (1 - t) * grid[j, 0, 0] + t * grid[j + 1, 0, 0]
        trailing = (1 - t) * grid[j, -1, 0] + t * grid[j + 1, -1, 0]
        fraction = (x - leading) / (trailing - leading)
        for weight, row in ((1 - t, j), (t, j + 1)):
            fractions = (grid[row, :, 0] - grid[row, 0, 0]) / (grid[row, -1, 0] - grid[row, 0, 0])
            for mode in range(len(shapes)):
                result[mode, q] += weight * np.interp(fraction, fractions, values[mode, row])
    return result


def planform_samples(points, chordwise=121, spanwise=121):
    """Midpoint samples of the wing planform (the wing's own edges: root chord 21.996 in)
    with their area and local thickness: (queries n x 2, area n, thickness n)."""
    root_chord, tip_chord, tip_leading = 0.5587, 0.3682, 0.8094
    eta = (np.arange(spanwise) + 0.5) / spanwise
    xi = (np.arange(chordwise) + 0.5) / chordwise
    y = eta * SEMISPAN_M
    chord = root_chord + (tip_chord - root_chord) * eta
    leading = tip_leading * eta
    queries = np.array([[leading[j] + xi[i] * chord[j], y[j]]
                        for j in range(spanwise) for i in range(chordwise)])
    area = np.repeat(chord * SEMISPAN_M / spanwise / chordwise, chordwise)
    half = np.interp(xi, THICKNESS_X, THICKNESS_Y)
    thickness = np.array([2 * half[i] * chord[j] for j in range(spanwise) for i in range(chordwise)])
    return queries, area, thickness


def sample_masses(area, thickness):
    """Mass of each planform sample (kg) for a wing of uniform density."""
    density = WING_MASS_KG / (area * thickness).sum()  # kg/m^3
    return density * thickness * area


def generalized_masses(shapes_at_samples, masses):
    return (shapes_at_samples * masses) @ shapes_at_samples.T


def leave_one_out(points, shapes):
    """Relative errors (modes x points) of predicting each non-root point from the rest."""
    largest = np.abs(shapes).max(axis=1)
    errors = np.full(shapes.shape, np.nan)
    for p in range(len(points)):
        if abs(points[p, 1]) < 1e-12:
            continue
        keep = np.arange(len(points)) != p
        spline = ThinPlateSpline(points[keep], shapes[:, keep])
        errors[:, p] = (spline(points[p:p + 1])[:, 0] - shapes[:, p]) / largest
    return errors


def leave_one_out_along_rows(points, shapes):
    """The same for the piecewise-linear interpolant: each point inside a row predicted
    from its two neighbours in the row (linear in chord fraction), NaN elsewhere."""
    largest = np.abs(shapes).max(axis=1)
    errors = np.full(shapes.shape, np.nan)
    for j in range(1, ROWS):
        for i in range(1, COLUMNS - 1):
            p = j * COLUMNS + i
            x0, x1, x = points[p - 1, 0], points[p + 1, 0], points[p, 0]
            f = (x - x0) / (x1 - x0)
            errors[:, p] = ((1 - f) * shapes[:, p - 1] + f * shapes[:, p + 1] - shapes[:, p]) / largest
    return errors


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("grid", nargs="?", default="cases/agard445/445.6-modes.dat")
    parser.add_argument("-o", "--output", help="figure of the two interpolants' difference")
    args = parser.parse_args()
    points, raw = read_grid(args.grid)
    shapes = clamp_root(points, raw)
    modes = len(shapes)
    largest = np.abs(shapes).max(axis=1)

    print("## Leave-one-out error of the thin-plate spline (relative to the largest |dz|)\n")
    errors = np.abs(leave_one_out(points, shapes))
    rows = points[:, 1].reshape(ROWS, COLUMNS)[:, 0]
    tip = np.isclose(points[:, 1], rows[-1])
    near_root = np.isclose(points[:, 1], rows[1])
    interior = ~tip & ~near_root & (points[:, 1] > 1e-12)
    print("| mode | tip row, max | tip row, mean | row next to the root, max | interior, max |")
    print("| --- | --- | --- | --- | --- |")
    for m in range(modes):
        print(f"| {m + 1} | {errors[m, tip].max():.4f} | {errors[m, tip].mean():.4f} | "
              f"{errors[m, near_root].max():.4f} | {errors[m, interior].max():.4f} |")
    along = np.abs(leave_one_out_along_rows(points, shapes))
    inside = ~np.isnan(along[0])
    print("\nOn the points inside the rows (not the leading or trailing edge), RMS / max: "
          "thin-plate spline (from the other 120 points) against linear in chord fraction "
          "(from the two neighbours in the row):\n")
    print("| mode | spline, tip row | linear, tip row | spline, all rows | linear, all rows |")
    print("| --- | --- | --- | --- | --- |")
    rms_max = lambda e: f"{np.sqrt((e ** 2).mean()):.4f} / {e.max():.4f}"  # noqa: E731
    for m in range(modes):
        print(f"| {m + 1} | {rms_max(errors[m, inside & tip])} | {rms_max(along[m, inside & tip])} | "
              f"{rms_max(errors[m, inside])} | {rms_max(along[m, inside])} |")

    queries, area, thickness = planform_samples(points)
    masses = sample_masses(area, thickness)
    spline = ThinPlateSpline(points, shapes)
    at_spline = spline(queries)
    at_bilinear = bilinear(points, shapes, queries)
    difference = (at_spline - at_bilinear) / largest[:, None]
    print("\n## Thin-plate spline minus bilinear on the planform (relative to the largest |dz|)\n")
    print("| mode | largest |difference| | at (x, y) m | RMS | RMS, outer 10 % of the span | "
          "RMS, inner 10 % |")
    print("| --- | --- | --- | --- | --- | --- |")
    outer = queries[:, 1] > 0.9 * SEMISPAN_M
    inner = queries[:, 1] < 0.1 * SEMISPAN_M
    for m in range(modes):
        k = np.abs(difference[m]).argmax()
        rms = lambda mask: np.sqrt((difference[m, mask] ** 2).mean())  # noqa: E731
        print(f"| {m + 1} | {abs(difference[m, k]):.4f} | ({queries[k, 0]:.3f}, "
              f"{queries[k, 1]:.3f}) | {rms(slice(None)):.4f} | {rms(outer):.4f} | "
              f"{rms(inner):.4f} |")

    print(f"\n## Generalized mass matrix of a uniform wing ({WING_MASS_KG} kg), in units of "
          f"the file's {GENERALIZED_MASS_KG} kg\n")
    unclamped = ThinPlateSpline(points, raw)(queries)
    for name, values in (("thin-plate spline", at_spline), ("bilinear", at_bilinear),
                         ("thin-plate spline, root not clamped", unclamped)):
        mass = generalized_masses(values, masses) / GENERALIZED_MASS_KG
        print(f"{name}:\n")
        print("| | " + " | ".join(f"mode {m + 1}" for m in range(modes)) + " |")
        print("| --- " * (modes + 1) + "|")
        for i in range(modes):
            print(f"| mode {i + 1} | " + " | ".join(f"{mass[i, j]:+.4f}" for j in range(modes)) + " |")
        print()
    outer_mass = generalized_masses(at_spline[:, outer], masses[outer])
    inner_mass = generalized_masses(at_spline[:, inner], masses[inner])
    total = generalized_masses(at_spline, masses)
    print("share of each mode's generalized mass in the outer 10 % of the span: " +
          ", ".join(f"{outer_mass[m, m] / total[m, m]:.3f}" for m in range(modes)) +
          "; in the inner 10 %: " +
          ", ".join(f"{inner_mass[m, m] / total[m, m]:.5f}" for m in range(modes)))

    if args.output:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        figure, axes = plt.subplots(1, modes, figsize=(4 * modes, 4), sharey=True)
        for m, axis in enumerate(axes):
            limit = 100 * np.abs(difference[m]).max()
            image = axis.tricontourf(queries[:, 0], queries[:, 1], 100 * difference[m],
                                     np.linspace(-limit, limit, 21), cmap="RdBu_r")
            axis.plot(points[:, 0], points[:, 1], "k.", markersize=2)
            axis.set_aspect("equal")
            axis.set_title(f"mode {m + 1}")
            axis.set_xlabel("x, m")
            figure.colorbar(image, ax=axis, orientation="horizontal", format="%.2g",
                            ticks=np.linspace(-limit, limit, 5),
                            label="TPS - bilinear, % of max |dz|")
        axes[0].set_ylabel("y, m")
        figure.suptitle("AGARD 445.6 mode shapes: thin-plate spline minus bilinear "
                        "(dots: the structural grid)")
        figure.tight_layout()
        figure.savefig(args.output, dpi=110)
        print(f"\nwrote {args.output}")


if __name__ == "__main__":
    main()
