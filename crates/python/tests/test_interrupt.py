"""Ctrl-C stops a long call: SIGINT during `Engine.eval`, a batch of `Model` dynamics, a sweep or
a simulation raises KeyboardInterrupt within half a second, not when the call would have ended.

Each call runs in a process of its own, sized there to take several seconds more than the
moment the signal is sent, so a call that ignores the signal until it ends misses the bound by
seconds; the bound itself is 25 times the 20 ms between two checks for signals."""

import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT

posix_only = pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process")

# SIGINT is sent AFTER s after the child says "start"; its call is sized to run at least
# AFTER + LONGER s.
AFTER, LONGER = 1.0, 4.0

PRELUDE = """
import time
import numpy as np
import spacearm

def sized(make, call, seconds, n=1000):
    # The input of make(n) for which call takes about `seconds`, from the time of a smaller n
    # (after a first call, which may read files and fill caches).
    call(make(n))
    while True:
        t0 = time.perf_counter()
        call(make(n))
        dt = time.perf_counter() - t0
        if dt > 0.1:
            return make(int(n * seconds / dt))
        n *= 4

def interrupted(call, check):
    # Run call(), reporting when KeyboardInterrupt came; then check() must still work.
    print("start", flush=True)
    t0 = time.monotonic()
    try:
        call()
        print("finished after", time.monotonic() - t0, flush=True)
    except KeyboardInterrupt:
        print("interrupted at", time.monotonic(), flush=True)
    print("afterwards", check(), flush=True)
"""


def assert_stops_within_half_a_second(code):
    """The child's call stops within 0.5 s of SIGINT and its objects still work afterwards.
    Tried twice when the first is late: this machine is shared, and one descheduling of the
    child can take longer than its 20 ms between checks (a call that ignores the signal is late
    by seconds, both times)."""
    delays = []
    for _ in range(2):
        delay, after = delay_after_sigint(code)
        assert after == "afterwards True"
        delays.append(delay)
        if delay < 0.5:
            return
    raise AssertionError("KeyboardInterrupt {} s after SIGINT".format(", ".join("%.3f" % d for d in delays)))


def delay_after_sigint(code):
    """Seconds from SIGINT to the child's KeyboardInterrupt (CLOCK_MONOTONIC is one clock for
    every process), and what the child printed after it."""
    child = subprocess.Popen(
        [sys.executable, "-c", PRELUDE + code],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = child.stdout.readline()
        assert line == "start\n", line + child.stderr.read()
        time.sleep(AFTER)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=300)
    finally:
        child.kill()
        child.wait()
    assert child.returncode == 0, "exit {}: {}\n{}".format(child.returncode, out, err)
    lines = out.splitlines()
    assert lines[0].startswith("interrupted at"), "the call was not interrupted: " + out
    return float(lines[0].split()[-1]) - sent, lines[1]


@posix_only
def test_engine_eval_stops_at_ctrl_c():
    assert_stops_within_half_a_second(
        """
from spacearm.fuzzy import Engine
engine = Engine.from_file("presets/fuzzy_pid.fis")
rng = np.random.default_rng(0)
x = sized(lambda n: rng.uniform(-3, 3, (n, 2)), engine.eval, {})
small = x[:100]
want = engine.eval(small)
interrupted(lambda: engine.eval(x), lambda: np.array_equal(engine.eval(small), want))
""".format(AFTER + LONGER)
    )


@posix_only
def test_model_dynamics_batch_stops_at_ctrl_c():
    assert_stops_within_half_a_second(
        """
m = spacearm.Model.urdf("crates/spatial/models/spacecraft7.urdf", base="free")
def states(n):
    q = np.zeros((n, m.nq))
    q[:, 6] = 1.0
    q[:, 7:] = np.linspace(-1, 1, n)[:, None]
    return q
q = sized(states, m.generalized_jacobian, {})
want = m.generalized_jacobian(q[-3:])
interrupted(lambda: m.generalized_jacobian(q),
            lambda: np.array_equal(m.generalized_jacobian(q[-3:]), want))
""".format(AFTER + LONGER)
    )


@posix_only
def test_sweep_stops_at_ctrl_c_during_its_runs():
    # Samples: no value is checked up front, the time is the runs'.
    assert_stops_within_half_a_second(
        """
def samples(n):
    return {{"controller.kp": [100.0 + i for i in range(n)]}}
def sweep(samples):
    return spacearm.sweep("examples/pid-ground.toml", samples=samples, threads=2)
many = sized(samples, sweep, {}, n=10)
one = sweep(samples(1))
interrupted(lambda: sweep(many), lambda: sweep(samples(1)).equals(one))
""".format(AFTER + LONGER)
    )


@posix_only
def test_sweep_stops_at_ctrl_c_while_checking_its_grid():
    # A grid's values are each checked (a case built) before any run: sized on the checks alone.
    assert_stops_within_half_a_second(
        """
path = "examples/pid-ground.toml"
scenario = spacearm.load_scenario(path)
def values(n):
    return [100.0 + i for i in range(n)]
many = sized(values, lambda v: spacearm.Sweep.grid(scenario, ["controller.kp"], [v]), {}, n=10)
one = spacearm.sweep(path, vary={{"controller.kp": [100.0]}})
interrupted(lambda: spacearm.sweep(path, vary={{"controller.kp": many}}),
            lambda: spacearm.sweep(path, vary={{"controller.kp": [100.0]}}).equals(one))
""".format(AFTER + LONGER)
    )


@posix_only
def test_simulate_returns_at_ctrl_c():
    assert_stops_within_half_a_second(
        """
path = "examples/spacecraft7-orbit.toml"
text = open(path).read()
def scenario(seconds):
    return spacearm.Scenario.from_text(text.replace("duration = 10.0", "duration = {{}}".format(seconds)), path)
run = sized(scenario, spacearm.simulate, {}, n=1)
short = spacearm.simulate(scenario(1)).data
interrupted(lambda: spacearm.simulate(run),
            lambda: np.array_equal(spacearm.simulate(scenario(1)).data, short))
""".format(AFTER + LONGER)
    )
