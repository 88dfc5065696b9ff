#!/usr/bin/env python3
"""The validation table of docs/validation.md, measured again: every check of
the engine that has a number, its tolerance, the engine's current value and
the command that runs it alone.

Why: the checks live in several places (the test suite, two second
transcriptions of the models, the envelope's convergence script, the
reference-path scan), each printing its numbers its own way; a reader
wants one table of where the engine stands, and the table must come from
running them, not from copying numbers by hand. This script runs them on a
`bearing` binary and writes the table:

    check-values   docs/model.md section 8 against `bearing simulate --json`
                   of the two benchmark cases (the table is read from
                   docs/model.md itself)
    closed-forms   Stribeck's maximum ball load, the catalogue's fault
                   orders against the data sets' published ones, and
                   Hamrock-Brewe against the exact Hertz solution (SciPy's
                   complete elliptic integrals)
    convergence    the convergence rule of docs/model.md section 7
                   (tolerances / 10), rigid-ring model on the cases of
                   scripts/model_md.py, ball-resolved model on the two
                   benchmark cases
    envelope       envelope lines of each defect kind (1 s records), and
                   the envelope's convergence (scripts/envelope_convergence.py)
    model-md       scripts/model_md.py suite, per case
    ball-resolved  scripts/ball_resolved.py suite, per case
    reference      the adaptive path against the fixed-step RK4 reference
                   (the tolerance_scan example of bearing-dynamics)

    python3 -m venv target/methods-venv
    target/methods-venv/bin/pip install numpy scipy
    target/methods-venv/bin/python scripts/validation.py target/release/bearing --out docs/validation.md
    target/methods-venv/bin/python scripts/validation.py target/release/bearing --only check-values,closed-forms

`just validation` builds the binary and the example and runs the first
(about 6 minutes on two cores once built, most of it the two transcriptions'
reference integrations). Without --out the table goes to stdout. Exit
status 1 when a value is outside its tolerance (the table is written all
the same, the row marked FAILED), 2 when a check could not run.
"""

import argparse
import json
import re
import subprocess
import sys
from dataclasses import dataclass, replace
from functools import cache
from math import pi
from pathlib import Path

from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ball_resolved  # the checks of scripts/, beside this file
import envelope_convergence
import model_md

ROOT = Path(__file__).resolve().parent.parent
BENCHMARKS = ("cwru-6205-outer", "paper-6307-ball")  # docs/model.md section 7, as sweeps/cases/NAME.toml
CONVERGENCE_RULE = 0.005  # docs/model.md section 7: tolerances / 10 move no pedestal peak or rms by more
PEDESTAL = ("pedestal_x", "pedestal_y")
QUANTITIES = ("displacement", "velocity", "acceleration")


@dataclass
class Row:
    check: str
    tolerance: str
    value: str
    command: str
    ok: bool | None = True  # None: reported, no tolerance

    def __post_init__(self):
        if self.ok is not None:
            self.ok = bool(self.ok)  # NumPy's bool_ is not `False`


class CheckFailed(Exception):
    """A check that could not run at all (not one whose value is off)."""


def percent(x):
    """A measured relative deviation."""
    return f"{100 * x:.3f} %"


def bound(x):
    """A tolerance, relative, as a percentage."""
    return f"{100 * x:g} %"


def sci(x, digits=2):
    """A small number in `digits` significant digits: `1.6e-6`, `1e-5`."""
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def engine(bearing, case_file):
    text, error = model_md.run_engine(bearing, case_file)
    if error:
        raise CheckFailed(f"{case_file}: {error}")
    return json.loads(text)


def work_file(args, name, text):
    path = Path(args.work) / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def pedestal_change(report, reference):
    """The largest relative change of a pedestal peak or rms from
    `reference`, values under the floors of docs/model.md section 6 aside:
    (change, which statistic)."""
    worst, which = 0.0, "none above the floors"
    for channel in PEDESTAL:
        for quantity in QUANTITIES:
            floor = model_md.FLOORS[quantity]
            for statistic in ("peak", "rms"):
                here = report["channels"][channel][quantity][statistic]
                there = reference["channels"][channel][quantity][statistic]
                if max(abs(here), abs(there)) < floor:
                    continue
                change = abs(here - there) / max(abs(there), floor)
                if change >= worst:
                    worst, which = change, f"{channel} {quantity} {statistic}"
    return worst, which


