"""Errors as Python exceptions: ConfigError with the place, PluginError by name."""
import pytest

import softservo


def bad_copy(tmp_path, source, old, new):
    text = source.read_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    return path, text.replace(old, new, 1)


def place_of(text, needle):
    """1-based line and column of needle's first character."""
    before = text[: text.index(needle)]
    return before.count("\n") + 1, len(before) - before.rfind("\n")


def test_a_misspelt_key_is_a_config_error_at_its_line_and_column(tmp_path, fast_task):
    path, text = bad_copy(tmp_path, fast_task, "gain    = 0.01", "gian    = 0.01")
    with pytest.raises(softservo.ConfigError) as e:
        softservo.validate(path)
    line, column = place_of(text, "gian")
    assert (e.value.file, e.value.line, e.value.column) == (str(path), line, column)
    assert "did you mean 'gain'" in e.value.message
    assert str(e.value).startswith(f"{path}:{line}:{column}: ")
    assert isinstance(e.value, ValueError)


def test_a_value_out_of_range_is_located_at_the_value(tmp_path, fast_task):
    path, text = bad_copy(tmp_path, fast_task, "damping  = 5.0", "damping  = -5.0")
    with pytest.raises(softservo.ConfigError) as e:
        softservo.run(path)
    assert (e.value.line, e.value.column) == place_of(text, "-5.0")


def test_a_bad_override_is_located_at_the_override(fast_task):
    with pytest.raises(softservo.ConfigError) as e:
        softservo.validate(fast_task, set={"estimator.gian": 0.1})
    assert e.value.file.startswith("--set estimator.gian=")
    assert "did you mean 'gain'" in e.value.message


def test_a_toml_syntax_error_is_located(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[task]\nname = \"x\"\nperiod = = 1\n")
    with pytest.raises(softservo.ConfigError) as e:
        softservo.validate(path)
    assert e.value.line == 3


def test_an_unknown_component_name_is_a_config_error_with_the_names_that_exist(tmp_path, fast_task):
    path, text = bad_copy(tmp_path, fast_task, 'plugin  = "broyden"', 'plugin  = "broyde"')
    with pytest.raises(softservo.ConfigError) as e:
        softservo.validate(path)
    assert e.value.line == place_of(text, '"broyde"')[0]
    assert "broyden" in e.value.message


def test_inspect_of_an_unknown_name_is_a_plugin_error():
    with pytest.raises(softservo.PluginError, match="broyden"):
        softservo.inspect("broyde")


def test_a_missing_file_is_an_error(tmp_path):
    with pytest.raises(softservo.Error):
        softservo.validate(tmp_path / "absent.toml")
