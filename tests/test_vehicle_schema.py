"""Vehicle files: validation with key paths, overrides, YAML round trip."""

import re
from pathlib import Path

import pytest
import yaml

from railstab.vehicle.builtin import builtin_names, builtin_parameters
from railstab.vehicle.load import load, read_parameters, to_yaml


def test_every_builtin_validates_and_has_the_documented_dofs(tmp_path):
    """The "Built-in models" table of docs/vehicle.md (parsed): the same names as the registry,
    and each model has the degrees of freedom (and damper states) the table states; each
    validated parameter set reads back equal from its YAML."""
    text = (Path(__file__).resolve().parents[1] / "docs" / "vehicle.md").read_text()
    section = text[text.index("## Built-in models"):]
    table = dict(re.findall(r"^\| `(\w+)` \| ([^|]+) \|", section, re.M))
    assert list(table) == builtin_names()
    for name in builtin_names():
        params = read_parameters(name)
        assert params["name"] == name
        path = tmp_path / f"{name}.yaml"
        path.write_text(to_yaml(params))
        assert read_parameters(path) == params
        if params["contact"].get("table_file"):
            continue  # DYTSI's table is not shipped (docs/validation.md): no model to build
        model = load(name)
        dofs, *damper = (int(n) for n in re.findall(r"\d+", table[name]))
        assert model.n_dof == dofs, name
        assert model.n_states == 2 * dofs + sum(damper), name


def test_unknown_key_is_an_error_naming_its_path():
    raw = builtin_parameters("bogie6")
    raw["bodies"][0]["masss"] = 1.0
    with pytest.raises(ValueError, match=r"bodies\.frame\.masss: unknown key"):
        read_parameters(raw)


def test_missing_key_names_its_path():
    raw = builtin_parameters("bogie6")
    del raw["wheelsets"][0]["mass"]
    with pytest.raises(ValueError, match=r"wheelsets\.ws1\.mass: missing"):
        read_parameters(raw)


@pytest.mark.parametrize("key,value,pattern", [
    ("mass", -3.0, r"bodies\.frame\.mass: must be > 0, got -3"),
    ("mass", 0.0, r"bodies\.frame\.mass: must be > 0"),
    ("yaw_inertia", -1.0, r"bodies\.frame\.yaw_inertia: must be > 0"),
])
def test_non_positive_mass_or_inertia(key, value, pattern):
    raw = builtin_parameters("bogie6")
    raw["bodies"][0][key] = value
    with pytest.raises(ValueError, match=pattern):
        read_parameters(raw)


def test_negative_stiffness():
    raw = builtin_parameters("bogie6")
    raw["springs"][0]["stiffness"][1] = -1.0
    with pytest.raises(ValueError, match=r"springs\.primary_ws1\.stiffness\[1\]: must be >= 0"):
        read_parameters(raw)


def test_override_by_name_and_unknown_override():
    params = read_parameters("bogie6", ["springs.primary_ws1.stiffness=[1.0e6, 2.0e6, 0.0]",
                                        "contact.flange_clearance=0.004"])
    assert params["springs"][0]["stiffness"] == [1.0e6, 2.0e6, 0.0]
    assert params["contact"]["flange_clearance"] == 0.004
    with pytest.raises(ValueError, match="unknown key 'contact.flange_clearence'"):
        read_parameters("bogie6", ["contact.flange_clearence=0.004"])
    with pytest.raises(ValueError, match="contact.friction: must be > 0"):
        read_parameters("bogie6", ["contact.friction=-0.3"])


def test_yaml_round_trip(tmp_path):
    params = read_parameters("coach")
    path = tmp_path / "coach.yaml"
    path.write_text(to_yaml(params))
    assert read_parameters(path) == params
    assert yaml.safe_load(path.read_text())["name"] == "coach"


def test_missing_file_and_bad_yaml(tmp_path):
    with pytest.raises(ValueError, match="neither a built-in"):
        read_parameters(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed")
    with pytest.raises(ValueError, match="not valid YAML"):
        read_parameters(bad)
