#!/usr/bin/env python3
"""docs/model.md sections 1-6, 9 (waviness) and 10 transcribed again, in Python with SciPy, for the two
benchmark cases of section 7 and variants of them (every defect kind and
profile among them): a check of the engine's dynamics from outside it, and
a bench for integration methods.

Why: docs/model.md section 8 lists static and closed-form values only; the
dynamic statistics are "deliberately not listed", since they are checked
against independent implementations. This file is one, written from
docs/model.md and not from the Rust code: plain NumPy, SciPy's integrators
(Hairer's DOP853 for the reference), nothing shared with the engine but the
text of the model. Two uses:

    check    holds `bearing simulate CASE.toml --json` to this
             transcription: the static solution, and every channel's peak
             and rms against DOP853 at tight tolerances, the pedestal's
             (what the convergence rule of section 7 looks at) to 0.2 %, the
             shaft's and resonator's to 0.5 %. `suite BEARING` runs the
             engine on every case below and checks each (.ci/run, `just
             crosscheck`); `toml` writes a case's engine case file.
    methods  how many right-hand-side evaluations Dormand-Prince 5(4)
             (SciPy's RK45), DOP853 (8th order, 5th and 3rd order
             estimates, 7th order dense output) and Bogacki-Shampine 3(2)
             take for a given accuracy of those statistics: issue 6's
             question whether a higher-order pair would pay.

Both integrate the state as the engine does (deviation from the static
equilibrium; positions then velocities; tolerances `factor` times rtol
1e-5, 1e-12 m, 1e-9 m/s, the engine's default being factor 50) with steps
that end on every defect edge and kink (a pivot profile's centre and depth
cap), the balls inside a pit looked up once between two such events, as the
engine does. Cases: `cwru-6205-outer` and `paper-6307-ball` (docs/model.md
section 7), and `cwru-6205-KIND-PROFILE` (the engine's
`Case::cwru_6205_every_kind_and_profile`: KIND outer, inner or ball, PROFILE
rectangular, half_sine or pivot, w = 0.5 mm, H = 0.1 mm, 0.2 s records),
`paper-6307-KIND-r0.6` (the seed paper's largest outer and ball pits),
two pits shallower than the ball's sag (`...-shallow`), and
`cwru-6205-outer-ramp`, the outer pit on a 1000 to 2000 rpm run-up over a
0.2 s record (section 10: the shaft angle the integral of the speed), and
`paper-6307-wavy`, the 6307's ball pit with waviness on both raceways and
one ball (section 9), over a 0.2 s record.

    python3 -m venv target/methods-venv
    target/methods-venv/bin/pip install numpy scipy
    bearing simulate sweeps/cases/paper-6307-ball.toml --json > target/paper.json
    target/methods-venv/bin/python scripts/model_md.py check paper-6307-ball target/paper.json
    target/methods-venv/bin/python scripts/model_md.py suite target/release/bearing
    target/methods-venv/bin/python scripts/model_md.py toml cwru-6205-inner-rectangular > target/inner.toml
    target/methods-venv/bin/python scripts/model_md.py methods paper-6307-ball
"""

import argparse
import io
import json
import multiprocessing
import shutil
import subprocess
import sys
from dataclasses import dataclass, replace
from itertools import pairwise
from math import log, pi, sqrt
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve


@dataclass(frozen=True)
class Defect:
    kind: str  # "outer", "inner" or "ball"
    width: float  # w (m)
    depth: float  # H (m)
    profile: str = "pivot"  # "rectangular", "half_sine" or "pivot"
    angle: float = -pi / 2  # phi_d (rad), outer and inner (at t = 0)
    ball: int = 0  # j_d, ball
    spin_phase: float = pi / 2  # phi_b0 (rad), ball


