"""Errors: the exception classes, and the file, line and field the CLI's
message names."""

from __future__ import annotations

import bearing_sweep as bs
import pytest
from conftest import run_cli

BAD_LOAD = 'bearing.name = "6205"\n[operating]\nspeed_rpm = 1797\nradial_load_n = -500\n'


def test_a_bad_case_file_names_file_line_and_field(bearing, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(BAD_LOAD)
    with pytest.raises(bs.CaseError) as caught:
        bs.simulate(path)
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.field) == (str(path), 4, "operating.radial_load_n")
    assert e.message == "a load must be zero or positive, got -500 N"
    cli = run_cli(bearing, "simulate", str(path))
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"error: {e}"


def test_case_text_has_lines_and_a_dict_has_fields():
    with pytest.raises(bs.CaseError) as caught:
        bs.case_id(BAD_LOAD)
    assert (caught.value.file, caught.value.line) == (None, 4)
    assert str(caught.value).startswith("line 4: operating.radial_load_n: ")
    case = {"bearing": {"name": "6205"}, "operating": {"speed_rpm": 1797, "radial_lod_n": 5}}
    with pytest.raises(bs.CaseError) as caught:
        bs.simulate(case)
    assert caught.value.field == "operating.radial_lod_n"
    assert caught.value.line is None


def test_a_bad_spec_names_its_field():
    # Text reads its base case relative to the current folder.
    spec = 'base = "sweeps/cases/cwru-6205-outer.toml"\n\n[[axes]]\npath = "operating.sped_rpm"\nvalues = [1]\n'
    with pytest.raises(bs.SpecError) as caught:
        bs.plan(spec)
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.field) == (None, 4, "axes[0].path")
    as_dict = {
        "base": {"bearing": {"name": "6205"}, "operating": {"speed_rpm": 1797, "radial_load_n": 500}},
        "axes": [{"path": "operating.speed_rpm", "values": [1000, "fast"]}],
    }
    with pytest.raises(bs.SpecError) as caught:
        bs.sweep(as_dict, progress=False)
    assert (caught.value.field, caught.value.line) == ("axes[0].values[1]", None)


def test_an_existing_table_is_neither_overwritten_nor_resumed_unasked(tmp_path):
    out = tmp_path / "t.parquet"
    out.write_bytes(b"not ours")
    spec = {
        "base": {"bearing": {"name": "6205"}, "operating": {"speed_rpm": 1797, "radial_load_n": 500},
                 "simulation": {"record_s": 0.02, "settle_s": 0.01}},
    }
    with pytest.raises(bs.SweepError, match="already exists: --resume continues it, --force starts over"):
        bs.sweep(spec, out=out, progress=False)
    assert out.read_bytes() == b"not ours"


def test_missing_files_and_wrong_types():
    with pytest.raises(OSError):
        bs.simulate("no/such/case.toml")
    with pytest.raises(OSError):
        bs.sweep("no/such/spec.toml", progress=False)
    with pytest.raises(TypeError, match="case must be a path, TOML text or a dict"):
        bs.simulate(42)
