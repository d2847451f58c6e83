"""opshock from Python: the operational-shock simulator of a hard-disk drive.

A thin binding over the functions the ``opshock`` command runs (no second implementation):

    import opshock
    case = opshock.Case.default()
    case["grid.nx"] = 48                      # validated as --set grid.nx=48
    result = opshock.run(case, shock_g=400)
    result.arrays["min_fly_height_m"]         # NumPy arrays by history.csv's column names
    result.summary["min_fly_height_nm"]       # summary.json as a dict

Runs, fly and the subcommands' work release the GIL. Bad input raises ConfigError (with the key,
the value, what is allowed, and the file and line where there is one); a computation that fails
raises ComputationError with the run's message. See docs/python.md.
"""

import collections
import csv
import json
import math
import numbers
import os
import re
import tempfile
import tomllib

import numpy as np

from . import _opshock

__all__ = ["Case", "ConfigError", "ComputationError", "Progress", "RunResult", "FlyResult",
           "TableResult", "FitResult", "run", "fly", "modes", "sweep", "study", "fit"]

__version__ = _opshock.version  # opshock's, as `opshock --version` prints it

ConfigError = _opshock.ConfigError
ConfigError.__doc__ = """Bad configuration input: an unknown key, a wrong type, a value out of
range, inconsistent values. Attributes (of the first problem; None where not known):
  problems  every problem, one line each, as the opshock command prints them
  key       the configuration key, "section.key"
  value     the value given
  allowed   what the key allows, in words
  file      the file (or "<string>" for TOML text) the value came from
  line      its line in that file"""

ComputationError = _opshock.ComputationError
ConfigError.__module__ = ComputationError.__module__ = __name__
ComputationError.__doc__ = """A computation that failed (no convergence, a model that refused its
parameters, a run that stopped early). The message is the run's; `result`, where there is one,
holds what was computed up to there."""


def _has_pandas():
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


_KEYS = None


def _key_names():
    global _KEYS
    if _KEYS is None:
        _KEYS = sorted(_opshock.key_names(), key=len, reverse=True)
    return _KEYS


_FILE_LINE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<column>\d+): (?P<rest>.*)$", re.S)
_SET = re.compile(r"^--set (?P<key>[^=:]+)=(?P<value>.*?): (?P<rest>.*)$", re.S)


def _lookup(document, key):
    section, _, name = key.partition(".")
    return document.get(section, {}).get(name)


def _describe(error, key=None, value=None, text=None):
    """Fills in ConfigError's attributes from its first problem's line."""
    problems = list(getattr(error, "problems", None) or [str(error)])
    error.problems = problems
    first = problems[0]
    rest = first
    error.file = error.line = None
    m = _FILE_LINE.match(first)
    if m:
        error.file, error.line, rest = m.group("file"), int(m.group("line")), m.group("rest")
    elif key is None:
        m = _SET.match(first)
        if m:
            key, value, rest = m.group("key"), m.group("value"), m.group("rest")
    if key is None:
        key = next((name for name in _key_names() if rest.startswith(name)), None)
        if key is None:
            key = next((name for name in _key_names() if name in rest), None)
    if value is None and key is not None and error.file is not None:
        try:
            if text is None and os.path.isfile(error.file):
                with open(error.file, "rb") as f:
                    text = f.read().decode()
            if text is not None:
                value = _lookup(tomllib.loads(text), key)
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
            value = None
    error.key = key
    error.value = value
    error.allowed = _opshock.key_allowed(key) if key else None
    return error


