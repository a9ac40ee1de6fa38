#!/usr/bin/python3
"""Joins the history of a coupled or unsteady run with that of its continuation.

usage: scripts/join_histories.py FIRST_history.h5 SECOND_history.h5 -o OUT_history.h5
                                 [--case NAME]

A run restarted from a checkpoint under another case name (e.g. a rerun of a stretch
from an earlier checkpoint) writes a history that starts at the step after the
checkpoint. OUT gets FIRST's rows before SECOND's first step, then all of SECOND's, for
/history and every dataset of /modal (one row per step); the attributes (case text, mesh
fingerprint, columns, modal frequencies) are SECOND's, plus a "note" naming both files
(--case NAME: the case name the figures show, default SECOND's).
The two must have the same columns and time step. Debian's python3-h5py, numpy.
"""
import argparse
import sys

import h5py
import numpy as np


def step_rows(datasets):
    return [name for name in datasets if name == "history" or name.startswith("modal/")]


def join(first_path, second_path, out_path, case=None):
    with h5py.File(first_path, "r") as first, h5py.File(second_path, "r") as second:
        for f, path in ((first, first_path), (second, second_path)):
            if "history" not in f:
                sys.exit(f"join_histories.py: {path} has no /history")
        if first["history"].attrs["columns"] != second["history"].attrs["columns"]:
            sys.exit("join_histories.py: the two histories have other columns")
        if first.attrs.get("time_step_s") != second.attrs.get("time_step_s"):
            sys.exit("join_histories.py: the two runs have other time steps")
        first_step = second["history"][0, 0]
        keep = int(np.searchsorted(first["history"][:, 0], first_step))
        if keep == 0 or first["history"][keep - 1, 0] != first_step - 1:
            sys.exit(f"join_histories.py: {first_path} does not reach step {first_step - 1:.0f}, "
                     f"the step before {second_path} starts")
        names = ["history"] + ["modal/" + k for k in second.get("modal", {})]
        with h5py.File(out_path, "w") as out:
            for key, value in second.attrs.items():
                out.attrs[key] = value
            if case:
                out.attrs["case"] = np.bytes_(case)
            out.attrs["note"] = (f"joined by scripts/join_histories.py: steps before "
                                 f"{first_step:.0f} from {first_path}, the rest from {second_path}")
            for name in names:
                if name not in first or first[name].shape[1:] != second[name].shape[1:]:
                    sys.exit(f"join_histories.py: {first_path} has no /{name} like {second_path}'s")
                rows = np.concatenate([first[name][:keep], second[name][...]])
                dataset = out.create_dataset(name, data=rows, maxshape=(None,) + rows.shape[1:],
                                             chunks=True)
                for key, value in second[name].attrs.items():
                    dataset.attrs[key] = value
            if "modal" in second:
                for key, value in second["modal"].attrs.items():
                    out["modal"].attrs[key] = value
        return keep, second["history"].shape[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("first", help="history of the run up to the checkpoint")
    parser.add_argument("second", help="history of the continuation")
    parser.add_argument("-o", "--output", required=True, help="joined history (written anew)")
    parser.add_argument("--case", help="the joined run's case name (default: SECOND's)")
    args = parser.parse_args()
    kept, added = join(args.first, args.second, args.output, args.case)
    print(f"{args.output}: {kept} rows of {args.first}, then {added} of {args.second}")


if __name__ == "__main__":
    main()