# --- docs/model.md section 8 ------------------------------------------------

# The engine's value of each quantity named in the table, from its --json.
ENGINE_VALUE = {
    "K_i": lambda r: r["stiffness"]["inner"],
    "K_o": lambda r: r["stiffness"]["outer"],
    "K_n": lambda r: r["stiffness"]["combined"],
    "f_s": lambda r: r["frequencies_hz"]["shaft"],
    "FTF": lambda r: r["frequencies_hz"]["ftf"],
    "BPFO": lambda r: r["frequencies_hz"]["bpfo"],
    "BPFI": lambda r: r["frequencies_hz"]["bpfi"],
    "BSF": lambda r: r["frequencies_hz"]["bsf"],
    "dx": lambda r: r["static"]["shaft_displacement_m"][0],
    "dy": lambda r: r["static"]["shaft_displacement_m"][1],
    "dz": lambda r: r["static"]["shaft_displacement_m"][2],
    "y_p": lambda r: r["static"]["pedestal_position_m"][1],
    "max static ball load": lambda r: r["static"]["max_ball_load_n"],
}
# Relative tolerance of a row: the digits the table gives (frequencies to
# 4 decimals of up to 250 Hz, the rest to 6 significant digits).
ROW_TOLERANCE = {"Hz": 5e-6}
DEFAULT_TOLERANCE = 1e-5
ZERO_TOLERANCE_M = 1e-12  # a check value of 0 m: the displacement floor of section 6


def section_8_table(model_page):
    """The rows of docs/model.md section 8: (label, names, unit, {case:
    values}), the cases named by the header."""
    text = Path(model_page).read_text()
    match = re.search(r"^## 8\. .*?$(.*?)(?=^## |\Z)", text, re.MULTILINE | re.DOTALL)
    if not match:
        raise CheckFailed(f"{model_page}: no section 8")
    lines = [line for line in match.group(1).splitlines() if line.startswith("|")]
    header = [cell.strip() for cell in lines[0].strip("|").split("|")]
    cases = header[1:]
    rows = []
    for line in lines[2:]:
        label, *cells = (cell.strip() for cell in line.strip("|").split("|"))
        quantity = re.fullmatch(r"(?:static )?(.+?)(?: \((.+)\))?", label)
        names, unit = quantity.group(1).split(", "), quantity.group(2) or ""
        values = {case: [float(v) for v in cell.split(", ")] for case, cell in zip(cases, cells, strict=True)}
        for case, these in values.items():
            if len(these) != len(names):
                raise CheckFailed(f"{model_page}: section 8, {label}: {len(these)} values for {case}")
        rows.append((label, names, unit, values))
    return cases, rows


def check_values(args):
    cases, table = section_8_table(ROOT / "docs/model.md")
    if tuple(cases) != BENCHMARKS:
        raise CheckFailed(f"docs/model.md section 8: cases {cases}, expected {BENCHMARKS}")
    reports = {case: engine(args.bearing, ROOT / f"sweeps/cases/{case}.toml") for case in cases}
    rows = []
    for label, names, unit, values in table:
        tolerance = ROW_TOLERANCE.get(unit, DEFAULT_TOLERANCE)
        ok, cells = True, []
        for case in cases:
            worst, which = 0.0, None
            for name, want in zip(names, values[case], strict=True):
                got = ENGINE_VALUE[name](reports[case])
                if want == 0.0:
                    ok &= abs(got) <= ZERO_TOLERANCE_M
                    continue
                off = abs(got - want) / abs(want)
                ok &= off <= tolerance
                if off >= worst:
                    worst, which = off, name
            cells.append(f"{case} {sci(worst)}" + (f" ({which})" if len(names) > 1 else ""))
        zero = " (0: within 1e-12 m)" if any(0.0 in v for v in values.values()) else ""
        rows.append(
            Row(
                f"section 8: {label}",
                f"{sci(tolerance, 1)} relative{zero}",
                "; ".join(cells),
                "`bearing simulate sweeps/cases/NAME.toml --json`",
                ok,
            )
        )
    return rows


