"""Rolling-bearing vibration simulation with localized defects, and sweeps
of such simulations, from Python.

The engine is the Rust library behind the ``bearing`` command: the same
case files (TOML, or a dict of the same structure), the same sweep specs,
the same results. Reports are dicts; tables are ``pyarrow.Table`` (numpy,
pandas and polars read their columns without a copy)::

    import bearing_sweep as bs

    result = bs.simulate("sweeps/cases/cwru-6205-outer.toml", series=True)
    result["envelope"]["peak_frequency_hz"]      # the --json report, a dict
    result.series["pedestal_y_acceleration"]     # a pyarrow column, SI units

    table = bs.sweep("sweeps/smoke.toml", out="results/smoke.parquet")
    table.to_pandas().pivot_table("pedestal_y_acceleration_rms_m_per_s2",
                                  index="defect_kind", columns="size_mm")

Functions: :func:`simulate`, :func:`sweep`, :func:`plan`,
:func:`read_results`, :func:`export_dataset`, :func:`series_manifest`,
:func:`analyze`, :func:`fit`, :func:`catalogue`, :func:`case_id`. Errors:
:class:`CaseError` and :class:`SpecError` (``ValueError``, with ``file``,
``line`` and ``field``), :class:`SimulationError`, :class:`SweepError`,
:class:`SweepInterrupted` (a ``KeyboardInterrupt``). The formats are the
repository's ``docs/case-format.md`` and ``docs/sweep-spec.md``.
"""

from __future__ import annotations

import json
import os
import tempfile
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, Union

import pyarrow as pa

from . import _native
from ._errors import (
    CaseError,
    SimulationError,
    SpecError,
    SweepError,
    SweepInterrupted,
)

__version__: str = _native.__version__

__all__ = [
    "CaseError",
    "Simulation",
    "SimulationError",
    "SpecError",
    "SweepError",
    "SweepInterrupted",
    "analyze",
    "case_id",
    "catalogue",
    "export_dataset",
    "fit",
    "plan",
    "read_results",
    "series_manifest",
    "simulate",
    "sweep",
]

# Union, not `|`: these run on Python 3.9.
PathLike = Union[str, "os.PathLike[str]"]
Source = Union[PathLike, Mapping[str, Any]]  # noqa: UP007
"""A case or a spec: a file path, TOML text (any string with a newline), or
a dict with the file's structure."""

ProgressCallback = Callable[[int, int, int], Any]


def _given(value: Source, what: str) -> tuple[str, str]:
    """``(kind, text)`` for the native module: a path, TOML text or a dict."""
    if isinstance(value, os.PathLike):
        return "path", os.fspath(value)
    if isinstance(value, str):
        return ("toml", value) if "\n" in value else ("path", value)
    if isinstance(value, Mapping):
        return "dict", json.dumps(value, default=_plain, allow_nan=False)
    raise TypeError(
        f"{what} must be a path, TOML text or a dict, not {type(value).__name__}"
    )


def _plain(value: Any) -> Any:
    """numpy scalars and paths inside a dict, as JSON takes them."""
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    item = getattr(value, "item", None)
    if callable(item):
        return item()
    raise TypeError(f"{type(value).__name__} is not a value a case or spec can hold")


def _table(stream: Any) -> pa.Table:
    """An Arrow stream from the native module as a table; the buffers are
    shared, not copied."""
    return pa.RecordBatchReader.from_stream(stream).read_all()