@dataclass(frozen=True)
class Case:
    """docs/model.md section 7; parameters shared by both cases as defaults."""

    ball_count: int
    ball_diameter: float
    pitch_diameter: float
    speed_rpm: float
    radial_load: float
    axial_load: float
    defect: Defect
    clearance: float = 10e-6
    groove_ratio: float = 0.52
    elastic_modulus: float = 2.0e11
    poisson_ratio: float = 0.3
    shaft: tuple = (1.0, 0.0, 1400.0)  # mass, stiffness, damping
    pedestal: tuple = (6.0, 1.5e7, 2200.0)
    resonator: tuple = (1.0, 8.9e8, 9400.0)
    settle: float = 0.05
    record: float = 0.5
    sample_rate: float = 50000.0
    end_speed_rpm: float | None = None  # section 10: a ramp over the record
    # Section 9: (surface, order n, amplitude A (m), phase psi (rad)), surface
    # "outer", "inner" or ("ball", j); at most one a surface, as in a case file.
    waviness: tuple = ()


CASES = {
    "cwru-6205-outer": Case(9, 7.94e-3, 39.04e-3, 1797.0, 500.0, 0.0, Defect("outer", 0.5e-3, 0.1e-3)),
    "paper-6307-ball": Case(8, 13.494e-3, 57.5e-3, 3000.0, 2000.0, 3000.0, Defect("ball", 0.8e-3, 0.1e-3)),
}
# Every defect kind and profile on the cwru-6205-outer rig, w = 0.5 mm, H =
# 0.1 mm, 0.2 s records: the set the engine's bench and reference-path test
# run (outer at -pi/2, inner at 0, ball 0 at spin phase pi/2).
for _kind in ("outer", "inner", "ball"):
    for _profile in ("rectangular", "half_sine", "pivot"):
        CASES[f"cwru-6205-{_kind}-{_profile}"] = replace(
            CASES["cwru-6205-outer"],
            defect=Defect(_kind, 0.5e-3, 0.1e-3, _profile, angle=0.0 if _kind == "inner" else -pi / 2),
            record=0.2,
        )
# The seed paper's largest pits (radius 0.6 mm) on the 6307 under its axial
# load, and pits shallower than the ball's sag, where the depth H bounds the
# clearance (the pivot profile's depth cap, a rectangular pit's lambda = H).
for _kind in ("outer", "ball"):
    CASES[f"paper-6307-{_kind}-r0.6"] = replace(
        CASES["paper-6307-ball"], defect=Defect(_kind, 1.2e-3, 0.1e-3), record=0.2
    )
for _kind, _profile in (("outer", "pivot"), ("inner", "rectangular")):
    CASES[f"cwru-6205-{_kind}-{_profile}-shallow"] = replace(
        CASES[f"cwru-6205-{_kind}-{_profile}"],
        defect=replace(CASES[f"cwru-6205-{_kind}-{_profile}"].defect, depth=2e-6),
    )
# Section 10: a run-up from 1000 to 2000 rpm over the record.
CASES["cwru-6205-outer-ramp"] = replace(CASES["cwru-6205-outer"], speed_rpm=1000.0, end_speed_rpm=2000.0, record=0.2)
# Section 9: waviness of both raceways and of ball 0, with the ball pit.
CASES["paper-6307-wavy"] = replace(
    CASES["paper-6307-ball"],
    record=0.2,
    waviness=(("outer", 9, 0.3e-6, 0.4), ("inner", 7, 0.2e-6, -1.0), (("ball", 0), 4, 0.1e-6, 2.0)),
)
SHIPPED = ("cwru-6205-outer", "paper-6307-ball")  # as sweeps/cases/NAME.toml


def number(x):
    """`x` for a TOML file, without the float's last-digit noise (7.94, not 7.9399999999999995)."""
    return repr(float(f"{x:.12g}"))


