//! Static equilibrium of rings and balls of the healthy bearing at `t = 0`:
//! Newton's method on the five ring equations of docs/model.md section 6 and the
//! two equations of every ball, with an analytic Jacobian (faer LU) and a
//! backtracking line search.
//!
//! The forces here are written independently of the right-hand side in
//! [`super::equations`]: as gradients of the potential, `f = -D^T grad V`
//! with `D` the derivative of each contact's vector `B - C` with respect to
//! the coordinates, so the Jacobian is `-D^T H D` with `H` the Hessian of
//! the Hertz potential. The test suite holds the two against each other.
//!
//! The start is the rigid-ring model's static solution (massless balls),
//! with each ball first brought to its own equilibrium between the fixed
//! rings; Newton then only has the balls' inertia (centrifugal force, the
//! split into two contacts) to add.
//!
//! One algorithm, one file: the balls' static terms with their Jacobian,
//! their condensation onto the rings, Newton's method, and the tests that
//! hold the Jacobian to finite differences and the forces to the equations
//! of motion.

use super::equations::{BallResolvedModel, ball_index};
use crate::contact::hertz_load;
use crate::record::StaticSolution;
use crate::rigid_ring::{StaticError, solve_static};
use crate::supports::{DOF, RESONATOR_Y};
use faer::Mat;
use faer::linalg::solvers::Solve;
use serde::{Deserialize, Serialize};

/// The static equilibrium of the ball-resolved model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BallResolvedStatics {
    /// Ring positions as the rigid-ring model reports them; its
    /// `ball_loads` are the outer contacts' loads `Q_o` (the larger of a
    /// ball's two once it has mass and orbits), `max_ball_load` their
    /// largest.
    pub solution: StaticSolution,
    /// The state's coordinates at equilibrium (m): the six ring and
    /// resonator ones, then each ball's offset `w_j = B_j - M_j` (radial,
    /// axial) from the midpoint of its curvature centres.
    pub positions: Vec<f64>,
    /// The outer ring's static centre `(x_p, y_p)` (m): the point the cage
    /// turns about in the dynamics.
    pub orbit_centre: [f64; 2],
    /// `Q_i` of each ball (N).
    pub inner_loads: Vec<f64>,
    /// `Q_o` of each ball (N).
    pub outer_loads: Vec<f64>,
    /// Contact angles (rad), as [`super::ContactLoads`].
    pub inner_angles: Vec<f64>,
    pub outer_angles: Vec<f64>,
}

const MAX_ITERATIONS: usize = 200;
/// Local coordinates of one ball's terms: `x_s, y_s, z_s, x_p, y_p, u, z`.
const LOCAL: usize = 7;

/// One ball's static terms in its local coordinates.
struct BallTerms {
    force: [f64; LOCAL],
    jacobian: [[f64; LOCAL]; LOCAL],
    inner_load: f64,
    outer_load: f64,
    inner_angle: f64,
    outer_angle: f64,
}

