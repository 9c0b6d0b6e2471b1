import json
import pickle

import numpy as np
import pytest

import spacearm
from spacearm import Model

URDFS = ["paper_arm.urdf", "industrial6.urdf", "spacecraft7.urdf"]


def states(model, n, seed=1):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-1.5, 1.5, (n, model.nq))
    if model.kind == "urdf" and model.base == "free":
        quat = rng.normal(size=(n, 4))
        q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    v = rng.uniform(-1, 1, (n, model.nv))
    tau = rng.uniform(-5, 5, (n, model.n_joints))
    return q, v, tau


def dynamics_json(cli, base, q, qd, tau, extra=()):
    r = lambda a: [repr(float(x)) for x in a]
    args = ["dynamics", "--base", base, "--q", *r(q), "--qd", *r(qd), "--tau", *r(tau), *extra]
    return json.loads(cli(*args).stdout)


@pytest.mark.parametrize("base,g", [("fixed", 9.8), ("fixed", 1.62), ("free", None)])
def test_planar_equals_cli_dynamics(cli, root, base, g):
    files = [None, str(root / "examples/arm-model.toml")]
    for path in files:
        m = Model.planar(path, base=base, g=g)
        q, v, tau = states(m, 3)
        fd, mm, h, gr = m.forward_dynamics(q, v, tau), m.mass_matrix(q), m.bias(q, v), m.gravity(q)
        jac, ke, pe = m.jacobian(q), m.kinetic_energy(q, v), m.potential_energy(q)
        for k in range(3):
            extra = ([] if g is None else ["--g", repr(g)]) + ([] if path is None else ["--model", path])
            d = dynamics_json(cli, base, q[k], v[k], tau[k], extra)
            assert np.array_equal(fd[k], d["qdd"])
            assert np.array_equal(mm[k], d["mass_matrix"])
            assert np.array_equal(h[k], d["bias"])
            assert np.array_equal(gr[k], d["gravity"])
            assert np.array_equal(jac[k], d["jacobian"])
            assert ke[k] == d["kinetic_energy"] and pe[k] == d["potential_energy"]
            if base == "free":
                assert np.array_equal(m.generalized_jacobian(q[k]), d["generalized_jacobian"])
                p = m.momentum(q[k], v[k])
                assert np.array_equal(p, d["linear_momentum"] + [d["angular_momentum"]])


def all_models(root):
    out = [Model.planar(base="fixed"), Model.planar(base="free")]
    for f in URDFS:
        for base in ("fixed", "free"):
            out.append(Model.urdf(str(root / "crates/spatial/models" / f), base=base))
    return out


def test_batches_equal_single_states_and_closed_forms(root):
    for m in all_models(root):
        q, v, tau = states(m, 20)
        a = m.forward_dynamics(q, v, tau)
        mm = m.mass_matrix(q)
        assert a.shape == (20, m.nv) and mm.shape == (20, m.nv, m.nv)
        for k in (0, 7, 19):
            assert np.array_equal(a[k], m.forward_dynamics(q[k], v[k], tau[k]))
            assert np.array_equal(mm[k], m.mass_matrix(q[k]))
        # M symmetric positive definite.
        assert np.allclose(mm, np.transpose(mm, (0, 2, 1)), rtol=0, atol=1e-12)
        assert (np.linalg.eigvalsh(mm) > 0).all()
        # Inverse dynamics of forward dynamics: the joint torques back, no force on a free base.
        forces = m.inverse_dynamics(q, v, a)
        base = m.nv - m.n_joints
        assert np.allclose(forces[:, base:], tau, atol=1e-9)
        assert np.allclose(forces[:, :base], 0, atol=1e-9)
        # M a + h = [0; tau] and T = v'Mv/2.
        ma = np.einsum("kij,kj->ki", mm, a) + m.bias(q, v)
        assert np.allclose(ma[:, base:], tau, atol=1e-9)
        ke = m.kinetic_energy(q, v)
        assert np.allclose(ke, 0.5 * np.einsum("ki,kij,kj->k", v, mm, v), rtol=1e-12, atol=1e-12)
        assert m.jacobian(q).shape[0] == 20 and m.generalized_jacobian(q).shape[2] == m.n_joints


