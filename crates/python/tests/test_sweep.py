import os
import pickle
import signal
import threading

import numpy as np
import pandas as pd
import pytest

import spacearm
import spacearm.dask

from conftest import parse_number, read_csv, same_float

VARY = {"plant.g": [1.62, 3.71, 9.8], "controller.kp": [100, 250, 500], "controller.ki": [0.0, 1.0]}


def assert_same_table(df, csv_text):
    header, rows = read_csv(csv_text)
    assert list(df.columns) == header
    assert len(df) == len(rows)
    for (_, got), row in zip(df.iterrows(), rows):
        for col, cell in zip(header, row):
            value = got[col]
            if col == "error":
                assert value == cell
            elif isinstance(value, str):
                assert value == cell
            else:
                assert same_float(float(value), parse_number(cell)), (col, value, cell)


@pytest.fixture(scope="module")
def cli_table(cli, root, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "out"
    args = ["sweep", "examples/pid-ground.toml", "--out", out, "--no-plots", "--quiet"]
    for k, v in VARY.items():
        args += ["--vary", "{}={}".format(k, ",".join(map(repr, v)))]
    cli(*args)
    return (out / "sweep.csv").read_text()


def test_local_sweep_equals_cli(root, cli_table):
    df = spacearm.sweep(root / "examples" / "pid-ground.toml", vary=VARY)
    assert_same_table(df, cli_table)
    assert df["error"].eq("").all()


def test_failed_runs_and_errors(root, cli, tmp_path):
    vary = {"simulation.dt": [0.01, -1.0]}
    out = tmp_path / "o"
    cli("sweep", "examples/pid-ground.toml", "--vary", "simulation.dt=0.01", "--out", out, "--no-plots", "--quiet")
    with pytest.raises(spacearm.SpacearmError, match=r"--vary simulation.dt=-1.0: "):
        spacearm.sweep(root / "examples" / "pid-ground.toml", vary=vary)
    with pytest.raises(spacearm.SpacearmError, match="given twice|lies inside"):
        spacearm.sweep(root / "examples" / "pid-ground.toml", vary={"plant": [1], "plant.g": [1.0]})
    with pytest.raises(spacearm.SpacearmError, match="either vary"):
        spacearm.sweep(root / "examples" / "pid-ground.toml")
    # A run that fails on its own is a row with its error, as in sweep.csv.
    samples = pd.DataFrame({"initial.q": [[0.1, 0.2], [1e9, 0.0]]})
    df = spacearm.sweep(root / "examples" / "pid-ground.toml", samples=samples)
    assert df["error"][0] == "" and "initial" in df["error"][1]
    assert np.isnan(df["worst_rms_joint_error"][1])


def test_one_key_in_two_spellings_is_refused_as_the_cli_refuses_it(root, cli, tmp_path, cluster):
    s = root / "examples" / "pid-ground.toml"
    for spelling in (" plant.g", "plant. g"):
        p = cli(
            "sweep", "examples/pid-ground.toml", "--vary", spelling + "=1.0", "--vary", "plant.g=5.0",
            "--out", tmp_path / "o", "--no-plots", "--quiet", check=False,
        )
        assert p.returncode == 2 and "--vary plant.g: given twice" in p.stderr, p.stderr
    # Here, on Dask too: refused before any run, so that no table says g = 1 of a run at g = 5.
    for sweep in (spacearm.sweep, lambda *a, **kw: spacearm.dask.sweep(*a, client=cluster, **kw)):
        with pytest.raises(
            spacearm.SpacearmError,
            match=r'^samples plant\.g: given twice \("plant\.g" and " plant\.g" are one key\); give all its values at once$',
        ):
            sweep(s, samples={"plant.g": [1.0], " plant.g": [5.0]})
        with pytest.raises(spacearm.SpacearmError, match=r'^--vary plant\.g: given twice \("plant\.g" and "plant\. g" are one key\)'):
            sweep(s, vary={"plant.g": [1.0], "plant. g": [5.0]})
    scenario = spacearm.load_scenario(s)
    with pytest.raises(spacearm.SpacearmError, match=r"^samples plant\.g: given twice; give all its values at once$"):
        spacearm.Sweep.samples(scenario, ["plant.g", "plant.g"], [[1.0, 5.0]])
    # An entry of a list key sets part of that key: also one key twice.
    with pytest.raises(spacearm.SpacearmError, match=r"^samples controller\.kp\[1\]: one key lies inside the other \(controller\.kp\)$"):
        spacearm.sweep(s, samples={"controller.kp": [[100.0, 100.0]], "controller.kp [ 1 ]": [5.0]})
    # One key in another spelling is that key: the same runs, under the key's one name.
    spaced = spacearm.sweep(s, samples={" plant . g ": [1.0, 5.0]})
    plain = spacearm.sweep(s, samples={"plant.g": [1.0, 5.0]})
    pd.testing.assert_frame_equal(spaced, plain, check_exact=True)
    assert list(plain["plant.g"]) == [1.0, 5.0]
    # ...and g is what the table says: the runs differ.
    assert plain["worst_rms_joint_error"][0] != plain["worst_rms_joint_error"][1]


LIST_VARY = {"initial.q": [[0.1, 0.2], [0.3, -0.1], [0.0, 1.0]], "controller.kp": [100, 250.0], "controller.ki": [0.0]}


@pytest.fixture(scope="module")
def cli_list_table(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep-list") / "out"
    cli(
        "sweep", "examples/pid-ground.toml", "--out", out, "--no-plots", "--quiet",
        "--vary", "initial.q=[0.1, 0.2],[0.3, -0.1],[0.0, 1.0]", "--vary", "controller.kp=100,250.0",
        "--vary", "controller.ki=0.0",
    )
    return (out / "sweep.csv").read_text()


def test_list_valued_key_columns_are_sweep_csvs_text(root, cli_list_table):
    df = spacearm.sweep(root / "examples" / "pid-ground.toml", vary=LIST_VARY)
    header, rows = read_csv(cli_list_table)
    assert list(df.columns) == header
    # The list key is the CSV's text; numbers stay numbers.
    assert list(df["initial.q"]) == [r[0] for r in rows]
    assert df["initial.q"][0] == "[0.1, 0.2]"
    assert list(df["controller.kp"]) == [100, 250.0] * 3
    assert_same_table(df, cli_list_table)


def test_a_sub_plan_carries_only_its_runs(root):
    rng = np.random.default_rng(2)
    s = root / "examples" / "pid-ground.toml"
    big = spacearm._sweep.plan(s, samples={"controller.kp": rng.uniform(100, 300, 10_000)})
    small = spacearm._sweep.plan(s, samples={"controller.kp": rng.uniform(100, 300, 100)})
    grid = spacearm._sweep.plan(s, vary=VARY)
    for plan in (big, grid):
        batch = range(5, 10)
        sub = plan.subset(list(batch))
        assert sub.runs == 5 and sub.keys == plan.keys
        assert [sub.values(i) for i in range(5)] == [plan.values(k) for k in batch]
        # The batch's results, under their indices in the whole sweep.
        assert repr(spacearm._sweep.run_batch(sub, batch)) == repr(plan.run(list(batch)))
        again = pickle.loads(pickle.dumps(sub))
        assert repr(again.run([0, 4])) == repr(sub.run([0, 4]))
    # A task's pickle does not grow with the sweep: the same 50 runs' worth from 100 or 10^4.
    size = lambda p: len(pickle.dumps(p.subset(list(range(50)))))
    assert size(big) < 1.1 * size(small)
    assert size(big) * 20 < len(pickle.dumps(big))
    with pytest.raises(spacearm.SpacearmError, match="run 18: the sweep has 18 runs"):
        grid.subset([0, 18])
    with pytest.raises(spacearm.SpacearmError, match="2 runs for 3 indices"):
        spacearm._sweep.run_batch(grid.subset([0, 1]), range(3))


def test_at_most_a_million_runs(root):
    scenario = spacearm.load_scenario(root / "examples" / "pid-ground.toml")
    # Refused before any value is read or any case built.
    with pytest.raises(spacearm.SpacearmError, match="samples: 1000001 runs, at most 1000000 allowed"):
        spacearm.Sweep.samples(scenario, ["controller.kp"], [[1.0]] * 1_000_001)
    with pytest.raises(spacearm.SpacearmError, match=r"--vary: 1001 × 1000 combinations, at most 1000000 allowed"):
        spacearm.Sweep.grid(scenario, ["controller.kp", "plant.g"], [[1.0] * 1001, [1.0] * 1000])
    # 10^5 combinations are a plan like any other (checked per distinct value, not per run).
    plan = spacearm.Sweep.grid(scenario, ["controller.kp", "plant.g"], [list(range(100, 600)), [1.0 + i / 10 for i in range(200)]])
    assert plan.runs == 100_000 and plan.values(99_999) == [599, 20.9]


def test_sweep_pickles(root):
    plan = spacearm._sweep.plan(root / "examples" / "pid-ground.toml", vary=VARY)
    again = pickle.loads(pickle.dumps(plan))
    assert again.runs == plan.runs == 18 and again.keys == plan.keys
    assert repr(again.run([3, 17])) == repr(plan.run([3, 17]))


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None, silence_logs=40,
    ) as c, distributed.Client(c) as client:
        yield client


def test_dask_sweep_equals_serial_and_cli(root, cluster, cli_table):
    df = spacearm.dask.sweep(root / "examples" / "pid-ground.toml", vary=VARY, client=cluster, batch_size=4)
    assert_same_table(df, cli_table)
    serial = spacearm.sweep(root / "examples" / "pid-ground.toml", vary=VARY, threads=1)
    pd.testing.assert_frame_equal(df, serial, check_exact=True)


class SubmitSpy:
    """A client that records what each task was given."""

    def __init__(self, client):
        self.client, self.tasks = client, []

    def submit(self, fn, *args, **kw):
        self.tasks.append(args)
        return self.client.submit(fn, *args, **kw)

    def __getattr__(self, name):
        return getattr(self.client, name)


def test_dask_tasks_carry_their_batch_only_and_list_keys(root, cluster, cli_list_table):
    spy = SubmitSpy(cluster)
    df = spacearm.dask.sweep(root / "examples" / "pid-ground.toml", vary=LIST_VARY, client=spy, batch_size=4)
    assert_same_table(df, cli_list_table)
    assert [len(b) for _, b in spy.tasks] == [4, 2]
    assert all(sub.runs == len(b) for sub, b in spy.tasks)
    assert [v for sub, _ in spy.tasks for v in (sub.values(i) for i in range(sub.runs))] == [
        [q, kp, 0.0] for q in LIST_VARY["initial.q"] for kp in LIST_VARY["controller.kp"]
    ]


def test_dask_monte_carlo_samples(root, cluster):
    rng = np.random.default_rng(3)
    samples = pd.DataFrame({
        "plant.perturbation.payload_mass": rng.uniform(0, 2, 12),
        "plant.perturbation.inertia_scale": rng.uniform(0.8, 1.2, 12),
    })
    # One inertia factor per link, then the base (a list-valued column).
    samples["plant.perturbation.inertia_scale"] = list(rng.uniform(0.8, 1.2, (12, 3)).tolist())
    s = root / "examples" / "ground-to-orbit-adaptive.toml"
    df = spacearm.dask.sweep(s, samples=samples, client=cluster, batch_size=3)
    serial = spacearm.sweep(s, samples=samples)
    pd.testing.assert_frame_equal(df, serial, check_exact=True)
    assert np.array_equal(df["plant.perturbation.payload_mass"], samples["plant.perturbation.payload_mass"])
    assert df["error"].eq("").all()
    assert df["plant.perturbation.inertia_scale"][0] == "[{}]".format(
        ", ".join(repr(x) for x in samples["plant.perturbation.inertia_scale"][0])
    )


def test_dask_sweep_survives_a_killed_worker(root, cluster):
    s = root / "examples" / "fuzzy-space.toml"
    vary = {
        "controller.fuzzy.k1": [0.05 * i for i in range(40)],
        "controller.kp": [200.0, 250.0, 300.0, 350.0, 400.0],
        "simulation.duration": [30.0],
    }
    pids = list(cluster.run(os.getpid).values())
    done, killed_at = threading.Event(), []

    # Kill one worker process (SIGKILL, no goodbye) as soon as a batch has finished.
    def killer():
        while not done.is_set():
            tasks = cluster.run_on_scheduler(
                lambda dask_scheduler: sum(ts.state == "memory" for ts in dask_scheduler.tasks.values())
            )
            if tasks >= 1:
                os.kill(pids[0], signal.SIGKILL)
                killed_at.append(tasks)
                return
            done.wait(0.01)

    t = threading.Thread(target=killer)
    t.start()
    try:
        df = spacearm.dask.sweep(s, vary=vary, client=cluster, batch_size=5)
    finally:
        done.set()
        t.join()
    with pytest.raises(ProcessLookupError):
        os.kill(pids[0], 0)  # the worker really died
    # Killed in the middle: some of the 40 batches done, not all.
    assert killed_at and killed_at[0] < 40
    assert len(df) == 200 and df["error"].eq("").all()
    serial = spacearm.sweep(s, vary=vary)
    pd.testing.assert_frame_equal(df, serial, check_exact=True)