/// The generalised forces of ball `ball`'s two contacts, its restraint and
/// its centrifugal force on the local coordinates `q`, and their Jacobian.
fn ball_terms(model: &BallResolvedModel, ball: usize, q: &[f64; LOCAL]) -> BallTerms {
    let (s, c) = model.ball_angle(ball, 0.0).sin_cos();
    // The orbit centre's projection: ring positions are taken from it.
    let [o_x, o_y] = model.orbit_centre;
    let centre = o_x * c + o_y * s;
    // Rows of d(B - C)/dq for C = C_i, C_o and the midpoint M.
    let d_inner = [
        [-c, -s, 0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0],
    ];
    let d_outer = [
        [0.0, 0.0, 0.0, -c, -s, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    ];
    let d_mid = [
        [-0.5 * c, -0.5 * s, 0.0, -0.5 * c, -0.5 * s, 1.0, 0.0],
        [0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 1.0],
    ];
    let apply = |d: &[[f64; LOCAL]; 2], constant: [f64; 2]| -> [f64; 2] {
        std::array::from_fn(|row| constant[row] + (0..LOCAL).map(|k| d[row][k] * q[k]).sum::<f64>())
    };
    let inner_vector = apply(&d_inner, [centre - model.inner_reach, 0.0]);
    let outer_vector = apply(&d_outer, [centre - model.outer_centre, 0.0]);
    let mid_vector = apply(
        &d_mid,
        [centre - 0.5 * (model.inner_reach + model.outer_centre), 0.0],
    );
    let mut terms = BallTerms {
        force: [0.0; LOCAL],
        jacobian: [[0.0; LOCAL]; LOCAL],
        inner_load: 0.0,
        outer_load: 0.0,
        inner_angle: 0.0,
        outer_angle: 0.0,
    };
    // Adds the potential with gradient `g` and Hessian `h` in the contact
    // vector whose derivative is `d`.
    let mut add = |d: &[[f64; LOCAL]; 2], g: [f64; 2], h: [[f64; 2]; 2]| {
        for a in 0..LOCAL {
            terms.force[a] -= d[0][a] * g[0] + d[1][a] * g[1];
            for b in 0..LOCAL {
                let mut sum = 0.0;
                for (i, hi) in h.iter().enumerate() {
                    for (j, hij) in hi.iter().enumerate() {
                        sum += d[i][a] * hij * d[j][b];
                    }
                }
                terms.jacobian[a][b] -= sum;
            }
        }
    };
    let mut loads = [(0.0, [1.0, 0.0]); 2];
    for (slot, (d, v, reach, stiffness)) in [
        (
            &d_inner,
            inner_vector,
            model.inner_reach,
            model.inner_stiffness,
        ),
        (
            &d_outer,
            outer_vector,
            model.outer_reach,
            model.outer_stiffness,
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let length = (v[0] * v[0] + v[1] * v[1]).sqrt();
        let n = [v[0] / length, v[1] / length];
        loads[slot].1 = n;
        let deflection = length - reach;
        if deflection <= 0.0 {
            continue;
        }
        let load = hertz_load(stiffness, deflection);
        let load_rate = 1.5 * stiffness * deflection.sqrt();
        let h = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let identity = if i == j { 1.0 } else { 0.0 };
                load_rate * n[i] * n[j] + load / length * (identity - n[i] * n[j])
            })
        });
        add(d, [load * n[0], load * n[1]], h);
        loads[slot].0 = load;
    }
    let k = model.restraint_stiffness;
    add(
        &d_mid,
        [k * mid_vector[0], k * mid_vector[1]],
        [[k, 0.0], [0.0, k]],
    );
    // Inertia, not springs: they act on the ball alone. The centrifugal
    // force about the outer ring's centre, and the ball's acceleration along
    // its steady path: riding with the midpoint of its curvature centres,
    // whose radial offset from the outer ring's centre turns with the
    // orbit, `M'' = -omega_c^2 ((x_s - x_p) cos + (y_s - y_p) sin) / 2`.
    let m_omega2 = model.centrifugal_rate;
    terms.force[5] += m_omega2 * (model.pitch_radius + q[5] - c * q[3] - s * q[4] + centre);
    terms.force[5] += 0.5 * m_omega2 * ((q[0] - q[3]) * c + (q[1] - q[4]) * s);
    terms.jacobian[5][5] += m_omega2;
    terms.jacobian[5][0] += 0.5 * m_omega2 * c;
    terms.jacobian[5][1] += 0.5 * m_omega2 * s;
    terms.jacobian[5][3] -= 1.5 * m_omega2 * c;
    terms.jacobian[5][4] -= 1.5 * m_omega2 * s;
    let ((inner_load, n_i), (outer_load, n_o)) = (loads[0], loads[1]);
    terms.inner_load = inner_load;
    terms.outer_load = outer_load;
    terms.inner_angle = (-n_i[1]).atan2(-n_i[0]);
    terms.outer_angle = n_o[1].atan2(n_o[0]);
    terms
}

/// Global index of local coordinate `k` of ball `ball` among the unknowns
/// `x_s, y_s, z_s, x_p, y_p, u_0, z_0, ...`.
fn global(ball: usize, k: usize) -> usize {
    if k < 5 { k } else { 5 + 2 * ball + (k - 5) }
}

fn local(unknowns: &[f64], ball: usize) -> [f64; LOCAL] {
    std::array::from_fn(|k| unknowns[global(ball, k)])
}

/// The residuals of all static equations (unknowns `x_s, y_s, z_s, x_p,
/// y_p, u_0, z_0, ...`), for the report and the tests.
fn full_residual(model: &BallResolvedModel, unknowns: &[f64]) -> Vec<f64> {
    let s = model.supports.support();
    let (radial_load, axial_load) = (model.supports.radial_load(), model.supports.axial_load());
    let mut r = vec![0.0; unknowns.len()];
    r[0] = -s.shaft_stiffness * unknowns[0];
    r[1] = -radial_load - s.shaft_stiffness * unknowns[1];
    r[2] = axial_load - s.shaft_stiffness * unknowns[2];
    r[3] = -s.pedestal_stiffness * unknowns[3];
    r[4] = -s.pedestal_stiffness * unknowns[4];
    for ball in 0..model.ball_count {
        let terms = ball_terms(model, ball, &local(unknowns, ball));
        for a in 0..LOCAL {
            r[global(ball, a)] += terms.force[a];
        }
    }
    r
}