class Simulation(Mapping):
    """What :func:`simulate` returns: the report, and the series if asked.

    The object reads as the report dict (``result["envelope"]``), which is
    the ``bearing simulate --json`` object: SI units throughout.

    Attributes:
        report: that dict: ``model``, ``frequencies_hz`` (shaft, ftf, bpfo,
            bpfi, bsf), ``stiffness``, ``static``, ``channels`` (peak, rms,
            p2p, crest, kurtosis of each channel's displacement, velocity
            and acceleration), ``envelope``, ``samples``, ``solver`` and,
            for a case with ``[noise]``, ``noise``.
        series: the recorded time series as a ``pyarrow.Table`` (``t_s``
            and one column per series, e.g. ``pedestal_y_acceleration``,
            each with its unit in the field metadata; the case's labels and
            resolved case in the schema metadata), or None.
        envelope_spectrum: the engine's squared envelope spectrum of the
            resonator's acceleration in the report's band, a table of
            ``frequency_hz`` and ``squared_envelope_m2_per_s4``.
        case_id: the id a sweep gives this case (16 hex digits).
        labels: ``defect_kind``, ``size_mm`` and the operating point.
        case: the case as resolved: every field in user units, defaults and
            catalogue values filled in.
    """

    report: dict
    series: pa.Table | None
    envelope_spectrum: pa.Table
    case_id: str
    labels: dict
    case: dict

    def __init__(
        self,
        report: dict,
        series: pa.Table | None,
        envelope_spectrum: pa.Table,
        case_id: str,
        labels: dict,
        case: dict,
    ) -> None:
        self.report = report
        self.series = series
        self.envelope_spectrum = envelope_spectrum
        self.case_id = case_id
        self.labels = labels
        self.case = case

    def __getitem__(self, key: str) -> Any:
        return self.report[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.report)

    def __len__(self) -> int:
        return len(self.report)

    def __repr__(self) -> str:
        envelope = self.report["envelope"]
        series = "no series" if self.series is None else f"{self.series.num_rows} samples"
        return (
            f"<Simulation {self.case_id}: {self.labels.get('defect_kind')} "
            f"{self.labels.get('size_mm')} mm, envelope peak at "
            f"{envelope['peak_frequency_hz']:.2f} Hz, {series}>"
        )


def simulate(
    case: Source,
    *,
    series: bool = False,
    channels: Sequence[str] | None = None,
) -> Simulation:
    """Simulate one case, as ``bearing simulate --json`` does.

    Args:
        case: a case file path (``.toml``, or ``.json``), TOML text (any
            string with a newline in it) or a dict with the case file's
            structure (``{"bearing": {"name": "6205"}, "operating":
            {"speed_rpm": 1797, "radial_load_n": 500}, "defects": [{"kind":
            "outer", "width_mm": 0.5, "depth_mm": 0.1}]}``). Fields are in
            the units their names say; ``docs/case-format.md`` lists them.
        series: also return the recorded time series as a table.
        channels: the series to record (implies ``series=True``): a channel
            (``pedestal_x``, ``pedestal_y``, ``shaft_x``, ``shaft_y``,
            ``shaft_z``, ``resonator_y``) for its displacement, velocity and
            acceleration, or one series such as
            ``pedestal_y_acceleration``. All 18 when not given.

    Returns:
        A :class:`Simulation`: ``result["envelope"]["peak_frequency_hz"]``,
        ``result.series``, ``result.envelope_spectrum``.

    Raises:
        CaseError: the case is not valid (its ``file``, ``line`` and
            ``field`` say where).
        SimulationError: the case is valid but did not simulate.
        OSError: the case file cannot be read.

    The GIL is released while the case runs, so other Python threads go on.
    """
    kind, text = _given(case, "case")
    report, series_stream, spectrum, identity, labels, resolved = _native.simulate(
        kind, text, series, list(channels) if channels is not None else None
    )
    return Simulation(
        report=json.loads(report),
        series=None if series_stream is None else _table(series_stream),
        envelope_spectrum=_table(spectrum),
        case_id=identity,
        labels=json.loads(labels),
        case=json.loads(resolved),
    )


