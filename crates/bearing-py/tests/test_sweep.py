"""`sweep`, `plan`, `read_results`, `catalogue`: the CLI's tables bit for
bit, the GIL released, an interrupted sweep resumed without a duplicate."""

from __future__ import annotations

import _thread
import json
import os
import signal
import threading
import time
from pathlib import Path

import bearing_sweep as bs
import pyarrow.parquet as pq
import pytest
from conftest import assert_releases_the_gil, assert_same_table, run_cli

SMOKE = "sweeps/smoke.toml"


@pytest.fixture(scope="module")
def cli_smoke(bearing, tmp_path_factory) -> Path:
    """The smoke sweep's table, written by the CLI on 2 threads."""
    out = tmp_path_factory.mktemp("cli") / "smoke.parquet"
    cli = run_cli(bearing, "sweep", SMOKE, "--threads", "2", "--quiet", "--out", str(out))
    assert cli.returncode == 0, cli.stderr
    return out


def test_the_smoke_sweep_is_the_cli_table_bit_for_bit(cli_smoke, tmp_path):
    out = tmp_path / "smoke.parquet"
    table = bs.sweep(SMOKE, out=out, threads=2, progress=False)
    assert table.num_rows == 14
    assert set(table.column("status").to_pylist()) == {"ok"}
    assert_same_table(table, bs.read_results(cli_smoke))
    assert_same_table(bs.read_results(out), table, ignore=())
    # The labelled series files of half the cases, in the table's own
    # folder, each named in the table's series_file column.
    ours = sorted(f for f in table.column("series_file").to_pylist() if f is not None)
    theirs = sorted(f for f in bs.read_results(cli_smoke).column("series_file").to_pylist() if f is not None)
    assert ours == theirs and len(ours) == 7
    assert all(f.startswith("smoke.series/") for f in ours)
    assert sorted(p.name for p in (tmp_path / "smoke.series").glob("*.parquet")) == sorted(
        Path(f).name for f in ours
    )
    for name in ours:
        assert_same_table(pq.read_table(tmp_path / name), pq.read_table(cli_smoke.parent / name), ignore=())
    # A unit on every result column, the spec in the metadata.
    field = table.schema.field("pedestal_y_acceleration_rms_m_per_s2")
    assert field.metadata[b"unit"] == b"m/s^2"
    assert table.schema.metadata[b"bearing_sweep.spec_name"] == SMOKE.encode()


def test_the_plan_is_the_tables_cases_and_parameters(cli_smoke):
    planned = bs.plan(SMOKE)
    table = bs.read_results(cli_smoke)
    assert planned.column("case_id").equals(table.column("case_id"))
    parameters = [c for c in planned.column_names if c != "error"]
    # The same columns, types, units and values; a plan has no table metadata.
    theirs = table.select(parameters).replace_schema_metadata(None)
    assert_same_table(planned.select(parameters), theirs, ignore=())
    assert planned.column("error").null_count == 14
    # A case too wide for the bearing still is a case, with its reason.
    too_wide = Path(SMOKE).read_text().replace("values = [0.3, 0.6]", "values = [0.3, 60.0]")
    too_wide = too_wide.replace('base = "cases/', 'base = "sweeps/cases/')
    errors = [e for e in bs.plan(too_wide).column("error").to_pylist() if e]
    assert errors and all("width_mm" in e for e in errors), errors


def test_catalogue_is_the_cli_catalogue(bearing):
    cli = run_cli(bearing, "catalogue", "--json")
    assert cli.returncode == 0, cli.stderr
    assert bs.catalogue() == json.loads(cli.stdout)
    assert any(row["name"] == "6205" for row in bs.catalogue())


def short_spec(cases: int, record_s: float = 0.1) -> dict:
    """A sweep of `cases` healthy cases at as many speeds, without series."""
    return {
        "name": "python-tests",
        "base": {
            "bearing": {"name": "6205"},
            "operating": {"speed_rpm": 1797, "radial_load_n": 500},
            "simulation": {"record_s": record_s, "settle_s": 0.02},
        },
        "axes": [
            {"path": "operating.speed_rpm", "values": [1000 + 50 * i for i in range(cases)]}
        ],
    }


