#!/usr/bin/python3
"""Predicted parallel efficiency of one coupled missile step from a partition study.

usage: scripts/scaling_model.py STUDY.txt [STUDY.txt ...] [--latency US] [--bandwidth GBS]
                                [--allreduce-latency US] [--cell-rate R]

STUDY.txt is the output of `bench_partition MESH` (per part count: cells per part, ghost
cells per owned cell, neighbouring ranks, bytes of one state exchange of the largest
part). The model of one physical step on P ranks (docs/scaling.md says where each
number comes from):

  T(P) = E * [ w(P) / r  +  2 * (n(P) * a + b(P) / B) ]  +  R * (g(P)) + T_rank0
  w(P) = i(P) (cells / P) (1 + 0.1 ghosts/owned)      cell work of the largest part
  b(P) = 4 * (bytes of the largest part's state exchange)   state (5) + gradients (15)

i(P) is METIS's load imbalance, ghosts/owned that of the worst part (a ghost cell costs
about a tenth of an owned one: primitives, boundary states, the packing of the exchange);
E = 28 residual evaluations per step (the case file's Newton-Krylov, 3 orders), r the
cell-evaluations per second of one core, n(P) the neighbours (messages per exchange,
2 exchanges per evaluation), a the point-to-point latency, B the bandwidth, R = 200
all-reduces per step (modified Gram-Schmidt GMRES, 8 iterations per Newton step: 44 dot
products and norms, 16 for the finite-difference step, the residual norm and the state
check, 3 Newton steps, plus Q), g(P) = a_r * log2(P) their latency, T_rank0 the modal step
on rank 0 (16 x 16 HLM, microseconds). Efficiency = T(1) / (P T(P)).
"""
import argparse
import math
import sys


def read_study(path):
    rows, cells = [], None
    with open(path) as f:
        for line in f:
            if line.startswith("mesh "):
                cells = int(line.split(":")[1].split()[0])
            parts = line.split()
            if parts and parts[0].isdigit():
                rows.append({"parts": int(parts[0]), "imbalance": float(parts[2]),
                             "ghost_ratio": float(parts[4]),
                             "neighbours": float(parts[6]), "exchange_kb": float(parts[7])})
    if cells is None or not rows:
        sys.exit("scaling_model.py: %s is not the output of bench_partition" % path)
    return cells, rows


def step_seconds(cells, row, args):
    evaluations, reductions = 28, 200
    parts = row["parts"]
    work = row["imbalance"] * cells / parts * (1 + 0.1 * row["ghost_ratio"]) / args.cell_rate
    exchange = 2 * (row["neighbours"] * args.latency * 1e-6 +
                    4 * row["exchange_kb"] * 1024 / (args.bandwidth * 1e9))
    reduce = reductions * args.allreduce_latency * 1e-6 * math.log2(parts)
    return evaluations * (work + exchange) + reduce, evaluations * exchange, reduce


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("studies", nargs="+")
    parser.add_argument("--latency", type=float, default=2.0,
                        help="point-to-point latency, us (default 2: InfiniBand HDR/EDR with MPI)")
    parser.add_argument("--bandwidth", type=float, default=10.0,
                        help="per-rank bandwidth, GB/s (default 10: a 100-200 Gb/s link shared)")
    parser.add_argument("--allreduce-latency", type=float, default=1.5,
                        help="all-reduce latency per tree level, us (default 1.5)")
    parser.add_argument("--cell-rate", type=float, default=1.1e6,
                        help="cell residual evaluations per second per core (default 1.1e6: "
                             "scripts/bench-flow.sh)")
    args = parser.parse_args()
    for path in args.studies:
        cells, rows = read_study(path)
        serial = 28 * cells / args.cell_rate
        print("%s: %d cells; one step on 1 rank %.2f s (28 evaluations at %.3g cells/s)"
              % (path, cells, serial, args.cell_rate))
        print("%6s %10s %12s %12s %12s %10s" % ("ranks", "cells/rank", "step, ms", "halo, ms",
                                                 "reduce, ms", "efficiency"))
        for row in rows:
            total, halo, reduce = step_seconds(cells, row, args)
            print("%6d %10.0f %12.2f %12.2f %12.2f %10.2f" % (
                row["parts"], cells / row["parts"], 1e3 * total, 1e3 * halo, 1e3 * reduce,
                serial / (row["parts"] * total)))


if __name__ == "__main__":
    main()
