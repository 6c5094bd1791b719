"""softservo.load_run agrees with log.csv and summary.json value for value."""
import csv
import json

import pytest

import softservo


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    import conftest
    out = tmp_path_factory.mktemp("run")
    softservo.run(conftest.SOURCE / "configs" / "linear_point_2dof.toml", out=out, force=True)
    return out


def test_summary_is_summary_json(run_dir):
    assert softservo.load_run(run_dir).summary == json.loads((run_dir / "summary.json").read_text())


def test_log_is_log_csv_value_for_value(run_dir):
    run = softservo.load_run(run_dir)
    with open(run_dir / "log.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert [c["name"] for c in run.columns] == header
    assert run.values.shape == (len(body), len(header))
    for r, row in enumerate(body):
        for c, text in enumerate(row):
            assert run.values[r, c] == float(text), (r, header[c])


def test_columns_carry_units_and_meanings(run_dir):
    run = softservo.load_run(run_dir)
    by_name = {c["name"]: c for c in run.columns}
    assert by_name["t"]["unit"] == "s" and by_name["t"]["group"] == "t"
    assert by_name["err1"]["group"] == "err" and by_name["err1"]["i"] == 1
    assert by_name["err1"]["unit"] == "px"
    assert by_name["A01"]["i"] == 0 and by_name["A01"]["j"] == 1
    assert "Δη" in by_name["err0"]["meaning"]


def test_config_is_the_resolved_pipeline(run_dir):
    run = softservo.load_run(run_dir)
    assert run.config_toml == (run_dir / "config.toml").read_text()
    assert run.config["estimator"]["plugin"] == "broyden"


def test_log_is_a_dataframe_with_pandas(run_dir):
    pandas = pytest.importorskip("pandas")
    run = softservo.load_run(run_dir)
    assert isinstance(run.log, pandas.DataFrame)
    assert list(run.log.columns) == [c["name"] for c in run.columns]


def test_log_is_a_dict_of_arrays_without_pandas(run_dir, monkeypatch):
    monkeypatch.setattr(softservo, "_pandas", None)
    run = softservo.load_run(run_dir)
    assert isinstance(run.log, dict) and run.log["t"].shape == (run.summary["cycles"],)


def test_a_directory_without_a_run_is_an_error(tmp_path):
    with pytest.raises(softservo.Error):
        softservo.load_run(tmp_path / "nothing")
