"""Hostile input raises a Python exception and never kills the interpreter: values that contain
themselves or nest without end, batches larger than memory, sizes that overflow. Each case runs
in a process of its own (conftest.isolated), so that a crash fails its test instead of pytest."""

import sys

import pytest

from conftest import isolated

linux_only = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS and /proc")

# A scenario dict of the paper's ground case whose `controller.kp` is the value under test.
SCENARIO = """
import spacearm
def scenario(kp):
    return {"plant": {"base": "fixed", "g": 9.8},
            "controller": {"kind": "pid-gravity", "kp": kp, "ki": 1.0, "kd": 50.0}}
def outcome(call):
    try:
        call()
    except spacearm.SpacearmError as e:
        print("SpacearmError:", e)
"""


def test_a_list_or_dict_that_contains_itself_is_an_error_naming_its_key():
    out = isolated(
        SCENARIO
        + """
kp = [250.0]
kp.append(kp)
outcome(lambda: spacearm.simulate(scenario(kp)))
table = {"kd": 50.0}
table["inner"] = table
outcome(lambda: spacearm.simulate({"controller": table}))
outcome(lambda: spacearm.sweep("examples/pid-ground.toml", vary={"controller.kp": [1.0, kp]}))
"""
    )
    lines = out.splitlines()
    assert lines[0] == "SpacearmError: controller.kp[1]: the list contains itself (a cycle); expected plain values"
    assert lines[1].startswith("SpacearmError: controller.inner: the dict contains itself")
    assert lines[2].startswith("SpacearmError: controller.kp[1][1]: the list contains itself")


def test_values_nested_ten_thousand_deep_are_refused_at_the_bound():
    out = isolated(
        SCENARIO
        + """
deep_list, deep_dict = 250.0, 1.0
for _ in range(10**4):
    deep_list, deep_dict = [deep_list], {"k": deep_dict}
outcome(lambda: spacearm.simulate(scenario(deep_list)))
outcome(lambda: spacearm.simulate({"controller": deep_dict}))
outcome(lambda: spacearm.Sweep.samples(spacearm.load_scenario("examples/pid-ground.toml"),
                                       ["controller.kp"], [[deep_list]]))
# Nesting up to the bound is converted (and then judged by the scenario's own checks).
ok = 250.0
for _ in range(28):
    ok = [ok]
outcome(lambda: spacearm.simulate(scenario(ok)))
"""
    )
    lines = out.splitlines()
    assert lines[0].startswith("SpacearmError: controller.kp" + "[0]" * 30 + ": nested more than 32 levels deep")
    assert lines[1].startswith("SpacearmError: controller" + ".k" * 31 + ": nested more than 32 levels deep")
    assert lines[2].startswith("SpacearmError: samples[0][0]" + "[0]" * 32 + ": nested more than 32 levels")
    assert "nested" not in lines[3] and "controller.kp" in lines[3], lines[3]


@linux_only
def test_batches_larger_than_memory_raise_memory_error():
    out = isolated(
        """
import numpy as np
import spacearm
from spacearm.fuzzy import Engine
engine = Engine.from_file("presets/fuzzy_pid.fis")
arm = spacearm.Model.planar(base="free")
# 10^11 rows that take no memory: a zero-stride view, copied into rows by the binding.
x = np.broadcast_to(np.zeros(2), (10**11, 2))
q = np.broadcast_to(np.zeros(5), (10**11, 5))
tau = np.broadcast_to(np.zeros(2), (10**11, 2))
# Inputs that fit and a result that does not: 25 values out per 5 in.
few = np.zeros((4_000_000, 5))
small = np.random.default_rng(0).uniform(-1, 1, (3, 5))
before = engine.eval(small[:, :2]), arm.mass_matrix(small)
limit_memory(400 << 20)
for what, call in [("eval", lambda: engine.eval(x)),
                   ("forward_dynamics", lambda: arm.forward_dynamics(q, q, tau)),
                   ("mass_matrix", lambda: arm.mass_matrix(few))]:
    try:
        call()
        print(what, "returned")
    except MemoryError as e:
        print(what, "MemoryError:", e)
# Nothing was lost: the same objects still compute, the same numbers.
after = engine.eval(small[:, :2]), arm.mass_matrix(small)
print("same", all(np.array_equal(a, b) for a, b in zip(before, after)))
"""
    )
    lines = out.splitlines()
    assert lines[0] == "eval MemoryError: x: cannot allocate 100000000000 rows of 2 values (1600000000000 bytes)"
    assert lines[1].startswith("forward_dynamics MemoryError: q: cannot allocate 100000000000 rows of 5 values")
    assert lines[2] == "mass_matrix MemoryError: result: cannot allocate 4000000 rows of 25 values (800000000 bytes)"
    assert lines[3] == "same True"


@linux_only
def test_a_sweep_table_of_2_to_the_62_joints_is_refused():
    out = isolated(
        """
import spacearm
plan = spacearm._sweep.plan("examples/pid-ground.toml", vary={"plant.g": [9.8]})
limit_memory(400 << 20)
for joints in (2**62, 2**64 - 1):
    try:
        plan.columns(joints)
    except ValueError as e:
        print(type(e).__name__, e)
print(plan.columns(2)[-3:])
"""
    )
    lines = out.splitlines()
    assert lines[0] == "SpacearmError joints 4611686018427387904: expected at most 1000000 (the joints of the swept arm)"
    assert lines[1].startswith("SpacearmError joints 18446744073709551615: expected at most")
    assert lines[2] == "['max_abs_torque2', 'final_gravity_estimate', 'error']"