def case_toml(case: Case) -> str:
    """The engine's case file for `case`, every parameter of docs/model.md written out."""
    d = case.defect
    where = (
        f"angle_deg = {number(d.angle * 180 / pi)}"
        if d.kind != "ball"
        else f"ball = {d.ball}\nspin_phase_deg = {number(d.spin_phase * 180 / pi)}"
    )
    (m_s, k_s, c_s), (m_p, k_p, c_p), (m_r, k_r, c_r) = case.shaft, case.pedestal, case.resonator
    return f"""model = "rigid-ring-6dof"
[bearing]
ball_count = {case.ball_count}
ball_diameter_mm = {number(case.ball_diameter * 1e3)}
pitch_diameter_mm = {number(case.pitch_diameter * 1e3)}
inner_groove_ratio = {number(case.groove_ratio)}
outer_groove_ratio = {number(case.groove_ratio)}
contact_angle_deg = 0.0
clearance_um = {number(case.clearance * 1e6)}
elastic_modulus_gpa = {number(case.elastic_modulus / 1e9)}
poisson_ratio = {number(case.poisson_ratio)}
[operating]
speed_rpm = {number(case.speed_rpm)}
radial_load_n = {number(case.radial_load)}
axial_load_n = {number(case.axial_load)}
{"" if case.end_speed_rpm is None else f"end_speed_rpm = {number(case.end_speed_rpm)}"}
[support]
shaft_mass_kg = {number(m_s)}
shaft_stiffness_n_per_m = {number(k_s)}
shaft_damping_ns_per_m = {number(c_s)}
pedestal_mass_kg = {number(m_p)}
pedestal_stiffness_n_per_m = {number(k_p)}
pedestal_damping_ns_per_m = {number(c_p)}
resonator_mass_kg = {number(m_r)}
resonator_stiffness_n_per_m = {number(k_r)}
resonator_damping_ns_per_m = {number(c_r)}
[[defects]]
kind = "{d.kind}"
width_mm = {number(d.width * 1e3)}
depth_mm = {number(d.depth * 1e3)}
profile = "{d.profile}"
{where}
[simulation]
settle_s = {number(case.settle)}
record_s = {number(case.record)}
sample_rate_hz = {number(case.sample_rate)}
cage_angle_deg = 0.0
""" + surface_toml(case)


def surface_toml(case: Case) -> str:
    """`[surface]` for the case's waviness, or nothing."""
    if not case.waviness:
        return ""
    lines = ["[surface]"]
    for surface, order, amplitude, phase in case.waviness:
        name = surface if isinstance(surface, str) else "ball"
        lines += [
            f"{name}_waviness_order = {order}",
            f"{name}_waviness_um = {number(amplitude * 1e6)}",
            f"{name}_waviness_phase_deg = {number(phase * 180 / pi)}",
        ]
        if name == "ball":
            lines.append(f"ball_waviness_ball = {surface[1]}")
    return "\n".join(lines) + "\n"


def wrap(angle):
    """To (-pi, pi] (the boundary itself never matters here)."""
    return angle - 2 * pi * np.round(angle / (2 * pi))


