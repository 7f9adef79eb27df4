"""synseek from Python: the paper's hybrid minimum-seeking examples and studies, run by the Rust
library in this process.

Every call takes a scenario as the command line does: a built-in name (see :func:`scenarios`), or
``config=`` a scenario file (a path) or a whole scenario as TOML text; ``set=`` overrides values as
``--set`` does (``{"epsilon": 0.1, "perturbation.amplitude": 0}``); ``seed=``, ``t_end=`` and
``controllers=`` are shorthands for overrides. Bad input raises :class:`ScenarioError` (a
``ValueError``) with the command line's message; a run that ends abnormally is not an exception
but a termination in its summary.

The work runs with the GIL released (other threads and the notebook's kernel go on), and Ctrl-C
(``KeyboardInterrupt``) stops it within a fraction of a second. Tables arrive as ``pyarrow.Table``
through the Arrow C stream interface, without a copy per row.
"""

from __future__ import annotations

import json
import math
import numbers
import operator
import os
import signal
import sys
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import pyarrow as pa  # type: ignore[import-untyped]

from . import _synseek
from ._synseek import ScenarioError, __version__

if TYPE_CHECKING:
    import pandas  # type: ignore[import-untyped]

__all__ = [
    "ARC_METADATA",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "StudyResult",
    "__version__",
    "merge",
    "monte_carlo",
    "run",
    "scenario_toml",
    "scenarios",
    "sweep_eps",
    "sweep_grid",
    "sweep_noise",
    "system",
    "use_extension",
]

#: The schema metadata key under which an arc carries its sidecar (JSON), as the Parquet export.
ARC_METADATA = b"synseek.arc"
#: The largest seed (a TOML integer, as the command line's ``--seed``).
SEED_MAX = 2**63 - 1

#: A value of ``set=``: what TOML can write.
Value = Union[bool, int, float, str, Sequence[Any], Mapping[str, Any]]
#: What ``set=`` takes: a mapping of dotted keys to values, or ``key=value`` strings in TOML syntax.
Overrides = Union[Mapping[str, Value], Sequence[str], None]
#: What ``config=`` takes: a scenario file's path, a whole scenario as TOML text, or as a mapping
#: (its tables as nested mappings, e.g. from :func:`system`).
Config = Union[str, "os.PathLike[str]", Mapping[str, Any], None]
#: What ``progress=`` takes: ``None`` (a tqdm bar in a terminal or notebook when tqdm is
#: installed, else nothing), ``False`` (nothing), ``True`` (a tqdm bar) or ``callback(done, total)``.
ProgressArg = Union[bool, Callable[[int, int], Any], None]


#: The extension every call runs on: `synseek._synseek` (the paper's examples), or a user's own
#: (see :func:`use_extension`).
_backend: Any = _synseek


def use_extension(module: Any) -> None:
    """Makes every call of this package run on `module`: an extension module that a user's crate
    built with ``_synseek::init_module(m, registry)`` (the crate of ``python/``), so that the
    systems registered there are reachable by name beside the paper's. ``use_extension(synseek._synseek)``
    goes back to the paper's examples. See ``python/examples/arm_extension``."""
    missing = [name for name in _synseek.__all__ if not hasattr(module, name)]
    if missing:
        raise ImportError(f"{getattr(module, '__name__', module)!r} is not a synseek extension (it lacks {', '.join(missing)})")
    if module.__version__ != __version__:
        raise ImportError(f"{module.__name__} was built with synseek's Python calls {module.__version__}, this package is {__version__}: rebuild one of them")
    global _backend
    _backend = module


def _call(name: str, *args: Any, **kwargs: Any) -> Any:
    """`name` of the current extension; its bad-input error is this package's ScenarioError."""
    backend = _backend
    try:
        return getattr(backend, name)(*args, **kwargs)
    except backend.ScenarioError as e:
        if isinstance(e, ScenarioError):
            raise
        raise ScenarioError(str(e)) from None


@dataclass(frozen=True)
class Scenario:
    """A built-in scenario, as ``synseek list`` shows it."""

    name: str
    description: str
    example: str
    controllers: List[str]


def scenarios() -> List[Scenario]:
    """The registered scenarios (the built-in ones, and a user's with :func:`use_extension`), in the
    order ``synseek run all`` runs them."""
    return [Scenario(s["name"], s["description"], s["example"], list(s["controllers"])) for s in json.loads(_call("scenarios_json"))]


