#!/usr/bin/env python3
"""docs/ball-resolved-model.md sections 1-8 transcribed again, in Python with
SciPy: a check of the engine's `model = "ball-resolved"` from outside it.

Why: the ball-resolved model's own tests and its validation table (section
12) come from the engine's code; nothing held its dynamics to a second,
independent reading of the text. This file is one, written from
docs/ball-resolved-model.md and docs/model.md only, not from the Rust code.
What docs/model.md defines and the ball-resolved model reuses (geometry, the Hertz
constants K_i and K_o, the defect profiles and positions, the defect edge and
kink times, the rigid-ring static solution it starts from, the statistics
and floors) is taken from scripts/model_md.py, the already checked
transcription of docs/model.md; what the ball-resolved document adds (every ball
a body with its own inner and outer Hertz contact, its centrifugal force,
contact dashpots at zeta_c = 0.05, the restraint to the midpoint of its
curvature centres at 50 Hz and damping ratio 1, ball density 7850 kg/m^3,
the static path inertia, the orbit about the outer ring's static centre, the
integration in w = B - M) is written here.

    check    holds `bearing simulate CASE.toml --json` of a ball-resolved case
             to this transcription: the static solution (section 6: every
             ball's outer load Q_o, floor 1 N, and the ring positions, floor
             1 nm, to 1e-8 relative; measured 2e-11), then every channel's
             peak and rms against SciPy's DOP853 at tight tolerances (rtol
             1e-5, atol 1e-12 m and 1e-9 m/s), its steps ending on every
             defect edge and kink as the engine's do: the pedestal's to
             0.2 %, the shaft's and resonator's to 0.5 % (values under
             the floors of docs/model.md as zero), the bounds of scripts/model_md.py.
             One line when it passes (--verbose: the whole comparison), the
             whole comparison on stderr and exit status 1 when it fails.
    suite    writes every case below, runs the engine on each and checks
             each, on two processes (about 2.5 minutes on two cores); one
             line a case, a failing case's whole comparison on stderr, exit
             status 1 if any fails.
    toml     a case's engine case file.

Measured on these cases: the engine at its default tolerances is within
0.037 % of this transcription on every channel (pedestal 0.030 %), which is
its own tolerance error: at tolerance / 10 it comes within 0.005 % (shaft
0.011 %), and DOP853 here moves by under 0.003 % at tolerance / 10. A 1 %
change of the shaft damping in the engine's case file moves the pedestal's
rms by 0.3-0.4 % and fails the check; a 1 % change of the pedestal damping
moves it by 0.04-0.09 % only, under the bound.

Cases (model_md.py's, under `model = "ball-resolved"`, records shortened to
0.1 s so that the suite stays within about three minutes): the docs/model.md
section 7 cases `cwru-6205-outer` and `paper-6307-ball`, and on the 6205
rig `cwru-6205-inner-pivot`, `cwru-6205-ball-pivot` and
`cwru-6205-outer-rectangular` (a pit whose force jumps at its edges).

    target/methods-venv/bin/python scripts/ball_resolved.py toml paper-6307-ball > target/pb.toml
    target/release/bearing simulate target/pb.toml --json > target/pb.json
    target/methods-venv/bin/python scripts/ball_resolved.py check paper-6307-ball target/pb.json
    target/methods-venv/bin/python scripts/ball_resolved.py suite target/release/bearing
"""

import argparse
import io
import json
import multiprocessing
import shutil
import sys
from dataclasses import replace
from math import pi
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import model_md  # docs/model.md sections 1-6, beside this file

RECORD = 0.1  # s, every case's record here (the benchmark cases have 0.5 s)
CASES = {
    name: replace(model_md.CASES[name], record=RECORD)
    for name in (
        "cwru-6205-outer",
        "paper-6307-ball",
        "cwru-6205-inner-pivot",
        "cwru-6205-ball-pivot",
        "cwru-6205-outer-rectangular",
    )
}