class Model:
    def __init__(self, case: Case):
        self.case = c = case
        d = c.ball_diameter
        # Section 1.
        self.gamma = d / c.pitch_diameter
        self.inner_radius = (c.pitch_diameter - d) / 2
        self.outer_radius = (c.pitch_diameter + d) / 2
        self.a0 = (2 * c.groove_ratio - 1) * d
        self.shaft_speed = 2 * pi * c.speed_rpm / 60
        self.cage_speed = self.shaft_speed * (1 - self.gamma) / 2
        self.bsf = self.shaft_speed / (2 * pi) * c.pitch_diameter / (2 * d) * (1 - self.gamma**2)
        self.offsets = 2 * pi * np.arange(c.ball_count) / c.ball_count
        # Section 10: omega_s(t) = w0 until the record, then w0 + a (t - t_settle)
        # up to w1 at its end, then w1. Every angle is a constant times phi_s(t),
        # so the kinematics below take `self.tau(t) = phi_s(t) / w0` where
        # section 1 has `t`.
        self.end_speed = self.shaft_speed if c.end_speed_rpm is None else 2 * pi * c.end_speed_rpm / 60
        self.acceleration = (self.end_speed - self.shaft_speed) / c.record
        # Section 2.
        self.stiffness = (self.raceway_stiffness(True) ** (-2 / 3) + self.raceway_stiffness(False) ** (-2 / 3)) ** (-1.5)
        # Section 4.
        self.rho_outer = 2 / d - 1 / self.outer_radius
        self.rho_inner = 2 / d + 1 / self.inner_radius
        self.tracks = self.defect_tracks()
        self.equilibrium = self.static_equilibrium()
        self.sample_times = c.settle + np.arange(round(c.record * c.sample_rate)) / c.sample_rate

    def shaft_angle(self, t):
        """phi_s(t), the integral of the speed (section 10)."""
        c, w0 = self.case, self.shaft_speed
        if c.end_speed_rpm is None or t <= c.settle:
            return w0 * t
        s = min(t, c.settle + c.record) - c.settle
        ramp = w0 * c.settle + w0 * s + self.acceleration * s * s / 2
        return ramp + self.end_speed * max(t - c.settle - c.record, 0.0)

    def tau(self, t):
        return t if self.case.end_speed_rpm is None else self.shaft_angle(t) / self.shaft_speed

    def time_of_tau(self, tau):
        """The t with tau(t) = tau: phi_s(t) = w0 tau solved piece by piece."""
        c, w0, a = self.case, self.shaft_speed, self.acceleration
        if c.end_speed_rpm is None:
            return tau
        phi = w0 * tau
        if phi <= w0 * c.settle:
            return phi / w0
        ramp_end = self.shaft_angle(c.settle + c.record)
        if phi > ramp_end:
            return c.settle + c.record + (phi - ramp_end) / self.end_speed
        left = phi - w0 * c.settle
        if a == 0:
            return c.settle + left / w0
        return c.settle + (-w0 + sqrt(w0 * w0 + 2 * a * left)) / a

    def raceway_stiffness(self, inner):
        c, d = self.case, self.case.ball_diameter
        e_prime = c.elastic_modulus / (1 - c.poisson_ratio**2)
        rx = 1 / ((2 / d) / ((1 - self.gamma) if inner else (1 + self.gamma)))
        ry = 1 / (2 / d - 1 / (c.groove_ratio * d))
        r = 1 / (1 / rx + 1 / ry)
        ratio = ry / rx
        second_kind = 1 + (pi / 2 - 1) / ratio
        first_kind = pi / 2 + (pi / 2 - 1) * log(ratio)
        return pi * ratio ** (2 / pi) * e_prime * sqrt(r * second_kind / (4.5 * first_kind**3))

    @property
    def defect(self):
        return self.case.defect

    def profile(self, xi, rho):
        """lambda at `xi` of a pit known to hold the ball (section 4)."""
        d = self.defect
        xi = min(abs(xi), 1.0)
        deepest = min(d.depth, (d.width**2 / 8) * rho)
        if d.profile == "rectangular":
            return deepest
        if d.profile == "half_sine":
            return deepest * np.cos(pi * xi / 2)
        return min(d.depth, (rho / 2) * ((d.width / 2) * (1 - xi)) ** 2)

    def defect_tracks(self):
        """(ball, rate, phase, radius, rho_rel) of every ball and raceway the
        defect can meet: the pit coordinate is `u = radius wrap(rate t +
        phase)` (section 4)."""
        d = self.defect
        if d.kind == "outer":
            return [(j, self.cage_speed, o - d.angle, self.outer_radius, self.rho_outer) for j, o in enumerate(self.offsets)]
        if d.kind == "inner":
            rate = self.cage_speed - self.shaft_speed
            return [(j, rate, o - d.angle, self.inner_radius, self.rho_inner) for j, o in enumerate(self.offsets)]
        rate, radius = 2 * pi * self.bsf, self.case.ball_diameter / 2
        return [(d.ball, rate, d.spin_phase, radius, self.rho_outer), (d.ball, rate, d.spin_phase - pi, radius, self.rho_inner)]

    def positions_in_pit(self, t):
        """(ball, xi, rho_rel) of every track near the pit (|xi| <= 1.5)."""
        half = self.defect.width / 2
        found = []
        for ball, rate, phase, radius, rho in self.tracks:
            xi = radius * wrap(rate * self.tau(t) + phase) / half
            if abs(xi) <= 1.5:
                found.append((ball, xi, rho))
        return found

    def inside_between(self, start, end):
        """Which (ball, rho_rel) tracks are inside the pit from `start` to
        `end`, two events apart: looked up once, at the middle, so that a
        rectangular pit's jump is never met by a stage on the wrong side."""
        return {(j, rho) for j, xi, rho in self.positions_in_pit((start + end) / 2) if abs(xi) <= 1}

    def clearances(self, t, inside):
        """lambda_j of every ball (section 4); `inside` from `inside_between`."""
        clearance = np.zeros(self.case.ball_count)
        for j, xi, rho in self.positions_in_pit(t):
            if (j, rho) in inside:
                clearance[j] += self.profile(xi, rho)
        return clearance

    def waviness(self, t, theta):
        """Section 9: lambda_i + lambda_o of every ball's waviness at orbital
        angles `theta`; the ball's spin phase phi_b = 2 pi BSF t."""
        clearance = np.zeros(self.case.ball_count)
        tau = self.tau(t)
        for surface, order, amplitude, phase in self.case.waviness:
            if surface == "outer":
                clearance += amplitude * np.cos(order * theta + phase)
            elif surface == "inner":
                clearance += amplitude * np.cos(order * (theta - self.shaft_speed * tau) + phase)
            else:
                spin = 2 * pi * self.bsf * tau
                clearance[surface[1]] += amplitude * (
                    np.cos(order * spin + phase) + np.cos(order * (spin + pi) + phase)
                )
        return clearance

    def events(self, t_end):
        """Times in (0, t_end) where a ball meets a pit's edge, or a pivot
        profile's centre or depth cap: where the force jumps or kinks."""
        d, half = self.defect, self.defect.width / 2
        times = []
        for _, rate, phase, radius, rho in self.tracks:
            xis = [-1.0, 1.0]
            if d.profile == "pivot":
                xis.append(0.0)
                reach = sqrt(2 * d.depth / rho) / half  # (1 - |xi|) where the cap starts
                if reach < 1:
                    xis += [-(1 - reach), 1 - reach]
            for xi in xis:
                target = xi * half / radius
                ends = [(rate * tau + phase - target) / (2 * pi) for tau in (0.0, self.tau(t_end))]
                for k in range(int(np.floor(min(ends))), int(np.ceil(max(ends))) + 1):
                    t = self.time_of_tau((target - phase + 2 * pi * k) / rate)
                    if 0 < t < t_end:
                        times.append(t)
        return sorted(set(times))

    def contact_forces(self, t, dx, dy, dz, inside=None):
        """Section 3: (F_x, F_y, F_z) on the inner ring, and the ball loads;
        healthy when `inside` is None."""
        theta = self.offsets + self.cage_speed * self.tau(t)
        cos_theta, sin_theta = np.cos(theta), np.sin(theta)
        radial = self.a0 - self.case.clearance / 2 + dx * cos_theta + dy * sin_theta
        distance = np.sqrt(radial * radial + dz * dz)
        deflection = distance - self.a0
        if inside is not None:
            deflection = deflection - self.clearances(t, inside) - self.waviness(t, theta)
        deflection = np.maximum(deflection, 0.0)
        load = self.stiffness * deflection * np.sqrt(deflection)
        cos_alpha, sin_alpha = radial / distance, dz / distance
        forces = (
            -np.sum(load * cos_alpha * cos_theta),
            -np.sum(load * cos_alpha * sin_theta),
            -np.sum(load * sin_alpha),
        )
        return forces, load

    def static_equilibrium(self):
        """Positions (x_s, y_s, z_s, x_p, y_p, y_r) of the healthy bearing at t = 0 (section 6)."""
        c = self.case

        def residual(relative):
            (fx, fy, fz), _ = self.contact_forces(0.0, *relative, inside=None)
            return [fx * 1e-3, (fy - c.radial_load) * 1e-3, (fz + c.axial_load) * 1e-3]

        relative = fsolve(residual, [0.0, -2e-5, 5e-5 if c.axial_load > 0 else 0.0], xtol=1e-12)
        (fx, fy, _), _ = self.contact_forces(0.0, *relative, inside=None)
        x_p, y_p = -fx / c.pedestal[1], -fy / c.pedestal[1]
        return np.array([relative[0] + x_p, relative[1] + y_p, relative[2], x_p, y_p, y_p])

    def accelerations(self, t, q, v, inside):
        """Section 5, positions and velocities absolute."""
        c = self.case
        (fx, fy, fz), _ = self.contact_forces(t, q[0] - q[3], q[1] - q[4], q[2], inside)
        (m_s, k_s, c_s), (m_p, k_p, c_p), (m_r, k_r, c_r) = c.shaft, c.pedestal, c.resonator
        resonator = c_r * (v[4] - v[5]) + k_r * (q[4] - q[5])
        return np.array(
            [
                (fx - c_s * v[0] - k_s * q[0]) / m_s,
                (fy - c.radial_load - c_s * v[1] - k_s * q[1]) / m_s,
                (fz + c.axial_load - c_s * v[2] - k_s * q[2]) / m_s,
                (-fx - c_p * v[3] - k_p * q[3]) / m_p,
                (-fy - c_p * v[4] - k_p * q[4] - resonator) / m_p,
                resonator / m_r,
            ]
        )