def _plain(value: Any, key: str) -> Any:
    """`value` as plain Python data: numpy's scalars and arrays (``np.float64(0.2)``,
    ``np.int64(3)``, ``np.bool_``, an ``ndarray`` for a point) become floats, ints, bools and
    lists, as a ``np.linspace`` grid gives them."""
    if isinstance(value, (bool, str)) or value is None:
        return value
    kind = getattr(getattr(value, "dtype", None), "kind", None)
    if kind == "b" and not hasattr(value, "__len__"):
        return bool(value)
    if isinstance(value, numbers.Integral):
        return operator.index(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, Mapping):
        return {str(k): _plain(v, f"{key}.{k}") for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, key) for v in value]
    if hasattr(value, "tolist") and callable(value.tolist):  # an ndarray, or a numpy scalar
        return _plain(value.tolist(), key)
    return value


def _toml(value: Any, key: str) -> str:
    """`value` as a TOML value (the right-hand side of ``--set key=value``)."""
    value = _plain(value, key)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {_toml(v, f'{key}.{k}')}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v, key) for v in value) + "]"
    raise ScenarioError(f"set: {key}: a {type(value).__name__} cannot be written in TOML; give a bool, number, string, list or mapping")


def _sets(overrides: Overrides) -> List[str]:
    if overrides is None:
        return []
    if isinstance(overrides, Mapping):
        return [f"{k}={_toml(v, k)}" for k, v in overrides.items()]
    if isinstance(overrides, str):
        raise ScenarioError(f"set: give a mapping ({{'epsilon': 0.1}}) or a list of 'key=value' strings, got the string {overrides!r}")
    return [str(s) for s in overrides]


def _integer(value: Any) -> Optional[int]:
    """`value` as an int if it is an integer (numpy's included), else None."""
    if isinstance(value, bool) or getattr(getattr(value, "dtype", None), "kind", None) == "b":
        return None
    if isinstance(value, numbers.Integral):
        return operator.index(value)
    return None


def _seed(seed: Optional[int]) -> Optional[int]:
    if seed is None:
        return None
    n = _integer(seed)
    if n is None or not 0 <= n <= SEED_MAX:
        raise ScenarioError(f"seed: must be an integer in 0..={SEED_MAX}, got {seed!r}")
    return n


def _count(name: str, value: Optional[int]) -> Optional[int]:
    if value is None:
        return None
    n = _integer(value)
    if n is None or n < 0:
        raise ScenarioError(f"{name}: must be a non-negative integer, got {value!r}")
    return n


def _numbers(name: str, values: Any) -> List[float]:
    """A list of numbers (a list, a tuple or an ndarray); one number or a string is refused with
    what to give instead."""
    values = _plain(values, name)
    if not isinstance(values, list):
        raise ScenarioError(f"{name}: give a list of numbers, e.g. {name}=[1, 0.5], got {values!r}")
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ScenarioError(f"{name}: every entry must be a number, got {v!r}")
        out.append(float(v))
    return out


def _seconds(name: str, value: Any) -> Optional[float]:
    if value is None:
        return None
    t = _plain(value, name)
    if isinstance(t, bool) or not isinstance(t, (int, float)):
        raise ScenarioError(f"{name}: must be a number of seconds, got {value!r}")
    return float(t)


def _t_end(t_end: Any) -> Optional[float]:
    return _seconds("t_end", t_end)


def _controllers(controllers: Union[str, Sequence[str], None]) -> Optional[List[str]]:
    if controllers is None:
        return None
    if isinstance(controllers, str):
        return [c.strip() for c in controllers.split(",")]
    return [str(c) for c in controllers]


def _config(config: Config) -> Tuple[Optional[str], Optional[str]]:
    """A path (``os.PathLike``, or a string of one line, which may hold ``=`` as a file name may),
    or TOML text (a string of several lines: a scenario has one key a line)."""
    if config is None:
        return None, None
    if isinstance(config, Mapping):
        return None, scenario_toml(config)
    if isinstance(config, os.PathLike):
        return os.fspath(config), None
    if not isinstance(config, str):
        raise ScenarioError(f"config: give a path or a scenario's TOML text, got {config!r}")
    if "\n" in config:
        return None, config
    return config, None


def scenario_toml(scenario: Mapping[str, Any]) -> str:
    """A whole scenario given as a mapping, as the TOML text of its file: one key a line, its
    tables (``system``, ``perturbation``, ``solver``, ...) as inline tables."""
    if not isinstance(scenario, Mapping):
        raise ScenarioError(f"config: a scenario as a mapping of its keys, got {scenario!r}")
    return "".join(f"{json.dumps(str(k))} = {_toml(v, str(k))}\n" for k, v in scenario.items())