def _toml_value(value):
    """A Python value as TOML text, for a "section.key=value" override."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, (str, os.PathLike)):
        return json.dumps(os.fspath(value), ensure_ascii=False)
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{json.dumps(str(k))} = {_toml_value(v)}"
                                for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a configuration value "
                    "(numbers, booleans, strings, lists and dicts of them)")


class Case:
    """An opshock case: the embedded default or a TOML file or text, then overrides, validated.

    Build one with Case.default() or Case.from_toml(path_or_text); change it with
    case["section.key"] = value or case.set(...), each validated as the command's
    --set section.key=value (the same checks and messages; a bad value raises ConfigError and
    leaves the case as it was). case["section.key"] reads a value; case.to_toml() gives the
    whole configuration as the commented TOML file `opshock print-default` prints.
    """

    def __init__(self, *, _path=None, _text=None, _source_name="", _overrides=()):
        self._path = _path
        self._text = _text
        self._source_name = _source_name
        self._overrides = list(_overrides)
        self._config = self._load(self._overrides)

    def _load(self, overrides, key=None, value=None):
        try:
            return _opshock.load_case(self._path, self._text, self._source_name, list(overrides))
        except ConfigError as error:
            raise _describe(error, key, value, self._text) from None

    @classmethod
    def default(cls):
        """The embedded default case (`opshock print-default`)."""
        return cls()

    @classmethod
    def from_toml(cls, path_or_text):
        """A case from a TOML file (a path: str or os.PathLike) or from TOML text.

        A str is a path when it holds no line break and names a file or ends in ".toml";
        otherwise it is the TOML text itself (relative paths in it are relative to the working
        folder, and messages name it "<string>").
        """
        if isinstance(path_or_text, os.PathLike):
            return cls(_path=os.fspath(path_or_text))
        if not isinstance(path_or_text, str):
            raise TypeError("Case.from_toml takes a path or TOML text, got "
                            f"{type(path_or_text).__name__}")
        if "\n" not in path_or_text and (os.path.isfile(path_or_text)
                                         or path_or_text.endswith(".toml")):
            return cls(_path=path_or_text)
        return cls(_text=path_or_text, _source_name="<string>")

    def to_toml(self):
        """The effective configuration as a commented TOML file that reads back to this case."""
        return self._config.to_toml()

    def set(self, key, value=None, **more):
        """Sets one key (set("operating.rpm", 5400)) or several (set({"grid.nx": 48, ...}));
        returns the case. Validated as --set section.key=value: ConfigError on a bad value,
        the case unchanged."""
        items = list(key.items()) if isinstance(key, dict) else [(key, value)]
        items += list(more.items())
        overrides = list(self._overrides)
        for k, v in items:
            if not isinstance(k, str):
                raise TypeError(f"a configuration key is a str 'section.key', got {k!r}")
            overrides.append(f"{k}={_toml_value(v)}")
        first_key, first_value = items[0] if len(items) == 1 else (None, None)
        self._config = self._load(overrides, first_key, first_value)
        self._overrides = overrides
        return self

    def __setitem__(self, key, value):
        self.set(key, value)

    def __getitem__(self, key):
        if _opshock.key_allowed(key) is None:
            raise KeyError(f"{key}: no such configuration key (see Case.keys())")
        return _lookup(tomllib.loads(self.to_toml()), key)

    @staticmethod
    def keys():
        """Every configuration key, "section.key"."""
        return _opshock.key_names()

    @staticmethod
    def describe(key):
        """A key's one-line documentation (with its unit) and what it allows."""
        doc = _opshock.key_doc(key)
        if doc is None:
            raise KeyError(f"{key}: no such configuration key (see Case.keys())")
        return f"{key}: {doc}; allowed: {_opshock.key_allowed(key)}"

    @property
    def overrides(self):
        """The overrides applied so far, as --set arguments "section.key=value"."""
        return list(self._overrides)

    def copy(self):
        """An independent copy."""
        other = Case.__new__(Case)
        other.__dict__.update(self.__dict__)
        other._overrides = list(self._overrides)
        return other

    def __eq__(self, other):
        return isinstance(other, Case) and self._config == other._config

    def __repr__(self):
        source = (self._path if self._path is not None else
                  "TOML text" if self._text is not None else "the default case")
        sets = "".join(f" --set {o}" for o in self._overrides)
        return f"<opshock.Case: {source}{sets}>"


Progress = collections.namedtuple("Progress", "time_s end_time_s step_s wall_time_s")
Progress.__doc__ = "A run's progress after an accepted step (progress=callable of run())."


def _frame(columns, arrays):
    if _has_pandas():
        import pandas
        return pandas.DataFrame(dict(zip(columns, arrays)), copy=False)
    return dict(zip(columns, arrays))


class RunResult:
    """A shock run's result.

    arrays      dict of NumPy arrays by history.csv's column names (one entry per history row:
                the initial state, then each accepted step); views of one C++-made buffer
    history     a pandas DataFrame of the same columns when pandas is installed, else `arrays`
    summary     summary.json as a dict
    impacts     summary.json's `impacts`: a list of dicts, one per impact (start, peak and end
                times, peak force, impulse, ...; docs/outputs.md)
    slaps       summary.json's `slaps`: the first slap after the break and the later slaps'
                envelope (docs/outputs.md)
    completed   whether the run reached its end; interrupted: whether it was stopped
    message     the run's message
    folder      the results folder (with out=...), else None
    """

    def __init__(self, d, summary):
        data = d["history"]
        self.columns = list(d["columns"])
        self.arrays = {name: data[k] for k, name in enumerate(self.columns)}
        if _has_pandas():
            import pandas
            self.history = pandas.DataFrame(data.T, columns=self.columns, copy=False)
        else:
            self.history = self.arrays
        self.summary = summary
        self.impacts = summary.get("impacts", [])
        self.slaps = summary.get("slaps")
        self.completed = d["completed"]
        self.interrupted = d["interrupted"]
        self.message = d["message"]
        self.folder = d["folder"]

    def __repr__(self):
        state = ("completed" if self.completed else "interrupted" if self.interrupted
                 else "stopped")
        return f"<opshock.RunResult: {state}, {len(self.arrays['time_s'])} rows>"


