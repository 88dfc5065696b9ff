#!/usr/bin/env python3
"""How far the envelope spectrum's numbers are converged at the engine's
default tolerances: each case of scripts/model_md.py run by `bearing
simulate --json` at the defaults and with every tolerance 10 and 100 times
tighter, and the envelope's levels (`median` and the lines at FTF, BPFO,
BPFI, BSF and 2 x BSF) and the resonator's acceleration (the envelope's
signal) compared with the tightest run.

Why: the convergence rule of docs/model.md section 7, and the defaults chosen by it, look at the
pedestal's statistics only. A fault-diagnosis data set also takes the
envelope's line levels and their ratios to the spectrum's median as
features, so a user needs to know which of them carry the integrator's
error. Engine only: no second transcription here.

    cargo build --release --locked -p bearing-cli
    target/methods-venv/bin/python scripts/envelope_convergence.py target/release/bearing

(the venv of scripts/model_md.py, whose cases it imports: numpy and scipy;
about 2 s).

Columns: each value's deviation at the defaults from the run 100 times
tighter, and in brackets the run 10 times tighter's: where the bracket is
not far below the first number, the value is not converging and sits at the
integration's noise floor. `own` is the line the defect excites (BPFO for
an outer-race pit, BPFI inner, 2 x BSF ball), `own/median` that line over
the median, `others` the worst of the lines the defect does not excite.
"""

import argparse
import json
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import model_md  # the cases, and their engine case files

TIGHTER = (1, 10, 100)  # tolerance divisors; the engine's defaults at 1
DEFAULTS = (5e-4, 5e-11, 5e-8)  # relative, displacement (m), velocity (m/s): docs/case-format.md
LINES = ("ftf", "bpfo", "bpfi", "bsf", "bsf2")
OWN_LINE = {"outer": "bpfo", "inner": "bpfi", "ball": "bsf2"}


def case_file(case, divisor):
    """The engine's case file with every tolerance divided by `divisor`."""
    text = model_md.case_toml(case)
    if divisor == 1:
        return text
    relative, displacement, velocity = (t / divisor for t in DEFAULTS)
    return (
        text + f"[solver]\nrelative_tolerance = {relative!r}\n"
        f"displacement_tolerance_m = {displacement!r}\nvelocity_tolerance_m_per_s = {velocity!r}\n"
    )


def run(bearing, path):
    engine_text, error = model_md.run_engine(bearing, path)
    if error:
        raise SystemExit(f"{path}: {error}")
    return json.loads(engine_text)


def features(report, kind):
    """The compared values of one report."""
    envelope = report["envelope"]
    acceleration = report["channels"]["resonator_y"]["acceleration"]
    own = OWN_LINE[kind]
    values = {"own": envelope[own], "own/median": envelope[own] / envelope["median"], "median": envelope["median"]}
    values.update({f"line {line}": envelope[line] for line in LINES if line != own})
    values["resonator peak"] = acceleration["peak"]
    values["resonator rms"] = acceleration["rms"]
    return values


def deviation(value, reference):
    return abs(value - reference) / abs(reference)


def reports(bearing, out):
    """Each case of scripts/model_md.py run at every divisor of `TIGHTER`,
    case files into the emptied folder `out`: yields (name, case, the
    engine's JSON reports, defaults first)."""
    out = Path(out)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    for name, case in model_md.CASES.items():
        runs = []
        for divisor in TIGHTER:
            path = out / f"{name}-tol{divisor}.toml"
            path.write_text(case_file(case, divisor))
            runs.append(run(bearing, path))
        yield name, case, runs


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bearing", help="the `bearing` binary")
    parser.add_argument("--out", default="target/envelope-convergence", help="emptied, then case files")
    args = parser.parse_args()
    header = ("own", "own/median", "median", "others", "resonator peak", "resonator rms")
    print(f"{'case':38s}" + "".join(f"{h:>20s}" for h in header))
    for name, case, runs in reports(args.bearing, args.out):
        default, tenth, reference = (features(report, case.defect.kind) for report in runs)
        cells = {}
        for key in reference:
            cells[key] = (deviation(default[key], reference[key]), deviation(tenth[key], reference[key]))
        others = [key for key in cells if key.startswith("line ")]
        worst_other = max(others, key=lambda key: cells[key][0])
        row = [cells["own"], cells["own/median"], cells["median"], cells[worst_other]]
        row += [cells["resonator peak"], cells["resonator rms"]]
        text = "".join(f"{100 * d:>9.2f} % ({100 * t:5.2f})" for d, t in row)
        print(f"{name:38s}{text}   others: worst {worst_other[5:]}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