def test_a_sweep_without_out_returns_its_table_and_leaves_nothing(tmp_path, monkeypatch):
    before = set(os.listdir(tmp_path))
    monkeypatch.chdir(tmp_path)
    table = bs.sweep(short_spec(3), threads=1, progress=False)
    assert table.num_rows == 3 and set(os.listdir(tmp_path)) == before
    with pytest.raises(ValueError, match=r"\[series\] writes time series files"):
        bs.sweep(str(Path(__file__).resolve().parents[3] / SMOKE), progress=False)


def test_failed_cases_are_rows_and_a_warning():
    spec = short_spec(2)
    spec["axes"].append({"path": "operating.radial_load_n", "values": [500, -1]})
    with pytest.warns(RuntimeWarning, match="2 of 4 cases failed"):
        table = bs.sweep(spec, threads=1, progress=False)
    assert table.column("status").to_pylist().count("failed") == 2


def test_a_sweep_releases_the_gil():
    assert_releases_the_gil(
        lambda: bs.sweep(short_spec(6, record_s=4.0), threads=1, progress=False)
    )


@pytest.mark.parametrize("how", ["thread", "signal"])
def test_an_interrupted_sweep_keeps_what_finished_and_resumes(tmp_path, how):
    """`thread`: another thread raises KeyboardInterrupt in the main one
    while a progress callback runs there; `signal`: SIGINT arrives while
    the sweep waits, with no callback."""
    # Python raises KeyboardInterrupt only where SIGINT is not ignored, and
    # a shell starts background jobs with it ignored: handle it here.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        interrupt_and_resume(tmp_path, how)
    finally:
        signal.signal(signal.SIGINT, previous)


def interrupt_and_resume(tmp_path, how):
    cases = 12 if how == "thread" else 24
    spec = short_spec(cases, record_s=2.0)
    out = tmp_path / "cut.parquet"
    three_done = threading.Event()
    delivered = threading.Event()

    def progress(done, total, failed):
        # Called on the sweeping thread; waits for the interrupt once.
        if done >= 3 and not three_done.is_set():
            three_done.set()
            delivered.wait(10)

    def interrupter():
        if how == "thread":
            three_done.wait(60)
            _thread.interrupt_main()
            delivered.set()
        else:
            time.sleep(0.3)
            os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupter).start()
    with pytest.raises(KeyboardInterrupt) as caught:
        bs.sweep(spec, out=out, threads=1, progress=progress if how == "thread" else False)
    e = caught.value
    assert isinstance(e, bs.SweepInterrupted), e
    assert (3 if how == "thread" else 1) <= e.done < cases and e.total == cases, e
    assert not out.exists(), "no table before every case is done"
    assert e.parts == str(out) + ".parts" and "resume=True" in str(e)
    kept = {}
    for part in sorted(Path(e.parts).glob("part-*.parquet")):
        rows = pq.read_table(part)
        kept.update(zip(rows.column("case_id").to_pylist(), rows.column("wall_s").to_pylist()))
    assert len(kept) == e.done

    resumed_from = []
    table = bs.sweep(
        spec, out=out, threads=1, resume=True,
        progress=lambda done, total, failed: resumed_from.append(done),
    )
    assert resumed_from[0] >= e.done
    ids = table.column("case_id").to_pylist()
    assert len(ids) == len(set(ids)) == cases
    assert table.column("case_index").to_pylist() == list(range(cases))
    # The kept cases were not computed again: their wall times are theirs.
    wall = dict(zip(ids, table.column("wall_s").to_pylist()))
    assert all(wall[i] == kept[i] for i in kept)
    assert not Path(e.parts).exists()
    assert_same_table(table, bs.sweep(spec, threads=2, progress=False))
