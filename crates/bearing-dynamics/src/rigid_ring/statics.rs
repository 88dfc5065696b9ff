//! Static equilibrium of the healthy bearing at `t = 0` (docs/model.md section 6),
//! the state every simulation starts from.
//!
//! Newton's method on the five static equations (the resonator sits where
//! the pedestal is), with the analytic Jacobian of the contact forces and a
//! backtracking line search: the contact law is stiff and one-sided, so a
//! full step from a poor guess can unload every ball. The start is a guess
//! that already loads balls (the axial load shared by all, the radial load
//! by the lower half), so the Jacobian is never the zero matrix of a ring
//! floating in its clearance.

use super::equations::RigidRingModel;
use crate::contact::hertz_load;
use crate::record::StaticSolution;
use crate::supports::{PEDESTAL_X, PEDESTAL_Y, RESONATOR_Y, SHAFT_X, SHAFT_Y, SHAFT_Z};
use faer::Mat;
use faer::linalg::solvers::Solve;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StaticError {
    #[error(
        "static equilibrium not found: Newton's method stalled after {iterations} iterations with a force residual of {residual:.3e} N"
    )]
    NotConverged { iterations: usize, residual: f64 },
    #[error(
        "the loads (radial {radial_load} N, axial {axial_load} N) deflect the most loaded ball by {deflection:.3e} m in static equilibrium ({max_ball_load:.4e} N on it), beyond the contact law's range: at most {limit:.3e} m ({percent} % of the ball diameter)"
    )]
    BeyondContactLaw {
        radial_load: f64,
        axial_load: f64,
        max_ball_load: f64,
        deflection: f64,
        limit: f64,
        percent: f64,
    },
}

const MAX_ITERATIONS: usize = 200;

/// Unknowns `u = (x_s, y_s, z_s, x_p, y_p)`.
type Unknowns = [f64; 5];

fn relative(u: &Unknowns) -> [f64; 3] {
    [u[0] - u[3], u[1] - u[4], u[2]]
}

/// Residuals of the static equations and their Jacobian.
fn residual(model: &RigidRingModel, u: &Unknowns) -> ([f64; 5], [[f64; 5]; 5]) {
    let s = model.support();
    let (f, g) = model.healthy_forces_and_jacobian(0.0, relative(u));
    let r = [
        f[0] - s.shaft_stiffness * u[0],
        f[1] - model.radial_load() - s.shaft_stiffness * u[1],
        f[2] + model.axial_load() - s.shaft_stiffness * u[2],
        -f[0] - s.pedestal_stiffness * u[3],
        -f[1] - s.pedestal_stiffness * u[4],
    ];
    // d(dx, dy, dz)/du: shaft columns +1, pedestal columns -1 on dx, dy.
    let mut j = [[0.0; 5]; 5];
    for row in 0..3 {
        for col in 0..3 {
            j[row][col] = g[row][col];
        }
        j[row][3] = -g[row][0];
        j[row][4] = -g[row][1];
        j[row][row] -= s.shaft_stiffness;
    }
    for (row, force_row) in [(3, 0), (4, 1)] {
        for col in 0..3 {
            j[row][col] = -g[force_row][col];
        }
        j[row][3] = g[force_row][0];
        j[row][4] = g[force_row][1];
    }
    j[3][3] -= s.pedestal_stiffness;
    j[4][4] -= s.pedestal_stiffness;
    (r, j)
}