def case_toml(case):
    """The engine's case file: model_md's, with the ball-resolved model selected."""
    text = model_md.case_toml(case)
    assert text.startswith('model = "rigid-ring-6dof"\n')
    return text.replace('model = "rigid-ring-6dof"', 'model = "ball-resolved"', 1)


class BallResolved:
    """The ball-resolved model of one case (docs/ball-resolved-model.md).

    Ring coordinates q = (x_s, y_s, z_s, x_p, y_p, y_r) as in docs/model.md; ball
    j's centre B_j = (rho, z) in its orbital plane, rho the radial offset from
    the pitch circle about the orbit centre O, z the axial position
    (section 1)."""

    def __init__(
        self,
        case,
        ball_density=7850.0,
        contact_damping_ratio=0.05,
        restraint_frequency=50.0,
        restraint_damping_ratio=1.0,
    ):
        self.case = case
        self.rigid = rigid = model_md.Model(case)  # docs/model.md sections 1-4, 6
        d = case.ball_diameter
        self.ball_count = case.ball_count
        self.cage_speed = rigid.cage_speed
        self.offsets = rigid.offsets
        self.half_pitch = case.pitch_diameter / 2
        # Section 2 of docs/model.md, each contact on its own (section 3).
        self.inner_stiffness = rigid.raceway_stiffness(True)
        self.outer_stiffness = rigid.raceway_stiffness(False)
        # Section 3: a ball touches a raceway when its centre is (f - 1/2) D
        # from that groove's curvature centre.
        self.inner_reach = (case.groove_ratio - 0.5) * d
        self.outer_reach = (case.groove_ratio - 0.5) * d
        # Sections 2, 3 and 9.
        self.ball_mass = ball_density * pi * d**3 / 6
        self.contact_damping_ratio = contact_damping_ratio
        restraint_omega = 2 * pi * restraint_frequency
        self.restraint_stiffness = self.ball_mass * restraint_omega**2
        self.restraint_damping = 2 * restraint_damping_ratio * self.ball_mass * restraint_omega
        # Section 6: the static solution; the cage turns about the outer
        # ring's static centre O.
        self.statics = self.static_solution()
        rings = self.statics["rings"]
        self.orbit_centre = rings[3:5].copy()
        self.ring_equilibrium = rings
        self.ball_equilibrium_offset = self.statics["ball_offset_from_midpoint"]  # w at t = 0, (Z, 2)
        self.sample_times = rigid.sample_times

    # -- contact geometry (section 3) ----------------------------------------

    def centres(self, theta, rings, orbit_centre):
        """Curvature centres C_i, C_o (arrays (Z, 2): rho, z) of every ball."""
        cos_t, sin_t = np.cos(theta), np.sin(theta)
        shaft = (rings[0] - orbit_centre[0]) * cos_t + (rings[1] - orbit_centre[1]) * sin_t
        pedestal = (rings[3] - orbit_centre[0]) * cos_t + (rings[4] - orbit_centre[1]) * sin_t
        inner = np.stack([self.inner_reach + shaft, np.full_like(theta, rings[2])], axis=1)
        outer = np.stack(
            [-self.outer_reach + self.case.clearance / 2 + pedestal, np.zeros_like(theta)], axis=1
        )
        return inner, outer

    def clearances(self, t, inside):
        """(lambda_i, lambda_o) of every ball (section 5): each pit's clearance
        goes to the contact it opens, told apart by the raceway's rho_rel."""
        inner = np.zeros(self.ball_count)
        outer = np.zeros(self.ball_count)
        if inside is None:
            return inner, outer
        for j, xi, rho in self.rigid.positions_in_pit(t):
            if (j, rho) in inside:
                if rho == self.rigid.rho_outer:
                    outer[j] += self.rigid.profile(xi, rho)
                else:
                    inner[j] += self.rigid.profile(xi, rho)
        return inner, outer

    # -- statics (section 6) --------------------------------------------------

    def static_residual(self, unknowns):
        """Static equations (N) at t = 0, the orbit centre at the pedestal:
        five ring equations (x_s, y_s, z_s, x_p, y_p) and two per ball (rho,
        z), dampers out, the ball's centrifugal force and the inertia of its
        path riding M included. `unknowns` = (x_s, y_s, z_s, x_p, y_p,
        rho_0, z_0, rho_1, ...)."""
        c = self.case
        m, omega = self.ball_mass, self.cage_speed
        rings = np.concatenate([unknowns[:5], unknowns[4:5]])  # y_r = y_p
        balls = unknowns[5:].reshape(-1, 2)
        theta = self.offsets.copy()
        inner, outer = self.centres(theta, rings, rings[3:5])
        inner_load, inner_normal = self.hertz(balls - inner, self.inner_reach, self.inner_stiffness)
        outer_load, outer_normal = self.hertz(balls - outer, self.outer_reach, self.outer_stiffness)
        midpoint = (inner + outer) / 2
        restraint = self.restraint_stiffness * (balls - midpoint)
        dx, dy = rings[0] - rings[3], rings[1] - rings[4]
        ball_force = -inner_load[:, None] * inner_normal - outer_load[:, None] * outer_normal - restraint
        ball_force[:, 0] += m * omega**2 * (self.half_pitch + balls[:, 0])  # centrifugal, O at the pedestal
        ball_force[:, 0] += m * omega**2 * (dx * np.cos(theta) + dy * np.sin(theta)) / 2  # -m M_rho''
        f_inner = inner_load[:, None] * inner_normal + restraint / 2
        f_outer = outer_load[:, None] * outer_normal + restraint / 2
        fx, fy = np.sum(f_inner[:, 0] * np.cos(theta)), np.sum(f_inner[:, 0] * np.sin(theta))
        fz = np.sum(f_inner[:, 1])
        gx, gy = np.sum(f_outer[:, 0] * np.cos(theta)), np.sum(f_outer[:, 0] * np.sin(theta))
        (_, k_s, _), (_, k_p, _) = c.shaft, c.pedestal
        ring_residual = [
            fx - k_s * rings[0],
            fy - c.radial_load - k_s * rings[1],
            fz + c.axial_load - k_s * rings[2],
            gx - k_p * rings[3],
            gy - k_p * rings[4],
        ]
        return np.concatenate([ring_residual, ball_force.ravel()]), inner_load, outer_load

    @staticmethod
    def hertz(offset, reach, stiffness):
        """Hertz load (no dashpot) and unit normal n = (B - C)/|B - C|."""
        distance = np.hypot(offset[:, 0], offset[:, 1])
        deflection = np.maximum(distance - reach, 0.0)
        return stiffness * deflection * np.sqrt(deflection), offset / distance[:, None]

    def static_solution(self):
        """Newton from the rigid-ring model's static solution (section 6), each
        ball started from the massless ball's place on the line of centres
        (or, a ball in the gap, touching the outer raceway under its
        centrifugal force), then Newton on every unknown at once with a
        finite-difference Jacobian and a backtracking line search."""
        rigid = self.rigid.equilibrium
        rings = rigid.copy()
        inner, outer = self.centres(self.offsets.copy(), rings, rings[3:5])
        line = inner - outer
        length = np.hypot(line[:, 0], line[:, 1])
        direction = line / length[:, None]
        approach = length - self.inner_reach - self.outer_reach  # docs/model.md's delta, healthy
        k_n = self.rigid.stiffness
        outer_share = np.where(
            approach > 0,
            np.maximum(approach, 0.0) * (k_n / self.outer_stiffness) ** (2 / 3),
            (self.ball_mass * self.cage_speed**2 * self.half_pitch / self.outer_stiffness) ** (2 / 3),
        )
        balls = outer + (self.outer_reach + outer_share)[:, None] * direction
        unknowns = np.concatenate([rings[:5], balls.ravel()])
        scale = 1e-6  # m: Newton in micrometres
        x = unknowns / scale

        def residual(x_scaled):
            return self.static_residual(x_scaled * scale)[0]

        r = residual(x)
        iterations = 0
        for iterations in range(1, 60):
            step = 1e-6
            jacobian = np.empty((len(x), len(x)))
            for k in range(len(x)):
                e = np.zeros(len(x))
                e[k] = step
                jacobian[:, k] = (residual(x + e) - residual(x - e)) / (2 * step)
            newton_step = np.linalg.solve(jacobian, -r)
            norm = np.linalg.norm(r)
            factor = 1.0
            while True:
                trial = x + factor * newton_step
                r_trial = residual(trial)
                if np.linalg.norm(r_trial) < norm or factor < 1e-6:
                    break
                factor /= 2
            x, r = trial, r_trial
            if np.max(np.abs(r)) < 1e-9 and np.max(np.abs(factor * newton_step)) < 1e-9:
                break
        unknowns = x * scale
        residual_n, inner_load, outer_load = self.static_residual(unknowns)
        rings = np.concatenate([unknowns[:5], unknowns[4:5]])
        balls = unknowns[5:].reshape(-1, 2)
        inner, outer = self.centres(self.offsets.copy(), rings, rings[3:5])
        return {
            "rings": rings,
            "balls": balls,
            "ball_offset_from_midpoint": balls - (inner + outer) / 2,
            "inner_loads": inner_load,
            "outer_loads": outer_load,
            "residual": float(np.max(np.abs(residual_n))),
            "iterations": iterations,
        }

    # -- dynamics (sections 4, 5, 8) -----------------------------------------

    def accelerations(self, t, rings, ring_velocities, w, w_velocity, inside):
        """Ring accelerations (6) and w'' (Z, 2) of section 4, in the
        variables of section 8; positions absolute, w = B - M."""
        c = self.case
        m, omega = self.ball_mass, self.cage_speed
        theta = self.offsets + omega * t
        cos_t, sin_t = np.cos(theta), np.sin(theta)
        o = self.orbit_centre
        inner, outer = self.centres(theta, rings, o)
        # Rates of the curvature centres: the projection's rate, with the
        # omega_c terms of the turning radial direction (section 3).
        xs, ys, xp, yp = rings[0] - o[0], rings[1] - o[1], rings[3] - o[0], rings[4] - o[1]
        vxs, vys, vzs, vxp, vyp = ring_velocities[:5]
        shaft_rate = vxs * cos_t + vys * sin_t + omega * (-xs * sin_t + ys * cos_t)
        pedestal_rate = vxp * cos_t + vyp * sin_t + omega * (-xp * sin_t + yp * cos_t)
        inner_rate = np.stack([shaft_rate, np.full_like(theta, vzs)], axis=1)
        outer_rate = np.stack([pedestal_rate, np.zeros_like(theta)], axis=1)
        midpoint = (inner + outer) / 2
        midpoint_rate = (inner_rate + outer_rate) / 2
        ball = midpoint + w
        ball_rate = midpoint_rate + w_velocity
        lambda_inner, lambda_outer = self.clearances(t, inside)
        inner_load, inner_normal = self.contact(
            ball - inner, ball_rate - inner_rate, self.inner_reach, lambda_inner, self.inner_stiffness
        )
        outer_load, outer_normal = self.contact(
            ball - outer, ball_rate - outer_rate, self.outer_reach, lambda_outer, self.outer_stiffness
        )
        restraint = self.restraint_stiffness * w + self.restraint_damping * w_velocity  # F_m
        # Ball (section 4): the centrifugal force dT/du_j of section 2's
        # orbit term, m omega_c^2 (d_m/2 + u_j), u_j measured from O.
        ball_force = -inner_load[:, None] * inner_normal - outer_load[:, None] * outer_normal - restraint
        ball_force[:, 0] += m * omega**2 * (self.half_pitch + ball[:, 0])
        ball_acceleration = ball_force / m
        # Rings and resonator (docs/model.md section 5 with these forces).
        on_inner = inner_load[:, None] * inner_normal + restraint / 2
        on_outer = outer_load[:, None] * outer_normal + restraint / 2
        fx, fy, fz = np.sum(on_inner[:, 0] * cos_t), np.sum(on_inner[:, 0] * sin_t), np.sum(on_inner[:, 1])
        gx, gy = np.sum(on_outer[:, 0] * cos_t), np.sum(on_outer[:, 0] * sin_t)
        (m_s, k_s, c_s), (m_p, k_p, c_p), (m_r, k_r, c_r) = c.shaft, c.pedestal, c.resonator
        q, v = rings, ring_velocities
        resonator = c_r * (v[4] - v[5]) + k_r * (q[4] - q[5])
        ring_acceleration = np.array(
            [
                (fx - c_s * v[0] - k_s * q[0]) / m_s,
                (fy - c.radial_load - c_s * v[1] - k_s * q[1]) / m_s,
                (fz + c.axial_load - c_s * v[2] - k_s * q[2]) / m_s,
                (gx - c_p * v[3] - k_p * q[3]) / m_p,
                (gy - c_p * v[4] - k_p * q[4] - resonator) / m_p,
                resonator / m_r,
            ]
        )
        # M'' (section 8): half the sum of the two projections' second
        # derivatives; axially half of z_s''.
        a = ring_acceleration

        def projection_acceleration(ax, ay, vx, vy, x, y):
            turning = 2 * omega * (vy * cos_t - vx * sin_t) - omega**2 * (x * cos_t + y * sin_t)
            return ax * cos_t + ay * sin_t + turning

        shaft_acceleration = projection_acceleration(a[0], a[1], vxs, vys, xs, ys)
        pedestal_acceleration = projection_acceleration(a[3], a[4], vxp, vyp, xp, yp)
        midpoint_acceleration = np.stack(
            [(shaft_acceleration + pedestal_acceleration) / 2, np.full_like(theta, a[2] / 2)], axis=1
        )
        return ring_acceleration, ball_acceleration - midpoint_acceleration

    def contact(self, offset, rate, reach, clearance, stiffness):
        """Q = max(0, K delta^1.5 + c delta') where delta > 0 (section 3), with
        c = 2 zeta_c sqrt(1.5 K delta^0.5 m); delta' = n . (B' - C')."""
        distance = np.hypot(offset[:, 0], offset[:, 1])
        normal = offset / distance[:, None]
        deflection = distance - reach - clearance
        touching = deflection > 0
        deflection = np.where(touching, deflection, 0.0)
        root = np.sqrt(deflection)
        damping = 2 * self.contact_damping_ratio * np.sqrt(1.5 * stiffness * root * self.ball_mass)
        approach_rate = np.sum(normal * rate, axis=1)
        load = np.where(touching, np.maximum(stiffness * deflection * root + damping * approach_rate, 0.0), 0.0)
        return load, normal


