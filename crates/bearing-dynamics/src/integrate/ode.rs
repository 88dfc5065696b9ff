//! The integrator's view of a model: a first-order system `y' = f(t, y)`
//! on a state that is a fixed array (the rigid-ring model: the compiler
//! unrolls the stages) or a `Vec` (models whose size depends on the ball
//! count).

/// Storage for a state: a fixed-size array or a `Vec`.
pub trait StateVector: Clone {
    /// A zero vector of the same length.
    fn zeros_like(&self) -> Self;
    fn as_slice(&self) -> &[f64];
    fn as_mut_slice(&mut self) -> &mut [f64];
}

impl<const N: usize> StateVector for [f64; N] {
    #[inline]
    fn zeros_like(&self) -> Self {
        [0.0; N]
    }
    #[inline]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
}

impl StateVector for Vec<f64> {
    fn zeros_like(&self) -> Self {
        vec![0.0; self.len()]
    }
    #[inline]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
}

/// A first-order system `y' = f(t, y)`.
pub trait OdeSystem<V: StateVector> {
    fn rhs(&self, t: f64, y: &V, dydt: &mut V);
}

/// The damped oscillator `x'' + 2 zeta w x' + w^2 x = 0` with its exact
/// solution: the known answer the steppers' tests are held to.
#[cfg(test)]
pub(crate) struct Oscillator {
    pub omega: f64,
    pub zeta: f64,
}

#[cfg(test)]
impl OdeSystem<[f64; 2]> for Oscillator {
    fn rhs(&self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = -2.0 * self.zeta * self.omega * y[1] - self.omega * self.omega * y[0];
    }
}

#[cfg(test)]
impl Oscillator {
    /// `x(t)` from `x(0) = 1`, `x'(0) = 0`.
    pub fn exact(&self, t: f64) -> f64 {
        let wd = self.omega * (1.0 - self.zeta * self.zeta).sqrt();
        let decay = (-self.zeta * self.omega * t).exp();
        decay * ((wd * t).cos() + self.zeta * self.omega / wd * (wd * t).sin())
    }
}
