#!/usr/bin/env python3
"""Reads a bearing-sweep results table with real clients, pyarrow, DuckDB,
pandas and polars, and checks what docs/sweep-spec.md promises about it:
its columns, metadata, statuses and ids, and that every physical column
says its unit in its name (`pedestal_y_acceleration_rms_m_per_s2`), the
name each client shows.

    python3 check_table.py TABLE.parquet [--expect-rows N] [--expect-failed N]
                           [--series [--expect-series N]]

With `--series`, the series files the table's `series_file` column names
(relative to the table's folder) are read back too.

Exits 0 when every check passes, 1 otherwise (each failure is printed).
Needs `pip install pyarrow duckdb pandas polars`.
"""

import argparse
import json
import math
import os
import sys

import duckdb
import pandas
import polars
import pyarrow
import pyarrow.parquet as pq

CHANNELS = ["shaft_x", "shaft_y", "shaft_z", "pedestal_x", "pedestal_y", "resonator_y"]
# Each quantity with the suffix of its SI unit: peak, rms and p2p carry it,
# crest factor and kurtosis are dimensionless.
QUANTITIES = {"displacement": "_m", "velocity": "_m_per_s", "acceleration": "_m_per_s2"}
STATS = {"peak": True, "rms": True, "p2p": True, "crest": False, "kurtosis": False}
STAT_COLUMNS = [
    f"{c}_{q}_{s}" + (suffix if has_unit else "")
    for c in CHANNELS
    for q, suffix in QUANTITIES.items()
    for s, has_unit in STATS.items()
]
RESULT_COLUMNS = STAT_COLUMNS + [
    "envelope_peak_frequency_hz", "envelope_median_m2_per_s4", "envelope_ftf_m2_per_s4",
    "envelope_bpfo_m2_per_s4", "envelope_bpfi_m2_per_s4", "envelope_bsf_m2_per_s4",
    "envelope_bsf2_m2_per_s4", "shaft_hz", "ftf_hz", "bpfo_hz", "bpfi_hz", "bsf_hz",
    "static_max_ball_load_n",
]
# How a column in each unit (its `unit` field metadata) ends its name: an
# outside transcription of bearing_case::units.
SUFFIX = {
    "m": "m", "mm": "mm", "um": "um", "deg": "deg", "rpm": "rpm", "GPa": "gpa",
    "kg": "kg", "N": "n", "N/m": "n_per_m", "N s/m": "ns_per_m", "N/m^1.5": "n_per_m1_5",
    "s": "s", "Hz": "hz", "m/s": "m_per_s", "m/s^2": "m_per_s2", "m^2/s^4": "m2_per_s4",
    "dB": "db", "order": "order",
}
# Columns every client must show by these names: the unit is in the name.
NAMED_WITH_UNITS = [
    "pedestal_y_acceleration_rms_m_per_s2", "pedestal_y_velocity_peak_m_per_s",
    "shaft_x_displacement_p2p_m", "envelope_bpfo_m2_per_s4", "bpfo_hz", "speed_rpm",
    "radial_load_n", "clearance_um", "size_mm", "wall_s",
]
DIMENSIONLESS = ["pedestal_y_acceleration_kurtosis", "pedestal_y_acceleration_crest"]
RMS = "pedestal_y_acceleration_rms_m_per_s2"
WITHOUT_UNITS = ["pedestal_y_acceleration_rms", "envelope_bpfo"]
REQUIRED = [
    "case_index", "case_id", "status", "error", "defect_kind", "size_mm", "model",
    "bearing_name", "speed_rpm", "radial_load_n", "axial_load_n", "defect0_kind",
    "solver_steps", "solver_rejected_steps", "solver_rhs_evals", "wall_s",
] + RESULT_COLUMNS
METADATA = [
    "bearing_sweep.spec", "bearing_sweep.spec_sha256", "bearing_sweep.version",
    "bearing_sweep.model", "bearing_sweep.plan_cases", "bearing_sweep.shard",
]

failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
    return ok


