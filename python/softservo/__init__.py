"""softservo from Python: run pipelines, read runs and studies, list and inspect plugins.

    import softservo
    run = softservo.run("configs/sim_point_2dof.toml", set={"task.seed": 3})
    run.summary["converged"], run.log["err0"]

The host is libsoftservo-host (softservo/host.hpp); every function here is a
thin call into it, so errors, results and files are those of the
``softservo`` program. docs/python.md has the whole API.
"""

import json as _json
import os as _os
import re as _re
import signal as _signal
import subprocess as _subprocess
import tomllib as _tomllib

from ._errors import ConfigError, Error, PluginError
from . import _softservo

try:
    import pandas as _pandas
except ImportError:  # pandas is optional: the log is then a dict of numpy arrays
    _pandas = None

__version__ = _softservo.__version__
__all__ = ["Run", "run", "load_run", "validate", "plugins", "inspect", "sweep", "load_study",
           "Error", "ConfigError", "PluginError", "program"]


def _toml_value(value):
    """A Python value as the TOML text of an override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return _json.dumps(value)  # a TOML basic string is a JSON string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return _toml_value(value.tolist())
    raise TypeError(f"cannot write {type(value).__name__} as a TOML value")


def _overrides(values):
    """set= as the host's KEY=VALUE list: a dict {key: value} or strings "KEY=VALUE"."""
    if values is None:
        return []
    if isinstance(values, dict):
        return [f"{k}={_toml_value(v)}" for k, v in values.items()]
    if isinstance(values, str):
        return [values]
    return [str(v) for v in values]


def _paths(plugin_path):
    if plugin_path is None:
        return []
    if isinstance(plugin_path, (str, _os.PathLike)):
        return [_os.fspath(plugin_path)]
    return [_os.fspath(p) for p in plugin_path]


def _table(columns, values):
    """The log: a DataFrame with pandas, else a dict of numpy arrays, one per column."""
    names = [c["name"] for c in columns]
    if _pandas is not None:
        return _pandas.DataFrame(values, columns=names, copy=False)
    return {name: values[:, i] for i, name in enumerate(names)}


class Run:
    """One run: from ``run()`` (in memory or into a directory) or ``load_run(dir)``.

    Attributes:
        summary: summary.json as a dict (converged, stop_reason, time_s, final_error, ...).
        log: every cycle, the columns of log.csv: a pandas DataFrame, or a dict
            of numpy arrays without pandas.
        columns: a dict per column: name, group, i, j, unit (None: unknown), meaning.
        units: {column name: unit}.
        config: the resolved pipeline as a dict; config_toml is its text.
        out: the run's directory, or None for a run kept in memory.
    """

    def __init__(self, data, out):
        record = data["record"]
        self.summary = _json.loads(data["summary_json"]) if data["summary_json"] else {}
        self.config_toml = data["config_toml"]
        self.config = _tomllib.loads(self.config_toml) if self.config_toml else {}
        self.columns = record["columns"]
        self.units = {c["name"]: c["unit"] for c in self.columns}
        self.values = record["values"]
        self.log = _table(self.columns, self.values)
        self.out = out
        self.output_error = data.get("output_error", "")

    @property
    def converged(self):
        return bool(self.summary.get("converged", False))

    @property
    def stop_reason(self):
        """summary.json's stop_reason: "converged", "timeout", "interrupted", "fault: ..."."""
        return self.summary.get("stop_reason", "")

    @property
    def stop(self):
        """The stop as one word: "converged", "timeout", "interrupted" or "fault"."""
        return self.stop_reason.split(":")[0].split(";")[0]

    def column(self, name):
        """One column's values as a numpy array."""
        for i, c in enumerate(self.columns):
            if c["name"] == name:
                return self.values[:, i]
        raise KeyError(f"the run has no column '{name}'")

    def __repr__(self):
        where = self.out if self.out else "in memory"
        return f"<softservo.Run {self.summary.get('task', '?')}: {self.stop_reason} ({where})>"


