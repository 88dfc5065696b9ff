"""`simulate`: the report is `bearing simulate --json`, the series are
its `--series` file, and the case may be a path, TOML text or a dict."""

from __future__ import annotations

import json
from pathlib import Path

import bearing_sweep as bs
import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import assert_releases_the_gil, assert_same_table, run_cli

CASE = "sweeps/cases/cwru-6205-outer.toml"


def without_wall_time(report: dict) -> dict:
    report = json.loads(json.dumps(report))
    del report["solver"]["wall_s"]
    return report


def test_the_report_is_the_cli_json(bearing):
    result = bs.simulate(CASE)
    cli = run_cli(bearing, "simulate", CASE, "--json")
    assert cli.returncode == 0, cli.stderr
    assert without_wall_time(result.report) == without_wall_time(json.loads(cli.stdout))
    # The README's one-liner: the result reads as the report.
    assert result["envelope"]["peak_frequency_hz"] == result.report["envelope"]["peak_frequency_hz"]
    assert set(result) == set(result.report)
    assert result.series is None


def test_the_series_are_the_cli_series_file(bearing, tmp_path):
    channels = ["pedestal_y", "resonator_y_acceleration"]
    result = bs.simulate(CASE, series=True, channels=channels)
    path = tmp_path / "series.parquet"
    cli = run_cli(bearing, "simulate", CASE, "--series", str(path), "--channels", ",".join(channels))
    assert cli.returncode == 0, cli.stderr
    assert result.series.column_names == [
        "t_s",
        "pedestal_y_displacement",
        "pedestal_y_velocity",
        "pedestal_y_acceleration",
        "resonator_y_acceleration",
    ]
    assert_same_table(result.series, pq.read_table(path), ignore=())
    labels = json.loads(result.series.schema.metadata[b"bearing_sweep.labels"])
    assert labels == result.labels and labels["defect_kind"] == "outer"
    # numpy gets the engine's buffer as it is.
    t = result.series.column("t_s").chunk(0).to_numpy(zero_copy_only=True)
    assert t.dtype == np.float64 and t.size == result.report["samples"]
    # All 18 when none are named.
    assert bs.simulate(CASE, series=True).series.num_columns == 19


def test_the_envelope_spectrum_has_the_reported_peak():
    result = bs.simulate(CASE)
    spectrum = result.envelope_spectrum
    frequency = spectrum.column("frequency_hz").to_numpy()
    amplitude = spectrum.column("squared_envelope_m2_per_s4").to_numpy()
    searched = (frequency >= 20.0) & (frequency <= 500.0)
    peak = frequency[searched][np.argmax(amplitude[searched])]
    assert abs(peak - result["envelope"]["peak_frequency_hz"]) <= frequency[1]


def test_a_path_toml_text_and_a_dict_are_one_case():
    text = Path(CASE).read_text()
    from_path = bs.simulate(CASE)
    from_text = bs.simulate(text)
    assert from_text.case_id == from_path.case_id == bs.case_id(CASE)
    as_dict = from_path.case
    assert bs.case_id(as_dict) == from_path.case_id
    assert without_wall_time(bs.simulate(as_dict).report) == without_wall_time(from_path.report)
    short = {
        "bearing": {"name": "6205"},
        "operating": {"speed_rpm": 1797, "radial_load_n": 500},
        "defects": [{"kind": "inner", "width_mm": np.float64(0.5), "depth_mm": 0.1}],
        "simulation": {"record_s": 0.05, "settle_s": 0.01},
    }
    result = bs.simulate(short)
    assert result.labels["defect_kind"] == "inner" and result.labels["size_mm"] == 0.5


def test_an_acquisition_chain_is_a_dict_away():
    short = {
        "bearing": {"name": "6205"},
        "operating": {"speed_rpm": 1797, "radial_load_n": 500},
        "defects": [{"kind": "outer", "width_mm": 0.5, "depth_mm": 0.1}],
        "simulation": {"record_s": 0.05, "settle_s": 0.01, "sample_rate_hz": 12000},
    }
    plain = bs.simulate(short, series=True)
    chained = bs.simulate({**short, "acquisition": {"oversampling": 4}}, series=True)
    assert "acquisition" not in plain.report
    chain = chained["acquisition"]
    assert chain["oversampling"] == 4 and chain["internal_rate_hz"] == 48000
    assert chain["anti_alias"]["stopband_edge_hz"] == 6000 and chain["mounting"] is None
    # The same sample times, other values: what point samples folded in is gone.
    assert chained.series.column("t_s") == plain.series.column("t_s")
    assert chained.series.column("resonator_y_acceleration") != plain.series.column("resonator_y_acceleration")
    with pytest.raises(bs.CaseError, match="acquisition.oversampling"):
        bs.simulate({**short, "acquisition": {"oversampling": 32}})


