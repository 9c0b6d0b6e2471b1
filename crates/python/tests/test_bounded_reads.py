"""The package reads files through the CLI's bounded reader: a 1 GiB file (sparse, made in no
time) is refused from its size before it is read, /dev/zero as a device, with the CLI's message."""

import pytest

import spacearm
from spacearm.fuzzy import Engine


def sparse(path):
    with open(path, "wb") as f:
        f.truncate(1 << 30)
    return str(path)


CASES = [
    ("big.urdf", lambda p: spacearm.Model.urdf(p), "more than the 16777216 accepted for a URDF"),
    ("big.toml", lambda p: spacearm.Model.planar(p), "more than the 4194304 accepted for a TOML file"),
    ("big.toml", lambda p: spacearm.Scenario.from_path(p), "more than the 4194304 accepted for a TOML file"),
    ("big.toml", lambda p: spacearm.simulate(p), "more than the 4194304 accepted for a TOML file"),
    ("big.fis", lambda p: Engine.from_fis(p), "more than the 33554432 accepted for a fuzzy system"),
    ("big.fll", lambda p: Engine.from_file(p, format="fll"), "more than the 33554432 accepted for a fuzzy system"),
]


@pytest.mark.parametrize("name,load,says", CASES)
def test_a_file_too_large_or_a_device_is_refused(tmp_path, name, load, says):
    big = sparse(tmp_path / name)
    with pytest.raises(spacearm.SpacearmError, match=says):
        load(big)
    with pytest.raises(spacearm.SpacearmError, match="/dev/zero: not a regular file or a pipe"):
        load("/dev/zero")


def test_the_files_a_scenario_names_are_bounded(tmp_path):
    big = sparse(tmp_path / "big.urdf")
    text = f'[plant]\nmodel = "{big}"\nbase = "fixed"\n[controller]\nkind = "pid"\n'
    with pytest.raises(spacearm.SpacearmError, match="key plant.model: .*more than the 16777216"):
        spacearm.Scenario.from_text(text, str(tmp_path / "s.toml"))


def test_scenario_text_over_the_bound_is_refused_before_parsing():
    text = 'name = "x"\n#' + " " * (4 << 20) + "\n"
    with pytest.raises(spacearm.SpacearmError, match="more than the 4194304 accepted"):
        spacearm.Scenario.from_text(text)