# --- closed forms --------------------------------------------------------------

INCH = 25.4e-3  # m
# Fault orders (multiples of the shaft frequency) as the data sets publish
# them: BPFI, BPFO, FTF and the ball spin, CWRU as 2 x BSF.
PUBLISHED_ORDERS = {
    "6205": ("CWRU drive end, SKF 6205", {"bpfi": 5.4152, "bpfo": 3.5848, "ftf": 0.39828, "bsf2": 4.7135}),
    "6203": ("CWRU fan end, SKF 6203", {"bpfi": 4.9469, "bpfo": 3.0530, "ftf": 0.3817, "bsf2": 3.9874}),
    "mfpt-nice": ("MFPT, NICE bearing", {"bpfi": 4.755, "bpfo": 3.245, "ftf": 0.406, "bsf": 2.555}),
}
ORDER_TOLERANCE = 5e-4


def catalogue_orders(args):
    rows = []
    for name, (where, published) in PUBLISHED_ORDERS.items():
        case = work_file(
            args,
            f"orders-{name}.toml",
            f'[bearing]\nname = "{name}"\n[operating]\nspeed_rpm = 60\nradial_load_n = 500\n'
            "[simulation]\nsettle_s = 0\nrecord_s = 0.01\n",
        )
        frequencies = engine(args.bearing, case)["frequencies_hz"]
        frequencies = {**frequencies, "bsf2": 2 * frequencies["bsf"]}
        shaft = frequencies["shaft"]
        off = {key: abs(frequencies[key] / shaft - want) for key, want in published.items()}
        which = max(off, key=off.get)
        rows.append(
            Row(
                f"catalogue `{name}` fault orders vs {where} ({', '.join(published)})",
                f"{sci(ORDER_TOLERANCE, 1)} absolute",
                f"{sci(off[which])} ({which})",
                "`bearing catalogue`; `scripts/validation.py BEARING --only closed-forms`",
                off[which] <= ORDER_TOLERANCE,
            )
        )
    return rows


def stribeck(args):
    """Zero clearance, pure radial load, ball 0 at the bottom: the most
    loaded ball carries about 4.37 F_r / Z (Stribeck)."""
    base = model_md.CASES["cwru-6205-outer"]
    case = replace(base, clearance=0.0, defect=replace(base.defect, kind="none"), record=0.01)
    text = model_md.case_toml(case)
    assert "cage_angle_deg = 0.0\n" in text
    path = work_file(args, "stribeck.toml", text.replace("cage_angle_deg = 0.0\n", "cage_angle_deg = -90.0\n"))
    load = engine(args.bearing, path)["static"]["max_ball_load_n"]
    ratio = load / (4.37 * case.radial_load / case.ball_count)
    return [
        Row(
            "Stribeck: zero clearance, pure radial load (6205 rig), max ball load / (4.37 F_r / Z)",
            "within 3 %",
            f"{ratio:.4f}",
            "`scripts/validation.py BEARING --only closed-forms`",
            abs(ratio - 1) <= 0.03,
        )
    ]


def exact_hertz_stiffness(inv_rx, inv_ry, reduced_modulus):
    """The exact Hertz point contact's `K` (Q = K delta^1.5): the ellipticity
    `k` solved from the curvature difference with the complete elliptic
    integrals (Harris and Kotzalas, Rolling Bearing Analysis, ch. 6)."""
    total = inv_rx + inv_ry
    difference = (inv_rx - inv_ry) / total

    def excess(k):
        m = 1 - 1 / k**2
        return ((k * k + 1) * ellipe(m) - 2 * ellipk(m)) / ((k * k - 1) * ellipe(m)) - difference

    k = brentq(excess, 1.001, 100.0, xtol=1e-14)
    m = 1 - 1 / k**2
    deflection_per_load = ellipk(m) * (9 / (2 * ellipe(m) / total)) ** (1 / 3) / (pi * k * reduced_modulus) ** (2 / 3)
    return deflection_per_load**-1.5


