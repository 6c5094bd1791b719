"""softservo.run: in memory and into a directory, the result, the record and its units."""
import json
import math

import numpy
import pytest

import softservo

TIMING = {"wall_time_s", "cycle_time_us", "jitter_us", "deadline_misses", "overruns"}


def values_of(log, name):
    return numpy.asarray(log[name])


def test_in_memory_run_converges_with_its_record(fast_task):
    run = softservo.run(fast_task)
    assert run.out is None
    assert run.converged and run.stop == "converged" and run.stop_reason == "converged"
    assert run.summary["cycles"] == len(run.values)
    # The record ends where the summary says the run ended.
    assert values_of(run.log, "t")[-1] == pytest.approx(run.summary["time_s"])
    assert values_of(run.log, "err0")[-1] == pytest.approx(run.summary["final_error"][0])
    assert run.units["t"] == "s" and run.units["err0"] == "px"
    assert run.config["task"]["name"] == "linear-point-2dof"


def test_overrides_as_a_dict_change_the_run(fast_task):
    run = softservo.run(fast_task, set={"task.seed": 7, "features[0].target": [330.0, 240.0]})
    assert run.config["task"]["seed"] == 7
    assert run.config["features"][0]["target"] == [330.0, 240.0]


def test_run_into_a_directory_matches_the_memory_run(fast_task, tmp_path):
    in_memory = softservo.run(fast_task)
    on_disk = softservo.run(fast_task, out=tmp_path / "run")
    assert on_disk.out == str(tmp_path / "run")
    for f in ("config.toml", "log.csv", "summary.json"):
        assert (tmp_path / "run" / f).is_file()
    written = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert {k: v for k, v in written.items() if k not in TIMING} == {
        k: v for k, v in in_memory.summary.items() if k not in TIMING}
    # The memory record is log.csv at full precision: equal to its 10 digits.
    loaded = softservo.load_run(tmp_path / "run")
    assert [c["name"] for c in loaded.columns] == [c["name"] for c in in_memory.columns]
    numpy.testing.assert_allclose(loaded.values, in_memory.values, rtol=1e-9, atol=1e-300)


def test_an_earlier_run_is_refused_then_replaced_with_force(fast_task, tmp_path):
    softservo.run(fast_task, out=tmp_path)
    with pytest.raises(softservo.Error, match="holds an earlier run"):
        softservo.run(fast_task, out=tmp_path)
    assert softservo.run(fast_task, out=tmp_path, force=True).converged


def test_a_bad_clock_is_refused(fast_task):
    with pytest.raises(ValueError, match="clock"):
        softservo.run(fast_task, clock="fast")


def test_the_default_task_converges_in_memory(default_task):
    run = softservo.run(default_task)
    assert run.converged, run.stop_reason
    assert run.units["x0"] == "m" and run.units["u0"] == "m/s"
    assert math.isfinite(run.summary["converge_time_s"])
