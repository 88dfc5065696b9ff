# The native module: the library crates as plain functions. The public API
# is bearing_sweep (__init__.py), which turns these JSON texts and Arrow
# streams into dicts and pyarrow tables.
from collections.abc import Callable
from typing import Any

__version__: str

class ArrowStream:
    """Record batches behind the Arrow C stream interface."""

    def __arrow_c_stream__(self, requested_schema: object | None = None) -> object: ...
    def __len__(self) -> int: ...

def simulate(
    kind: str, text: str, series: bool, channels: list[str] | None = None
) -> tuple[str, ArrowStream | None, ArrowStream, str, str, str]: ...
def sweep(
    kind: str,
    text: str,
    out: str,
    threads: int | None,
    resume: bool,
    force: bool,
    scratch: bool,
    progress: Callable[[int, int, int], Any] | None = None,
) -> str: ...
def plan(kind: str, text: str, threads: int) -> ArrowStream: ...
def read_results(path: str) -> ArrowStream: ...
def export_dataset(
    results: str,
    root: str,
    name: str | None,
    window: int | None,
    split_by: str | None,
    fractions: list[float],
    seed: int,
    series_dir: str | None,
) -> str: ...
def series_manifest(results: str, series_dir: str | None) -> ArrowStream: ...
def analyze(
    record: str,
    bearing: str,
    speed_rpm: float | None,
    fs: float | None,
    channel: str | None,
    band_hz: tuple[float, float] | None,
) -> str: ...
def fit(
    record: str,
    spec: str,
    channel: str | None,
    fs: float | None,
    band_hz: tuple[float, float] | None,
    tolerance: float,
    refine_points: int,
    refine_rounds: int,
    refine_starts: int,
    out: str | None,
    threads: int | None,
) -> str: ...
def catalogue() -> str: ...
def case_id(kind: str, text: str) -> str: ...
