"""Executes notebooks top to bottom in a fresh kernel, as CI does, and
fails on the first cell that raises: `python run_notebook.py NB.ipynb...`.
The outputs are thrown away; the committed notebooks carry none."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import nbclient
import nbformat


def main(paths: list[str]) -> int:
    for name in paths:
        path = Path(name)
        notebook = nbformat.read(path, as_version=4)
        started = time.perf_counter()
        client = nbclient.NotebookClient(
            notebook,
            timeout=600,
            kernel_name="python3",
            resources={"metadata": {"path": str(path.parent)}},
        )
        client.execute()
        cells = sum(1 for c in notebook.cells if c.cell_type == "code")
        print(f"{path}: {cells} code cells ran in {time.perf_counter() - started:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