/// The five ring equations with every ball in its own equilibrium between
/// the rings `rings`, and their Jacobian: each ball's block is condensed
/// out, `J_rr - J_rb J_bb^-1 J_br`. Writes the balls' positions to `balls`.
fn condensed_residual(
    model: &BallResolvedModel,
    rings: &[f64],
    balls: &mut [f64],
    tolerance: f64,
) -> Result<(Vec<f64>, Mat<f64>), StaticError> {
    let s = model.supports.support();
    let (radial_load, axial_load) = (model.supports.radial_load(), model.supports.axial_load());
    let mut r = vec![
        -s.shaft_stiffness * rings[0],
        -radial_load - s.shaft_stiffness * rings[1],
        axial_load - s.shaft_stiffness * rings[2],
        -s.pedestal_stiffness * rings[3],
        -s.pedestal_stiffness * rings[4],
    ];
    let mut j = Mat::<f64>::zeros(5, 5);
    for k in 0..3 {
        j[(k, k)] = -s.shaft_stiffness;
    }
    j[(3, 3)] = -s.pedestal_stiffness;
    j[(4, 4)] = -s.pedestal_stiffness;
    for ball in 0..model.ball_count {
        let b = ball_equilibrium(model, ball, rings, tolerance)?;
        balls[2 * ball] = b[0];
        balls[2 * ball + 1] = b[1];
        let mut q = [0.0; LOCAL];
        q[..5].copy_from_slice(&rings[..5]);
        q[5..].copy_from_slice(&b);
        let t = ball_terms(model, ball, &q);
        let jb = &t.jacobian;
        let det = jb[5][5] * jb[6][6] - jb[5][6] * jb[6][5];
        // A free ball without a restraint: nothing couples it to the rings.
        let det = if det == 0.0 { f64::INFINITY } else { det };
        let inverse = [
            [jb[6][6] / det, -jb[5][6] / det],
            [-jb[6][5] / det, jb[5][5] / det],
        ];
        for a in 0..5 {
            r[a] += t.force[a];
            for c in 0..5 {
                let mut coupling = 0.0;
                for (p, row) in inverse.iter().enumerate() {
                    for (q, value) in row.iter().enumerate() {
                        coupling += jb[a][5 + p] * value * jb[5 + q][c];
                    }
                }
                j[(a, c)] += jb[a][c] - coupling;
            }
        }
    }
    Ok((r, j))
}