def test_an_unknown_channel_is_named():
    with pytest.raises(ValueError, match="unknown series `pedestal_q`"):
        bs.simulate(CASE, channels=["pedestal_q"])


def test_simulate_releases_the_gil():
    # A record long enough to take a while.
    long = bs.simulate(CASE).case
    long["simulation"]["record_s"] = 10.0
    assert_releases_the_gil(lambda: bs.simulate(long))


def test_analyze_is_the_cli_analyze(bearing, tmp_path):
    short = {
        "bearing": {"name": "6205"},
        "operating": {"speed_rpm": 1797, "radial_load_n": 500, "slip": 0.02},
        "defects": [{"kind": "outer", "width_mm": 0.5, "depth_mm": 0.1}],
        "simulation": {"record_s": 1.0, "settle_s": 0.05, "sample_rate_hz": 20000},
        "noise": {"acceleration_rms_m_per_s2": 0.5},
    }
    record = tmp_path / "record.parquet"
    pq.write_table(bs.simulate(short, channels=["pedestal_y_acceleration"]).series, record)
    report = bs.analyze(record, "6205", 1797)
    cli = run_cli(bearing, "analyze", str(record), "--bearing", "6205", "--speed-rpm", "1797", "--json")
    assert cli.returncode == 0, cli.stderr
    assert report == json.loads(cli.stdout)
    assert abs(report["slip"]["found"] - 0.02) <= 0.002
    assert report["slip"]["from"] == "bpfo"
    with pytest.raises(ValueError, match="not in the catalogue"):
        bs.analyze(record, "6299x", 1797)
    bad = tmp_path / "bad.csv"
    bad.write_text("t_s,a\n0,1\n0.1,x\n")
    with pytest.raises(ValueError, match="line 3"):
        bs.analyze(bad, "6205", 1797)


def test_fit_is_the_cli_fit(bearing, tmp_path):
    def case(width_mm):
        return {
            "bearing": {"name": "6205"},
            "operating": {"speed_rpm": 1797, "radial_load_n": 500},
            "defects": [{"kind": "outer", "width_mm": width_mm, "depth_mm": 0.1}],
            "simulation": {"record_s": 0.2, "settle_s": 0.05, "sample_rate_hz": 20000},
            "noise": {"acceleration_rms_m_per_s2": 0.5},
        }

    record = tmp_path / "record.parquet"
    pq.write_table(bs.simulate(case(0.55), channels=["pedestal_y_acceleration"]).series, record)
    (tmp_path / "base.json").write_text(json.dumps(case(0.5)))
    spec = tmp_path / "fit.toml"
    spec.write_text(
        'base = "base.json"\n[[axes]]\npath = "defects[0].width_mm"\nvalues = [0.3, 0.5, 0.7]\n'
    )
    options = {"refine_points": 3, "refine_rounds": 2, "refine_starts": 1}
    result = bs.fit(record, spec, out=tmp_path / "fit.parquet", threads=2, **options)
    cli = run_cli(
        bearing, "fit", str(record), "--spec", str(spec), "--refine-points", "3",
        "--refine-rounds", "2", "--refine-starts", "1", "--json",
    )
    assert cli.returncode == 0, cli.stderr
    from_cli = json.loads(cli.stdout)
    assert from_cli.pop("table") is None
    assert result.pop("table") == str(tmp_path / "fit.parquet")
    assert result == from_cli
    width = result["best"]["parameters"]["defects[0].width_mm"]
    assert abs(width / 0.55 - 1) < 0.1, result
    table = pq.read_table(tmp_path / "fit.parquet")
    assert table.num_rows == result["cases"]
    assert min(table["score"].to_pylist()) == result["best"]["score"]
    with pytest.raises(ValueError, match="never over a file"):
        bs.fit(record, spec, out=tmp_path / "fit.parquet")
