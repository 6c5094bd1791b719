"""softservo.sweep and softservo.load_study: a small study, results.csv as a table."""
import pytest

import softservo


@pytest.fixture
def study(tmp_path, fast_task):
    path = tmp_path / "study.toml"
    path.write_text(f"""
[study]
name = "pytest-study"

[[groups]]
name = "linear"
pipeline = "{fast_task}"
axes = {{ "task.seed" = [1, 2], "estimator.gain" = [0.01, 0.02] }}
""")
    return path


def test_sweep_runs_every_case_and_returns_its_results(study, tmp_path):
    results = softservo.sweep(study, tmp_path / "out", jobs=2)
    pandas = pytest.importorskip("pandas")
    assert isinstance(results, pandas.DataFrame)
    assert len(results) == 4
    assert results["converged"].dtype == bool and results["converged"].all()
    assert sorted(results["estimator.gain"].unique()) == [0.01, 0.02]
    assert (results["final_error_norm"] < 1.0).all()
    # load_study reads the same file back.
    assert softservo.load_study(tmp_path / "out").equals(results)


def test_a_second_sweep_resumes(study, tmp_path):
    first = softservo.sweep(study, tmp_path / "out", jobs=2)
    again = softservo.sweep(study, tmp_path / "out", jobs=2)
    assert list(again["id"]) == list(first["id"])


def test_a_bad_study_is_a_config_error(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[study]\nname = "x"\nnmae = 3\n')
    with pytest.raises(softservo.Error):
        softservo.sweep(path, tmp_path / "out")
