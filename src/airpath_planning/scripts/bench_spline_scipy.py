#!/usr/bin/env python3
# Copyright 2026 airpath developers. Apache-2.0.
"""scipy side of bench_spline: times make_interp_spline(u, D, k=3, bc_type='natural') and
the evaluation of the result at n sorted parameters, on the same points and parameters as
bench_spline.cpp, and prints per size: n fit_s eval_s index:x:y ... (some control points, so the
C++ side can check that both computed the same spline)."""
import argparse
import sys
import time

import numpy as np
from scipy.interpolate import make_interp_spline


def make_points(count):
    # Same formula as make_points() in bench_spline.cpp.
    x = np.arange(count, dtype=float)
    return np.column_stack((0.01 * x + 0.3 * np.sin(0.05 * x) + 0.1 * np.sin(0.61 * x),
                            0.5 * np.cos(0.031 * x) + 0.1 * np.cos(0.73 * x)))


def parameters(points, kind):
    chord = np.hypot(*np.diff(points, axis=0).T)
    step = {"uniform": np.ones_like(chord), "chord": chord, "centripetal": np.sqrt(chord)}[kind]
    return np.concatenate(([0.0], np.cumsum(step)))


def best_of(repeats, f):
    # Like best_of() in bench_spline.cpp: process CPU time (all threads, should a LAPACK use
    # several), at least 'repeats' runs and at least 0.3 s.
    best, total, runs = float("inf"), 0.0, 0
    while runs < repeats or (total < 0.3 and runs < 1000):
        start = time.process_time()
        f()
        dt = time.process_time() - start
        best, total, runs = min(best, dt), total + dt, runs + 1
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sizes", default="1000,10000,100000,1000000")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--param", default="chord", choices=["uniform", "chord", "centripetal"])
    args = ap.parse_args()
    for n in (int(s) for s in args.sizes.split(",")):
        d = make_points(n)
        u = parameters(d, args.param)
        spline = make_interp_spline(u, d, k=3, bc_type="natural")
        fit_s = best_of(args.repeats, lambda: make_interp_spline(u, d, k=3, bc_type="natural"))
        uu = u[0] + (u[-1] - u[0]) * (np.arange(n) + 0.5) / n
        eval_s = best_of(args.repeats, lambda: spline(uu))
        c = spline.c
        picks = sorted({0, 1, n // 3, n // 2, n, n + 1})  # n points: n + 2 control points
        items = " ".join(f"{i}:{c[i, 0]!r}:{c[i, 1]!r}" for i in picks)
        print(f"{n} {fit_s!r} {eval_s!r} {items}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