def hertz(args):
    """The catalogue 6205 with f_i = 0.52, f_o = 0.53: the engine's
    Hamrock-Brewe K_i, K_o, K_n (docs/model.md section 2) against the exact
    Hertz solution computed here."""
    ball, pitch, inner_ratio, outer_ratio = 0.3126 * INCH, 1.537 * INCH, 0.52, 0.53
    modulus, poisson = 2.0e11, 0.3
    path = work_file(
        args,
        "hertz.toml",
        f"[bearing]\nball_count = 9\nball_diameter_mm = {ball * 1e3!r}\npitch_diameter_mm = {pitch * 1e3!r}\n"
        f"inner_groove_ratio = {inner_ratio}\nouter_groove_ratio = {outer_ratio}\n"
        "[operating]\nspeed_rpm = 1797\nradial_load_n = 500\n[simulation]\nsettle_s = 0\nrecord_s = 0.01\n",
    )
    stiffness = engine(args.bearing, path)["stiffness"]
    gamma = ball / pitch
    reduced = modulus / (1 - poisson**2)
    inner = exact_hertz_stiffness((2 / ball) / (1 - gamma), 2 / ball - 1 / (inner_ratio * ball), reduced)
    outer = exact_hertz_stiffness((2 / ball) / (1 + gamma), 2 / ball - 1 / (outer_ratio * ball), reduced)
    combined = (inner ** (-2 / 3) + outer ** (-2 / 3)) ** -1.5
    rows = []
    for name, key, exact, limit in (
        ("K_i", "inner", inner, 0.015),
        ("K_o", "outer", outer, 0.015),
        ("K_n", "combined", combined, 0.01),
    ):
        off = stiffness[key] / exact - 1
        rows.append(
            Row(
                f"Hamrock-Brewe {name} vs exact Hertz, catalogue 6205, f_i = 0.52, f_o = 0.53",
                f"within {bound(limit)}",
                f"{100 * off:+.2f} %",
                "`scripts/validation.py BEARING --only closed-forms`",
                abs(off) <= limit,
            )
        )
    return rows


def closed_forms(args):
    return stribeck(args) + catalogue_orders(args) + hertz(args)


# --- convergence and the envelope -------------------------------------------------

# The cases of scripts/model_md.py in groups, one row a group.
GROUPS = (
    ("cwru-6205-outer", lambda name: name == "cwru-6205-outer"),
    ("paper-6307-ball", lambda name: name == "paper-6307-ball"),
    (
        "9 kinds x profiles, 6205 rig, 0.2 s",
        lambda name: re.fullmatch(r"cwru-6205-(outer|inner|ball)-(rectangular|half_sine|pivot)", name),
    ),
    ("seed's 0.6 mm outer and ball pits, 0.2 s", lambda name: name.endswith("-r0.6")),
    ("pits shallower than the ball's sag, 0.2 s", lambda name: name.endswith("-shallow")),
)


def grouped(values):
    """{name: (value, detail)} by GROUPS: (group, worst value, its case and detail)."""
    for label, member in GROUPS:
        names = [name for name in values if member(name)]
        if not names:
            raise CheckFailed(f"no case of scripts/model_md.py in the group {label!r}")
        name = max(names, key=lambda n: values[n][0])
        yield label, values[name][0], name if len(names) > 1 else "", values[name][1]


def worst_in(name, detail):
    return ", ".join(part for part in (name, detail) if part)