fn norm(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Newton's method with a backtracking line search on `f(x) = 0`, where
/// `f` returns the residual and its Jacobian.
fn newton(
    mut x: Vec<f64>,
    tolerance: f64,
    mut f: impl FnMut(&[f64]) -> Result<(Vec<f64>, Mat<f64>), StaticError>,
) -> Result<(Vec<f64>, usize, f64), StaticError> {
    let (mut r, mut j) = f(&x)?;
    let mut r_norm = norm(&r);
    let mut iterations = 0;
    let n = x.len();
    let stalled = |iterations, residual| StaticError::NotConverged {
        iterations,
        residual,
    };
    while r_norm > tolerance {
        if iterations == MAX_ITERATIONS {
            return Err(stalled(iterations, r_norm));
        }
        iterations += 1;
        let b = Mat::from_fn(n, 1, |row, _| -r[row]);
        let step = j.partial_piv_lu().solve(&b);
        let direction: Vec<f64> = (0..n).map(|k| step[(k, 0)]).collect();
        if direction.iter().any(|d| !d.is_finite()) {
            return Err(stalled(iterations, r_norm));
        }
        // Backtrack until the residual falls.
        let mut scale = 1.0;
        loop {
            let trial: Vec<f64> = (0..n).map(|k| x[k] + scale * direction[k]).collect();
            let (r_trial, j_trial) = f(&trial)?;
            let trial_norm = norm(&r_trial);
            if trial_norm < r_norm || scale < 1e-12 {
                let no_progress = trial_norm >= r_norm;
                x = trial;
                r = r_trial;
                j = j_trial;
                r_norm = trial_norm;
                if no_progress {
                    return Err(stalled(iterations, r_norm));
                }
                break;
            }
            scale *= 0.5;
        }
        // Converged to round-off: the step no longer moves the solution.
        let step_size = direction.iter().map(|d| d.abs()).fold(0.0, f64::max);
        if step_size < 1e-18 && r_norm <= 1e4 * tolerance {
            break;
        }
    }
    Ok((x, iterations, r_norm))
}

/// Where a ball in a gap comes to rest: the centrifugal force, against the
/// restraint, pushes it out from the midpoint `M` of its curvature centres,
/// along the line from the outer curvature centre `C_o` through `M`, until
/// the restraint holds it or the outer raceway does. Newton from the
/// midpoint would not find the raceway: where the centrifugal stiffness
/// `m omega_c^2` exceeds the restraint's, it points inwards.
fn free_ball_guess(model: &BallResolvedModel, inner: [f64; 2], outer: [f64; 2]) -> [f64; 2] {
    let mid = [0.5 * (inner[0] + outer[0]), 0.5 * (inner[1] + outer[1])];
    // The outer ring's centre projected, from the orbit centre.
    let outer_ring = outer[0] - model.outer_centre;
    let free_force = model.centrifugal_rate * (model.pitch_radius + mid[0] - outer_ring);
    if free_force <= 0.0 {
        return mid;
    }
    let to_mid = [mid[0] - outer[0], mid[1] - outer[1]];
    let length = (to_mid[0] * to_mid[0] + to_mid[1] * to_mid[1]).sqrt();
    let direction = [to_mid[0] / length, to_mid[1] / length];
    // How far the ball moves outwards before it touches the outer raceway.
    let gap = model.outer_reach - length;
    let net_stiffness = model.restraint_stiffness - model.centrifugal_rate;
    let travel = if net_stiffness > 0.0 && free_force / net_stiffness < gap {
        free_force / net_stiffness
    } else {
        gap + (free_force / model.outer_stiffness).powf(2.0 / 3.0)
    };
    [
        mid[0] + travel * direction[0],
        mid[1] + travel * direction[1],
    ]
}

/// Ball `ball`'s equilibrium between fixed rings (the unknowns `0..5`):
/// Newton on its two equations from the line between its curvature
/// centres, split as a massless ball splits its deflection, or from the
/// midpoint of a gap.
fn ball_equilibrium(
    model: &BallResolvedModel,
    ball: usize,
    rings: &[f64],
    tolerance: f64,
) -> Result<[f64; 2], StaticError> {
    let (s, c) = model.ball_angle(ball, 0.0).sin_cos();
    let [o_x, o_y] = model.orbit_centre;
    let inner = [
        model.inner_reach + (rings[0] - o_x) * c + (rings[1] - o_y) * s,
        rings[2],
    ];
    let outer = [
        model.outer_centre + (rings[3] - o_x) * c + (rings[4] - o_y) * s,
        0.0,
    ];
    let e = [inner[0] - outer[0], inner[1] - outer[1]];
    let length = (e[0] * e[0] + e[1] * e[1]).sqrt();
    let deflection = length - model.inner_reach - model.outer_reach;
    let guess = if deflection > 0.0 {
        // Q = K_i delta_i^1.5 = K_o delta_o^1.5.
        let (wi, wo) = (
            model.inner_stiffness.powf(-2.0 / 3.0),
            model.outer_stiffness.powf(-2.0 / 3.0),
        );
        let to_ball = model.inner_reach + deflection * wi / (wi + wo);
        [
            inner[0] - to_ball * e[0] / length,
            inner[1] - to_ball * e[1] / length,
        ]
    } else {
        free_ball_guess(model, inner, outer)
    };
    let solve = |b: &[f64]| {
        let mut q = [0.0; LOCAL];
        q[..5].copy_from_slice(&rings[..5]);
        q[5] = b[0];
        q[6] = b[1];
        let terms = ball_terms(model, ball, &q);
        let jacobian = Mat::from_fn(2, 2, |i, j| terms.jacobian[5 + i][5 + j]);
        Ok((vec![terms.force[5], terms.force[6]], jacobian))
    };
    let (b, _, _) = newton(guess.to_vec(), tolerance, solve)?;
    Ok([b[0], b[1]])
}

impl BallResolvedModel {
    /// Solves the static equations of the healthy bearing at `t = 0`.
    pub fn solve_static(&self) -> Result<BallResolvedStatics, StaticError> {
        let z = self.ball_count;
        let load_scale = self.supports.radial_load()
            + self.supports.axial_load()
            + 1.0
            + z as f64 * self.centrifugal_force();
        let tolerance = 1e-11 * load_scale;
        let rigid = solve_static(&self.rigid)?;
        // Each ball is solved to well below the ring tolerance, so the
        // condensed ring residual is smooth to Newton.
        let ball_tolerance = 1e-3 * tolerance;
        let mut balls = vec![0.0; 2 * z];
        let (rings, iterations, _) = newton(rigid.positions[..5].to_vec(), tolerance, |rings| {
            condensed_residual(self, rings, &mut balls, ball_tolerance)
        })?;
        condensed_residual(self, &rings, &mut balls, ball_tolerance)?;
        let x: Vec<f64> = rings.iter().chain(&balls).copied().collect();
        let residual_norm = norm(&full_residual(self, &x));
        // The dynamics' cage turns about the outer ring's static centre.
        let orbit_centre = [x[3], x[4]];
        let mut positions = vec![0.0; self.position_count()];
        positions[..5].copy_from_slice(&x[..5]);
        positions[RESONATOR_Y] = x[4];
        for ball in 0..z {
            // The state's ball coordinates: offsets from the midpoint of
            // the curvature centres, whatever the orbit centre.
            let (s, c) = self.ball_angle(ball, 0.0).sin_cos();
            let [o_x, o_y] = self.orbit_centre;
            let mid = 0.5
                * (self.inner_reach
                    + self.outer_centre
                    + (x[0] + x[3] - 2.0 * o_x) * c
                    + (x[1] + x[4] - 2.0 * o_y) * s);
            positions[ball_index(ball)] = x[5 + 2 * ball] - mid;
            positions[ball_index(ball) + 1] = x[6 + 2 * ball] - 0.5 * x[2];
        }
        let mut statics = BallResolvedStatics {
            solution: StaticSolution {
                positions: std::array::from_fn(|k| positions[k]),
                relative: [x[0] - x[3], x[1] - x[4], x[2]],
                ball_loads: vec![0.0; z],
                max_ball_load: 0.0,
                iterations,
                residual: residual_norm,
            },
            positions,
            orbit_centre,
            inner_loads: vec![0.0; z],
            outer_loads: vec![0.0; z],
            inner_angles: vec![0.0; z],
            outer_angles: vec![0.0; z],
        };
        for ball in 0..z {
            let terms = ball_terms(self, ball, &local(&x, ball));
            statics.inner_loads[ball] = terms.inner_load;
            statics.outer_loads[ball] = terms.outer_load;
            statics.inner_angles[ball] = terms.inner_angle;
            statics.outer_angles[ball] = terms.outer_angle;
        }
        statics.solution.ball_loads = statics.outer_loads.clone();
        statics.solution.max_ball_load = statics.outer_loads.iter().copied().fold(0.0, f64::max);
        debug_assert_eq!(statics.positions.len(), DOF + 2 * z);
        Ok(statics)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ball_resolved::BallResolvedOptions;
    use crate::case::Case;

    /// Local coordinates near contact for ball `ball` of the 6307 under
    /// combined load: every ball pressed on both raceways.
    fn loaded(model: &BallResolvedModel, ball: usize) -> [f64; LOCAL] {
        let statics = model.solve_static().unwrap();
        let mut q = [0.0; LOCAL];
        q[..5].copy_from_slice(&statics.positions[..5]);
        q[5] = statics.positions[ball_index(ball)];
        q[6] = statics.positions[ball_index(ball) + 1];
        // Off equilibrium, so every force term is non-zero.
        q[0] += 1.1e-6;
        q[3] -= 0.7e-6;
        q[5] += 0.4e-6;
        q[6] -= 0.9e-6;
        q
    }

    fn model(speed_rpm: f64) -> BallResolvedModel {
        let mut case = Case::paper_6307_ball();
        case.defects.clear();
        case.operating.shaft_speed = speed_rpm * std::f64::consts::PI / 30.0;
        BallResolvedModel::new(&case, BallResolvedOptions::default().undamped())
            .with_orbit_centre([2e-6, -1.3e-4])
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let model = model(20_000.0);
        for ball in 0..model.ball_count {
            let q = loaded(&model, ball);
            let terms = ball_terms(&model, ball, &q);
            let largest = terms
                .jacobian
                .iter()
                .flatten()
                .map(|j| j.abs())
                .fold(0.0, f64::max);
            for b in 0..LOCAL {
                // Against deflections of micrometres: truncation error
                // 1e-6 relative, round-off 1e-13 of kilonewtons over 2h.
                let h = 1e-9;
                let (mut plus, mut minus) = (q, q);
                plus[b] += h;
                minus[b] -= h;
                let (fp, fm) = (
                    ball_terms(&model, ball, &plus).force,
                    ball_terms(&model, ball, &minus).force,
                );
                for a in 0..LOCAL {
                    let numeric = (fp[a] - fm[a]) / (2.0 * h);
                    let analytic = terms.jacobian[a][b];
                    let scale = 1e-5 * analytic.abs() + 1e-8 * largest;
                    assert!(
                        (numeric - analytic).abs() <= scale,
                        "ball {ball} d f{a} / d q{b}: analytic {analytic:.6e}, numeric {numeric:.6e}"
                    );
                }
            }
        }
    }

    /// The static forces (gradients of the potential) against the
    /// equations of motion (written per contact, in the midpoint
    /// coordinates) at positions off equilibrium, at rest, dampers off.
    #[test]
    fn static_forces_are_the_equations_of_motion_at_rest() {
        let model = model(20_000.0);
        let s = *model.supports.support();
        let statics = model.solve_static().unwrap();
        let z = model.ball_count;
        // Unknowns off equilibrium: rings and every ball moved.
        let mut x = vec![0.0; 5 + 2 * z];
        x[..5].copy_from_slice(&statics.positions[..5]);
        let midpoint = |x: &[f64], ball: usize, o: [f64; 2]| {
            let (sn, cs) = model.ball_angle(ball, 0.0).sin_cos();
            [
                0.5 * (model.inner_reach
                    + model.outer_centre
                    + (x[0] + x[3] - 2.0 * o[0]) * cs
                    + (x[1] + x[4] - 2.0 * o[1]) * sn),
                0.5 * x[2],
            ]
        };
        for ball in 0..z {
            let mid = midpoint(&x, ball, model.orbit_centre);
            x[5 + 2 * ball] = mid[0] + statics.positions[ball_index(ball)];
            x[6 + 2 * ball] = mid[1] + statics.positions[ball_index(ball) + 1];
        }
        assert!(norm(&full_residual(&model, &x)) < 1e-6);
        for (k, value) in x.iter_mut().enumerate() {
            *value += 1e-7 * ((k as f64 * 1.7).sin());
        }
        let want = full_residual(&model, &x);
        // With the cage turning about the outer ring's centre, the statics'
        // steady-path acceleration is the midpoint's at rest.
        let statics_centre = model.orbit_centre;
        let model = model.clone().with_orbit_centre([x[3], x[4]]);
        let mut positions = vec![0.0; model.position_count()];
        positions[..5].copy_from_slice(&x[..5]);
        positions[RESONATOR_Y] = x[4];
        for ball in 0..z {
            // `x` measures the balls from the statics' orbit centre; `w`
            // does not depend on it.
            let mid = midpoint(&x, ball, statics_centre);
            positions[ball_index(ball)] = x[5 + 2 * ball] - mid[0];
            positions[ball_index(ball) + 1] = x[6 + 2 * ball] - mid[1];
        }
        let mut balls = vec![0.0; 2 * z];
        let a = model.accelerations(0.0, |k| positions[k], |_| 0.0, Some(&mut balls));
        let masses = [
            s.shaft_mass,
            s.shaft_mass,
            s.shaft_mass,
            s.pedestal_mass,
            s.pedestal_mass,
        ];
        let mut got: Vec<f64> = (0..5).map(|k| a[k] * masses[k]).collect();
        for ball in 0..z {
            // w'' = B'' - M'': add back the part of M'' that the rings'
            // own accelerations make.
            let (sn, cs) = model.ball_angle(ball, 0.0).sin_cos();
            let rings = 0.5 * ((a[0] + a[3]) * cs + (a[1] + a[4]) * sn);
            got.push(model.ball_mass * (balls[2 * ball] + rings));
            got.push(model.ball_mass * (balls[2 * ball + 1] + 0.5 * a[2]));
        }
        let scale = want.iter().map(|f| f.abs()).fold(0.0, f64::max);
        assert!(scale > 10.0, "the perturbation leaves {scale} N");
        for (k, (got, want)) in got.iter().zip(&want).enumerate() {
            assert!(
                (got - want).abs() <= 1e-9 * scale,
                "force {k}: equations of motion {got:.9e} N, statics {want:.9e} N"
            );
        }
    }
}
