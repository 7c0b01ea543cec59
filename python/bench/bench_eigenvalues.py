"""Eigenvalues of the benchmark bicycle at the same 10,000 speeds, three ways, one run:

1. bikestab: ``Bicycle.eigenvalues(speeds)`` (Rust, roots followed in speed, GIL released),
   on one thread and on one thread per core (``threads=0``);
2. BicycleParameters 1.5.2: ``Bicycle.eig(speeds)`` (its own method, a Python loop over
   speeds building the state matrix and calling numpy's ``eig``);
3. numpy: ``numpy.linalg.eigvals`` on the stacked 10,000 state matrices (batched LAPACK),
   timed with and without building the matrices.

All three use the benchmark bicycle as BicycleParameters reads it from its own file
(shared/data/bicycleparameters/BenchmarkBenchmark.txt). The roots are checked equal (as
sets) before anything is timed. N rounds, each timing every method once (bikestab five
times, numpy twice), interleaved so that a slow spell of a shared machine falls on all of
them; the best run of each is kept (the least disturbed). BicycleParameters and numpy's
batched ``eigvals`` of 4x4 matrices run on one thread.

Run:  python python/bench/bench_eigenvalues.py [--shared DIR] [--speeds 10000]
To measure numpy at its best, unset OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE for that command
alone (this machine sets them for older OpenBLAS builds; they slow a current numpy):
      env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python python/bench/bench_eigenvalues.py
"""

from __future__ import annotations

import argparse
import os
import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np

import bikestab


def best_of(n, f):
    best = float("inf")
    out = None
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def find_shared(arg):
    here = pathlib.Path(__file__).resolve().parents[2]
    for c in [arg, os.environ.get("BIKESTAB_SHARED"), here.parent / "shared", "/work/shared"]:
        if c and (pathlib.Path(c) / "data" / "bicycleparameters").is_dir():
            return pathlib.Path(c)
    sys.exit("shared/data/bicycleparameters not found: pass --shared DIR")


def state_matrices(M, C1, K0, K2, g, speeds):
    """A(v) = [[0, I], [-M⁻¹(g K0 + v² K2), -M⁻¹ v C1]] for every speed, stacked (N, 4, 4)."""
    Minv = np.linalg.inv(M)
    v = speeds[:, None, None]
    A = np.zeros((len(speeds), 4, 4))
    A[:, 0, 2] = 1.0
    A[:, 1, 3] = 1.0
    A[:, 2:, :2] = -(Minv @ (g * K0 + v**2 * K2))
    A[:, 2:, 2:] = -(Minv @ (v * C1))
    return A


def max_set_distance(a, b):
    """The largest distance from a root of b to the nearest root of a, relative to max(|λ|, 1)."""
    d = np.abs(a[:, :, None] - b[:, None, :]).min(axis=1) / np.maximum(np.abs(b), 1.0)
    return float(d.max())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shared", default=None)
    ap.add_argument("--speeds", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()

    import bicycleparameters as bp
    from bicycleparameters.bicycle import benchmark_par_to_canonical

    shared = find_shared(args.shared)
    tmp = pathlib.Path(tempfile.mkdtemp())
    d = tmp / "bicycles" / "Benchmark" / "Parameters"
    d.mkdir(parents=True)
    shutil.copy(shared / "data" / "bicycleparameters" / "BenchmarkBenchmark.txt", d)
    theirs = bp.Bicycle("Benchmark", pathToData=str(tmp))
    ours = bikestab.from_bicycleparameters(theirs)

    speeds = np.linspace(0.0, 10.0, args.speeds)
    par = {k: float(getattr(v, "nominal_value", v)) for k, v in theirs.parameters["Benchmark"].items()}
    M, C1, K0, K2 = (np.asarray(x, dtype=float) for x in benchmark_par_to_canonical(par))
    g = par["g"]

    # The answers first: all three agree.
    lam = ours.eigenvalues(speeds)
    ev_bp = np.asarray(theirs.eig(speeds)[0])
    ev_np = np.linalg.eigvals(state_matrices(M, C1, K0, K2, g, speeds))
    dev_bp = max_set_distance(lam, ev_bp)
    dev_np = max_set_distance(lam, ev_np)

    cores = os.cpu_count() or 1
    lam_par = ours.eigenvalues(speeds, threads=0)
    dev_par = max_set_distance(lam, lam_par)
    A = state_matrices(M, C1, K0, K2, g, speeds)
    # Interleaved: each round times every method once (the fast ones a few times), so a
    # slow spell of this shared machine (they last seconds) falls on all of them alike
    # rather than on whichever was being timed; the best of the rounds is kept.
    methods = [
        (lambda: ours.eigenvalues(speeds), 5),
        (lambda: ours.eigenvalues(speeds, threads=0), 5),
        (lambda: theirs.eig(speeds), 1),
        (lambda: np.linalg.eigvals(A), 2),
        (lambda: np.linalg.eigvals(state_matrices(M, C1, K0, K2, g, speeds)), 2),
    ]
    best = [float("inf")] * len(methods)
    for _ in range(args.repeat):
        for i, (f, times) in enumerate(methods):
            t, _ = best_of(times, f)
            best[i] = min(best[i], t)
    t_ours, t_par, t_bp, t_np, t_np_build = best

    n = len(speeds)
    ns = lambda t: 1e9 * t / n  # noqa: E731
    env = {k: os.environ.get(k, "(unset)") for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    try:
        import threadpoolctl

        pools = "; ".join(
            f"{p.get('internal_api')} {p.get('version')} {p.get('architecture')} x{p.get('num_threads')}"
            for p in threadpoolctl.threadpool_info()
        )
    except ImportError:
        pools = "threadpoolctl not installed"
    print(
        f"eigenvalues of the benchmark bicycle at {n} speeds, 0 to 10 m/s, "
        f"best of {args.repeat} interleaved rounds"
    )
    print(f"numpy {np.__version__}, bicycleparameters {bp.__version__}, {env}")
    print(f"BLAS: {pools}")
    print(
        f"max deviation from bikestab (relative to max(|λ|,1)): BicycleParameters {dev_bp:.1e}, "
        f"numpy {dev_np:.1e}, bikestab on {cores} threads {dev_par:.1e}"
    )
    print(f"{'method':52s} {'total ms':>10s} {'ns/speed':>10s} {'bikestab is':>12s}")
    rows = [
        ("bikestab Bicycle.eigenvalues (one thread)", t_ours),
        (f"bikestab Bicycle.eigenvalues(threads=0): {cores} threads", t_par),
        ("BicycleParameters Bicycle.eig", t_bp),
        ("numpy eigvals, stacked state matrices", t_np),
        ("numpy eigvals, stacked, incl. building the matrices", t_np_build),
    ]
    for name, t in rows:
        print(f"{name:52s} {1e3 * t:10.2f} {ns(t):10.0f} {t / t_ours:11.1f}x")
    print(
        f"on one thread bikestab is {t_bp / t_ours:.1f}x BicycleParameters and "
        f"{t_np / t_ours:.1f}x numpy eigvals ({t_np_build / t_ours:.1f}x incl. building); "
        f"on {cores} threads {t_bp / t_par:.1f}x and {t_np / t_par:.1f}x"
    )
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