def with_pyarrow(path, args):
    table = pq.read_table(path)
    names = set(table.schema.names)
    for name in REQUIRED:
        check(name in names, f"pyarrow: column {name} is missing")
    metadata = {k.decode(): v.decode() for k, v in (pq.read_metadata(path).metadata or {}).items()}
    schema_metadata = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
    for key in METADATA:
        check(key in metadata, f"pyarrow: file metadata {key} is missing")
        check(key in schema_metadata, f"pyarrow: schema metadata {key} is missing")
    check(
        RMS in names and table.schema.field(RMS).metadata.get(b"unit") == b"m/s^2",
        f"pyarrow: {RMS} has no unit m/s^2",
    )
    check_units_in_names(table.schema)
    rows = table.to_pylist()
    if args.expect_rows is not None:
        check(len(rows) == args.expect_rows, f"pyarrow: {len(rows)} rows, expected {args.expect_rows}")
    ids = [r["case_id"] for r in rows]
    check(len(set(ids)) == len(ids), "pyarrow: duplicate case_id")
    check(all(len(i) == 16 and all(c in "0123456789abcdef" for c in i) for i in ids),
          "pyarrow: a case_id is not 16 hex digits")
    index = [r["case_index"] for r in rows]
    check(index == sorted(set(index)), "pyarrow: rows are not sorted by a unique case_index")
    statuses = {r["status"] for r in rows}
    check(statuses <= {"ok", "failed"}, f"pyarrow: unexpected status values {statuses - {'ok', 'failed'}}")
    failed = 0
    for r in rows:
        if r["status"] == "ok":
            check(r["error"] is None, f"pyarrow: ok case {r['case_id']} has an error")
            for name in RESULT_COLUMNS:
                v = r.get(name)
                if not check(v is not None and math.isfinite(v),
                             f"pyarrow: ok case {r['case_id']}: {name} = {v} is not finite"):
                    break
            check(r["solver_steps"] > 0, f"pyarrow: ok case {r['case_id']} took no step")
        else:
            failed += 1
            check(bool(r["error"]), f"pyarrow: failed case {r['case_id']} has no message")
            check(r.get(RMS) is None,
                  f"pyarrow: failed case {r['case_id']} has statistics")
    if args.expect_failed is not None:
        check(failed == args.expect_failed, f"pyarrow: {failed} failed rows, expected {args.expect_failed}")
    return len(rows), failed, metadata


def with_duckdb(path, rows, failed):
    con = duckdb.connect()
    quoted = path.replace("'", "''")
    con.execute(f"CREATE VIEW t AS SELECT * FROM read_parquet('{quoted}')")
    n, distinct, ok, bad = con.execute(
        "SELECT count(*), count(DISTINCT case_id), count(*) FILTER (status = 'ok'),"
        " count(*) FILTER (status NOT IN ('ok', 'failed')) FROM t"
    ).fetchone()
    check(n == rows, f"duckdb: {n} rows, pyarrow read {rows}")
    check(distinct == n, f"duckdb: {n - distinct} duplicate case ids")
    check(ok == rows - failed, f"duckdb: {ok} ok rows, pyarrow counted {rows - failed}")
    check(bad == 0, f"duckdb: {bad} rows with an unknown status")
    present = {row[0] for row in con.execute("DESCRIBE t").fetchall()}
    not_finite = " OR ".join(
        f"NOT isfinite({c}) OR {c} IS NULL" for c in RESULT_COLUMNS if c in present
    ) or "false"
    (count,) = con.execute(f"SELECT count(*) FROM t WHERE status = 'ok' AND ({not_finite})").fetchone()
    check(count == 0, f"duckdb: {count} ok rows with a null or non-finite result")
    names = [row[0] for row in con.execute("DESCRIBE t").fetchall()]
    check_client_names("duckdb", names)
    if RMS in names:
        (mean,) = con.execute(f"SELECT avg({RMS}) FROM t WHERE status = 'ok'").fetchone()
        check(ok == 0 or (mean is not None and mean > 0), f"duckdb: mean {RMS} = {mean}")
    keys = {
        k.decode() if isinstance(k, bytes) else k
        for (k,) in con.execute("SELECT key FROM parquet_kv_metadata(?)", [path]).fetchall()
    }
    check("bearing_sweep.spec_sha256" in keys, "duckdb: no bearing_sweep.spec_sha256 metadata")
    by_kind = con.execute(
        "SELECT defect_kind, count(*) FROM t WHERE status = 'ok' GROUP BY defect_kind ORDER BY 1"
    ).fetchall()
    return by_kind