@cache
def tolerance_runs(bearing, work):
    """The cases of scripts/model_md.py at the default tolerances and 10 and
    100 times tighter, run once for both the convergence rule and the
    envelope."""
    return list(envelope_convergence.reports(bearing, Path(work) / "tolerances"))


def convergence(args):
    rows = []
    changes = {name: pedestal_change(runs[0], runs[1]) for name, _, runs in tolerance_runs(args.bearing, args.work)}
    for label, change, name, which in grouped(changes):
        rows.append(
            Row(
                f"convergence rule, rigid-ring, {label}: tolerances / 10, every pedestal peak and rms",
                f"within {bound(CONVERGENCE_RULE)}",
                f"{percent(change)} ({worst_in(name, which)})",
                "`scripts/validation.py BEARING --only convergence`",
                change <= CONVERGENCE_RULE,
            )
        )
    for case in BENCHMARKS:
        text = (ROOT / f"sweeps/cases/{case}.toml").read_text()
        assert 'model = "rigid-ring-6dof"' in text
        text = text.replace('model = "rigid-ring-6dof"', 'model = "ball-resolved"')
        default = engine(args.bearing, work_file(args, f"convergence-ball-resolved/{case}.toml", text))
        relative, displacement, velocity = (t / 10 for t in envelope_convergence.DEFAULTS)
        tight = text + (
            f"\n[solver]\nrelative_tolerance = {relative!r}\ndisplacement_tolerance_m = {displacement!r}\n"
            f"velocity_tolerance_m_per_s = {velocity!r}\n"
        )
        tight = engine(args.bearing, work_file(args, f"convergence-ball-resolved/{case}-tol10.toml", tight))
        change, which = pedestal_change(default, tight)
        rows.append(
            Row(
                f"convergence rule, ball-resolved, {case}: tolerances / 10, every pedestal peak and rms",
                f"within {bound(CONVERGENCE_RULE)}",
                f"{percent(change)} ({which})",
                "`scripts/validation.py BEARING --only convergence`",
                change <= CONVERGENCE_RULE,
            )
        )
    return rows


ENVELOPE_KINDS = (("outer", "bpfo", "BPFO"), ("inner", "bpfi", "BPFI"), ("ball", "bsf2", "2 x BSF"))
LINE_OVER_MEDIAN = 10.0


def envelope_lines(args):
    """Each defect kind on the 6205 rig recorded for 1 s (1 Hz bins): the
    envelope's largest line is a harmonic of the defect's own line (outer
    and ball; an inner pit's largest line may be a shaft sideband), and that
    line stands 10 times over the spectrum's median."""
    rows = []
    for kind, line, label in ENVELOPE_KINDS:
        case = replace(model_md.CASES[f"cwru-6205-{kind}-pivot"], record=1.0)
        report = engine(args.bearing, work_file(args, f"envelope-{kind}.toml", model_md.case_toml(case)))
        envelope, frequencies = report["envelope"], report["frequencies_hz"]
        own = 2 * frequencies["bsf"] if line == "bsf2" else frequencies[line]
        bin_width = 1 / case.record
        peak = envelope["peak_frequency_hz"]
        order = next((n for n in range(1, 11) if abs(peak - n * own) <= 1.01 * bin_width), None)
        ratio = envelope[line] / envelope["median"]
        ok = ratio >= LINE_OVER_MEDIAN and (kind == "inner" or order is not None)
        shaft_order = round(peak / frequencies["shaft"])
        if order:
            harmonic = f"{order} x {label}"
        elif shaft_order and abs(peak - shaft_order * frequencies["shaft"]) <= 1.01 * bin_width:
            harmonic = f"{shaft_order} x f_s"
        else:
            harmonic = f"not a harmonic of {label}"
        rows.append(
            Row(
                f"envelope, {kind} pit (6205 rig, pivot, 1 s): largest line; {label} line / median",
                ("" if kind == "inner" else f"a harmonic of {label} within a bin; ") + f"at least {LINE_OVER_MEDIAN:g}",
                f"{peak:g} Hz ({harmonic}, {label} = {own:.2f} Hz); {ratio:.3g}",
                "`scripts/validation.py BEARING --only envelope`",
                ok,
            )
        )
    # Convergence of the envelope's numbers: defaults against tolerances / 100.
    own, signal, floor = {}, {}, {}
    for name, case, runs in tolerance_runs(args.bearing, args.work):
        default, _, reference = (envelope_convergence.features(run, case.defect.kind) for run in runs)
        deviation = {key: envelope_convergence.deviation(default[key], reference[key]) for key in reference}
        own[name] = (deviation["own"], "")
        key = max(("resonator peak", "resonator rms"), key=deviation.get)
        signal[name] = (deviation[key], key)
        key = max((k for k in deviation if k == "median" or k.startswith("line ")), key=deviation.get)
        floor[name] = (deviation[key], key)
    command = "`scripts/envelope_convergence.py BEARING`"
    for values, what, bounded in (
        (own, "the defect's own line (BPFO, BPFI or 2 x BSF)", True),
        (signal, "the resonator's acceleration peak and rms (the envelope's signal)", True),
        (floor, "the median and the lines the defect does not excite", False),
    ):
        worst = max(values, key=lambda name: values[name][0])
        value, detail = values[worst]
        rows.append(
            Row(
                f"envelope, {what}: defaults vs tolerances / 100, the cases of scripts/model_md.py",
                f"within {bound(CONVERGENCE_RULE)}" if bounded else "reported: the integration's noise floor",
                f"{percent(value)} ({worst_in(worst, detail)})",
                command,
                value <= CONVERGENCE_RULE if bounded else None,
            )
        )
    return rows