def system(
    manifold: str,
    p0: Sequence[float],
    target: Sequence[float],
    b: Union[str, Sequence[Sequence[str]]],
    W: str,
    V: Optional[Sequence[str]] = None,
    *,
    family: Optional[Mapping[str, Any]] = None,
    bad_point: Optional[Sequence[float]] = None,
    define: Optional[Mapping[str, str]] = None,
    constants: Optional[Mapping[str, float]] = None,
    display: Optional[Sequence[int]] = None,
    spread: Optional[float] = None,
    name: str = "custom",
    **scenario: Any,
) -> Dict[str, Any]:
    """A whole scenario of a system typed in expressions (``example = "custom"``), for
    ``config=`` of every call: the manifold from the catalogue (``"R3"``, ``"S3"``, ``"SO3"``,
    ``"T2"``, ``"S2 x R1"``), the start, target and bad point as values, ``b`` the plant's b_i
    (``"tangent"``, ``"body"`` on SO(3), or a list of r lists of N expressions of p1..pN), ``W``
    and the family ``V`` (V_1..V_m) as expressions, or ``family`` from the catalogue
    (``{"kind": "rotation", "gains": [0.5, -0.5], "axis": [0, 1, 0]}``). Every other keyword is a
    key of the scenario itself (``epsilon=0.2``, ``periods=[1, 2, 3, 4]``, ``perturbation={...}``).
    The same checks as a scenario file's refuse it with :class:`ScenarioError` when it is run."""
    table: Dict[str, Any] = {"manifold": manifold, "p0": list(p0), "target": list(target), "b": b, "W": W}
    for key, value in [("V", V), ("family", family), ("bad_point", bad_point), ("define", define), ("constants", constants), ("display", display), ("spread", spread)]:
        if value is not None:
            table[key] = value
    return {"name": name, "example": "custom", **scenario, "system": table}


def _scenario(scenario: Optional[str], config: Config) -> Dict[str, Any]:
    path, text = _config(config)
    if scenario is None and path is None and text is None:
        raise ScenarioError("scenario: name a scenario (see synseek.scenarios()) or give config= a file or TOML text")
    return {"scenario": scenario, "config": path, "config_text": text}


def _in_notebook() -> bool:
    shell = getattr(sys.modules.get("IPython"), "get_ipython", lambda: None)()
    return type(shell).__name__ == "ZMQInteractiveShell"


class _Bar:
    """A tqdm bar fed by ``callback(done, total)``."""

    def __init__(self, description: str) -> None:
        from tqdm.auto import tqdm  # type: ignore[import-untyped]

        self._bar: Any = None
        self._tqdm = tqdm
        self._description = description

    def __call__(self, done: int, total: int) -> None:
        if self._bar is None:
            self._bar = self._tqdm(total=total, desc=self._description, unit="run")
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _progress(progress: ProgressArg, description: str) -> Tuple[Optional[Callable[[int, int], Any]], Callable[[], None]]:
    """The callback for the extension, and what closes it."""
    if progress is False:
        return None, lambda: None
    if callable(progress):
        return progress, lambda: None
    if progress is None:
        try:
            import tqdm  # type: ignore[import-untyped]  # noqa: F401
        except ImportError:
            return None, lambda: None
        if not (sys.stderr.isatty() or _in_notebook()):
            return None, lambda: None
    bar = _Bar(description)
    return bar, bar.close


def _table(stream: Any) -> pa.Table:
    return pa.table(stream)


class RunResult:
    """One scenario's runs: ``summary`` (the summary JSON as a dict), ``arcs[controller]`` (each run's
    hybrid arc as a ``pyarrow.Table``: the columns and row convention of ``synseek export``, with the
    sidecar's JSON on the schema under :data:`ARC_METADATA`), and ``record`` (the recording written,
    if one was asked for)."""

    def __init__(self, summary: Dict[str, Any], arcs: Dict[str, pa.Table], record: Optional[Path]) -> None:
        self.summary = summary
        self.arcs = arcs
        self.record = record

    def sidecar(self, controller: str) -> Dict[str, Any]:
        """The sidecar of `controller`'s arc (units, meanings, convention), as ``export`` writes it."""
        meta = self.arcs[controller].schema.metadata or {}
        return dict(json.loads(meta[ARC_METADATA]))

    def to_pandas(self) -> "pandas.DataFrame":
        """Every arc in one DataFrame, a ``controller`` column first."""
        import pandas

        frames = []
        for controller, arc in self.arcs.items():
            frame = arc.to_pandas()
            frame.insert(0, "controller", controller)
            frames.append(frame)
        return pandas.concat(frames, ignore_index=True)

    def __repr__(self) -> str:
        verdicts = ", ".join(f"{r['controller']}: {'success' if r['success'] else 'failure'} ({r['termination']})" for r in self.summary["runs"])
        return f"<synseek.RunResult {self.summary['scenario']} seed {self.summary['seed']}: {verdicts}>"