def test_pickle_by_file_content(root, tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text((root / "crates/spatial/models/paper_arm.urdf").read_text())
    m = Model.urdf(str(path), base="free")
    blob = pickle.dumps(m)
    path.unlink()  # the pickle holds the file's content, not its path
    again = pickle.loads(blob)
    q, v, tau = states(m, 4)
    assert np.array_equal(again.forward_dynamics(q, v, tau), m.forward_dynamics(q, v, tau))
    p = pickle.loads(pickle.dumps(Model.planar(str(root / "examples/arm-model.toml"), base="fixed", g=3.7)))
    assert p.g == 3.7


def test_bad_input_raises_with_a_message(root, cli, tmp_path):
    m = Model.planar(base="free")
    with pytest.raises(spacearm.SpacearmError, match=r"q: expected 5 values per row \(x0 y0 theta0 q1 q2\), got 2"):
        m.mass_matrix([0.0, 0.0])
    with pytest.raises(spacearm.SpacearmError, match="rows"):
        m.forward_dynamics(np.zeros((3, 5)), np.zeros((2, 5)), np.zeros((3, 2)))
    with pytest.raises(spacearm.SpacearmError, match="3 dimensions"):
        m.gravity(np.zeros((2, 2, 5)))
    with pytest.raises(spacearm.SpacearmError, match="row 1: "):
        m.forward_dynamics([[0.0] * 5, [np.nan] * 5], np.zeros((2, 5)), np.zeros((2, 2)))
    with pytest.raises(spacearm.SpacearmError, match="free-floating base has no gravity"):
        Model.planar(base="free", g=9.8)
    with pytest.raises(spacearm.SpacearmError, match="base"):
        Model.urdf(str(root / "crates/spatial/models/paper_arm.urdf"), base="floating")
    with pytest.raises(spacearm.SpacearmError, match="frame"):
        Model.urdf(str(root / "crates/spatial/models/paper_arm.urdf")).jacobian(np.zeros(2), frame="nope")
    with pytest.raises(spacearm.SpacearmError):
        Model.urdf_from_string("<robot name='x'><link name='a'/>", name="broken.urdf")
    bad = "[[links]]\na = 0.5\nb = 0.5\nmass = -4.0\ninertia = 0.3\n"
    path = tmp_path / "bad-arm.toml"
    with pytest.raises(spacearm.SpacearmError) as e:
        Model.planar_from_string(bad, name=str(path))
    path.write_text(bad)
    msg = cli("dynamics", "--base", "fixed", "--q", "0", "--qd", "0", "--model", path, check=False).stderr
    assert str(e.value) in msg


def close(got, want, what):
    """Equal to 1e-12 relative to the largest entry of `want` (entries that cancel to ~1e-17
    in one and 0 in the other compare equal)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert got.shape == want.shape, (what, got.shape, want.shape)
    scale = max(1.0, float(np.abs(want).max(initial=0.0)))
    assert np.abs(got - want).max(initial=0.0) <= 1e-12 * scale, (what, got, want)


@pytest.mark.parametrize("base", ["fixed", "free"])
@pytest.mark.parametrize("urdf", URDFS)
def test_urdf_equals_cli_dynamics(cli, root, urdf, base):
    path = str(root / "crates/spatial/models" / urdf)
    m = Model.urdf(path, base=base)
    q, v, tau = states(m, 2, seed=5)
    # The default frame (the last link of the longest chain), then a named one.
    frames = [None, m.frames[len(m.frames) // 2]]
    for k in range(2):
        for frame in frames:
            extra = ["--model", path] + ([] if frame is None else ["--frame", frame])
            d = dynamics_json(cli, base, q[k], v[k], tau[k], extra)
            assert d["coordinates"] == m.coordinates and d["base"] == base, (d["coordinates"], m.coordinates)
            close(m.mass_matrix(q[k]), d["mass_matrix"], "mass_matrix")
            close(m.bias(q[k], v[k]), d["bias"], "bias")
            close(m.gravity(q[k]), d["gravity"], "gravity")
            close(m.forward_dynamics(q[k], v[k], tau[k]), d["qdd"], "qdd")
            close(m.kinetic_energy(q[k], v[k]), d["kinetic_energy"], "kinetic_energy")
            close(m.potential_energy(q[k]), d["potential_energy"], "potential_energy")
            close(m.center_of_mass(q[k]), d["com"], "com")
            close(m.jacobian(q[k], frame=frame), d["jacobian"], "jacobian")
            if base == "free":
                close(m.generalized_jacobian(q[k], frame=frame), d["generalized_jacobian"], "J*")
                close(m.momentum(q[k], v[k]), d["linear_momentum"] + d["angular_momentum"], "momentum")
    # Batched, the same rows.
    close(m.center_of_mass(q)[1], m.center_of_mass(q[1]), "batched com")


def test_planar_fixed_base_momentum_and_com_are_the_closed_forms(root):
    # examples/arm-model.toml: a_i, b_i, m_i, I_i of Table 4; angles from +y, counter-clockwise.
    a, b, mass, inertia = [0.5, 0.5], [0.5, 0.5], [4.0, 3.0], [0.333, 0.25]
    for path in (None, str(root / "examples/arm-model.toml")):
        m = Model.planar(path, base="fixed", g=9.8)
        q, v, _ = states(m, 5, seed=9)
        got_p, got_c = m.momentum(q, v), m.center_of_mass(q)
        for k in range(5):
            q1, q12 = q[k, 0], q[k, 0] + q[k, 1]
            w1, w12 = v[k, 0], v[k, 0] + v[k, 1]
            l1 = a[0] + b[0]
            c1 = np.array([-a[0] * np.sin(q1), a[0] * np.cos(q1)])
            c2 = np.array([-l1 * np.sin(q1) - a[1] * np.sin(q12), l1 * np.cos(q1) + a[1] * np.cos(q12)])
            v1 = np.array([-a[0] * np.cos(q1) * w1, -a[0] * np.sin(q1) * w1])
            v2 = np.array([
                -l1 * np.cos(q1) * w1 - a[1] * np.cos(q12) * w12,
                -l1 * np.sin(q1) * w1 - a[1] * np.sin(q12) * w12,
            ])
            p = mass[0] * v1 + mass[1] * v2
            cross = lambda r, u: r[0] * u[1] - r[1] * u[0]
            L = mass[0] * cross(c1, v1) + mass[1] * cross(c2, v2) + inertia[0] * w1 + inertia[1] * w12
            close(got_p[k], [p[0], p[1], L], "planar fixed momentum")
            close(got_c[k], (mass[0] * c1 + mass[1] * c2) / sum(mass), "planar fixed com")


def test_help_and_docstrings_are_useful():
    import inspect
    import pydoc

    import spacearm.dask
    import spacearm.fuzzy

    assert "resolution" in spacearm.fuzzy.Engine.eval.__doc__
    assert "matlab:" in spacearm.fuzzy.Engine.eval.__doc__
    assert "batch" in Model.__doc__ and "torques" in Model.forward_dynamics.__doc__
    missing = []
    for mod in (spacearm, spacearm.fuzzy, spacearm.dask):
        assert (mod.__doc__ or "").strip(), mod.__name__
        names = getattr(mod, "__all__", None) or [n for n in dir(mod) if not n.startswith("_")]
        for name in names:
            obj = getattr(mod, name)
            if not (inspect.isclass(obj) or callable(obj)):
                continue
            if not (obj.__doc__ or "").strip():
                missing.append("{}.{}".format(mod.__name__, name))
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    if not (getattr(member, "__doc__", None) or "").strip():
                        missing.append("{}.{}.{}".format(mod.__name__, name, attr))
    assert not missing, missing
    text = pydoc.render_doc(Model, renderer=pydoc.plaintext)
    for word in ("forward_dynamics", "mass_matrix", "jacobian", "momentum", "center_of_mass"):
        assert word in text
    assert "resolution" in pydoc.render_doc(spacearm.fuzzy.Engine, renderer=pydoc.plaintext)
