#!/usr/bin/env python3
"""Reads the labelled series of a sweep whose cases have an acceleration
floor (`[noise] acceleration_rms_m_per_s2`, docs/case-format.md) with
pyarrow and NumPy, and checks the noise from outside the engine.

    python3 check_noise.py TABLE.parquet [--expect-series N]

reads the series files the table's `series_file` column names (relative to
the table's folder).

- A healthy case's pedestal accelerations are the floor: their standard
  deviation is the case's `acceleration_rms_m_per_s2` within 3 %, their
  mean within 4 standard errors of 0, their kurtosis 3 within 0.25
  (Gaussian; the sampling error of a kurtosis of 25,000 samples is 0.03).
- Two replicates of one condition (the same labels, another `seed`) differ,
  and their difference is uncorrelated between the x and y series.
- A defect's series is more impulsive than the floor (kurtosis over 3.5 on
  the y axis, the load zone's).

Exits 0 when every check passes, 1 otherwise (each failure is printed).
Needs `pip install pyarrow numpy`.
"""

import argparse
import itertools
import json
import os
import sys

import numpy as np
import pyarrow.parquet as pq

failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
    return ok


def kurtosis(x):
    d = x - x.mean()
    return float((d**4).mean() / (d**2).mean() ** 2)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("table")
    parser.add_argument("--expect-series", type=int)
    args = parser.parse_args()

    named = pq.read_table(args.table, columns=["series_file"]).column("series_file").to_pylist()
    folder = os.path.dirname(args.table)
    files = sorted(os.path.join(folder, f) for f in named if f is not None)
    if args.expect_series is not None:
        check(len(files) == args.expect_series,
              f"{len(files)} series files, expected {args.expect_series}")
    conditions = {}
    healthy = 0
    for name in files:
        table = pq.read_table(name)
        meta = {k.decode(): v.decode() for k, v in table.schema.metadata.items()}
        labels = json.loads(meta["bearing_sweep.labels"])
        case = json.loads(meta["bearing_sweep.case"])
        floor = case.get("noise", {}).get("acceleration_rms_m_per_s2")
        if not check(floor is not None and floor > 0, f"{name}: no acceleration floor in its case"):
            continue
        x = table.column("pedestal_x_acceleration").to_numpy()
        y = table.column("pedestal_y_acceleration").to_numpy()
        if labels["defect_kind"] == "none":
            healthy += 1
            for axis, s in (("x", x), ("y", y)):
                check(abs(s.std() / floor - 1) < 0.03,
                      f"{name} {axis}: std {s.std():.4g} against a floor of {floor}")
                check(abs(s.mean()) < 4 * floor / np.sqrt(len(s)),
                      f"{name} {axis}: mean {s.mean():.3g}")
                check(abs(kurtosis(s) - 3) < 0.25, f"{name} {axis}: kurtosis {kurtosis(s):.3f}")
        else:
            check(kurtosis(y) > 3.5, f"{name}: a {labels['defect_kind']} defect's y kurtosis "
                  f"{kurtosis(y):.3f} is the floor's")
        key = json.dumps(labels, sort_keys=True)
        conditions.setdefault(key, []).append((name, case["noise"]["seed"], x, y))

    check(healthy > 0, "no healthy case")
    pairs = 0
    for replicates in conditions.values():
        for (name_a, seed_a, xa, ya), (name_b, seed_b, xb, yb) in itertools.pairwise(
            replicates
        ):
            pairs += 1
            check(seed_a != seed_b, f"{name_a} and {name_b}: one condition, one seed")
            dx, dy = xa - xb, ya - yb
            check(np.abs(dx).max() > 0, f"{name_a} and {name_b}: the same noise")
            correlation = float(np.corrcoef(dx, dy)[0, 1])
            check(abs(correlation) < 4 / np.sqrt(len(dx)),
                  f"{name_a} and {name_b}: x and y noise correlated ({correlation:.4f})")
    check(pairs > 0, "no replicates of one condition")

    for failure in failures:
        print(f"FAIL: {failure}")
    print(f"check_noise: {len(files)} series, {healthy} healthy, {pairs} replicate pairs, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
