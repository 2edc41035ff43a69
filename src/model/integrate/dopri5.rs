//! The Dormand-Prince 5(4) pair (Hairer, Norsett & Wanner, "Solving ODEs I", code
//! DOPRI5): seven stages, first same as last, and its 4th-order continuous extension.
//! [`Dopri5`] is the pair under [`Adaptive`] step-size control.

use super::adaptive::{with_model_sizes, Adaptive, EmbeddedPair, Stages, Tolerance};
use super::OdeSystem;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error weights: 5th-order minus 4th-order solution.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Adaptive Dormand-Prince 5(4).
pub type Dopri5 = Adaptive<Dp54>;

/// The Dormand-Prince 5(4) pair.
#[derive(Debug, Clone)]
pub struct Dp54(Stages<7, 5>);

impl Dp54 {
    /// One attempt on the first `n` components (n = y.len(), a constant where inlined).
    #[inline(always)]
    fn attempt_n<S: OdeSystem + ?Sized>(
        &mut self,
        n: usize,
        sys: &S,
        t: f64,
        y: &[f64],
        h: f64,
        tolerance: &Tolerance,
    ) -> f64 {
        let y = &y[..n];
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.0.k;
        // Slices of exactly n elements: the bounds checks vanish from the loops.
        let (k1, s) = (&k1[..n], &mut self.0.stage[..n]);
        for i in 0..n {
            s[i] = y[i] + h * A21 * k1[i];
        }
        sys.rhs(t + C2 * h, s, &mut k2[..n]);
        let k2 = &k2[..n];
        for i in 0..n {
            s[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.rhs(t + C3 * h, s, &mut k3[..n]);
        let k3 = &k3[..n];
        for i in 0..n {
            s[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.rhs(t + C4 * h, s, &mut k4[..n]);
        let k4 = &k4[..n];
        for i in 0..n {
            s[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.rhs(t + C5 * h, s, &mut k5[..n]);
        let k5 = &k5[..n];
        for i in 0..n {
            s[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        sys.rhs(t + h, s, &mut k6[..n]);
        let k6 = &k6[..n];
        let yn = &mut self.0.y_new[..n];
        for i in 0..n {
            yn[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs(t + h, yn, &mut k7[..n]);
        let k7 = &k7[..n];
        tolerance.scaled_rms(y, yn, |i| {
            h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
        })
    }
}

impl EmbeddedPair for Dp54 {
    const ERROR_ORDER: f64 = 5.0;
    const EVALUATIONS: u64 = 6;
    const DENSE_DERIVATIVE: bool = true;

    fn with_dim(n: usize) -> Dp54 {
        Dp54(Stages::with_dim(n))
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
        with_model_sizes!(y.len(), n => self.attempt_n(n, sys, t, y, h, tolerance))
    }

    fn new_state(&self) -> &[f64] {
        &self.0.y_new
    }

    fn accept(&mut self) {
        self.0.accept();
    }

    #[inline]
    fn prepare_dense(&mut self, y: &[f64], h: f64) {
        let n = y.len();
        let [k1, _, k3, k4, k5, k6, k7] = &self.0.k;
        let (k1, k3, k4, k5, k6, k7) = (&k1[..n], &k3[..n], &k4[..n], &k5[..n], &k6[..n], &k7[..n]);
        let y_new = &self.0.y_new[..n];
        let [r1, r2, r3, r4, r5] = &mut self.0.dense;
        let (r1, r2, r3, r4, r5) = (
            &mut r1[..n],
            &mut r2[..n],
            &mut r3[..n],
            &mut r4[..n],
            &mut r5[..n],
        );
        for i in 0..n {
            let dy = y_new[i] - y[i];
            let bspl = h * k1[i] - dy;
            r1[i] = y[i];
            r2[i] = dy;
            r3[i] = bspl;
            r4[i] = dy - h * k7[i] - bspl;
            r5[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    #[inline]
    fn interpolate(&mut self, theta: f64, h: f64) -> (&[f64], Option<&[f64]>) {
        let n = self.0.out.len();
        // y = r1 + theta p, p = r2 + (1 - theta) q, q = r3 + theta r, r = r4 + (1 - theta) r5,
        // and d/dt = (1 / h) d/dtheta of it.
        let t1 = 1.0 - theta;
        let inv_h = 1.0 / h;
        let [r1, r2, r3, r4, r5] = &self.0.dense;
        let (r1, r2, r3, r4, r5) = (&r1[..n], &r2[..n], &r3[..n], &r4[..n], &r5[..n]);
        let (out, out_dy) = (&mut self.0.out[..n], &mut self.0.out_derivative[..n]);
        for i in 0..n {
            let r = r4[i] + t1 * r5[i];
            let q = r3[i] + theta * r;
            let p = r2[i] + t1 * q;
            out[i] = r1[i] + theta * p;
            let dq = r - theta * r5[i];
            let dp = t1 * dq - q;
            out_dy[i] = (p + theta * dp) * inv_h;
        }
        (out, Some(out_dy))
    }
}