# --- the second transcriptions ----------------------------------------------------


def model_md_suite(args):
    suite_args = argparse.Namespace(
        bearing=args.bearing, out=str(Path(args.work) / "model-md"), cases=str(ROOT / "sweeps/cases"), factor=1.0
    )
    suite_args.bound, suite_args.bound_other = 0.002, 0.005
    defaults = model_md.bounds_arguments().parse_args([])
    if (defaults.bound, defaults.bound_other) != (suite_args.bound, suite_args.bound_other):
        raise CheckFailed("scripts/model_md.py's default bounds changed: update validation.py's")
    rows = []
    for name, failures, worst, report in model_md.run_suite(suite_args):
        if worst is None:
            raise CheckFailed(report)
        rows.append(
            Row(
                f"scripts/model_md.py, {name}: static solution; pedestal peak and rms; every channel",
                "1e-6; 0.2 %; 0.5 %",
                f"{sci(worst['static'])}; {percent(worst['pedestal'])}; {percent(worst['every'])}",
                "`scripts/model_md.py suite BEARING`",
                not failures,
            )
        )
    return rows


def ball_resolved_suite(args):
    suite_args = argparse.Namespace(
        bearing=args.bearing, out=str(Path(args.work) / "ball-resolved"), processes=args.processes, factor=1.0
    )
    suite_args.bound, suite_args.bound_other, suite_args.static_bound = 0.002, 0.005, 1e-8
    rows = []
    for name, failures, worst, report in ball_resolved.run_suite(suite_args):
        if worst is None:
            raise CheckFailed(report)
        rows.append(
            Row(
                f"scripts/ball_resolved.py, {name}, 0.1 s: static solution; pedestal; shaft; resonator",
                "1e-8; 0.2 %; 0.5 %; 0.5 %",
                f"{sci(worst['static'])}; {percent(worst['pedestal'])}; {percent(worst['shaft'])}; "
                f"{percent(worst['resonator'])}",
                "`scripts/ball_resolved.py suite BEARING`",
                not failures,
            )
        )
    return sorted(rows, key=lambda row: ball_resolved_order(row.check))


def ball_resolved_order(check):
    names = list(ball_resolved.CASES)
    return next(i for i, name in enumerate(names) if f", {name}," in check)


# --- the fixed-step reference -------------------------------------------------------

