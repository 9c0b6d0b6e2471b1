#!/usr/bin/env python3
"""Reference data from Pinocchio for crates/spatial/tests/pinocchio.rs.

Loads each URDF (fixed base, or with pin.JointModelFreeFlyer() as root), draws random states with
a fixed seed and writes reference.json beside this script: mass matrix, nonlinear effects, gravity
vector, RNEA at a random acceleration, ABA (the free-flyer's base gets zero generalized force),
the derivatives of both (computeRNEADerivatives at that acceleration, computeABADerivatives at
that torque: nv x nv, columns along the tangent space, q (+) delta = pin.integrate(q, delta)),
the end-effector frame's placement and LOCAL_WORLD_ALIGNED Jacobian, centre of mass, total
momentum about the world origin (world axes), kinetic and potential energy.

Conventions written to the JSON are spacearm-spatial's: a continuous joint is one angle (Pinocchio
stores cos, sin); joints are listed in Pinocchio's order with their names, and the Rust test maps
them by name. Matrices are row-major.

Run from the repository root:
    python3 -m venv /tmp/pin-venv && /tmp/pin-venv/bin/pip install pin numpy
    /tmp/pin-venv/bin/python crates/spatial/tests/data/pinocchio/make_reference.py
"""
import json
import pathlib

import numpy as np
import pinocchio as pin

HERE = pathlib.Path(__file__).resolve().parent
CRATE = HERE.parents[2]
SEED = 20240611
STATES = 8

# (name, urdf relative to the crate, base, gravity, end-effector link)
CASES = [
    ("paper_arm", "models/paper_arm.urdf", "fixed", 9.81, "tool"),
    ("paper_arm", "models/paper_arm.urdf", "free", 0.0, "tool"),
    ("industrial6", "models/industrial6.urdf", "fixed", 9.81, "tool"),
    ("spacecraft7", "models/spacecraft7.urdf", "free", 0.0, "tool"),
    ("spacecraft7", "models/spacecraft7.urdf", "fixed", 9.81, "tool"),
    ("branched", "tests/data/pinocchio/branched.urdf", "fixed", 9.81, "l_tool"),
    ("branched", "tests/data/pinocchio/branched.urdf", "free", 9.81, "l_tool"),
    # Last, so that the random states of the cases above stay what they were.
    ("industrial6", "models/industrial6.urdf", "free", 0.0, "tool"),
]


def load(path, base, g):
    if base == "free":
        model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    else:
        model = pin.buildModelFromUrdf(str(path))
    model.gravity = pin.Motion(np.array([0.0, 0.0, -g]), np.zeros(3))
    return model


def actuated(model):
    """Pinocchio's 1-DOF joints in its order: (name, idx_q, nq, idx_v, is prismatic)."""
    out = []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if model.names[j] == "root_joint":
            continue
        assert jm.nv == 1, model.names[j]
        out.append((model.names[j], jm.idx_q, jm.nq, jm.idx_v, "Prismatic" in jm.shortname()))
    return out


def draw(rng, model, joints, free):
    """A state in spacearm's convention (one angle per joint) and the matching Pinocchio q."""
    base = []
    q_pin = np.zeros(model.nq)
    if free:
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        base = list(rng.uniform(-1.0, 1.0, 3)) + list(quat)
        q_pin[:7] = base
    angles = []
    for _, iq, nq, _, prismatic in joints:
        x = rng.uniform(-0.2, 0.2) if prismatic else rng.uniform(-np.pi, np.pi)
        angles.append(x)
        if nq == 2:
            q_pin[iq : iq + 2] = [np.cos(x), np.sin(x)]
        else:
            q_pin[iq] = x
    v = rng.uniform(-1.5, 1.5, model.nv)
    a = rng.uniform(-3.0, 3.0, model.nv)
    tau = rng.uniform(-20.0, 20.0, len(joints))
    return base + angles, q_pin, v, a, tau


def momentum_about_origin(model, data, q, v):
    """Σ oMi · (I_i v_i), checked against the centroidal momentum moved to the origin."""
    pin.forwardKinematics(model, data, q, v)
    total = pin.Force.Zero()
    for i in range(1, model.njoints):
        total += data.oMi[i].act(model.inertias[i] * data.v[i])
    hg = pin.computeCentroidalMomentum(model, data, q, v)
    com = data.com[0]
    moved = hg.angular + np.cross(com, hg.linear)
    assert np.allclose(total.linear, hg.linear, atol=1e-10)
    assert np.allclose(total.angular, moved, atol=1e-10)
    return total