def _config_of(case):
    if not isinstance(case, Case):
        raise TypeError(f"expected an opshock.Case, got {type(case).__name__}")
    return case._config


def run(case, shock_g=None, out=None, progress=None):
    """The operational-shock run of `case` (`opshock run`), in this process.

    shock_g   the shock amplitude (G), as --shock-g (refused for a tabulated pulse)
    out       a results folder: then the same files as `opshock run --out` (config.toml,
              history.csv written as the run goes, summary.json, the PNG plots), published when
              the run ends; None writes nothing
    progress  called as progress(Progress(time_s, end_time_s, step_s, wall_time_s)) after each
              accepted step, with the GIL taken; if it raises, the run stops after that step and
              the exception propagates, with the result up to there as its `result`

    Returns a RunResult. Ctrl-C (SIGINT, or any signal handler that raises) stops the run after
    its current step (signals are looked at after every step with `progress`, else at most every
    20 ms) and raises KeyboardInterrupt whose `result` holds the run up to there (and,
    with out=..., its folder holds history.csv and summary.json with interrupted true). A run
    that stops early (no convergence) raises ComputationError with the run's message and
    `result`. Bad input raises ConfigError.
    """
    config = _config_of(case)
    try:
        if shock_g is not None:
            config = _opshock.with_shock_level(config, float(shock_g))
        callback = None
        if progress is not None:
            def callback(time_s, end_time_s, step_s, wall_time_s):
                progress(Progress(time_s, end_time_s, step_s, wall_time_s))
        d = _opshock.run(config, None if out is None else os.fspath(out), callback)
    except ConfigError as error:
        raise _describe(error, "shock.amplitude_G" if shock_g is not None else None,
                        shock_g) from None
    if d["folder"] is not None:
        with open(os.path.join(d["folder"], "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
    else:
        summary = json.loads(d["summary_json"])
    result = RunResult(d, summary)
    if d["exception"] is not None:
        exception = d["exception"]
        exception.result = result
        raise exception
    if not result.completed:
        error = ComputationError(result.message)
        error.result = result
        raise error
    return result


class FlyResult:
    """The steady air bearing (`opshock fly`).

    steady        steady.json as a dict (attitude, loads, contact, stiffness, grid, ...)
    attitude      dict: z_m, pitch_rad, roll_rad, nominal_fly_height_m
    stiffness     3 x 3: -d(force, pitch moment, roll moment)/d(fly height m, pitch, roll rad)
    contact_stiffness  the same for the head-disk contact's loads
    x_m, y_m      the cells' centres (m, slider frame; x from the leading edge)
    x_faces_m, y_faces_m  the cells' faces
    pressure_Pa, gauge_pressure_Pa, gap_m, recess_depth_m   (ny, nx) arrays over the cells:
                  value[j, i] at (x_m[i], y_m[j])
    converged, message
    """

    def __init__(self, d):
        self.steady = json.loads(d.pop("steady_json"))
        for name, value in d.items():
            setattr(self, name, value)

    def __repr__(self):
        return (f"<opshock.FlyResult: nominal fly height "
                f"{self.attitude['nominal_fly_height_m'] * 1e9:.3f} nm>")


def fly(case, fixed=None, start=None):
    """The steady air bearing of `case` (`opshock fly`), in this process.

    Without `fixed`, the flying attitude from `start` (nominal fly height nm, pitch urad, roll
    urad; default 30, 200, 0); with fixed=(fly height nm, pitch urad, roll urad), the pressure
    at that attitude. Returns a FlyResult; ComputationError (with `result`) when the solve does
    not converge.
    """
    config = _config_of(case)
    for name, given in (("fixed", fixed), ("start", start)):
        if given is not None and len(given) != 3:
            raise ValueError(f"{name} takes (fly height nm, pitch urad, roll urad), got {given!r}")
    try:
        d = _opshock.fly(config, [] if fixed is None else [float(v) for v in fixed],
                         [30.0, 200.0, 0.0] if start is None else [float(v) for v in start])
    except ConfigError as error:
        raise _describe(error) from None
    result = FlyResult(d)
    if not result.converged:
        error = ComputationError(f"the solve did not converge: {result.message}")
        error.result = result
        raise error
    return result


def _number(text):
    try:
        return float(text) if text != "" else math.nan
    except ValueError:
        return None


def _read_table(path):
    """A CSV file as (columns, dict of arrays): numbers as float arrays (empty fields NaN), other
    columns as arrays of str."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    columns, body = rows[0], rows[1:]
    table = {}
    for k, name in enumerate(columns):
        cells = [row[k] for row in body]
        values = [_number(c) for c in cells]
        if all(v is not None for v in values):
            table[name] = np.array(values, dtype=float)
        else:
            table[name] = np.array(cells, dtype=str)
    return columns, table


def _history_file(path):
    with open(path, encoding="utf-8") as f:
        columns = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2).T.copy()
    return columns, data


class TableResult:
    """The result of a sweep or a study: one row per point.

    table     sweep.csv / study.csv: a pandas DataFrame when pandas is installed, else a dict of
              arrays (numbers as floats, empty fields NaN; status and outcome as str)
    arrays    that dict of arrays, always
    points    per point, in the table's order: dict with name, status, summary (summary.json
              or None) and history (dict of arrays of its history.csv, or None)
    folder    the results folder (with out=...), else None (a temporary one, removed)
    """

    def __init__(self, folder, csv_name, names, keep_folder):
        columns, self.arrays = _read_table(os.path.join(folder, csv_name))
        self.table = _frame(columns, [self.arrays[c] for c in columns])
        self.points = []
        for name in names:
            point = {"name": name, "summary": None, "history": None}
            summary = os.path.join(folder, name, "summary.json")
            if os.path.isfile(summary):
                with open(summary, encoding="utf-8") as f:
                    point["summary"] = json.load(f)
            history = os.path.join(folder, name, "history.csv")
            if os.path.isfile(history):
                hc, data = _history_file(history)
                point["history"] = {c: data[k] for k, c in enumerate(hc)}
            self.points.append(point)
        self.folder = folder if keep_folder else None

    def __repr__(self):
        return f"<opshock.TableResult: {len(self.points)} points>"


def _command(args):
    """Runs one opshock subcommand in this process; its exit status and standard error. The
    points of sweeps and studies run the `opshock` executable this module was built with, or
    the one the environment variable OPSHOCK_EXECUTABLE names."""
    os.environ.setdefault("OPSHOCK_EXECUTABLE", _opshock.executable)
    try:
        return _opshock.command(args)
    except ConfigError as error:
        raise _describe(error) from None


class _Workspace:
    """The case's configuration in a temporary file (the command reads its case from a file) and
    the results folder: `out`, or a temporary one removed afterwards."""

    def __init__(self, case, out):
        self._temp = tempfile.TemporaryDirectory(prefix="opshock-")
        self.config = os.path.join(self._temp.name, "case.toml")
        with open(self.config, "w", encoding="utf-8") as f:
            f.write(case.to_toml())
        self.keep = out is not None
        self.out = os.fspath(out) if out is not None else os.path.join(self._temp.name, "out")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._temp.cleanup()


def _finish(status, errors, what, result):
    """Raises for a command's non-zero status, with `result` attached."""
    if status == 0:
        return result
    message = errors.strip() or f"opshock {what} exited with status {status}"
    if status >= 128:
        error = KeyboardInterrupt(message)
    elif status == 2:
        error = ConfigError(message)
        _describe(error)
    else:
        error = ComputationError(message)
    error.result = result
    raise error


def _spec(values):
    if isinstance(values, str):
        return values
    return ",".join(str(int(v)) if float(v).is_integer() and abs(v) < 1e15 else repr(float(v))
                    for v in values)


def _point_args(jobs, resume):
    args = []
    if jobs:
        args += ["--jobs", str(int(jobs))]
    if resume:
        args.append("--resume")
    return args


def _names_of(folder):
    record = os.path.join(folder, "study.json")
    if not os.path.isfile(record):
        return []
    with open(record, encoding="utf-8") as f:
        return [p["name"] for p in json.load(f)["points"]]


def _table_command(name, csv_name, case, args, out):
    with _Workspace(case, out) as w:
        status, errors = _command([name, w.config, "--out", w.out, "--quiet"] + args)
        result = None
        if os.path.isfile(os.path.join(w.out, csv_name)):
            result = TableResult(w.out, csv_name, _names_of(w.out), w.keep)
        return _finish(status, errors, name, result)


def sweep(case, g, out=None, jobs=0, resume=False):
    """The shock run at several shock levels (`opshock sweep`).

    g        the levels (G): "START:STOP:STEP" or a list of numbers
    out      the results folder (sweep.csv, the plots over G, one run folder per level as
             `opshock run --out` writes it); None: a temporary folder, removed
    jobs     levels at a time (0: the number of cores); resume: rerun only the levels without
             a row (needs `out`)

    Each level runs as its own `opshock run` process, as the command does, so the results are
    those of the command. Returns a TableResult; a failed level raises ComputationError and an
    interruption (Ctrl-C: the running levels stop after their current step) KeyboardInterrupt,
    each with the levels that ended as `result`.
    """
    return _table_command("sweep", "sweep.csv", case, ["--g", _spec(g)] + _point_args(jobs, resume),
                          out)


def study(case, vary, samples=0, seed=None, out=None, jobs=0, resume=False):
    """A parameter study (`opshock study`): the shock run at every point of a grid (or a seeded
    Monte-Carlo sample) of configuration keys.

    vary     "KEY=SPEC" strings, or a dict {key: spec} with spec "START:STOP:STEP", a list of
             numbers, or with `samples` "normal(mean,std)" / "uniform(a,b)"; the first varies
             slowest
    samples  draw this many points from the distributions instead of a grid; seed: their seed
    out, jobs, resume   as for sweep()

    Returns a TableResult (study.csv, with each point's outcome); errors as for sweep().
    """
    items = vary.items() if isinstance(vary, dict) else [(None, v) for v in vary]
    args = []
    for key, spec in items:
        args += ["--vary", spec if key is None else f"{key}={_spec(spec)}"]
    if samples:
        args += ["--samples", str(int(samples))]
    if seed is not None:
        args += ["--seed", str(int(seed))]
    return _table_command("study", "study.csv", case, args + _point_args(jobs, resume), out)


def modes(case):
    """The disk's and the suspension's modes (`opshock modes`): modes.json as a dict, with
    "disk" (n, m, frequency_Hz, frequency_spinning_Hz, forward_Hz, backward_Hz, ...) and
    "suspension" (frequency_Hz, damping_ratio, character, participation_z_kg_sqrt) lists."""
    with _Workspace(case, None) as w:
        status, errors = _command(["modes", w.config, "--out", w.out, "--quiet"])
        path = os.path.join(w.out, "modes.json")
        result = None
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                result = json.load(f)
        return _finish(status, errors, "modes", result)


class FitResult:
    """A suspension fit (`opshock fit`): report (fit_report.json as a dict), fitted (the case with
    the fitted stiffness parameters, an opshock.Case), folder (with out=..., else None)."""

    def __init__(self, report, fitted_toml, folder):
        self.report = report
        self.fitted = Case.from_toml(fitted_toml)
        self.folder = folder

    def __repr__(self):
        return f"<opshock.FitResult: Ipopt {self.report.get('ipopt_status')}>"


def fit(case, modes, params=None, bound_factor=None, regularization=None, out=None):
    """Fits the built-in suspension's stiffness parameters to measured modes (`opshock fit`).

    modes           the CSV of measured modes (--modes)
    params          the parameters to fit (names or suspension.* keys); None: those the data
                    determine
    bound_factor, regularization   as --bound-factor and --regularization (None: the defaults)
    out             the results folder (fitted.toml, fit_report.json); None: temporary

    Returns a FitResult; ComputationError (with `result`) when Ipopt does not converge.
    """
    args = ["--modes", os.fspath(modes)]
    if params:
        args += ["--params", ",".join(params)]
    if bound_factor is not None:
        args += ["--bound-factor", repr(float(bound_factor))]
    if regularization is not None:
        args += ["--regularization", repr(float(regularization))]
    with _Workspace(case, out) as w:
        status, errors = _command(["fit", w.config, "--out", w.out, "--quiet"] + args)
        result = None
        report = os.path.join(w.out, "fit_report.json")
        if os.path.isfile(report):
            with open(report, encoding="utf-8") as f:
                report_dict = json.load(f)
            with open(os.path.join(w.out, "fitted.toml"), encoding="utf-8") as f:
                fitted = f.read()
            result = FitResult(report_dict, fitted, w.out if w.keep else None)
        return _finish(status, errors, "fit", result)
