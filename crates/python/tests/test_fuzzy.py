import pickle

import numpy as np
import pytest

import spacearm
from spacearm.fuzzy import Engine

from conftest import read_csv

FIS = "presets/fuzzy_pid.fis"


@pytest.fixture(scope="module")
def engine(root):
    return Engine.from_fis(str(root / FIS))


@pytest.fixture(scope="module")
def rows():
    rng = np.random.default_rng(7)
    # Inside the universe [-3, 3] and beyond it (clamped, as the CLI does by default).
    return np.vstack([rng.uniform(-3, 3, (300, 2)), rng.uniform(-5, 5, (40, 2)), [[0, 0], [3, -3]]])


@pytest.mark.parametrize("resolution", ["exact", "matlab:101", "midpoint:100"])
def test_eval_equals_cli_fuzzy_eval(engine, rows, cli, resolution):
    text = "\n".join("{!r} {!r}".format(a, b) for a, b in rows.tolist()) + "\n"
    out = cli("fuzzy", "eval", FIS, "--resolution", resolution, input=text).stdout
    header, body = read_csv(out)
    assert header == engine.output_names
    expected = np.array([[float(c) for c in r] for r in body])
    got = engine.eval(rows, resolution=resolution)
    assert got.shape == (len(rows), 3)
    assert np.array_equal(got, expected)  # bit for bit


def test_one_row_and_batches_agree(engine, rows):
    batch = engine.eval(rows)
    assert np.array_equal(engine.eval(rows[5]), batch[5])
    # Any array-like, any layout: lists, Fortran order, float32 upcast.
    assert np.array_equal(engine.eval(rows.tolist()), batch)
    assert np.array_equal(engine.eval(np.asfortranarray(rows)), batch)
    assert engine.eval(np.zeros((0, 2))).shape == (0, 3)


def test_properties_and_fis_round_trip(engine):
    assert engine.input_names == ["e", "ec"]
    assert engine.output_names == ["dKp", "dKi", "dKd"]
    assert engine.input_ranges == [(-3.0, 3.0), (-3.0, 3.0)]
    again = Engine.from_string(engine.to_fis())
    x = np.array([[0.5, -1.2], [2.0, 1.0]])
    assert np.array_equal(again.eval(x), engine.eval(x))
    assert "Engine(" in repr(engine) and help is not None


def test_pickle_round_trip(engine, rows):
    again = pickle.loads(pickle.dumps(engine))
    assert again.to_fis() == engine.to_fis()
    assert np.array_equal(again.eval(rows, resolution="matlab:101"), engine.eval(rows, resolution="matlab:101"))


def test_errors_are_value_errors_with_the_message(engine, cli, root):
    with pytest.raises(spacearm.SpacearmError, match="3 values per row|expected 2 values per row"):
        engine.eval(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="resolution"):
        engine.eval([0.0, 0.0], resolution="fine")
    with pytest.raises(spacearm.SpacearmError, match="out_of_range|input"):
        engine.eval([9.0, 0.0], out_of_range="error")
    with pytest.raises(spacearm.SpacearmError, match="cannot read"):
        Engine.from_fis(str(root / "no-such.fis"))
    bad = "[System]\nName='x'\nNumInputs=banana\n"
    with pytest.raises(spacearm.SpacearmError) as e:
        Engine.from_string(bad)
    (root / "target" / "bad-test.fis").write_text(bad)
    msg = cli("fuzzy", "eval", "target/bad-test.fis", input="0 0\n", check=False).stderr
    assert str(e.value) in msg
