"""deburr: robotic deburring and edge grinding, after the thesis, checked (docs/python.md).

>>> import deburr
>>> run = deburr.load("sim5").run()
>>> run.trace["f_n"].shape, run.units["f_n"]      # doctest: +SKIP
((10001,), 'N')

The numbers are the command line's, to the bit: each function makes the library call that the
matching ``deburr`` command makes.
"""

from __future__ import annotations

import csv
import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _deburr
from ._errors import CertificateError, DeburrError, InputError, SimulationError

__all__ = [
    "CertificateError",
    "DeburrError",
    "InputError",
    "Run",
    "Scenario",
    "SimulationError",
    "Table",
    "Tuning",
    "bench",
    "load",
    "scenarios",
    "sweep",
    "tune",
    "verify_certificate",
]

__version__: str = _deburr.__version__

PathLike = Union[str, "os.PathLike[str]"]


def scenarios() -> Dict[str, str]:
    """Returns the built-in scenarios, each name mapped to its title, as ``deburr list`` shows them."""
    return dict(_deburr.scenarios())


def load(name_or_path: PathLike) -> "Scenario":
    """Loads a scenario and validates it.

    ``name_or_path`` is a built-in scenario's name (``"sim5"``), a controller on another
    task (``"parallel5@sim8"``), or the path of a scenario file (docs/scenarios.md).
    A bad file raises :class:`InputError`.
    """
    return Scenario(_deburr.load(os.fspath(name_or_path)))


def _plain(value: Any) -> Any:
    """Turns numpy values into Python ones: arrays into lists, scalars into float, int or bool."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _implementation(
    sample_rate: Optional[float],
    delay: Optional[int],
    sensor_cutoff: Optional[float],
    sensor_order: Optional[int],
    sensor_damping: Optional[float],
    force_noise: Optional[float],
    angle_noise: Optional[float],
    velocity_noise: Optional[float],
) -> Dict[str, Any]:
    """Returns the keywords that override a scenario's ``[implementation]``, as the native module takes them."""
    return {
        "sample_rate": sample_rate,
        "delay": delay,
        "sensor_cutoff": sensor_cutoff,
        "sensor_order": sensor_order,
        "sensor_damping": sensor_damping,
        "force_noise": force_noise,
        "angle_noise": angle_noise,
        "velocity_noise": velocity_noise,
    }


class Scenario:
    """A validated scenario. It is immutable: :meth:`with_` returns a new one."""

    def __init__(self, inner: "_deburr.Scenario") -> None:
        self._inner = inner

    @property
    def name(self) -> str:
        """The scenario's name."""
        return self._inner.name

    @property
    def title(self) -> str:
        """The scenario's title."""
        return self._inner.title

    @property
    def origin(self) -> str:
        """The file it came from, such as ``scenarios/sim5.toml`` for a built-in."""
        return self._inner.origin

    @property
    def text(self) -> str:
        """The scenario file's TOML text, with any overrides applied."""
        return self._inner.text

    @property
    def duration(self) -> float:
        """The run's duration, in s."""
        return self._inner.duration

    def __repr__(self) -> str:
        return f"<deburr.Scenario {self.name!r}: {self.title}>"

    def with_(self, overrides: Optional[Mapping[str, Any]] = None, **fields: Any) -> "Scenario":
        """Returns the scenario with fields set by their dotted paths, validated again.

        The paths are those of the scenario file and of sweep files (docs/sweeps.md). Give them
        as a dict, for example ``{"edge.burrs[0].seed": 3}``, or as keywords with ``__`` in
        place of ``.``, for example ``controller__force__kfi=[2.0, 0.0]``. numpy arrays and
        scalars are accepted. A value that breaks a rule raises :class:`InputError`.
        """
        items: List[Tuple[str, Any]] = list((overrides or {}).items())
        items += [(k.replace("__", "."), v) for k, v in fields.items()]
        return Scenario(self._inner.with_overrides([(p, _plain(v)) for p, v in items]))

    def run(self, method: Optional[str] = None, rtol: Optional[float] = None) -> "Run":
        """Runs the scenario, as ``deburr run`` does.

        ``method`` is one of ``dopri5``, ``tsit45``, ``esdirk34``, ``tr_bdf2`` or ``bdf``. It and
        ``rtol`` override the scenario's own. A run that fails raises :class:`SimulationError`.
        """
        columns, report, schema = self._inner.run(method, rtol)
        return Run(columns, json.loads(report), json.loads(schema))

    def analyze(
        self,
        time: float = 5.0,
        *,
        grid: int = 0,
        sample_rate: Optional[float] = None,
        delay: Optional[int] = None,
        sensor_cutoff: Optional[float] = None,
        sensor_order: Optional[int] = None,
        sensor_damping: Optional[float] = None,
        force_noise: Optional[float] = None,
        angle_noise: Optional[float] = None,
        velocity_noise: Optional[float] = None,
    ) -> Dict[str, Any]:
        """Returns the stability assessment of ``deburr analyze --json`` as a dict.

        The operating point is at ``time`` s on the flat-edge run. The keywords override the
        scenario's ``[implementation]``, as the flags of the same names do (in Hz, samples,
        N, rad and rad/s). With ``sample_rate`` set, the sampled loop is assessed too.
        ``grid`` > 0 adds the robustness maps. The verified certificates of
        ``--certificates`` are under ``"certificates"``, keyed by file name; each one passes
        :func:`verify_certificate`.
        """
        text, certs = self._inner.analyze(
            time,
            grid,
            _implementation(
                sample_rate, delay, sensor_cutoff, sensor_order, sensor_damping,
                force_noise, angle_noise, velocity_noise,
            ),
        )
        out = json.loads(text)
        out["certificates"] = {name: json.loads(c) for name, c in certs}
        return out