def sweep(
    spec: Source,
    *,
    out: PathLike | None = None,
    threads: int | None = None,
    resume: bool = False,
    force: bool = False,
    progress: bool | ProgressCallback = True,
) -> pa.Table:
    """Run a sweep spec and return its results table, as ``bearing sweep``.

    Args:
        spec: a spec file path, TOML text (any string with a newline) or a
            dict with the spec's structure (``docs/sweep-spec.md``). A base
            case named by path (``base = "cases/x.toml"``) is read relative
            to the spec file, or to the current folder for text and dicts.
        out: where to write the table (Parquet), with the command's rules:
            rows reach disk in batches as cases finish, the table is written
            whole at the end, and an existing table is never overwritten
            unless ``resume`` or ``force`` says what to do with it. Without
            ``out`` the table is only returned (a spec with ``[series]``
            needs ``out``: the series files go beside the table).
        threads: worker threads; every core by default.
        resume: continue the sweep in ``out`` (after an interruption, a
            crash or ``kill -9``): cases on disk are neither computed nor
            written again.
        force: delete an existing ``out`` (and its ``.parts``) and start
            over.
        progress: a progress bar (tqdm's, in a terminal or a notebook, when
            tqdm is installed; nothing otherwise); False for none; or a
            function ``progress(done, total, failed)`` called as cases
            finish.

    Returns:
        The table: one row per case in plan order, ``case_index``,
        ``case_id``, ``status`` (``ok`` or ``failed``), ``error``, the labels
        ``defect_kind`` and ``size_mm``, every parameter in user units, the
        result columns in SI units (each column's unit in its field
        metadata) and ``wall_s``. A case that fails is a ``failed`` row, and
        a ``RuntimeWarning`` says how many there are.

    Raises:
        SpecError: the spec (or its base case) is not valid.
        SweepError: ``out`` exists and neither ``resume`` nor ``force`` is
            set, it was written by another spec, or another run is writing
            it.
        SweepInterrupted: Ctrl-C (a ``KeyboardInterrupt``): the cases that
            were running finished; with ``out`` they are kept for
            ``resume=True``.

    The GIL is released while the sweep runs.
    """
    kind, text = _given(spec, "spec")
    if out is None and (resume or force):
        raise ValueError("resume= and force= are about a table on disk: give out= too")
    callback, close = _progress(progress)
    try:
        if out is not None:
            path = os.fspath(out)
            summary = _run(kind, text, path, threads, resume, force, callback, False)
            table = read_results(path)
        else:
            with tempfile.TemporaryDirectory(prefix="bearing-sweep-") as scratch:
                path = os.path.join(scratch, "sweep.parquet")
                summary = _run(kind, text, path, threads, False, False, callback, True)
                table = read_results(path)
    finally:
        close()
    if summary["failed"]:
        first = summary["failures"][0] if summary["failures"] else ("", "")
        warnings.warn(
            f"{summary['failed']} of {summary['rows']} cases failed (status "
            f"'failed'; the error column says why), e.g. {first[0]}: {first[1]}",
            RuntimeWarning,
            stacklevel=2,
        )
    return table


def _run(
    kind: str,
    text: str,
    path: str,
    threads: int | None,
    resume: bool,
    force: bool,
    callback: ProgressCallback | None,
    scratch: bool,
) -> dict:
    try:
        return json.loads(
            _native.sweep(kind, text, path, threads, resume, force, scratch, callback)
        )
    except SweepInterrupted as interrupted:
        if scratch:
            raise SweepInterrupted(
                f"sweep interrupted after {interrupted.done} of {interrupted.total} "
                "cases; nothing is kept without out=",
                parts=None,
                done=interrupted.done,
                total=interrupted.total,
            ) from None
        raise SweepInterrupted(
            f"sweep interrupted: {interrupted.done} of {interrupted.total} cases "
            f"are kept in {interrupted.parts}; the same call with resume=True "
            "computes the rest",
            parts=interrupted.parts,
            done=interrupted.done,
            total=interrupted.total,
        ) from None


def _progress(
    progress: bool | ProgressCallback,
) -> tuple[ProgressCallback | None, Callable[[], None]]:
    """The callback for the native sweep, and what closes it."""
    if callable(progress):
        return progress, lambda: None
    if not progress:
        return None, lambda: None
    try:
        # A notebook without ipywidgets gets tqdm's text bar, not a warning.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            from tqdm.auto import tqdm
    except ImportError:
        return None, lambda: None
    bars: list = []

    def update(done: int, total: int, failed: int) -> None:
        if not bars:
            bars.append(tqdm(total=total, initial=done, unit="case", desc="sweep"))
        bar = bars[0]
        bar.set_postfix(failed=failed, refresh=False)
        bar.update(done - bar.n)

    def close() -> None:
        if bars:
            bars[0].close()

    return update, close