class Deviation:
    """y' = f(t, y), y = (positions - equilibrium, velocities); counts its calls."""

    def __init__(self, model):
        self.model = model
        self.evaluations = 0
        self.inside = set()  # of the stretch being integrated

    def __call__(self, t, y):
        self.evaluations += 1
        m = self.model
        return np.concatenate([y[6:], m.accelerations(t, m.equilibrium + y[:6], y[6:], self.inside)])


CHANNELS = (
    ("shaft_x", 0), ("shaft_y", 1), ("shaft_z", 2), ("pedestal_x", 3), ("pedestal_y", 4), ("resonator_y", 5),
)  # fmt: skip
PEDESTAL = CHANNELS[3:5]
# Section 6: a value under its floor counts as zero.
FLOORS = {"displacement": 1e-12, "velocity": 1e-9, "acceleration": 1e-6}


def integrate_between_events(model, system, y, method, rtol, atol, what):
    """`system` (y' = f(t, y), with the set `inside` of the stretch being
    integrated) from y at t = 0 to `model`'s last sample, in stretches that
    end on every defect edge and kink (`model.events`), the balls inside a
    pit looked up once a stretch: the states at the sample times (columns)
    and the `inside` set of each sample."""
    times = model.sample_times
    t_end = times[-1]
    bounds = [0.0, *model.events(t_end), t_end]
    columns, insides = [], []
    for start, end in pairwise(bounds):
        system.inside = model.inside_between(start, end)
        within = times[(times > start) & (times < end)]
        solution = solve_ivp(
            system, (start, end), y, method=method, rtol=rtol, atol=atol, t_eval=np.append(within, end), max_step=1e-3
        )
        if not solution.success:
            raise RuntimeError(f"{what}: {solution.message}")
        columns.append(solution.y[:, :-1])
        insides += [system.inside] * len(within)
        y = solution.y[:, -1]
    columns.append(y[:, None])
    insides.append(system.inside)
    states = np.hstack(columns)
    assert states.shape[1] == len(times), states.shape
    return states, insides


