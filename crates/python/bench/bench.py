"""Python-side benchmarks of the spacearm package, to set beside the Rust criterion benches.

    python crates/python/bench/bench.py [--sweep] [--cli target/release/spacearm]

1. Engine.eval over 10^6 rows of the paper's fuzzy system (the inputs of
   crates/fuzzy/benches/engine.rs: its golden-ratio set of 4096 points, repeated), per row.
2. Model.forward_dynamics over 10^5 states of the paper's arm, fixed and free-floating (the
   states of crates/planar/benches/dynamics.rs, repeated), per state.
3. With --sweep: a 1000-run sweep of examples/fuzzy-space.toml (40 x 25 grid) by the CLI
   (`spacearm sweep --no-plots --quiet`, wall time of the process, on every core) and by
   spacearm.dask.sweep on LocalClusters of 1 and 2 single-threaded worker processes (started
   beforehand; the time is that of the call).

Each figure is the fastest of several repetitions.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import spacearm
import spacearm.dask
from spacearm.fuzzy import Engine

ROOT = Path(__file__).resolve().parents[3]


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def fuzzy_inputs(n):
    g1, g2 = 0.7548776662466927, 0.5698402909980532
    i = np.arange(4096, dtype=float)
    base = np.stack([-3 + 6 * ((0.5 + g1 * i) % 1.0), -3 + 6 * ((0.5 + g2 * i) % 1.0)], axis=1)
    return np.ascontiguousarray(np.resize(base, (n, 2)))


def bench_fuzzy(repeat):
    e = Engine.from_fis(str(ROOT / "presets" / "fuzzy_pid.fis"))
    x = fuzzy_inputs(1_000_000)
    for res in ("exact", "matlab:101"):
        e.eval(x[:1000], resolution=res)
        t = best(lambda: e.eval(x, resolution=res), repeat)
        print("Engine.eval, 1e6 rows, {:<10}: {:7.1f} ns/row".format(res, t / len(x) * 1e9))


def bench_dynamics(repeat):
    n = 100_000
    cases = [
        ("fixed 2-link", spacearm.Model.planar(base="fixed"), [0.4, -0.9], [0.3, -0.2]),
        ("free 5 coords", spacearm.Model.planar(base="free"), [0.1, -0.2, 0.05, 0.4, -0.9], [0.01, 0.02, -0.03, 0.3, -0.2]),
    ]
    for label, m, q, v in cases:
        Q, V = np.tile(q, (n, 1)), np.tile(v, (n, 1))
        T = np.tile([12.0, 3.0], (n, 1))
        t = best(lambda: m.forward_dynamics(Q, V, T), repeat)
        print("forward_dynamics, 1e5 states, {:<13}: {:6.1f} ns/state".format(label, t / n * 1e9))


SWEEP_K1 = [round(0.02 * i, 2) for i in range(40)]
SWEEP_KP = [200.0 + 10.0 * i for i in range(25)]


def bench_sweep(cli, repeat):
    from distributed import Client, LocalCluster

    scenario = ROOT / "examples" / "fuzzy-space.toml"
    vary = {"controller.fuzzy.k1": SWEEP_K1, "controller.kp": SWEEP_KP}
    with tempfile.TemporaryDirectory() as tmp:
        args = [cli, "sweep", str(scenario), "--no-plots", "--quiet", "--out", os.path.join(tmp, "o")]
        for k, vs in vary.items():
            args += ["--vary", "{}={}".format(k, ",".join(repr(v) for v in vs))]
        t_cli = best(lambda: subprocess.run(args, check=True, capture_output=True), repeat)
    print("spacearm sweep, 1000 runs, every core ({}): {:.3f} s".format(os.cpu_count(), t_cli))
    t_local = best(lambda: spacearm.sweep(scenario, vary=vary), repeat)
    print("spacearm.sweep (in process, every core): {:.3f} s".format(t_local))
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          host="127.0.0.1", dashboard_address=None, silence_logs=40) as c, Client(c) as client:
            spacearm.dask.sweep(scenario, vary={"controller.kp": [250.0]}, client=client)  # warm up
            t = best(lambda: spacearm.dask.sweep(scenario, vary=vary, client=client), repeat)
            print("spacearm.dask.sweep, 1000 runs, LocalCluster({} worker{}): {:.3f} s ({:.2f}x the CLI)".format(
                workers, "s" if workers > 1 else "", t, t / t_cli))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sweep", action="store_true", help="also time the 1000-run sweep (needs dask)")
    p.add_argument("--sweep-only", action="store_true", help="only the sweep")
    p.add_argument("--cli", default=str(ROOT / "target" / "release" / "spacearm"))
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args()
    print("spacearm", spacearm.__version__, "Python", sys.version.split()[0], "numpy", np.__version__)
    if not a.sweep_only:
        bench_fuzzy(a.repeat)
        bench_dynamics(a.repeat)
    if a.sweep or a.sweep_only:
        bench_sweep(a.cli, a.repeat)


if __name__ == "__main__":
    main()
