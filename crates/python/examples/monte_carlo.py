"""Monte Carlo over an uncertain payload and link inertias: 1000 runs of the ground-to-orbit
release (examples/ground-to-orbit-adaptive.toml: bolted to the ground for 10 s, then released
into orbit) on a Dask cluster, summarised as a table and a histogram.

    python crates/python/examples/monte_carlo.py [--runs 1000] [--workers 2] [--out docs/figures/monte-carlo.png]

The controller keeps the nominal arm model; the plant carries the drawn payload (kg, at the
end effector) and one inertia scale per body, drawn independently: link 1's, link 2's and the
base's centroidal inertia (``plant.perturbation.inertia_scale = [k1, k2, k_base]``).

Needs matplotlib for the histogram: ``pip install "./crates/python[examples]"`` (dask, pandas
and matplotlib).
"""

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
from distributed import Client, LocalCluster

import spacearm.dask

ROOT = Path(__file__).resolve().parents[3]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=int, default=1000)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default=str(ROOT / "docs" / "figures" / "monte-carlo.png"))
    a = p.parse_args()

    rng = np.random.default_rng(a.seed)
    samples = pd.DataFrame({
        # A payload of 0 to 3 kg (the last link weighs 3 kg) and, for each of link 1, link 2
        # and the base, its own inertia factor from N(1, 0.1) clipped to [0.7, 1.3].
        "plant.perturbation.payload_mass": rng.uniform(0.0, 3.0, a.runs),
        "plant.perturbation.inertia_scale": rng.normal(1.0, 0.1, (a.runs, 3)).clip(0.7, 1.3).tolist(),
    })
    with LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        df = spacearm.dask.sweep(ROOT / "examples" / "ground-to-orbit-adaptive.toml", samples=samples, client=client)

    ok = df[df["error"] == ""]
    print("{} of {} runs completed".format(len(ok), len(df)))
    bins = pd.cut(ok["plant.perturbation.payload_mass"], [0, 0.5, 1, 1.5, 2, 2.5, 3], include_lowest=True)
    table = ok.groupby(bins, observed=True).agg(
        runs=("worst_rms_joint_error", "size"),
        rms_error_median=("worst_rms_joint_error", "median"),
        rms_error_p95=("worst_rms_joint_error", lambda s: s.quantile(0.95)),
        peak_torque1_max=("max_abs_torque1", "max"),
        g_hat_final_median=("final_gravity_estimate", "median"),
    )
    table.index.name = "payload (kg)"
    print(table.to_string(float_format=lambda v: "{:.4g}".format(v)))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.6), dpi=110)
    ax.hist(ok["worst_rms_joint_error"] * 1e3, bins=40, color="#2a7ab0")
    ax.set_xlabel("worst-joint RMS tracking error over the run (mrad)")
    ax.set_ylabel("runs")
    ax.set_title("Ground-to-orbit release, adaptive PID: {} runs, payload 0-3 kg, per-body inertia ±10 %".format(len(ok)), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out)
    print("histogram ->", a.out)


if __name__ == "__main__":
    main()
