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
import os
import sys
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
    "monte_carlo",
    "run",
    "scenarios",
    "sweep_eps",
    "sweep_noise",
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


def _toml(value: Any, key: str) -> str:
    """`value` as a TOML value (the right-hand side of ``--set key=value``)."""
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


def _seed(seed: Optional[int]) -> Optional[int]:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= SEED_MAX:
        raise ScenarioError(f"seed: must be an integer in 0..={SEED_MAX}, got {seed!r}")
    return seed


def _count(name: str, value: Optional[int]) -> Optional[int]:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ScenarioError(f"{name}: must be a non-negative integer, got {value!r}")
    return value


def _controllers(controllers: Union[str, Sequence[str], None]) -> Optional[List[str]]:
    if controllers is None:
        return None
    if isinstance(controllers, str):
        return [c.strip() for c in controllers.split(",")]
    return [str(c) for c in controllers]


def _config(config: Union[str, "os.PathLike[str]", None]) -> Tuple[Optional[str], Optional[str]]:
    """A path (``os.PathLike``, or a string without a newline or ``=``), or TOML text."""
    if config is None:
        return None, None
    if isinstance(config, os.PathLike):
        return os.fspath(config), None
    if "\n" in config or "=" in config:
        return None, config
    return config, None


def _scenario(scenario: Optional[str], config: Union[str, "os.PathLike[str]", None]) -> Dict[str, Any]:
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
    ``runs`` is the noise sweep's per-run table (``None`` for the other studies)."""

    def __init__(self, summary: Dict[str, Any], table: pa.Table, runs: Optional[pa.Table] = None) -> None:
        self.summary = summary
        self.table = table
        self.runs = runs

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
    config: Union[str, "os.PathLike[str]", None] = None,
    record: Union[str, "os.PathLike[str]", None] = None,
) -> RunResult:
    """Runs one scenario, every controller side by side (as ``synseek run``).

    ``record="x.rrd"`` also writes its recording, whole or not at all, as ``run`` does; it opens in
    the Rerun viewer and in ``rerun-sdk==0.36.3``.
    """
    path = None if record is None else os.fspath(record)
    summary, arcs = _call(
        "run",
        **_scenario(scenario, config), set=_sets(set), seed=_seed(seed), t_end=t_end, controllers=_controllers(controllers), record=path
    )
    return RunResult(json.loads(summary), {c: _table(s) for c, s in arcs}, None if path is None else Path(path))


def _study(name: str, progress: ProgressArg, **kwargs: Any) -> StudyResult:
    """Study `name` of the extension with its progress shown as asked."""
    callback, close = _progress(progress, name.replace("_", "-"))
    try:
        summary, *tables = _call(name, progress=callback, **kwargs)
    finally:
        close()
    return StudyResult(json.loads(summary), _table(tables[0]), _table(tables[1]) if len(tables) > 1 else None)


def monte_carlo(
    scenario: Optional[str],
    runs: int,
    *,
    controllers: Union[str, Sequence[str], None] = None,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    set: Overrides = None,
    config: Union[str, "os.PathLike[str]", None] = None,
    progress: ProgressArg = None,
) -> StudyResult:
    """Success rates from `runs` uniformly drawn initial states (``synseek sweep monte-carlo``): the
    scenario's controllers and the ablation unless `controllers` is given; results do not depend on
    `threads` (default: every core)."""
    return _study(
        "monte_carlo", progress, **_scenario(scenario, config), runs=_count("runs", runs) or 0, set=_sets(set), seed=_seed(seed),
        t_end=t_end, controllers=_controllers(controllers), threads=_count("threads", threads),
    )


def sweep_eps(
    scenario: Optional[str],
    factors: Sequence[float] = (1.0, 0.5, 0.25, 0.125),
    *,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    set: Overrides = None,
    config: Union[str, "os.PathLike[str]", None] = None,
    progress: ProgressArg = None,
) -> StudyResult:
    """The ES runs against the averaged runs as ε = f ε_paper shrinks (Theorem 2, ``synseek sweep
    eps``): one row per factor, and the fitted slope in the summary."""
    return _study(
        "sweep_eps", progress, **_scenario(scenario, config), factors=[float(f) for f in factors], set=_sets(set), seed=_seed(seed), t_end=t_end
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
    config: Union[str, "os.PathLike[str]", None] = None,
    progress: ProgressArg = None,
) -> StudyResult:
    """The q-logic's hysteresis under measurement noise (``synseek sweep noise``): ``table`` has one
    row per (δ, level) cell as its CSV, ``runs`` one row per run."""
    return _study(
        "sweep_noise", progress, **_scenario(scenario, config), levels=[float(x) for x in levels], deltas=[float(x) for x in deltas],
        runs=_count("runs", runs) or 0, kind=kind, hold=hold, set=_sets(set), seed=_seed(seed), t_end=t_end,
    )
