"""The calls that loop release the GIL: a Python thread keeps counting while they run.

Not a timing test: the counter's own free-running rate is measured first, on the same machine
under the same load, and the call must let the counter reach a fraction of what it would have
counted in that time. A call holding the GIL lets it count only during the few switch intervals
(5 ms each) around the call, far less than the threshold for calls of half a second or more."""

import sys
import threading
import time

import numpy as np
import pytest

import spacearm
from spacearm.fuzzy import Engine


class Counter:
    """A thread that counts as fast as the GIL lets it."""

    def __init__(self):
        self.n = 0
        self.stop = False
        self.thread = threading.Thread(target=self._count, daemon=True)

    def _count(self):
        while not self.stop:
            self.n += 1

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop = True
        self.thread.join()


def advance_during(call):
    """(counts the thread made during call(), counts it makes in the same time with the main
    thread asleep, seconds the call took)."""
    with Counter() as c:
        time.sleep(0.05)  # the thread is running
        n0, t0 = c.n, time.perf_counter()
        call()
        n1, t1 = c.n, time.perf_counter()
        elapsed = t1 - t0
        m0 = c.n
        time.sleep(elapsed)
        free = c.n - m0
    return n1 - n0, free, elapsed


def sized(make, call, target=0.6, start=1000, cap=4_000_000):
    """The input of `make(n)` for which `call` takes about `target` seconds (n at most `cap`)."""
    n = start
    while True:
        x = make(n)
        t0 = time.perf_counter()
        call(x)
        dt = time.perf_counter() - t0
        if dt >= target / 4 or n >= cap:
            return make(min(cap, max(n, int(n * target / max(dt, 1e-6)))))
        n = min(cap, n * 8)


def assert_released(call, what):
    advanced, free, elapsed = advance_during(call)
    # Holding the GIL, the counter would get ~2 switch intervals: a fraction of
    # 2 * interval / elapsed of its free count (under 2 % for a 0.5-s call).
    held_bound = 2 * sys.getswitchinterval() / elapsed
    assert elapsed > 0.2, "{}: call too short to judge ({:.3f} s)".format(what, elapsed)
    assert advanced > max(5 * held_bound, 0.1) * free, (
        "{}: the thread counted {} during {:.2f} s, {} when free".format(what, advanced, elapsed, free)
    )


@pytest.fixture(scope="module")
def engine(root):
    return Engine.from_file(str(root / "presets" / "fuzzy_pid.fis"))


def test_engine_eval_releases_the_gil(engine):
    rng = np.random.default_rng(0)
    x = sized(lambda n: rng.uniform(-3, 3, (n, 2)), lambda x: engine.eval(x, resolution="matlab:101"))
    assert_released(lambda: engine.eval(x, resolution="matlab:101"), "Engine.eval")


def test_forward_dynamics_releases_the_gil():
    m = spacearm.Model.planar(base="free")
    rng = np.random.default_rng(1)

    def make(n):
        return rng.uniform(-1, 1, (n, 5)), rng.uniform(-1, 1, (n, 5)), rng.uniform(-1, 1, (n, 2))

    q, v, tau = sized(make, lambda s: m.forward_dynamics(*s))
    assert_released(lambda: m.forward_dynamics(q, v, tau), "Model.forward_dynamics")


def test_sweep_run_and_grid_release_the_gil(root):
    s = root / "examples" / "pid-ground.toml"
    plan = spacearm._sweep.plan(s, vary={"controller.kp": [100.0 + i for i in range(400)]})
    runs = sized(lambda n: list(range(n)), plan.run, start=10, cap=400)
    assert_released(lambda: plan.run(runs), "Sweep.run")
    scenario = spacearm.load_scenario(s)
    values = sized(
        lambda n: [100.0 + i * 1e-3 for i in range(n)],
        lambda v: spacearm.Sweep.grid(scenario, ["controller.kp"], [v]),
        start=1000,
        cap=1_000_000,
    )
    assert_released(lambda: spacearm.Sweep.grid(scenario, ["controller.kp"], [values]), "Sweep.grid")


def test_the_check_catches_a_call_that_holds_the_gil():
    # sorted() of floats runs in C holding the GIL, without letting other threads in.
    import random

    rng = random.Random(0)
    values = sized(lambda n: [rng.random() for _ in range(n)], sorted, start=100_000, cap=8_000_000)
    with pytest.raises(AssertionError, match="sorted: the thread counted"):
        assert_released(lambda: sorted(values), "sorted")
