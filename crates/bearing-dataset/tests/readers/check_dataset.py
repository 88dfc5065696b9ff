#!/usr/bin/env python3
"""Opens a `bearing dataset export` with the bearing-datasets package (its
reader, as a user of real CWRU data would) and checks it against the sweep
it came from.

    python3 check_dataset.py ROOT NAME --spec SPEC.toml --table TABLE.parquet
        [--expect-signals N] [--window SAMPLES] [--split-by COLUMN] [--csv DIR]
        [--mat DIR] [--manifest FILE]

- `bearing_datasets.open(NAME, root=ROOT)`: `metadata()` has every required
  column of `bearing_datasets.schema.REQUIRED` and passes the package's own
  `schema.validate()` (vocabularies, units, no nulls, severity levels);
- `with_signals()` returns every signal, each `n_samples` long and equal,
  bit for bit, to its samples in the series file it came from (the one the
  results table's `series_file` column names; a window: its slice of the
  record);
- the fault types and speeds are those of the spec's axes;
- with `--split-by`: every group of that column is in one split only, the
  windows of one case too, and each split has a group;
- with `--csv`: every CSV file read back by pandas equals its series file;
- with `--mat`: every MAT file read back by SciPy's `scipy.io.loadmat`
  holds `X###_DE_time` (the pedestal's vertical acceleration), one
  `X###_<series>_time` column per other series and `X###RPM` (### the
  case index), equal to its series file and the case's speed;
- with `--manifest`: the series manifest (Parquet and CSV) has a row per
  case of the export, with its label, speed and length.

Exits 0 when every check passes, 1 otherwise (each failure is printed).
Needs `pip install bearing-datasets pyarrow pandas numpy scipy`.
"""

import argparse
import os
import sys
import tomllib

import bearing_datasets as bd
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import scipy.io
from bearing_datasets.schema import REQUIRED, validate

FAULT_TYPE = {"none": "normal", "outer": "outer", "inner": "inner", "ball": "rolling_element"}

failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
    return ok