fn norm(r: &[f64; 5]) -> f64 {
    r.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// A first guess that loads balls: the axial load shared by every ball at
/// its contact angle, the radial load by about a quarter of them.
fn initial_guess(model: &RigidRingModel) -> Unknowns {
    let (a0, radial_offset, stiffness) = (model.a0(), model.radial_offset(), model.stiffness());
    let z = model.ball_count() as f64;
    let s = model.support();
    let mut dz = 0.0;
    let mut axial_deflection = 0.0;
    if model.axial_load() > 0.0 {
        // Z K delta^1.5 sin(alpha) = F_a with A = A0 + delta and
        // sin(alpha) = dz / A: bisect on delta.
        let axial_of = |delta: f64| {
            let a = a0 + delta;
            let dz = (a * a - radial_offset * radial_offset).max(0.0).sqrt();
            (z * hertz_load(stiffness, delta) * dz / a, dz)
        };
        let (mut low, mut high) = (0.0, a0);
        for _ in 0..200 {
            let mid = 0.5 * (low + high);
            if axial_of(mid).0 < model.axial_load() {
                low = mid;
            } else {
                high = mid;
            }
        }
        axial_deflection = high;
        dz = axial_of(high).1;
    }
    let mut dy = 0.0;
    if model.radial_load() > 0.0 {
        let clearance_half = a0 - radial_offset;
        dy = if axial_deflection > 0.0 {
            let radial_stiffness = 0.5 * z * 1.5 * stiffness * axial_deflection.sqrt();
            -model.radial_load() / radial_stiffness
        } else {
            -(clearance_half.max(0.0)
                + (model.radial_load() / (0.25 * z * stiffness)).powf(2.0 / 3.0))
        };
    }
    let y_p = -model.radial_load() / s.pedestal_stiffness;
    [0.0, dy + y_p, dz, 0.0, y_p]
}

/// Solves the static equations of the healthy bearing at `t = 0`.
pub fn solve_static(model: &RigidRingModel) -> Result<StaticSolution, StaticError> {
    let load_scale = model.radial_load() + model.axial_load() + 1.0;
    let tolerance = 1e-11 * load_scale;
    let mut u = initial_guess(model);
    let (mut r, mut j) = residual(model, &u);
    let mut r_norm = norm(&r);
    let mut iterations = 0;
    while r_norm > tolerance {
        if iterations == MAX_ITERATIONS {
            return Err(StaticError::NotConverged {
                iterations,
                residual: r_norm,
            });
        }
        iterations += 1;
        let a = Mat::from_fn(5, 5, |row, col| j[row][col]);
        let b = Mat::from_fn(5, 1, |row, _| -r[row]);
        let step = a.partial_piv_lu().solve(&b);
        let mut direction = [0.0; 5];
        for (k, d) in direction.iter_mut().enumerate() {
            *d = step[(k, 0)];
        }
        if direction.iter().any(|d| !d.is_finite()) {
            return Err(StaticError::NotConverged {
                iterations,
                residual: r_norm,
            });
        }
        // Backtrack until the residual falls.
        let mut scale = 1.0;
        loop {
            let trial: Unknowns = std::array::from_fn(|k| u[k] + scale * direction[k]);
            let (r_trial, j_trial) = residual(model, &trial);
            let trial_norm = norm(&r_trial);
            if trial_norm < r_norm || scale < 1e-12 {
                u = trial;
                r = r_trial;
                j = j_trial;
                let stalled = trial_norm >= r_norm;
                r_norm = trial_norm;
                if stalled {
                    return Err(StaticError::NotConverged {
                        iterations,
                        residual: r_norm,
                    });
                }
                break;
            }
            scale *= 0.5;
        }
        // Converged to round-off: the step no longer moves the solution.
        let step_size = direction.iter().map(|d| d.abs()).fold(0.0, f64::max);
        if step_size < 1e-18 && r_norm <= 1e-7 * load_scale {
            break;
        }
    }
    let rel = relative(&u);
    let mut ball_loads = vec![0.0; model.ball_count()];
    model.ball_loads(0.0, rel, false, &mut ball_loads);
    let max_ball_load = ball_loads.iter().copied().fold(0.0, f64::max);
    // The inverse of `Q = K_n delta^1.5`.
    let deflection = (max_ball_load / model.stiffness).powf(2.0 / 3.0);
    if deflection.is_nan() || deflection > model.max_static_deflection {
        return Err(StaticError::BeyondContactLaw {
            radial_load: model.radial_load(),
            axial_load: model.axial_load(),
            max_ball_load,
            deflection,
            limit: model.max_static_deflection,
            percent: 100.0 * super::equations::MAX_DEFLECTION_OF_BALL_DIAMETER,
        });
    }
    let mut positions = [0.0; 6];
    positions[SHAFT_X] = u[0];
    positions[SHAFT_Y] = u[1];
    positions[SHAFT_Z] = u[2];
    positions[PEDESTAL_X] = u[3];
    positions[PEDESTAL_Y] = u[4];
    positions[RESONATOR_Y] = u[4];
    Ok(StaticSolution {
        positions,
        relative: rel,
        ball_loads,
        max_ball_load,
        iterations,
        residual: r_norm,
    })
}