def derivatives(model, data, q, v, a, tau_full):
    """computeRNEADerivatives at (q, v, a) and computeABADerivatives at (q, v, tau_full): nv x nv
    each, columns along the tangent space (a continuous joint's one angle, a free-flyer's
    q (+) delta = integrate(q, delta)). Checked here: ddq_dq = -Minv dtau_dq at the ABA's
    acceleration, and ddq_dv likewise (the relation the Rust code relies on)."""
    dtau_dq, dtau_dv, _ = (np.array(m) for m in pin.computeRNEADerivatives(model, data, q, v, a))
    ddq_dq, ddq_dv, minv = (np.array(m) for m in pin.computeABADerivatives(model, data, q, v, tau_full))
    minv = np.triu(minv) + np.triu(minv, 1).T
    qdd = pin.aba(model, data, q, v, tau_full)
    at_qdd = [np.array(m) for m in pin.computeRNEADerivatives(model, data, q, v, qdd)[:2]]
    scale = 1.0 + np.abs(ddq_dq).max()
    assert np.abs(ddq_dq + minv @ at_qdd[0]).max() < 1e-9 * scale
    assert np.abs(ddq_dv + minv @ at_qdd[1]).max() < 1e-9 * (1.0 + np.abs(ddq_dv).max())
    m = pin.crba(model, data, q)
    m = np.triu(m) + np.triu(m, 1).T
    assert np.abs(m @ minv - np.eye(model.nv)).max() < 1e-9
    return {
        "dtau_dq": dtau_dq,
        "dtau_dv": dtau_dv,
        "ddq_dq": ddq_dq,
        "ddq_dv": ddq_dv,
        "ddq_dtau": minv,
    }


def state_record(model, data, frame, joints, free, rng):
    my_q, q, v, a, tau = draw(rng, model, joints, free)
    tau_full = np.zeros(model.nv)
    tau_full[6 if free else 0 :] = tau
    rec = {"q": my_q, "v": list(v), "a": list(a), "tau": list(tau)}
    rec["M"] = pin.crba(model, data, q)
    rec["M"] = np.triu(rec["M"]) + np.triu(rec["M"], 1).T
    rec["nle"] = pin.nonLinearEffects(model, data, q, v)
    rec["gravity"] = pin.computeGeneralizedGravity(model, data, q)
    rec["rnea"] = pin.rnea(model, data, q, v, a)
    rec["aba"] = pin.aba(model, data, q, v, tau_full)
    rec.update(derivatives(model, data, q, v, a, tau_full))
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    placement = data.oMf[frame]
    rec["frame_rotation"] = placement.rotation
    rec["frame_translation"] = placement.translation
    rec["jacobian"] = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
    rec["com"] = pin.centerOfMass(model, data, q)
    h = momentum_about_origin(model, data, q, v)
    rec["momentum_linear"] = h.linear
    rec["momentum_angular"] = h.angular
    rec["kinetic"] = pin.computeKineticEnergy(model, data, q, v)
    rec["potential"] = pin.computePotentialEnergy(model, data, q)
    return {k: np.asarray(x).tolist() if not isinstance(x, list) else x for k, x in rec.items()}


def case_record(name, urdf, base, g, tool, rng):
    free = base == "free"
    model = load(CRATE / urdf, base, g)
    data = model.createData()
    joints = actuated(model)
    frame = model.getFrameId(tool, pin.BODY)
    return {
        "model": name,
        "urdf": urdf,
        "base": base,
        "g": g,
        "frame": tool,
        "joints": [j[0] for j in joints],
        "states": [state_record(model, data, frame, joints, free, rng) for _ in range(STATES)],
    }


def main():
    rng = np.random.default_rng(SEED)
    cases = [case_record(*c, rng) for c in CASES]
    out = {
        "generator": "crates/spatial/tests/data/pinocchio/make_reference.py",
        "pinocchio": pin.__version__,
        "numpy": np.__version__,
        "seed": SEED,
        "cases": cases,
    }
    text = json.dumps(out, separators=(",", ":"), allow_nan=False)
    (HERE / "reference.json").write_text(text + "\n")
    print(f"{len(cases)} cases, {len(text)} bytes, pinocchio {pin.__version__}")


if __name__ == "__main__":
    main()
