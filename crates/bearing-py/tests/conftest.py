"""Shared fixtures: the repository root as the current folder, and the
`bearing` binary the package's results are held against."""

from __future__ import annotations

import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(autouse=True)
def at_root(monkeypatch: pytest.MonkeyPatch) -> Path:
    """Paths in the tests are the README's, relative to the repository."""
    monkeypatch.chdir(ROOT)
    return ROOT


@pytest.fixture(scope="session")
def bearing() -> Path:
    """The CLI: $BEARING_BIN, else target/release/bearing, else
    target/debug/bearing (what `cargo test` builds)."""
    candidates = [os.environ.get("BEARING_BIN"), "target/release/bearing", "target/debug/bearing"]
    for candidate in candidates:
        if candidate and (ROOT / candidate).is_file():
            return ROOT / candidate
    pytest.fail(
        "no bearing binary: set BEARING_BIN, or build one with "
        "`cargo build --release --locked -p bearing-cli`"
    )


def run_cli(bearing: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(bearing), *args], cwd=ROOT, capture_output=True, text=True, check=False
    )


def assert_same_table(ours: pa.Table, theirs: pa.Table, ignore: tuple = ("wall_s",)) -> None:
    """Equal schema (metadata too) and every column bit for bit, but
    `ignore`."""
    ours = ours.drop_columns([c for c in ignore if c in ours.column_names])
    theirs = theirs.drop_columns([c for c in ignore if c in theirs.column_names])
    assert ours.schema.equals(theirs.schema, check_metadata=True), (
        ours.schema,
        theirs.schema,
    )
    assert ours.num_rows == theirs.num_rows
    for name in ours.column_names:
        a = ours.column(name).combine_chunks()
        b = theirs.column(name).combine_chunks()
        assert a.is_null().equals(b.is_null()), name
        if pa.types.is_floating(a.type):
            bits_a = a.fill_null(0.0).to_numpy().view(np.uint64)
            bits_b = b.fill_null(0.0).to_numpy().view(np.uint64)
            assert np.array_equal(bits_a, bits_b), name
        else:
            assert a.equals(b), name


def assert_releases_the_gil(call) -> None:
    """`call()` lets another Python thread run while it works: the other
    thread counts on at a good part of its own pace during the call; a held
    GIL would let it count only between calls (one switch interval, 5 ms)."""
    counts = []
    stop = threading.Event()

    def count():
        n = 0
        while not stop.is_set():
            n += 1
            if n % 1000 == 0:
                counts.append(n)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        time.sleep(0.1)
        rate = len(counts) / 0.1  # entries a second, counting alone
        before = len(counts)
        started = time.perf_counter()
        call()
        elapsed = time.perf_counter() - started
        during = len(counts) - before
    finally:
        stop.set()
        counter.join()
    assert elapsed > 0.1
    assert during > 0.3 * rate * elapsed, (during, rate, elapsed)
