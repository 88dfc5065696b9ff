//! How large a step may be before the method itself goes unstable: the
//! stability region of Dormand-Prince 5(4), and the eigenvalues of a model
//! linearised about its static equilibrium that a step must keep inside
//! it.

use super::dynamics::Dynamics;
use super::ode::StateVector;

/// The stability function of Dormand-Prince 5(4):
/// `R(z) = sum_{k<=5} z^k / k! + z^6 / 600`.
fn dopri5_stability(re: f64, im: f64) -> f64 {
    // Horner in complex arithmetic, coefficients from z^6 down.
    let coefficients = [
        1.0 / 600.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ];
    let (mut r, mut i) = (0.0, 0.0);
    for c in coefficients {
        let (nr, ni) = (r * re - i * im + c, r * im + i * re);
        r = nr;
        i = ni;
    }
    (r * r + i * i).sqrt()
}

/// The largest step `h` for which every `h lambda` of a linear system with
/// eigenvalues `lambda = (re, im)` lies in Dormand-Prince 5(4)'s stability
/// region (`|R(h lambda)| <= 1`). Eigenvalues with a positive real part
/// (unstable physics) or zero are ignored.
pub fn dopri5_stable_step(eigenvalues: &[(f64, f64)]) -> f64 {
    let stable = |h: f64| {
        eigenvalues
            .iter()
            .filter(|(re, _)| *re < 0.0)
            .all(|&(re, im)| dopri5_stability(h * re, h * im) <= 1.0)
    };
    let magnitude = eigenvalues
        .iter()
        .filter(|(re, _)| *re < 0.0)
        .map(|(re, im)| re.hypot(*im))
        .fold(0.0, f64::max);
    if magnitude == 0.0 {
        return f64::INFINITY;
    }
    // The region reaches at most |z| = 3.4; scan up to it, then bisect the
    // first crossing.
    let (mut low, mut high) = (0.0, 3.5 / magnitude);
    let scan = 64;
    for k in 1..=scan {
        let h = high * k as f64 / scan as f64;
        if !stable(h) {
            high = h;
            break;
        }
        low = h;
    }
    for _ in 0..40 {
        let mid = 0.5 * (low + high);
        if stable(mid) {
            low = mid;
        } else {
            high = mid;
        }
    }
    low
}

/// Eigenvalues `(re, im)` of a model linearised about its static
/// equilibrium at `t = 0`, by central differences of the right-hand side.
pub fn linearised_eigenvalues<D: Dynamics>(dynamics: &D) -> Vec<(f64, f64)> {
    let origin = dynamics.initial_state();
    let n = origin.as_slice().len();
    let mut jacobian = faer::Mat::<f64>::zeros(n, n);
    let mut plus = origin.zeros_like();
    let mut minus = origin.zeros_like();
    for column in 0..n {
        // Displacements vary by nanometres, velocities by micrometres per
        // second: well inside the contact's smooth range, far above round-off.
        let delta = if column < n / 2 { 1e-9 } else { 1e-6 };
        let mut y = origin.clone();
        y.as_mut_slice()[column] += delta;
        dynamics.rhs(0.0, &y, &mut plus);
        y.as_mut_slice()[column] -= 2.0 * delta;
        dynamics.rhs(0.0, &y, &mut minus);
        for row in 0..n {
            jacobian[(row, column)] =
                (plus.as_slice()[row] - minus.as_slice()[row]) / (2.0 * delta);
        }
    }
    jacobian
        .eigenvalues()
        .map(|values| values.iter().map(|z| (z.re, z.im)).collect())
        .unwrap_or_default()
}

/// The largest stable step of a model. A step must stay inside the
/// method's stability region for every mode: beyond it, a quiescent healthy
/// bearing would be integrated into noise at the tolerance level instead of
/// resting at round-off. Contact stiffness rises with load (as `Q^(1/3)`),
/// so the linearised limit gets a margin.
pub fn stable_step<D: Dynamics>(dynamics: &D) -> f64 {
    STABILITY_MARGIN * dopri5_stable_step(&linearised_eigenvalues(dynamics))
}

/// Fraction of the linearised stability limit a step may use.
const STABILITY_MARGIN: f64 = 0.8;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dopri5_stability_limit_matches_the_known_region() {
        // Real axis: the region of DOPRI5 ends near -3.31.
        let h = dopri5_stable_step(&[(-1.0, 0.0)]);
        assert!((h - 3.306).abs() < 0.01, "real-axis limit {h}");
        // A lightly damped oscillator (zeta = 0.16): about 2.89 / omega.
        let (zeta, omega) = (0.16f64, 1000.0);
        let h = dopri5_stable_step(&[(-zeta * omega, omega * (1.0 - zeta * zeta).sqrt())]);
        assert!((h * omega - 2.89).abs() < 0.02, "h omega {}", h * omega);
    }
}