class Run:
    """A finished run.

    ``trace`` maps each column of ``deburr run --csv`` to a numpy array: float64 in SI units,
    int64 for ``mode``, ``contact`` and ``saturated``, str for ``mode_name``. ``units`` maps
    each column to its unit and ``what`` to its meaning. ``summary`` is the summary of
    ``deburr run --json``, and ``report`` is that whole report.
    """

    def __init__(self, columns: List[Tuple[str, str, Any]], report: Dict[str, Any], schema: Dict[str, Any]) -> None:
        self.trace: Dict[str, np.ndarray] = {}
        self.units: Dict[str, str] = {}
        for name, unit, values in columns:
            self.trace[name] = values if isinstance(values, np.ndarray) else np.array(values, dtype=str)
            self.units[name] = unit
        self.what: Dict[str, str] = {c["name"]: c["what"] for c in schema["columns"]}
        self.modes: List[str] = list(schema["modes"])
        self.report: Dict[str, Any] = report
        self.summary: Dict[str, Any] = report["summary"]
        self.method: str = report["method"]
        self.rtol: float = report["rtol"]

    def __repr__(self) -> str:
        n = len(self.trace["t"])
        return f"<deburr.Run {self.summary['scenario']!r}: {n} samples, {self.method} at rtol {self.rtol:g}>"

    def to_pandas(self) -> "Any":
        """Returns the trace as a pandas DataFrame. This needs pandas installed."""
        import pandas as pd

        return pd.DataFrame(self.trace)


class Table(dict):
    """A table, one numpy array per column, read from the CSV file that the command line writes.

    ``path`` is that file.
    """

    def __init__(self, path: PathLike) -> None:
        super().__init__()
        self.path = os.fspath(path)
        with open(self.path, newline="") as f:
            rows = list(csv.reader(f))
        header, body = rows[0], rows[1:]
        for k, name in enumerate(header):
            self[name] = _column([r[k] for r in body])

    def __repr__(self) -> str:
        n = len(next(iter(self.values()))) if self else 0
        return f"<deburr.Table {self.path}: {n} rows × {len(self)} columns>"

    def to_pandas(self) -> "Any":
        """Returns the table as a pandas DataFrame, as ``pandas.read_csv(path)`` would read it."""
        import pandas as pd

        return pd.read_csv(self.path)


def _column(cells: List[str]) -> np.ndarray:
    """Returns a CSV column as int64 if every cell is an integer, else float64, else str.

    Empty cells are NaN in a numeric column.
    """
    for dtype in (np.int64, np.float64):
        try:
            if dtype is np.int64 and any(c == "" for c in cells):
                continue
            return np.array([dtype(c) if c != "" else np.nan for c in cells], dtype=dtype)
        except ValueError:
            continue
    return np.array(cells, dtype=str)


def verify_certificate(certificate: Union[Mapping[str, Any], str]) -> str:
    """Verifies a certificate in exact rational arithmetic.

    ``certificate`` is a dict or JSON text, as ``deburr analyze --certificates`` or
    :meth:`Scenario.analyze` give it. Returns its kind: ``lyapunov``, ``discrete`` or
    ``passivity``. Raises :class:`CertificateError` if it does not verify.
    """
    text = certificate if isinstance(certificate, str) else json.dumps(certificate)
    return _deburr.verify_certificate(text)