class Deviation:
    """y' = f(t, y); y = (ring positions - equilibrium (6), w - w at t = 0 (2Z,
    interleaved rho, z), ring velocities (6), w' (2Z))."""

    def __init__(self, model):
        self.model = model
        self.size = 6 + 2 * model.ball_count
        self.inside = set()
        self.evaluations = 0

    def unpack(self, y):
        m, n = self.model, self.size
        rings = m.ring_equilibrium + y[:6]
        w = m.ball_equilibrium_offset + y[6:n].reshape(-1, 2)
        return rings, y[n : n + 6], w, y[n + 6 :].reshape(-1, 2)

    def accelerations(self, t, y, inside):
        return self.model.accelerations(t, *self.unpack(y), inside)

    def __call__(self, t, y):
        self.evaluations += 1
        ring_acceleration, w_acceleration = self.accelerations(t, y, self.inside)
        return np.concatenate([y[self.size :], ring_acceleration, w_acceleration.ravel()])


def integrate(case, factor=1.0):
    """Peak and rms of every ring channel (docs/model.md section 6), DOP853 at
    rtol 1e-5 factor, atol 1e-12 factor m and 1e-9 factor m/s, steps ending
    on every defect edge and kink; balls start on their steady path, w' = 0."""
    model = BallResolved(case)
    system = Deviation(model)
    n = system.size
    atol = np.array([1e-12 * factor] * n + [1e-9 * factor] * n)
    states, insides = model_md.integrate_between_events(
        model.rigid, system, np.zeros(2 * n), "DOP853", 1e-5 * factor, atol, f"DOP853 x{factor}"
    )
    accelerations = np.array(
        [
            system.accelerations(t, s, inside)[0]
            for t, s, inside in zip(model.sample_times, states.T, insides, strict=True)
        ]
    ).T
    statistics = model_md.peak_and_rms(states, accelerations, n, model_md.CHANNELS)
    return {"evaluations": system.evaluations, "statistics": statistics, "model": model}