REFERENCE_BOUND = 0.005  # tests/reference_path.rs
SCAN_LINE = re.compile(r"(?P<label>.+?)\s+ref (?P<own>[\d.]+)% \| x1: +(?P<steps>\d+) steps (?P<deviation>[\d.]+)%")


def reference_path(args):
    command = (
        [args.tolerance_scan, "1"]
        if args.tolerance_scan
        else ["cargo", "run", "--release", "--locked", "--quiet", "-p", "bearing-dynamics", "--example", "tolerance_scan", "--", "1"]
    )
    scan = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, check=False)
    if scan.returncode != 0:
        raise CheckFailed(f"{' '.join(command)}: {scan.stderr.strip()}")
    lines = [SCAN_LINE.fullmatch(line.strip()) for line in scan.stdout.splitlines() if line.strip()]
    if not lines or not all(lines):
        raise CheckFailed(f"tolerance_scan printed what this script cannot read:\n{scan.stdout}")
    scanned = {m["label"]: (float(m["deviation"]) / 100, float(m["own"]) / 100) for m in lines}
    groups = (
        ("9 kinds x profiles, 6205 rig", lambda label: label.startswith("6205 ") and "rpm" not in label),
        ("corners of sweeps/doe-6205.toml", lambda label: "rpm" in label),
        ("paper-6307-ball, pivot and rectangular", lambda label: label.startswith("paper-6307-ball")),
    )
    rows = []
    for label, member in groups:
        labels = [name for name in scanned if member(name)]
        if not labels:
            raise CheckFailed(f"tolerance_scan: no case in the group {label!r}")
        worst = max(labels, key=lambda name: scanned[name][0])
        rows.append(
            Row(
                f"adaptive path vs RK4 at 1/32 of the sample interval, {label}, 0.2 s: every pedestal statistic",
                f"within {bound(REFERENCE_BOUND)}",
                f"{percent(scanned[worst][0])} ({worst})",
                "`cargo run --release -p bearing-dynamics --example tolerance_scan -- 1`",
                scanned[worst][0] <= REFERENCE_BOUND,
            )
        )
    worst = max(scanned, key=lambda name: scanned[name][1])
    rows.append(
        Row(
            "the reference's own error: RK4 at 1/8 against 1/32 of the sample interval, the same cases",
            "reported",
            f"{percent(scanned[worst][1])} ({worst})",
            "`cargo run --release -p bearing-dynamics --example tolerance_scan -- 1`",
            None,
        )
    )
    return rows


CHECKS = {
    "check-values": check_values,
    "closed-forms": closed_forms,
    "convergence": convergence,
    "reference": reference_path,
    "envelope": envelope_lines,
    "model-md": model_md_suite,
    "ball-resolved": ball_resolved_suite,
}

PAGE_HEAD = """# Validation

Every check of the engine that has a number: what is compared, the
tolerance it is held to, the value the engine gives now, and the command
that runs the check alone. `BEARING` is the `bearing` binary
(`target/release/bearing` after `cargo build --release --locked -p
bearing-cli`). The page is generated: `just validation` runs every check
and rewrites it (about 6 minutes on two cores); do not edit it by hand.
The model the checks refer to is [model.md](model.md), its sections cited
by number; the ball-resolved model is
[ball-resolved-model.md](ball-resolved-model.md).

"""