def run(config, out=None, set=None, clock="virtual", force=False, plugin_path=None):
    """Runs a pipeline file to its stop and returns its Run.

    out: a directory for config.toml, log.csv and summary.json (an earlier run
    there is refused unless force=True); None keeps the run in memory only.
    set: overrides, {"task.seed": 3, "features[0].target": [400, 220]}.
    clock: "virtual" (as fast as possible, deterministic) or "wall".
    Ctrl-C stops the run as SIGINT stops `softservo run` (robots at rest,
    outputs complete, stop_reason "interrupted"), then raises KeyboardInterrupt.
    """
    if clock not in ("virtual", "wall"):
        raise ValueError(f"clock must be 'virtual' or 'wall', not {clock!r}")
    out = _os.fspath(out) if out is not None else ""
    data = _softservo.run(_os.fspath(config), _overrides(set), _paths(plugin_path), out, force, clock)
    return Run(data, out or None)


def load_run(path):
    """The Run of a run directory (config.toml, log.csv, summary.json)."""
    path = _os.fspath(path)
    return Run(_softservo.read_run(path), path)


def validate(config, set=None, plugin_path=None):
    """Every check short of running: a dict (task, m, n, feature_blocks, robots, points, warnings).

    Raises ConfigError (file, line, column, message) or PluginError."""
    return _softservo.validate(_os.fspath(config), _overrides(set), _paths(plugin_path))


def plugins(plugin_path=None):
    """Every component the plugin path offers: a list of dicts (`softservo plugins --json`)."""
    text, _warnings = _softservo.plugins(_paths(plugin_path))
    return _json.loads(text)


def inspect(name, plugin_path=None):
    """One component (or host table: "task", "safety", ...) with its parameters (`softservo inspect NAME --json`)."""
    return _json.loads(_softservo.inspect(name, _paths(plugin_path)))


def program():
    """The `softservo` program installed with this package."""
    return _softservo.program_path()


def load_study(path):
    """A study's results.csv: a DataFrame with pandas, else a dict of numpy arrays (or lists of text)."""
    import numpy
    columns = {}
    for name, kind, values in _softservo.read_study(_os.fspath(path)):
        columns[name] = values.astype(bool) if kind == "bool" else values
    if _pandas is not None:
        return _pandas.DataFrame(columns)
    return {k: (v if isinstance(v, numpy.ndarray) else list(v)) for k, v in columns.items()}


_LOCATED = _re.compile(r"^error: (.+?):(\d+):(\d+): (.*)$")


def _raise_from_stderr(stderr, what):
    first = next((l for l in stderr.splitlines() if l.startswith("error: ")), "")
    located = _LOCATED.match(first)
    if located:
        raise ConfigError(located.group(4), located.group(1), int(located.group(2)), int(located.group(3)))
    raise Error(first[len("error: "):] if first else f"{what} failed: {stderr.strip()}")


def sweep(study, out, jobs=None, force=False, plugin_path=None):
    """Runs a study (docs/studies.md) into `out`, each case in its own process; returns load_study(out).

    A second sweep into the same `out` resumes it; force=True starts afresh.
    Ctrl-C stops it as it stops `softservo sweep`, then raises KeyboardInterrupt."""
    cmd = [program(), "sweep", _os.fspath(study), "--out", _os.fspath(out)]
    if jobs is not None:
        cmd += ["--jobs", str(int(jobs))]
    if force:
        cmd.append("--force")
    for p in _paths(plugin_path):
        cmd += ["--plugin-path", p]
    child = _subprocess.Popen(cmd, stdout=_subprocess.PIPE, stderr=_subprocess.PIPE, text=True)
    try:
        _stdout, stderr = child.communicate()
    except KeyboardInterrupt:
        child.send_signal(_signal.SIGINT)
        child.communicate()
        raise
    if child.returncode == 1:  # a signal reached it too: the finished cases are kept, a second sweep resumes
        raise Error(f"softservo sweep {study} was interrupted; sweep into {out} again to resume it")
    if child.returncode != 0:
        _raise_from_stderr(stderr, "softservo sweep")
    return load_study(out)
