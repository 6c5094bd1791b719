"""plugins() and inspect() as Python data: the same as the program's --json."""
import json
import subprocess

import pytest

import softservo


def program_json(*args):
    out = subprocess.run([softservo.program(), *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def test_plugins_lists_every_kind_with_parameters():
    listed = softservo.plugins()
    by_name = {c["name"]: c for c in listed}
    assert by_name["broyden"]["kind"] == "estimator"
    assert by_name["point"]["kind"] == "feature"
    # The kinds and names of the program's text listing, line for line.
    text = subprocess.run([softservo.program(), "plugins"], check=True, capture_output=True, text=True).stdout
    assert [(c["kind"], c["name"]) for c in listed] == [tuple(line.split()[:2]) for line in text.splitlines()]
    gain = next(p for p in by_name["broyden"]["parameters"] if p["name"] == "gain")
    assert gain["default"] == "0.01" and gain["type"] == "float"


def test_plugins_is_the_programs_json():
    assert softservo.plugins() == program_json("plugins")


@pytest.mark.parametrize("name", ["broyden", "point", "sim.elastic", "task", "faults"])
def test_inspect_is_the_programs_json(name):
    assert softservo.inspect(name) == program_json("inspect", name)


def test_inspect_of_a_feature_has_the_host_keys():
    keys = {k["name"] for k in softservo.inspect("point")["host_keys"]}
    assert {"points", "target"} <= keys


def test_inspect_of_a_host_table():
    task = softservo.inspect("task")
    assert task["kind"] == "table"
    period = next(p for p in task["parameters"] if p["name"] == "period")
    assert period["default"] == "0.004" and period["unit"] == "s"


def test_validate_gives_the_sizes(default_task):
    v = softservo.validate(default_task)
    assert (v["m"], v["n"], v["feature_blocks"], v["robots"]) == (2, 2, 1, 1)
    assert v["task"] == "sim-point-2dof"