def check_units_in_names(schema):
    """Every column with a physical unit ends its name with the unit's
    suffix; every float column has a unit (`1` when dimensionless)."""
    for field in schema:
        unit = (field.metadata or {}).get(b"unit", b"").decode()
        if pyarrow.types.is_floating(field.type):
            check(unit != "", f"pyarrow: float column {field.name} has no unit metadata")
        if unit in ("", "1"):
            continue
        suffix = SUFFIX.get(unit)
        if check(suffix is not None, f"pyarrow: {field.name}: unknown unit {unit!r}"):
            check(field.name.endswith("_" + suffix),
                  f"pyarrow: {field.name} is in {unit} but its name does not end with _{suffix}")


def check_client_names(client, names):
    """The columns a client shows name their units."""
    for name in NAMED_WITH_UNITS + DIMENSIONLESS:
        check(name in names, f"{client}: no column {name}")
    for name in WITHOUT_UNITS:
        check(name not in names, f"{client}: a column {name} without its unit")


def with_pandas_and_polars(path):
    frame = pandas.read_parquet(path)
    check_client_names("pandas", list(frame.columns))
    check(RMS in frame.columns and frame[RMS].dtype.kind == "f",
          f"pandas: {RMS} is not a float column")
    table = polars.read_parquet(path)
    check_client_names("polars", table.columns)
    check(table.height == len(frame), f"polars: {table.height} rows, pandas read {len(frame)}")


def check_series(path, expected, spec_sha256):
    """The series file of every row that names one in `series_file`."""
    table = pq.read_table(path, columns=["case_id", "series_file"])
    folder = os.path.dirname(path)
    named = [(c, f) for c, f in zip(table.column("case_id").to_pylist(),
                                    table.column("series_file").to_pylist()) if f is not None]
    if expected is not None:
        check(len(named) == expected, f"series: {len(named)} rows name a series file, expected {expected}")
    for case_id, relative in named:
        name = os.path.basename(relative)
        if not check(os.path.exists(os.path.join(folder, relative)), f"series: {relative} does not exist"):
            continue
        short_id = name.removesuffix(".parquet").rsplit("-", 1)[-1]
        check(name.endswith(".parquet") and len(short_id) >= 8 and case_id.startswith(short_id),
              f"series: {name} does not end with the start of its case id {case_id}")
        series = pq.read_table(os.path.join(folder, relative))
        metadata = {k.decode(): v.decode() for k, v in (series.schema.metadata or {}).items()}
        check(metadata.get("bearing_sweep.case_id") == case_id,
              f"series: {name}: case_id metadata is not its row's {case_id}")
        labels = json.loads(metadata.get("bearing_sweep.labels", "{}"))
        for key in ["defect_kind", "size_mm", "speed_rpm", "radial_load_n", "axial_load_n"]:
            check(key in labels, f"series: {name}: label {key} is missing")
        check(name.startswith(labels.get("defect_kind", "?") + "-"),
              f"series: {name} does not start with its defect kind")
        check(metadata.get("bearing_sweep.spec_sha256") == spec_sha256,
              f"series: {name}: written by another spec")
        check(series.schema.names[0] == "t_s" and series.num_columns > 1 and series.num_rows > 0,
              f"series: {name}: expected t_s and at least one series")
    return len(named)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table")
    parser.add_argument("--expect-rows", type=int)
    parser.add_argument("--expect-failed", type=int)
    parser.add_argument("--series", action="store_true",
                        help="read the series files its series_file column names")
    parser.add_argument("--expect-series", type=int)
    args = parser.parse_args()
    rows, failed, metadata = with_pyarrow(args.table, args)
    by_kind = with_duckdb(args.table, rows, failed)
    with_pandas_and_polars(args.table)
    series = None
    if args.series:
        series = check_series(args.table, args.expect_series, metadata.get("bearing_sweep.spec_sha256"))
    for message in failures:
        print(f"FAIL {message}", file=sys.stderr)
    if failures:
        return 1
    kinds = ", ".join(f"{k}: {n}" for k, n in by_kind)
    extra = f", {series} series files" if series is not None else ""
    print(f"ok: {args.table}: {rows} rows ({failed} failed; ok by defect kind {kinds}){extra}; "
          f"read by pyarrow {pyarrow.__version__}, duckdb {duckdb.__version__}, "
          f"pandas {pandas.__version__} and polars {polars.__version__}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