def comparison(args, out):
    """The whole comparison of one case, printed to `out`: (the values
    outside their bounds, the worst relative deviation of each group: the
    static solution, the pedestal's, the shaft's and the resonator's
    statistics)."""
    case = CASES[args.case]
    with open(args.engine_json) as file:
        engine = json.load(file)
    failures = []
    worst = {"static": 0.0, "pedestal": 0.0, "shaft": 0.0, "resonator": 0.0}

    def compare(what, here, there, bound, floor, group):
        off = abs(there - here) / max(abs(here), floor)
        worst[group] = max(worst[group], off)
        mark = "ok" if off <= bound else "FAILED"
        print(f"  {what:38s} here {here: .9e}  engine {there: .9e}  {off:.2e}  {mark}", file=out)
        if off > bound:
            failures.append(what)

    if engine.get("model") not in (None, "ball-resolved"):
        failures.append(f"engine model {engine.get('model')!r}")
    model = BallResolved(case)
    statics, static = model.statics, engine["static"]
    print(
        f"{args.case}: static solution ({statics['iterations']} Newton iterations, residual "
        f"{statics['residual']:.1e} N), bound {args.static_bound:g} relative",
        file=out,
    )
    rings = statics["rings"]
    for k, axis in enumerate("xyz"):
        compare(f"shaft {axis} (m)", rings[k], static["shaft_position_m"][k], args.static_bound, 1e-9, "static")
    displacement = rings[:3] - np.array([rings[3], rings[4], 0.0])
    for k, axis in enumerate("xyz"):
        compare(f"d{axis} (m)", displacement[k], static["shaft_displacement_m"][k], args.static_bound, 1e-9, "static")
    for k, axis in enumerate("xy"):
        compare(f"pedestal {axis} (m)", rings[3 + k], static["pedestal_position_m"][k], args.static_bound, 1e-9, "static")
    compare("resonator y (m)", rings[5], static["resonator_position_m"], args.static_bound, 1e-9, "static")
    loads = statics["outer_loads"]
    if len(static["ball_loads_n"]) != len(loads):
        failures.append("ball count")
    for j, (here, there) in enumerate(zip(loads, static["ball_loads_n"], strict=False)):
        compare(f"ball {j} Q_o (N)", here, there, args.static_bound, 1.0, "static")

    reference = integrate(case, args.factor)
    print(
        f"{args.case}: peak and rms of every channel, engine against DOP853 x{args.factor:g} here "
        f"({reference['evaluations']} evaluations), bound {100 * args.bound:g} % for the pedestal, "
        f"{100 * args.bound_other:g} % for the rest (values under the floors of docs/model.md section 6 as zero)",
        file=out,
    )
    for (channel, quantity, statistic), here in reference["statistics"].items():
        there = engine["channels"][channel][quantity][statistic]
        floor = model_md.FLOORS[quantity]
        off = 0.0 if max(abs(here), abs(there)) < floor else abs(there - here) / max(abs(here), floor)
        group = channel.split("_")[0]
        worst[group] = max(worst[group], off)
        bound = args.bound if group == "pedestal" else args.bound_other
        mark = "ok" if off <= bound else "FAILED"
        what = f"{channel}.{quantity}.{statistic}"
        print(f"  {what:38s} here {here: .6e}  engine {there: .6e}  {100 * off:.4f} %  {mark}", file=out)
        if off > bound:
            failures.append(what)
    print(
        f"{args.case}: worst static {worst['static']:.1e}, worst pedestal statistic {100 * worst['pedestal']:.4f} %, "
        f"shaft {100 * worst['shaft']:.4f} %, resonator {100 * worst['resonator']:.4f} %",
        file=out,
    )
    if failures:
        print(f"{args.case}: FAILED: {', '.join(failures)}", file=out)
    return failures, worst


