//! Classic 4th-order Runge-Kutta with an embedded 3rd-order error estimate from the
//! first-same-as-last stage: with k5 = f(t + h, y_new), the weights (1/6, 1/3, 1/3, 0,
//! 1/6) on (k1, k2, k3, k4, k5) satisfy the four 3rd-order conditions, so
//! y_new - y3 = h (k4 - k5) / 6 estimates the error at the cost of no extra evaluation
//! (k5 is the next step's k1). Output between steps by cubic Hermite interpolation.
//!
//! Why a 4th-order pair next to Dormand-Prince: where the step is held by stability,
//! not accuracy (the full model's ball modes, ~5 % damped at 20-60 kHz), RK4 is stable
//! up to h omega = 2.9 with 4 evaluations per step, DOPRI5 up to 2.4 with 6.

use super::adaptive::{Adaptive, EmbeddedPair, Stages, Tolerance};
use super::OdeSystem;

/// Adaptive RK4 with the FSAL 3rd-order error estimate.
pub type Rk43 = Adaptive<Rk43Pair>;

/// The RK4(3) pair. Its continuous extension is the cubic Hermite interpolant in
/// DOPRI5's form without the 5th-order term:
/// y(theta) = r1 + theta (r2 + (1 - theta) (r3 + theta r4)).
#[derive(Debug, Clone)]
pub struct Rk43Pair(Stages<5, 4>);

impl EmbeddedPair for Rk43Pair {
    const ERROR_ORDER: f64 = 4.0;
    const EVALUATIONS: u64 = 4;
    /// The cubic Hermite extension's derivative is only 2nd order in h.
    const DENSE_DERIVATIVE: bool = false;

    fn with_dim(n: usize) -> Rk43Pair {
        Rk43Pair(Stages::with_dim(n))
    }

    fn first_stage(&mut self) -> &mut [f64] {
        &mut self.0.k[0]
    }

    #[inline(always)]
    fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64],
        h: f64,
        tolerance: &Tolerance,
    ) -> f64 {
        let n = y.len();
        let [k1, k2, k3, k4, k5] = &mut self.0.k;
        // Slices of exactly n elements: the bounds checks vanish from the loops.
        let (k1, s) = (&k1[..n], &mut self.0.stage[..n]);
        let half = 0.5 * h;
        for i in 0..n {
            s[i] = y[i] + half * k1[i];
        }
        sys.rhs(t + half, s, &mut k2[..n]);
        let k2 = &k2[..n];
        for i in 0..n {
            s[i] = y[i] + half * k2[i];
        }
        sys.rhs(t + half, s, &mut k3[..n]);
        let k3 = &k3[..n];
        for i in 0..n {
            s[i] = y[i] + h * k3[i];
        }
        sys.rhs(t + h, s, &mut k4[..n]);
        let k4 = &k4[..n];
        let yn = &mut self.0.y_new[..n];
        let sixth = h / 6.0;
        for i in 0..n {
            yn[i] = y[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        sys.rhs(t + h, yn, &mut k5[..n]);
        let k5 = &k5[..n];
        tolerance.scaled_rms(y, yn, |i| sixth * (k4[i] - k5[i]))
    }

    fn new_state(&self) -> &[f64] {
        &self.0.y_new
    }

    fn accept(&mut self) {
        self.0.accept();
    }

    fn prepare_dense(&mut self, y: &[f64], h: f64) {
        let [k1, _, _, _, k5] = &self.0.k;
        let [r1, r2, r3, r4] = &mut self.0.dense;
        for i in 0..y.len() {
            let dy = self.0.y_new[i] - y[i];
            let bspl = h * k1[i] - dy;
            r1[i] = y[i];
            r2[i] = dy;
            r3[i] = bspl;
            r4[i] = dy - h * k5[i] - bspl;
        }
    }

    fn interpolate(&mut self, theta: f64, _h: f64) -> (&[f64], Option<&[f64]>) {
        let t1 = 1.0 - theta;
        let [r1, r2, r3, r4] = &self.0.dense;
        for i in 0..self.0.out.len() {
            self.0.out[i] = r1[i] + theta * (r2[i] + t1 * (r3[i] + theta * r4[i]));
        }
        (&self.0.out, None)
    }
}
