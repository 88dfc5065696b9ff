"""What calling the engine from Python costs over the `bearing` command: the
smoke sweep (14 cases) run alternately by `bearing sweep` and by
`bearing_sweep.sweep`, same threads, same table; prints the fastest and
median of each and their ratio.

    python crates/bearing-py/benches/overhead.py target/release/bearing [ROUNDS]

Run from the repository root with the package installed (pip install
./crates/bearing-py, a release build) and a release `bearing`. The CLI's time
includes starting its process; the Python time is the call alone, in a
running interpreter, with the table read back into a pyarrow.Table; "in
run_sweep" is the library's own time inside that call (its summary's
elapsed), so the difference is what the Python layer adds (planning, the
waiting thread, reading the table back).
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import bearing_sweep as bs
from bearing_sweep import _native

SPEC = "sweeps/smoke.toml"
THREADS = 2


def main(bearing: str, rounds: int) -> None:
    cli, python, library = [], [], []
    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch)
        for _ in range(rounds):
            started = time.perf_counter()
            subprocess.run(
                [bearing, "sweep", SPEC, "--threads", str(THREADS), "--force", "--quiet",
                 "--out", str(out / "cli" / "smoke.parquet")],
                check=True,
            )
            cli.append(time.perf_counter() - started)
            started = time.perf_counter()
            table = bs.sweep(SPEC, out=out / "py" / "smoke.parquet", threads=THREADS,
                             force=True, progress=False)
            python.append(time.perf_counter() - started)
            assert table.num_rows == 14
            summary = _native.sweep("path", SPEC, str(out / "lib" / "smoke.parquet"),
                                    THREADS, False, True, False, None)
            library.append(json.loads(summary)["elapsed_s"])
    for name, times in (("bearing sweep", cli), ("bearing_sweep.sweep", python),
                        ("  in run_sweep", library)):
        print(f"{name:20} fastest {min(times) * 1e3:7.1f} ms  median {statistics.median(times) * 1e3:7.1f} ms")
    print(f"python / cli: fastest {min(python) / min(cli):.3f}, "
          f"median {statistics.median(python) / statistics.median(cli):.3f} ({rounds} rounds)")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 20)