def check(args):
    """One line when the engine's report agrees with this transcription (the
    whole comparison too with --verbose); else the whole comparison on
    stderr and exit status 1."""
    report = io.StringIO()
    failures, _ = comparison(args, report)
    lines = report.getvalue().splitlines()
    if not failures:
        print("\n".join(lines) if args.verbose else lines[-1], flush=True)
        return 0
    print(report.getvalue(), end="", file=sys.stderr, flush=True)
    return 1


def _run_case(task):
    """One suite case: case file, engine run, check. (name, failures, worst,
    the whole comparison); a case the engine fails on has no worst."""
    args, name = task
    out = Path(args.out)
    case_file = out / f"{name}.toml"
    case_file.write_text(case_toml(CASES[name]))
    engine_text, error = model_md.run_engine(args.bearing, case_file)
    if error:
        return name, [error], None, f"{name}: {error}\n"
    engine_json = out / f"{name}.json"
    engine_json.write_text(engine_text)
    report = io.StringIO()
    failures, worst = comparison(argparse.Namespace(**{**vars(args), "case": name, "engine_json": engine_json}), report)
    return name, failures, worst, report.getvalue()


def run_suite(args):
    """`comparison` for every case, the engine run on each, on
    `args.processes` processes: yields `_run_case`'s (name, failures, worst,
    the whole comparison) a case."""
    out = Path(args.out)
    shutil.rmtree(out, ignore_errors=True)  # no stale case from an older run
    out.mkdir(parents=True)
    # The slowest cases first, so that two processes finish together.
    names = sorted(CASES, key=lambda name: name != "cwru-6205-outer-rectangular")
    with multiprocessing.Pool(args.processes) as pool:
        yield from pool.imap(_run_case, [(args, name) for name in names])