def plan(spec: Source, *, threads: int | None = None) -> pa.Table:
    """The cases a sweep would run, as ``bearing sweep --dry-run`` lists them.

    Args:
        spec: as for :func:`sweep`.
        threads: threads to resolve the cases on; every core by default.

    Returns:
        One row per case in plan order: ``case_index``, ``case_id``,
        ``defect_kind``, ``size_mm`` and every parameter in user units (the
        columns of the results table before its results, so the two join
        on ``case_id``), and ``error``: why the case does not resolve (it
        would be a ``failed`` row), null when it does.

    Raises:
        SpecError: the spec is not valid.
    """
    kind, text = _given(spec, "spec")
    return _table(_native.plan(kind, text, threads or os.cpu_count() or 1))


def read_results(path: PathLike) -> pa.Table:
    """Read a results table (or a series file) written by :func:`sweep` or
    ``bearing sweep``, with its metadata (the spec, its hash, the tool's
    version) in ``table.schema.metadata`` and each column's unit in its
    field metadata."""
    return _table(_native.read_results(os.fspath(path)))


def export_dataset(
    results: PathLike,
    root: PathLike,
    name: str | None = None,
    *,
    window: int | None = None,
    split_by: str | None = None,
    fractions: Sequence[float] = (0.7, 0.15, 0.15),
    seed: int = 0,
    series_dir: PathLike | None = None,
) -> str:
    """Write a sweep's labelled series as a data set in the bearing-datasets
    layout, as ``bearing dataset export`` does: ``root/name/`` with
    ``manifest.json``, ``metadata.parquet`` and
    ``signals/part-float64.parquet``, which
    ``bearing_datasets.open(name, root=root)`` opens beside real data.

    Args:
        results: the sweep's results table (its spec had ``[series]``).
        root: the data sets' root folder.
        name: the data set's name (one folder name); the spec's by default.
        window: cut each record into non-overlapping windows of this many
            samples, each window a recording.
        split_by: assign train / validation / test by whole groups:
            ``condition``, ``replicate``, ``bearing``, ``operating``,
            ``recording`` or a metadata column, so no group is in two
            splits.
        fractions: train, validation and test fractions of the groups.
        seed: the split's seed.
        series_dir: the series folder, if it moved from where the table
            says.

    Returns:
        The data set's folder.

    Raises:
        ValueError: a bad option (fractions, grouping, name).
        SweepError: the table or a series file is not what it should be, or
            ``root/name`` exists and is not a data set exported by
            bearing-sweep (it is never replaced then).
        OSError: a file cannot be read or written.
    """
    if len(fractions) != 3:
        raise ValueError("fractions: give three, train, validation, test")
    written = _native.export_dataset(
        os.fspath(results),
        os.fspath(root),
        name,
        window,
        split_by,
        [float(f) for f in fractions],
        seed,
        None if series_dir is None else os.fspath(series_dir),
    )
    return json.loads(written)["dir"]


def series_manifest(results: PathLike, *, series_dir: PathLike | None = None) -> pa.Table:
    """The manifest of a sweep's series files, as ``bearing dataset
    manifest`` writes it: one row per series file with its path (relative
    to the table's folder), readable name, ``case_id``, label, defect size,
    speed, loads, bearing, sample rate, length, characteristic frequencies
    and replicate."""
    return _table(
        _native.series_manifest(
            os.fspath(results), None if series_dir is None else os.fspath(series_dir)
        )
    )


