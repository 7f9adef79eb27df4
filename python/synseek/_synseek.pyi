"""Type stubs of the Rust extension `synseek._synseek` (checked against it by mypy's stubtest)."""

from typing import Any, Callable, Optional, final

__all__ = ["ScenarioError", "__version__", "ArrowStream", "scenarios_json", "run", "library_run_seconds", "monte_carlo", "sweep_eps", "sweep_grid", "sweep_noise", "merge", "_sigint"]

__version__: str

class ScenarioError(ValueError): ...

@final
class ArrowStream:
    def __arrow_c_stream__(self, requested_schema: Optional[object] = None) -> object: ...
    def __len__(self) -> int: ...

def scenarios_json() -> str: ...
def run(
    scenario: Optional[str] = None,
    *,
    config: Optional[str] = None,
    config_text: Optional[str] = None,
    set: list[str] = ...,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    controllers: Optional[list[str]] = None,
    record: Optional[str] = None,
) -> tuple[str, list[tuple[str, ArrowStream]]]: ...
def library_run_seconds(scenario: str, repeats: int) -> list[float]: ...
def monte_carlo(
    scenario: Optional[str],
    runs: int,
    *,
    start: Optional[str] = None,
    config: Optional[str] = None,
    config_text: Optional[str] = None,
    set: list[str] = ...,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    controllers: Optional[list[str]] = None,
    threads: Optional[int] = None,
    shard: Optional[tuple[int, int]] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> tuple[str, ArrowStream, Optional[str]]: ...
def merge(parts: list[str]) -> tuple[str, ArrowStream, str]: ...
def sweep_grid(
    scenario: Optional[str],
    vary: list[str],
    *,
    seeds: Optional[list[int]] = None,
    runs: Optional[int] = None,
    start: Optional[str] = None,
    config: Optional[str] = None,
    config_text: Optional[str] = None,
    set: list[str] = ...,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    controllers: Optional[list[str]] = None,
    threads: Optional[int] = None,
    shard: Optional[tuple[int, int]] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> tuple[str, ArrowStream]: ...
def sweep_eps(
    scenario: Optional[str],
    factors: list[float],
    *,
    config: Optional[str] = None,
    config_text: Optional[str] = None,
    set: list[str] = ...,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> tuple[str, ArrowStream]: ...
def sweep_noise(
    scenario: Optional[str],
    *,
    levels: list[float],
    deltas: list[float],
    runs: int,
    kind: str = ...,
    hold: Optional[float] = None,
    config: Optional[str] = None,
    config_text: Optional[str] = None,
    set: list[str] = ...,
    seed: Optional[int] = None,
    t_end: Optional[float] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> tuple[str, ArrowStream, ArrowStream]: ...
def _sigint() -> None: ...