def suite(args):
    """`check` for every case: one line a case, a failing case's whole
    comparison on stderr."""
    failed = []
    for name, failures, _, report in run_suite(args):
        if failures:
            print(report, end="", file=sys.stderr, flush=True)
            failed.append(name)
        else:
            print(report.splitlines()[-1], flush=True)
    if failed:
        print(f"FAILED: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    bounds = model_md.bounds_arguments()
    bounds.add_argument(
        "--static-bound", type=float, default=1e-8, help="relative bound, static solution (default 1e-8)"
    )
    check_parser = commands.add_parser(
        "check", parents=[bounds], help="hold `bearing simulate --json` of a ball-resolved case to this transcription"
    )
    check_parser.add_argument("case", choices=sorted(CASES))
    check_parser.add_argument("engine_json")
    check_parser.add_argument("--verbose", action="store_true", help="the whole comparison also when it passes")
    suite_parser = commands.add_parser(
        "suite", parents=[bounds], help="run BEARING on every case into --out and `check` each"
    )
    suite_parser.add_argument("bearing", help="the `bearing` binary")
    suite_parser.add_argument("--out", default="target/ball-resolved-md", help="emptied, then case files and JSON reports")
    suite_parser.add_argument("--processes", type=int, default=2)
    toml_parser = commands.add_parser("toml", help="the engine's case file for a case")
    toml_parser.add_argument("case", choices=sorted(CASES))
    args = parser.parse_args()
    if args.command == "toml":
        print(case_toml(CASES[args.case]), end="")
        return 0
    return {"check": check, "suite": suite}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
