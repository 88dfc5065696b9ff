"""The package as a user meets it: help() text, type stubs, exceptions."""

from __future__ import annotations

import pydoc
from pathlib import Path

import bearing_sweep as bs


def test_help_says_what_a_user_needs():
    text = pydoc.render_doc(bs.simulate, renderer=pydoc.plaintext)
    for needed in ("case file path", "TOML text", "dict", "series", "channels",
                   "peak_frequency_hz", "CaseError", "GIL"):
        assert needed in text, needed
    text = pydoc.render_doc(bs.sweep, renderer=pydoc.plaintext)
    for needed in ("out", "threads", "resume", "force", "progress", "SweepInterrupted"):
        assert needed in text, needed
    for function in (bs.plan, bs.read_results, bs.catalogue, bs.case_id):
        assert function.__doc__ and len(function.__doc__) > 80, function


def test_type_information_ships_with_the_package():
    package = Path(bs.__file__).parent
    assert (package / "py.typed").is_file()
    stub = (package / "_native.pyi").read_text()
    for name in ("def simulate", "def sweep", "def plan", "def read_results",
                 "def catalogue", "def case_id", "class ArrowStream"):
        assert name in stub, name


def test_the_exceptions_are_what_their_callers_catch():
    assert issubclass(bs.CaseError, ValueError) and issubclass(bs.SpecError, ValueError)
    assert issubclass(bs.SimulationError, RuntimeError) and issubclass(bs.SweepError, RuntimeError)
    assert issubclass(bs.SweepInterrupted, KeyboardInterrupt)