def peak_and_rms(states, accelerations, velocity_offset, channels):
    """docs/model.md section 6's peak and rms of each channel's displacement
    (state row `index`), velocity (row `velocity_offset + index`) and
    acceleration (row `index` of `accelerations`)."""
    statistics = {}
    for channel, index in channels:
        for quantity, series in (
            ("displacement", states[index]),
            ("velocity", states[velocity_offset + index]),
            ("acceleration", accelerations[index]),
        ):
            statistics[(channel, quantity, "peak")] = float(np.max(np.abs(series)))
            statistics[(channel, quantity, "rms")] = float(np.sqrt(np.mean(series * series)))
    return statistics


def integrate(name, method, factor, free_components=(), channels=PEDESTAL):
    """Peak and rms of `channels` for one method and tolerance factor;
    `free_components` (state indices) are left out of the error norm
    (absolute tolerances 1e6 times looser)."""
    model = Model(CASES[name])
    atol = np.array([1e-12 * factor] * 6 + [1e-9 * factor] * 6)
    atol[list(free_components)] *= 1e6
    system = Deviation(model)
    states, insides = integrate_between_events(
        model, system, np.zeros(12), method, 1e-5 * factor, atol, f"{name}, {method} x{factor}"
    )
    accelerations = np.array(
        [
            model.accelerations(t, model.equilibrium + s[:6], s[6:], inside)
            for t, s, inside in zip(model.sample_times, states.T, insides)
        ]
    ).T
    statistics = peak_and_rms(states, accelerations, 6, channels)
    return {"method": method, "factor": factor, "evaluations": system.evaluations, "statistics": statistics}


def worst_deviation(statistics, reference):
    key = max(reference, key=lambda k: abs(statistics[k] / reference[k] - 1))
    return abs(statistics[key] / reference[key] - 1), ".".join(key)