def analyze(
    record: PathLike,
    bearing: str,
    speed_rpm: float | None = None,
    *,
    fs: float | None = None,
    channel: str | None = None,
    band_hz: tuple[float, float] | None = None,
) -> dict:
    """Analyse a measured or simulated record, as ``bearing analyze
    --json`` does: statistics, the fast kurtogram's most impulsive band
    (or ``band_hz``), the squared envelope spectrum's fault lines found
    where slip has moved them, the slip, and with a
    ``shaft_speed_rad_per_s`` column the envelope in shaft orders.

    Args:
        record: a Parquet file (a series file, or any table of float
            columns) or a CSV file with a header row.
        bearing: a catalogue name (:func:`catalogue`).
        speed_rpm: the shaft speed; a record with a speed column gives its
            own mean.
        fs: the sample rate (Hz) of a record without a ``t_s`` column.
        channel: the column to analyse; the only signal, or the pedestal's
            vertical acceleration, by default.
        band_hz: the envelope band ``(low, high)`` in Hz.

    Returns:
        The report as a dict (the repository's ``docs/analyze.md``).

    Raises:
        ValueError: a bad option, or a record that is not what it should be
            (the message names the file, the line and the column).
        OSError: the file cannot be read.
    """
    return json.loads(
        _native.analyze(
            os.fspath(record),
            bearing,
            None if speed_rpm is None else float(speed_rpm),
            None if fs is None else float(fs),
            channel,
            None if band_hz is None else (float(band_hz[0]), float(band_hz[1])),
        )
    )


def fit(
    record: PathLike,
    spec: PathLike,
    *,
    channel: str | None = None,
    fs: float | None = None,
    band_hz: tuple[float, float] | None = None,
    tolerance: float = 0.5,
    refine_points: int = 5,
    refine_rounds: int = 3,
    refine_starts: int = 3,
    out: PathLike | None = None,
    threads: int | None = None,
) -> dict:
    """Fit the model to a record, as ``bearing fit --json`` does: the
    spec's sweep, each case scored by the distance between its features
    and the record's (level, kurtosis, fault lines, the spectrum's shape
    in twelfth-octave bands), refined around the best cases, with the
    spread of the cases within ``tolerance`` of the best score.

    Args:
        record: the record, as :func:`analyze` reads it.
        spec: a sweep spec file whose axes are the parameters to fit.
        channel: the record's column; the cases record the same series.
        fs: the sample rate (Hz) of a record without a ``t_s`` column.
        band_hz: the envelope band ``(low, high)`` in Hz; the record's
            kurtogram's by default.
        tolerance: the score difference that makes the uncertainty.
        refine_points: values of each swept axis in a refining sweep.
        refine_rounds: refining sweeps at most from each start.
        refine_starts: the best first-sweep cases refined on their own.
        out: write the scored table here (a new Parquet file).
        threads: worker threads; every core by default.

    Returns:
        The result as a dict (the repository's ``docs/fit.md``).

    Raises:
        ValueError: a bad option or spec, or a record that is not what it
            should be.
        OSError: the record cannot be read.
    """
    return json.loads(
        _native.fit(
            os.fspath(record),
            os.fspath(spec),
            channel,
            None if fs is None else float(fs),
            None if band_hz is None else (float(band_hz[0]), float(band_hz[1])),
            float(tolerance),
            int(refine_points),
            int(refine_rounds),
            int(refine_starts),
            None if out is None else os.fspath(out),
            threads,
        )
    )


def catalogue() -> list:
    """The bearings known by name, as ``bearing catalogue --json``: one dict
    per bearing with ``name``, ``source``, ``is_estimate``, ``ball_count``,
    ``ball_diameter_mm``, ``pitch_diameter_mm``, ``contact_angle_deg`` and
    ``orders`` (ftf, bpfo, bpfi, bsf as multiples of the shaft frequency)."""
    return json.loads(_native.catalogue())


def case_id(case: Source) -> str:
    """The ``case_id`` a sweep gives this case: 16 hex digits that depend only
    on the case as resolved (two spellings of one case share it), so a case
    can be found in any table.

    Raises:
        CaseError: the case is not valid.
    """
    kind, text = _given(case, "case")
    return _native.case_id(kind, text)