class StudyResult:
    """A study: ``summary`` (its JSON as a dict, without the per-run rows) and ``table`` (one row per
    run, or per cell for the noise sweep, as the command line's CSV, as a ``pyarrow.Table``);
    ``runs`` is the noise sweep's per-run table (``None`` for the other studies). A shard of a
    Monte Carlo or a grid also keeps its whole result, which :func:`merge` takes."""

    def __init__(self, summary: Dict[str, Any], table: pa.Table, runs: Optional[pa.Table] = None, whole: Optional[str] = None) -> None:
        self.summary = summary
        self.table = table
        self.runs = runs
        self._whole = whole

    def to_pandas(self) -> "pandas.DataFrame":
        """The table as a DataFrame."""
        return self.table.to_pandas()

    def __repr__(self) -> str:
        return f"<synseek.StudyResult {self.summary.get('scenario')}: {self.table.num_rows} rows>"


def run(
    scenario: Optional[str] = None,
    *,
    controllers: Union[str, Sequence[str], None] = None,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    set: Overrides = None,
    config: Config = None,
    record: Union[str, "os.PathLike[str]", None] = None,
) -> RunResult:
    """Runs one scenario, every controller side by side (as ``synseek run``).

    ``record="x.rrd"`` also writes its recording, whole or not at all, as ``run`` does; it opens in
    the Rerun viewer and in ``rerun-sdk==0.36.3``.
    """
    path = None if record is None else os.fspath(record)
    summary, arcs = _call(
        "run",
        **_scenario(scenario, config), set=_sets(set), seed=_seed(seed), t_end=_t_end(t_end), controllers=_controllers(controllers), record=path
    )
    return RunResult(json.loads(summary), {c: _table(s) for c, s in arcs}, None if path is None else Path(path))


def _study(name: str, progress: ProgressArg, **kwargs: Any) -> StudyResult:
    """Study `name` of the extension with its progress shown as asked."""
    callback, close = _progress(progress, name.replace("_", "-"))
    try:
        out = _call(name, progress=callback, **kwargs)
    finally:
        close()
    summary, table = out[0], _table(out[1])
    if name == "sweep_noise":
        return StudyResult(json.loads(summary), table, _table(out[2]))
    if name == "monte_carlo":
        return StudyResult(json.loads(summary), table, whole=out[2])
    if name == "sweep_grid":
        return StudyResult(json.loads(summary), table, whole=summary)
    return StudyResult(json.loads(summary), table)


def monte_carlo(
    scenario: Optional[str],
    runs: int,
    *,
    controllers: Union[str, Sequence[str], None] = None,
    threads: Optional[int] = None,
    start: Optional[str] = None,
    shard: Optional[Tuple[int, int]] = None,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    set: Overrides = None,
    config: Config = None,
    progress: ProgressArg = None,
) -> StudyResult:
    """Success rates from `runs` initial states (``synseek sweep monte-carlo``), drawn from `start`
    (``"uniform"``, ``"ball:bad:0.2"``, ``"file:starts.parquet"``; default the scenario's): the
    scenario's controllers and the ablation unless `controllers` is given; results do not depend on
    `threads` (default: every core). ``shard=(k, n)`` runs the starts i with i mod n = k - 1;
    :func:`merge` of the n shards is the whole study, byte for byte."""
    return _study(
        "monte_carlo", progress, **_scenario(scenario, config), runs=_count("runs", runs) or 0, start=start, set=_sets(set), seed=_seed(seed),
        t_end=_t_end(t_end), controllers=_controllers(controllers), threads=_count("threads", threads), shard=shard,
    )


def merge(parts: Sequence[StudyResult]) -> StudyResult:
    """The shards of one Monte Carlo or grid study (``shard=(k, n)`` for k = 1..n, run anywhere)
    as the single call's result, byte for byte (``synseek sweep merge``): parts of different
    studies, a part twice or a part missing are refused with :class:`ScenarioError`."""
    wholes = []
    for k, p in enumerate(parts):
        whole = getattr(p, "_whole", None)
        if whole is None:
            raise ScenarioError(f"parts[{k}]: not a shard of a Monte Carlo or grid study (run it with shard=(k, n))")
        wholes.append(whole)
    summary, table, whole = _call("merge", wholes)
    return StudyResult(json.loads(summary), _table(table), whole=whole)