def comparison(args, out):
    """The whole comparison of one case, printed to `out`: (the values
    outside their bounds, the worst relative deviation of the static
    solution, of a pedestal statistic and of any channel's)."""
    model = Model(CASES[args.case])
    with open(args.engine_json) as engine_file:
        engine = json.load(engine_file)
    failures = []
    worst = {"static": 0.0, "pedestal": 0.0, "every": 0.0}

    def compare(what, here, there, bound):
        off = abs(there - here) / max(abs(here), bound[1])
        worst["static"] = max(worst["static"], off)
        mark = "ok" if off <= bound[0] else "FAILED"
        print(f"  {what:38s} here {here: .6e}  engine {there: .6e}  {mark}", file=out)
        if off > bound[0]:
            failures.append(what)

    print(f"{args.case}: static solution", file=out)
    relative = model.equilibrium[:3] - np.array([model.equilibrium[3], model.equilibrium[4], 0.0])
    for axis, here, there in zip("xyz", relative, engine["static"]["shaft_displacement_m"]):
        compare(f"d{axis} (m)", here, there, (1e-6, 1e-9))
    compare("y_p (m)", model.equilibrium[4], engine["static"]["pedestal_position_m"][1], (1e-6, 1e-9))
    _, loads = model.contact_forces(0.0, *relative, inside=None)
    compare("max ball load (N)", float(np.max(loads)), engine["static"]["max_ball_load_n"], (1e-6, 1.0))

    reference = integrate(args.case, "DOP853", args.factor, channels=CHANNELS)
    print(
        f"{args.case}: peak and rms of every channel, engine against DOP853 x{args.factor:g} here "
        f"({reference['evaluations']} evaluations), bound {100 * args.bound:g} % for the pedestal, "
        f"{100 * args.bound_other:g} % for the rest (values under the floors of docs/model.md section 6 as zero)",
        file=out,
    )
    for (channel, quantity, statistic), here in reference["statistics"].items():
        there = engine["channels"][channel][quantity][statistic]
        floor = FLOORS[quantity]
        off = 0.0 if max(abs(here), abs(there)) < floor else abs(there - here) / max(abs(here), floor)
        worst["every"] = max(worst["every"], off)
        if channel.startswith("pedestal"):
            worst["pedestal"] = max(worst["pedestal"], off)
        bound = args.bound if channel.startswith("pedestal") else args.bound_other
        mark = "ok" if off <= bound else "FAILED"
        what = f"{channel}.{quantity}.{statistic}"
        print(f"  {what:38s} here {here: .6e}  engine {there: .6e}  {100 * off:.4f} %  {mark}", file=out)
        if off > bound:
            failures.append(what)
    print(
        f"{args.case}: worst static {worst['static']:.1e}, worst pedestal statistic {100 * worst['pedestal']:.4f} %, "
        f"worst of every channel {100 * worst['every']:.4f} %",
        file=out,
    )
    return failures, worst


def check(args):
    """Exit 1 unless the engine's report agrees with this transcription."""
    failures, _ = comparison(args, sys.stdout)
    if failures:
        print(f"{args.case}: FAILED: {', '.join(failures)}", file=sys.stderr)
        return 1
    return 0


def run_engine(bearing, case_file):
    """`bearing simulate CASE_FILE --json`: (its JSON text, None), or (None,
    why it failed) when the engine exits non-zero."""
    engine = subprocess.run([bearing, "simulate", str(case_file), "--json"], capture_output=True, text=True, check=False)
    if engine.returncode != 0:
        return None, f"bearing simulate failed: {engine.stderr.strip()}"
    return engine.stdout, None


def run_suite(args):
    """`comparison` for every case, the engine run on each: the shipped
    cases as they stand in sweeps/cases/, the others from `case_toml`.
    Yields (name, failures, worst, the whole comparison) a case; a case the
    engine fails on has failures [its error] and no worst."""
    out = Path(args.out)
    shutil.rmtree(out, ignore_errors=True)  # no stale case from an older run
    out.mkdir(parents=True)
    for name, case in CASES.items():
        case_file = out / f"{name}.toml"
        if name in SHIPPED:
            shutil.copy(Path(args.cases) / f"{name}.toml", case_file)
        else:
            case_file.write_text(case_toml(case))
        engine_text, error = run_engine(args.bearing, case_file)
        if error:
            yield name, [error], None, f"{name}: {error}\n"
            continue
        engine_json = out / f"{name}.json"
        engine_json.write_text(engine_text)
        report = io.StringIO()
        failures, worst = comparison(argparse.Namespace(**{**vars(args), "case": name, "engine_json": engine_json}), report)
        if failures:
            print(f"{name}: FAILED: {', '.join(failures)}", file=report)
        yield name, failures, worst, report.getvalue()


