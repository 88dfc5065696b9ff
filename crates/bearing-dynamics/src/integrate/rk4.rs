//! The classical fourth-order Runge-Kutta method at a fixed step: slow
//! and obviously correct, the reference the adaptive path is held to in
//! tests and benchmarks (`Integrator::FixedRk4`).

// As in the Dormand-Prince stepper: index loops read like the tableau.
#![allow(clippy::needless_range_loop)]

use super::ode::{OdeSystem, StateVector};

/// The classical fourth-order Runge-Kutta method with a fixed step: slow and
/// obviously correct, the reference the adaptive path is held to in tests.
pub fn rk4_step<V: StateVector, S: OdeSystem<V>>(system: &S, t: f64, y: &mut V, h: f64) {
    let mut k1 = y.zeros_like();
    let mut k2 = y.zeros_like();
    let mut k3 = y.zeros_like();
    let mut k4 = y.zeros_like();
    let mut stage = y.zeros_like();
    let combine = |stage: &mut V, y: &V, k: &V, factor: f64| {
        for ((s, y), k) in stage
            .as_mut_slice()
            .iter_mut()
            .zip(y.as_slice())
            .zip(k.as_slice())
        {
            *s = y + factor * k;
        }
    };
    system.rhs(t, y, &mut k1);
    combine(&mut stage, y, &k1, 0.5 * h);
    system.rhs(t + 0.5 * h, &stage, &mut k2);
    combine(&mut stage, y, &k2, 0.5 * h);
    system.rhs(t + 0.5 * h, &stage, &mut k3);
    combine(&mut stage, y, &k3, h);
    system.rhs(t + h, &stage, &mut k4);
    let y = y.as_mut_slice();
    let (k1, k2, k3, k4) = (k1.as_slice(), k2.as_slice(), k3.as_slice(), k4.as_slice());
    for i in 0..y.len() {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::ode::Oscillator;

    #[test]
    fn rk4_is_fourth_order_on_the_oscillator() {
        let system = Oscillator {
            omega: 10.0,
            zeta: 0.1,
        };
        let error = |h: f64| {
            let mut y = [1.0, 0.0];
            let steps = (1.0 / h).round() as usize;
            for k in 0..steps {
                rk4_step(&system, k as f64 * h, &mut y, h);
            }
            (y[0] - system.exact(1.0)).abs()
        };
        let ratio = error(1e-2) / error(5e-3);
        assert!(
            (14.0..18.0).contains(&ratio),
            "halving the step divided the error by {ratio}"
        );
    }
}