def sweep(spec: PathLike, out: PathLike, shard: Optional[str] = None) -> Optional[Table]:
    """Runs a sweep file (docs/sweeps.md) into the folder ``out`` on every core, as ``deburr sweep`` does.

    It resumes what is already there. Ctrl-C stops it: the points that are running finish,
    and running it again resumes. ``shard="K/N"`` runs one shard of a job array, and then
    nothing is returned. Otherwise it returns ``results.csv`` as a :class:`Table`; the other
    tables (``aggregate.csv`` and the rest) are beside it.
    """
    done = _deburr.sweep(os.fspath(spec), os.fspath(out), shard)
    return None if done is None else Table(os.path.join(done, "results.csv"))


class Tuning(dict):
    """The result of :func:`tune`: ``tune.json`` as a dict.

    ``scenario`` is the tuned scenario, or ``None`` if no gains met every constraint.
    ``tuned`` says whether gains were found.
    """

    def __init__(self, report: Dict[str, Any], tuned_text: Optional[str]) -> None:
        super().__init__(report)
        self.tuned_text = tuned_text
        self.scenario: Optional[Scenario] = None

    @property
    def tuned(self) -> bool:
        return self.tuned_text is not None


def tune(
    scenario: Union[Scenario, str],
    *,
    sample_rate: Optional[float] = None,
    delay: Optional[int] = None,
    sensor_cutoff: Optional[float] = None,
    sensor_order: Optional[int] = None,
    sensor_damping: Optional[float] = None,
    force_noise: Optional[float] = None,
    angle_noise: Optional[float] = None,
    velocity_noise: Optional[float] = None,
    gains: Optional[Iterable[str]] = None,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
    bound_factor: Optional[float] = None,
    box: Optional[Mapping[str, Tuple[float, float]]] = None,
    margin: Optional[float] = None,
    gain_margin: Optional[float] = None,
    objective: Optional[str] = None,
    weight: Optional[float] = None,
    seeds: Optional[int] = None,
    saturation: Optional[float] = None,
    seed: Optional[int] = None,
    particles: Optional[int] = None,
    iterations: Optional[int] = None,
    path_points: Optional[int] = None,
    certify_points: Optional[int] = None,
    time_budget: Optional[float] = None,
    anti_windup: Optional[float] = None,
) -> Tuning:
    """Tunes a scenario's gains for its implementation with certification, as ``deburr tune`` does.

    The keywords are the flags of the same names (docs/tuning.md). A keyword left at ``None``
    takes the flag's default, the one ``deburr tune --help`` shows (both read the library's
    one set of defaults). ``box`` and ``bounds`` map a name to a range ``(lo, hi)``. Returns ``tune.json`` as a :class:`Tuning`. When gains
    are found, ``.scenario`` is the tuned scenario and ``.tuned_text`` is its file, the one
    ``deburr tune --out`` writes.
    """
    sc = load(scenario) if isinstance(scenario, str) else scenario
    report, tuned_text = _deburr.tune(
        sc._inner,
        _implementation(
            sample_rate, delay, sensor_cutoff, sensor_order, sensor_damping,
            force_noise, angle_noise, velocity_noise,
        ),
        None if gains is None else list(gains),
        [(k, float(lo), float(hi)) for k, (lo, hi) in (bounds or {}).items()],
        bound_factor,
        [(k, float(lo), float(hi)) for k, (lo, hi) in (box or {}).items()],
        margin,
        gain_margin,
        objective,
        weight,
        seeds,
        saturation,
        seed,
        particles,
        iterations,
        path_points,
        certify_points,
        time_budget,
        anti_windup,
    )
    t = Tuning(json.loads(report), tuned_text)
    if tuned_text is not None:
        t.scenario = Scenario(sc._inner.with_text(tuned_text))
    return t


def bench(spec: Optional[PathLike] = None, *, out: PathLike, shard: Optional[str] = None) -> Optional[Table]:
    """Runs the benchmark (docs/benchmark.md) into the folder ``out``, as ``deburr bench`` does.

    ``spec`` is a benchmark file; without one, the standard benchmark runs, which takes about
    2 h on 2 cores. The tuned gains that the cache lacks are made first. The runs resume and
    Ctrl-C stops them. With ``shard="K/N"``, one shard runs and nothing is returned; merge the
    shards with ``deburr bench merge``. Otherwise it returns ``cells.csv`` as a
    :class:`Table`: one row per cell, each metric's mean and 95 % interval. ``results.csv``,
    ``margins.csv``, ``benchmark.md`` and the figures are beside it.
    """
    done = _deburr.bench(None if spec is None else os.fspath(spec), os.fspath(out), shard)
    return None if done is None else Table(os.path.join(done, "cells.csv"))