PAGE_NOTES = """
How to read it:

- **Section 8** rows hold `bearing simulate --json` of the two benchmark
  cases to the check values of docs/model.md section 8, read from that
  page; `cargo test -p bearing-tests --test tests check_values` holds the
  same in the test suite.
- **Stribeck, fault orders, Hertz**: the static load of the most loaded
  ball of a bearing without clearance against Stribeck's 4.37 `F_r / Z`;
  the bearing catalogue's fault frequencies, in multiples of the shaft
  frequency, against the orders the fault data sets publish; and the
  Hamrock-Brewe closed forms of section 2 against the exact Hertz solution,
  solved here with SciPy's complete elliptic integrals. The model
  prescribes Hamrock-Brewe, so the per-raceway error is a property of the
  model, not of the engine; it nearly cancels in `K_n`, the constant the
  model uses (`cargo test -p bearing-tests --test tests kinematics_contact`
  and `dynamics` hold the same).
- **Convergence rule** (section 7): each case run at the default
  tolerances and ten times tighter; the largest change of a pedestal peak
  or rms. `tests/dynamics.rs` and `tests/ball_resolved.rs` hold the two
  benchmark cases and every kind and profile to it.
- **Adaptive path vs reference**: the engine's adaptive Dormand-Prince 5(4)
  against classical RK4 at a fixed step of 1/32 of the sample interval,
  every pedestal statistic (peak, rms, peak-to-peak, crest, kurtosis);
  `tests/reference_path.rs` holds it in the test suite.
- **Envelope**: the envelope spectrum of the resonator's acceleration
  shows each defect's line; at the default tolerances the defect's own
  line and the resonator's acceleration are converged, the spectrum's
  median and the lines the defect does not excite are not (they sit at the
  integration's noise floor of a strictly periodic record): a data set
  that uses them as features should give its cases `[noise]`
  ([case-format.md](case-format.md#noise)).
- **Second transcriptions**: `scripts/model_md.py` is sections 1-6 of
  docs/model.md written again in NumPy and SciPy (DOP853 at tolerances 50
  times tighter than the engine's defaults), sharing no code with the
  engine; `scripts/ball_resolved.py` does the same for the ball-resolved
  model on top of it. Each row is one case's largest deviation of the
  static solution and of any peak or rms (values under the floors of
  section 6 as zero). The convergence rule covers the pedestal only,
  so the shaft and resonator carry the engine's own tolerance error and a
  wider bound. Both run in `.ci/run`.

The test suite holds further checks without a number to print: the AVX2
integration loop gives the portable loop's results bit for bit
(`tests/instruction_sets.rs`), a released bearing settles onto its static
solution (`tests/dynamics.rs`), an inner pit's BPFI line has its shaft-rate
sidebands, measurement noise has its level, mean and Gaussian kurtosis
(`tests/measurement_noise.rs`), and the ball-resolved model reduces to the
rigid-ring one for light, slow balls
([ball-resolved-model.md](ball-resolved-model.md) section 12).
"""


def markdown(rows):
    def mark(row):
        return "" if row.ok is not False else " **FAILED**"

    lines = ["| check | tolerance | current value | command |", "|---|---|---|---|"]
    lines += [f"| {r.check} | {r.tolerance} | {r.value}{mark(r)} | {r.command} |" for r in rows]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bearing", help="the `bearing` binary")
    parser.add_argument("--out", help="write the page here (docs/validation.md); without it, the table to stdout")
    parser.add_argument("--only", help=f"comma-separated, of {', '.join(CHECKS)} (default: all)")
    parser.add_argument("--tolerance-scan", help="the built tolerance_scan example (default: cargo run)")
    parser.add_argument("--work", default="target/validation", help="case files and reports (default target/validation)")
    parser.add_argument("--processes", type=int, default=2, help="for scripts/ball_resolved.py (default 2)")
    args = parser.parse_args()
    args.bearing = str(Path(args.bearing).resolve())
    names = args.only.split(",") if args.only else list(CHECKS)
    unknown = [name for name in names if name not in CHECKS]
    if unknown:
        parser.error(f"--only: unknown {', '.join(unknown)}; known: {', '.join(CHECKS)}")
    rows = []
    try:
        for name in names:
            print(f"validation: {name}", file=sys.stderr, flush=True)
            rows += CHECKS[name](args)
    except CheckFailed as error:
        print(f"validation: {error}", file=sys.stderr)
        return 2
    table = markdown(rows)
    if args.out:
        Path(args.out).write_text(PAGE_HEAD + table + PAGE_NOTES)
    else:
        print(table, end="")
    failed = [row.check for row in rows if row.ok is False]
    for check in failed:
        print(f"validation: FAILED: {check}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
