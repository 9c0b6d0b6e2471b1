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
    assert engine.output_ranges == [(-3.0, 3.0)] * 3
    again = Engine.from_string(engine.to_fis())
    assert (again.input_ranges, again.output_ranges) == (engine.input_ranges, engine.output_ranges)
    x = np.array([[0.5, -1.2], [2.0, 1.0]])
    assert np.array_equal(again.eval(x), engine.eval(x))
    assert "Engine(" in repr(engine) and help is not None


def test_pickle_round_trip(engine, rows):
    again = pickle.loads(pickle.dumps(engine))
    assert again.to_fis() == engine.to_fis()
    assert np.array_equal(again.eval(rows, resolution="matlab:101"), engine.eval(rows, resolution="matlab:101"))


def test_errors_are_value_errors_with_the_message(engine, cli, root, tmp_path):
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
    (tmp_path / "bad-test.fis").write_text(bad)
    msg = cli("fuzzy", "eval", tmp_path / "bad-test.fis", input="0 0\n", check=False).stderr
    assert str(e.value) in msg


FUZZYLITE = "crates/fuzzy/tests/data/fuzzylite"


@pytest.mark.parametrize(
    "name",
    ["mamdani/SimpleDimmer.fll", "takagi-sugeno/approximation.fll", "hybrid/tipper.fcl", "tsukamoto/tsukamoto.fll"],
)
def test_fll_and_fcl_files_evaluate_as_the_cli_does(root, cli, name):
    """Any of the three formats, with the file's options, the rows one sequence (approximation's
    lock-previous outputs keep the row before's value): bit for bit the CLI's answers."""
    path = f"{FUZZYLITE}/{name}"
    engine = Engine.from_file(str(root / path))
    assert engine.format == name.rsplit(".", 1)[1]
    rng = np.random.default_rng(11)
    lo, hi = np.array(engine.input_ranges).T
    x = lo + (hi - lo) * rng.uniform(0, 1, (200, len(lo)))
    x[::7] = lo  # rows where no rule fires, so that lock-previous matters
    text = "\n".join(" ".join(repr(v) for v in r) for r in x.tolist()) + "\n"
    header, body = read_csv(cli("fuzzy", "eval", path, input=text).stdout)
    assert header == engine.output_names
    expected = np.array([[float(c) if c != "" else np.nan for c in r] for r in body])
    assert np.array_equal(engine.eval(x), expected, equal_nan=True)
    again = pickle.loads(pickle.dumps(engine))
    assert again.format == engine.format
    assert np.array_equal(again.eval(x), expected, equal_nan=True)


def test_formats_convert_and_the_firing_threshold_is_fuzzylites(root):
    path = root / FUZZYLITE / "mamdani/octave/investment_portfolio.fll"
    engine = Engine.from_file(str(path))
    # fuzzylite prints 67.362058048 here; it skips rules firing below 1e-6, the engine by
    # default does not.
    row = [32.903225806, 6.129032258]
    assert abs(engine.eval(row, firing_threshold="fuzzylite")[0] - 67.362058048) < 1e-8
    assert abs(engine.eval(row, firing_threshold=1e-6)[0] - 67.362058048) < 1e-8
    assert abs(engine.eval(row)[0] - 67.362058048) > 5e-6
    for bad in [2.0, -0.5, float("nan"), "often"]:
        with pytest.raises(spacearm.SpacearmError, match="firing_threshold"):
            engine.eval(row, firing_threshold=bad)
    fcl = Engine.from_string(engine.to_string("fcl"), "fcl")
    x = np.array([[30.0, 5.0], [60.0, 2.0]])
    options = dict(resolution="midpoint:200", out_of_range="unclamped")
    assert np.array_equal(fcl.eval(x, **options), engine.eval(x, **options))
    with pytest.raises(spacearm.SpacearmError, match="cannot express"):
        engine.to_fis()
    with pytest.raises(spacearm.SpacearmError, match="extension"):
        Engine.from_file(str(root / "README.md"))


def test_maxima_follow_the_file_and_the_argument(root):
    # Laundry: Detergent's set has two plateaus at one height here; fuzzylite 6 takes the
    # first (its printed 34.8), MATLAB's mom the mean over both.
    engine = Engine.from_file(str(root / FUZZYLITE / "mamdani/Laundry.fll"))
    row = [3.483870968, 3.096774194]
    assert abs(engine.eval(row)[0] - 34.8) < 1e-9
    assert abs(engine.eval(row, maxima="fuzzylite")[0] - 34.8) < 1e-9
    assert engine.eval(row, maxima="matlab")[0] > 45.0
    with pytest.raises(spacearm.SpacearmError, match="maxima"):
        engine.eval(row, maxima="first")
    # Its premise names Detergent twice, which FLL and FCL say and a .fis cannot. FCL
    # carries no resolution: exact by default, fuzzylite's sampling on demand.
    again = Engine.from_string(engine.to_string("fcl"), "fcl")
    assert abs(again.eval(row, resolution="midpoint:500")[0] - 34.8) < 1e-9
    # Exact: the first plateau is less_than_usual (10, 40, 50) clipped at h = 0.483870968,
    # over [10 + 30 h, 50 - 10 h]; its middle is 30 + 10 h.
    assert abs(again.eval(row)[0] - (30 + 10 * 0.483870968)) < 1e-9
    with pytest.raises(spacearm.SpacearmError, match="premise"):
        engine.to_fis()