def suite(args):
    """`check` for every case: one line a case, a failing case's whole
    comparison on stderr."""
    failed = []
    for name, failures, _, report in run_suite(args):
        if failures:
            print(report, end="", file=sys.stderr)
            failed.append(name)
        else:
            print(report.splitlines()[-1])
    if failed:
        print(f"FAILED: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


def _integrate(task):
    return integrate(*task)


def methods(args):
    factors = {"RK45": (10, 25, 50, 100, 200, 400), "DOP853": (10, 50, 100, 300, 1000, 3000), "RK23": (1, 3, 10)}
    free = tuple(int(i) for i in args.free_components.split(",")) if args.free_components else ()
    scan = [(args.case, method, f, free) for method in args.methods.split(",") for f in factors[method]]
    if free:
        print(f"state components {list(free)} left out of the scanned runs' error norm")
    with multiprocessing.Pool(args.processes) as pool:
        reference, *results = pool.map(_integrate, [(args.case, "DOP853", 0.001)] + scan)
    print(f"{args.case}: reference DOP853 x0.001, {reference['evaluations']} evaluations")
    print("method  factor  evaluations  worst pedestal peak or rms against the reference")
    for result in results:
        deviation, key = worst_deviation(result["statistics"], reference["statistics"])
        print(f"{result['method']:7s} x{result['factor']:<6g} {result['evaluations']:11d}  {100 * deviation:.3f} % ({key})")
    return 0


def bounds_arguments():
    """The options `check` and `suite` share, here and in ball_resolved.py:
    DOP853's tolerance factor and the bounds on the statistics."""
    bounds = argparse.ArgumentParser(add_help=False)
    bounds.add_argument("--factor", type=float, default=1.0, help="DOP853's tolerance factor (default 1)")
    bounds.add_argument("--bound", type=float, default=0.002, help="relative bound, pedestal (default 0.002)")
    bounds.add_argument(
        "--bound-other",
        type=float,
        default=0.005,
        help="relative bound, shaft and resonator (default 0.005: the convergence rule of docs/model.md covers the pedestal only,"
        " and at the engine's default tolerances the resonator's acceleration peak moves by up to 0.33 %% at"
        " tolerance / 10)",
    )
    return bounds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    bounds = bounds_arguments()
    check_parser = commands.add_parser(
        "check", parents=[bounds], help="hold `bearing simulate --json` to this transcription"
    )
    check_parser.add_argument("case", choices=sorted(CASES))
    check_parser.add_argument("engine_json")
    suite_parser = commands.add_parser(
        "suite", parents=[bounds], help="run BEARING on every case into --out and `check` each"
    )
    suite_parser.add_argument("bearing", help="the `bearing` binary")
    suite_parser.add_argument("--out", default="target/model-md", help="emptied, then case files and JSON reports")
    suite_parser.add_argument("--cases", default="sweeps/cases", help="where the shipped benchmark case files are")
    toml_parser = commands.add_parser("toml", help="the engine's case file for a case")
    toml_parser.add_argument("case", choices=sorted(CASES))
    methods_parser = commands.add_parser("methods", help="evaluations against accuracy, per method")
    methods_parser.add_argument("case", choices=sorted(CASES))
    methods_parser.add_argument("--processes", type=int, default=2)
    methods_parser.add_argument("--methods", default="RK45,DOP853,RK23", help="of RK45, DOP853, RK23")
    methods_parser.add_argument(
        "--free-components",
        help="state indices left out of the error norm, e.g. 5,11 (the resonator; positions 0-5, velocities 6-11)",
    )
    args = parser.parse_args()
    if args.command == "toml":
        print(case_toml(CASES[args.case]), end="")
        return 0
    return {"check": check, "suite": suite, "methods": methods}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
