"""`export_dataset` and `series_manifest`: the CLI's data set and manifest
bit for bit, a grouped split that keeps groups whole, and a folder in the
way that is not an export of ours left alone."""

from __future__ import annotations

from pathlib import Path

import bearing_sweep as bs
import pyarrow.parquet as pq
import pytest
from conftest import assert_same_table, run_cli

SMOKE = "sweeps/smoke.toml"


@pytest.fixture(scope="module")
def smoke(tmp_path_factory) -> Path:
    """The smoke sweep's table, with its series (half its cases)."""
    out = tmp_path_factory.mktemp("smoke") / "smoke.parquet"
    bs.sweep(SMOKE, out=out, threads=2, progress=False)
    return out


def test_the_export_is_the_clis_and_splits_keep_conditions_whole(bearing, smoke, tmp_path):
    ours = bs.export_dataset(smoke, tmp_path / "py", split_by="condition", seed=3)
    assert Path(ours) == tmp_path / "py" / "smoke"
    cli = run_cli(
        bearing, "dataset", "export", str(smoke), "--out", str(tmp_path / "cli"),
        "--split-by", "condition", "--seed", "3",
    )
    assert cli.returncode == 0, cli.stderr
    for name in ["metadata.parquet", "signals/part-float64.parquet"]:
        assert_same_table(
            pq.read_table(Path(ours) / name), pq.read_table(tmp_path / "cli/smoke" / name), ignore=()
        )
    metadata = pq.read_table(Path(ours) / "metadata.parquet").to_pandas()
    assert len(metadata) == 7 * 2, "a signal per series file and channel"
    splits = metadata.groupby("sim_condition_id")["sim_split"].nunique()
    assert (splits == 1).all(), "no condition in two splits"


def test_the_manifest_is_the_clis(bearing, smoke, tmp_path):
    manifest = bs.series_manifest(smoke)
    assert manifest.num_rows == 7
    assert manifest.column_names[:3] == ["path", "name", "case_id"]
    out = tmp_path / "m.parquet"
    cli = run_cli(bearing, "dataset", "manifest", str(smoke), "--out", str(out))
    assert cli.returncode == 0, cli.stderr
    assert_same_table(manifest, pq.read_table(out), ignore=())


def test_a_folder_that_is_not_an_export_of_ours_is_left_alone(smoke, tmp_path):
    theirs = tmp_path / "smoke"
    theirs.mkdir()
    (theirs / "notes.txt").write_text("mine")
    with pytest.raises(bs.SweepError, match="not a data set exported by bearing-sweep"):
        bs.export_dataset(smoke, tmp_path)
    assert (theirs / "notes.txt").read_text() == "mine"
    with pytest.raises(ValueError, match="fractions"):
        bs.export_dataset(smoke, tmp_path, "other", split_by="condition", fractions=(0.5, 0.5))
    with pytest.raises(ValueError, match="one folder name"):
        bs.export_dataset(smoke, tmp_path, "../elsewhere")