def _axis(key: str, values: Union[str, Sequence[Any]]) -> str:
    """One ``--vary`` axis: a range ``"START:STOP:STEP"`` (or ``"V1,V2"``) as it is, a sequence
    of values each written in TOML."""
    if isinstance(values, str):
        return f"{key}={values}"
    return f"{key}=" + ",".join(_toml(v, key) for v in values)


def sweep_grid(
    scenario: Optional[str],
    vary: Mapping[str, Union[str, Sequence[Any]]],
    *,
    seeds: Union[Sequence[int], range, None] = None,
    runs: Optional[int] = None,
    start: Optional[str] = None,
    controllers: Union[str, Sequence[str], None] = None,
    threads: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    set: Overrides = None,
    config: Config = None,
    progress: ProgressArg = None,
) -> StudyResult:
    """Where a method breaks as its parameters vary (``synseek sweep grid``): every cell of the
    cartesian product of `vary` (a key and its values, or a range ``"0.2:0.4:0.1"``), in each the
    runs of `seeds` or a Monte Carlo of `runs` starts (from `start`: ``"ball:bad:0.2"``, ...);
    ``table`` has one row per (cell, controller) as the CSV, ``summary`` the study with its
    fingerprint. ``shard=(k, n)`` runs the cells c with c mod n = k - 1."""
    return _study(
        "sweep_grid", progress, **_scenario(scenario, config), vary=[_axis(k, v) for k, v in vary.items()],
        seeds=None if seeds is None else [_seed(s) or 0 for s in seeds], runs=_count("runs", runs), start=start, set=_sets(set), seed=_seed(seed),
        t_end=_t_end(t_end), controllers=_controllers(controllers), threads=_count("threads", threads), shard=shard,
    )


def sweep_eps(
    scenario: Optional[str],
    factors: Sequence[float] = (1.0, 0.5, 0.25, 0.125),
    *,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    set: Overrides = None,
    config: Config = None,
    progress: ProgressArg = None,
) -> StudyResult:
    """The ES runs against the averaged runs as ε = f ε_paper shrinks (Theorem 2, ``synseek sweep
    eps``): one row per factor, and the fitted slope in the summary."""
    return _study(
        "sweep_eps", progress, **_scenario(scenario, config), factors=_numbers("factors", factors), set=_sets(set), seed=_seed(seed), t_end=_t_end(t_end)
    )


def sweep_noise(
    scenario: Optional[str],
    *,
    levels: Sequence[float] = (0.0, 0.02, 0.05, 0.1),
    deltas: Sequence[float] = (0.25, 0.05, 0.001),
    runs: int = 20,
    kind: str = "uniform",
    hold: Optional[float] = None,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    set: Overrides = None,
    config: Config = None,
    progress: ProgressArg = None,
) -> StudyResult:
    """The q-logic's hysteresis under measurement noise (``synseek sweep noise``): ``table`` has one
    row per (δ, level) cell as its CSV, ``runs`` one row per run."""
    return _study(
        "sweep_noise", progress, **_scenario(scenario, config), levels=_numbers("levels", levels), deltas=_numbers("deltas", deltas),
        runs=_count("runs", runs) or 0, kind=kind, hold=_seconds("hold", hold), set=_sets(set), seed=_seed(seed), t_end=_t_end(t_end),
    )


def _install_sigint_handler() -> None:
    """Counts Ctrl-C for the synseek calls that run in other threads than the main one (Python
    delivers SIGINT to the main thread only; see ``detached`` in the extension), then does what
    Python does (raise KeyboardInterrupt in the main thread). A handler of the user's own is left
    as it is."""
    if threading.current_thread() is not threading.main_thread():
        return
    try:
        previous = signal.getsignal(signal.SIGINT)
    except (ValueError, OSError):
        return
    if previous is not signal.default_int_handler:
        return

    def handler(signum: int, frame: Any) -> None:
        for module in {id(_synseek): _synseek, id(_backend): _backend}.values():
            count = getattr(module, "_sigint", None)
            if count is not None:
                count()
        signal.default_int_handler(signum, frame)

    signal.signal(signal.SIGINT, handler)


_install_sigint_handler()