def axis_values(spec, path):
    for axis in spec.get("axes", []):
        if axis["path"] == path:
            return axis["values"]
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("root")
    parser.add_argument("name")
    parser.add_argument("--spec", required=True)
    parser.add_argument("--table", required=True, help="the results table the export came from")
    parser.add_argument("--expect-signals", type=int)
    parser.add_argument("--window", type=int)
    parser.add_argument("--split-by")
    parser.add_argument("--csv")
    parser.add_argument("--mat")
    parser.add_argument("--manifest")
    args = parser.parse_args()

    ds = bd.open(args.name, root=args.root)
    meta = ds.metadata()
    missing = [c for c in REQUIRED if c not in meta.columns]
    check(not missing, f"missing required columns {missing}")
    try:
        validate(meta, ds.manifest["columns"])
    except ValueError as e:
        check(False, f"bearing_datasets.schema.validate: {e}")
    if args.expect_signals is not None:
        check(len(meta) == args.expect_signals, f"{len(meta)} signals, expected {args.expect_signals}")
    check(ds.manifest["n_signals"] == len(meta), "manifest n_signals differs from the metadata")

    table = pq.read_table(args.table, columns=["case_index", "case_id", "series_file", "speed_rpm"]).to_pylist()
    series_file = {
        r["case_id"]: os.path.join(os.path.dirname(args.table), r["series_file"])
        for r in table
        if r["series_file"] is not None
    }
    case_row = {r["case_id"]: r for r in table}

    with_signals = ds.with_signals()
    check(len(with_signals) == len(meta), "with_signals() lost signals")
    series = {}
    for row in with_signals.itertuples():
        x = row.signal
        check(len(x) == row.n_samples, f"{row.signal_id}: {len(x)} samples, n_samples {row.n_samples}")
        if args.window:
            check(row.n_samples == args.window, f"{row.signal_id}: {row.n_samples} samples, window {args.window}")
        if row.sim_case_id not in series:
            series[row.sim_case_id] = pq.read_table(series_file[row.sim_case_id])
        record = series[row.sim_case_id].column(row.channel).to_numpy()
        start = row.sim_window * (args.window or 0)
        expected = record[start : start + row.n_samples]
        check(
            len(expected) == len(x) and np.array_equal(expected, x),
            f"{row.signal_id}: samples differ from {series_file[row.sim_case_id]}[{start}:]",
        )

    with open(args.spec, "rb") as f:
        spec = tomllib.load(f)
    kinds = axis_values(spec, "defects[0].kind")
    if kinds is not None:
        want = sorted(FAULT_TYPE[k] for k in kinds)
        got = sorted(meta["fault_type"].unique())
        check(got == want, f"fault types {got}, the spec's {want}")
    speeds = axis_values(spec, "operating.speed_rpm")
    if speeds is not None:
        got = sorted(meta["speed_rpm"].unique())
        check(got == sorted(float(s) for s in speeds), f"speeds {got}, the spec's {speeds}")
    check(
        (meta["fault_type"] == "normal").eq(meta["fault_size_mm"] == 0).all(),
        "a fault of size 0 or a healthy case with a size",
    )

    if args.split_by:
        groups = meta.groupby(args.split_by)["sim_split"].nunique()
        check((groups == 1).all(), f"groups of {args.split_by} in two splits: {list(groups[groups > 1].index)[:5]}")
        cases = meta.groupby("sim_case_id")["sim_split"].nunique()
        check((cases == 1).all(), "windows of one case in two splits")
        counts = meta.groupby("sim_split")[args.split_by].nunique().to_dict()
        check(set(counts) == {"train", "validation", "test"}, f"splits {counts}")
        print(f"split by {args.split_by}: groups per split {counts}")

    if args.csv:
        files = sorted(f for f in os.listdir(args.csv) if f.endswith(".csv"))
        check(len(files) == len(series) or not series, f"{len(files)} CSV files for {len(series)} cases")
        for name in files:
            frame = pd.read_csv(os.path.join(args.csv, name))
            case_id = name.removesuffix(".csv").rsplit("_", 1)[1]
            matches = [path for c, path in series_file.items() if c.startswith(case_id)]
            if not check(len(matches) == 1, f"{name}: no series file of case {case_id}"):
                continue
            table = pq.read_table(matches[0])
            for column in table.column_names:
                unit = table.schema.field(column).metadata[b"unit"].decode()
                suffix = {"s": "", "m/s^2": "_m_per_s2", "m/s": "_m_per_s", "m": "_m"}[unit]
                csv_column = column if column == "t_s" else column + suffix
                check(
                    csv_column in frame
                    and np.array_equal(frame[csv_column].to_numpy(), table.column(column).to_numpy()),
                    f"{name}: column {csv_column} differs from {matches[0]}",
                )
        print(f"{len(files)} CSV files equal their series files")

    if args.mat:
        files = sorted(f for f in os.listdir(args.mat) if f.endswith(".mat"))
        check(len(files) == len(series_file), f"{len(files)} MAT files for {len(series_file)} series files")
        for name in files:
            mat = scipy.io.loadmat(os.path.join(args.mat, name))
            case_id = name.removesuffix(".mat").rsplit("_", 1)[1]
            matches = [c for c in series_file if c.startswith(case_id)]
            if not check(len(matches) == 1, f"{name}: no series file of case {case_id}"):
                continue
            row = case_row[matches[0]]
            number = f"X{row['case_index']:03}"
            table = pq.read_table(series_file[matches[0]])
            want = {f"{number}RPM"}
            for column in table.column_names[1:]:
                sensor = "DE" if column == "pedestal_y_acceleration" else column
                variable = f"{number}_{sensor}_time"
                want.add(variable)
                values = table.column(column).to_numpy()
                check(
                    variable in mat
                    and mat[variable].shape == (len(values), 1)
                    and mat[variable].dtype == np.float64
                    and np.array_equal(mat[variable][:, 0], values),
                    f"{name}: {variable} differs from {column} of its series file",
                )
            rpm = mat.get(f"{number}RPM")
            check(rpm is not None and rpm.shape == (1, 1) and rpm[0, 0] == row["speed_rpm"],
                  f"{name}: {number}RPM is not the case's speed {row['speed_rpm']}")
            got = {k for k in mat if not k.startswith("__")}
            check(got == want, f"{name}: variables {sorted(got)}, expected {sorted(want)}")
        print(f"{len(files)} MAT files read by scipy.io.loadmat equal their series files")

    if args.manifest:
        parquet = pd.read_parquet(args.manifest)
        text = {c: str for c in parquet.columns if pd.api.types.is_string_dtype(parquet[c])}
        csv = pd.read_csv(args.manifest.removesuffix(".parquet") + ".csv", dtype=text)
        try:
            pd.testing.assert_frame_equal(parquet, csv, check_dtype=False)
        except AssertionError as e:
            check(False, f"the manifest's Parquet and CSV differ: {e}")
        cases = meta.drop_duplicates("sim_case_id").set_index("sim_case_id")
        check(sorted(parquet["case_id"]) == sorted(cases.index), "manifest cases differ from the export's")
        joined = parquet.merge(cases, left_on="case_id", right_index=True, suffixes=("", "_export"))
        check((joined["label"] == joined["native_label"]).all(), "manifest labels differ")
        check((joined["speed_rpm"] == joined["speed_rpm_export"]).all(), "manifest speeds differ")
        if not args.window:
            check((joined["n_samples"] == joined["n_samples_export"]).all(), "manifest lengths differ")
        print(f"manifest: {len(parquet)} series files")

    if failures:
        for f in failures:
            print("FAIL:", f, file=sys.stderr)
        return 1
    print(
        f"{args.name}: {len(meta)} signals of {meta['recording_id'].nunique()} recordings open with "
        f"bearing_datasets {bd.__version__}; lengths, samples, fault types and speeds check"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
