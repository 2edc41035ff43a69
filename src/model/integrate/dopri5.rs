//! Dormand-Prince 5(4) with embedded error control, FSAL, a PI step controller
//! (Hairer, Norsett & Wanner, "Solving ODEs I", code DOPRI5) and its 4th-order
//! continuous extension for output between steps.

use super::{IntegrateError, Integrator, OdeSystem, StepStats};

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

const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO: f64 = 0.2 - BETA * 0.75;
const MAX_GROWTH: f64 = 10.0;
const MAX_SHRINK: f64 = 0.2;

/// x^p for x >= 0, p in [0, 1], to ~1e-6 relative, without a library call (step-size
/// factors need ~3 digits; `powf` costs as much as a reduced-model right-hand side):
/// log2 from the exponent bits and the atanh series of the mantissa, 2^y from a
/// polynomial. Zero and denormals count as 1e-300.
#[inline]
fn step_factor_power(x: f64, p: f64) -> f64 {
    const MANTISSA: u64 = 0x000f_ffff_ffff_ffff;
    const ONE: u64 = 0x3ff0_0000_0000_0000;
    // atanh(t) / t in powers of t^2, and e^z in powers of z.
    const ATANH: [f64; 7] = [
        1.0,
        1.0 / 3.0,
        1.0 / 5.0,
        1.0 / 7.0,
        1.0 / 9.0,
        1.0 / 11.0,
        1.0 / 13.0,
    ];
    const EXP: [f64; 10] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
    ];
    let bits = x.max(1e-300).to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & MANTISSA) | ONE);
    // log2 m = 2 atanh(t) / ln 2, t = (m - 1) / (m + 1) in [0, 1/3): error ~ t^15 / 15.
    let t = (m - 1.0) / (m + 1.0);
    let atanh = t * ATANH.iter().rev().fold(0.0, |acc, &c| acc * t * t + c);
    let y = p * (exponent as f64 + 2.0 * std::f64::consts::LOG2_E * atanh);
    // 2^y = 2^k 2^f, k = floor(y) by truncation (no rounding instruction on baseline x86-64).
    let mut k = y as i64;
    let mut f = y - k as f64;
    if f < 0.0 {
        f += 1.0;
        k -= 1;
    }
    // 2^f = e^z, z in [0, ln 2): error ~ z^10 / 10! < 1e-8.
    let z = f * std::f64::consts::LN_2;
    let two_f = EXP.iter().rev().fold(0.0, |acc, &c| acc * z + c);
    two_f * f64::from_bits(((k.clamp(-1022, 1023) + 1023) as u64) << 52)
}

/// Adaptive Dormand-Prince 5(4). The error of each step is the RMS over components of
/// `err_i / (atol_i + rtol max(|y_i|, |y_new_i|))`; a step is accepted when it is <= 1.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    rtol: f64,
    atol: Vec<f64>,
    max_step_s: f64,
    h: f64,
    fac_old: f64,
    k1_valid: bool,
    k: [Vec<f64>; 7],
    y_new: Vec<f64>,
    stage: Vec<f64>,
    dense: [Vec<f64>; 5],
    out: Vec<f64>,
    stats: StepStats,
}

impl Dopri5 {
    /// `atol` holds one absolute tolerance per state component.
    pub fn new(rtol: f64, atol: Vec<f64>, max_step_s: f64) -> Dopri5 {
        let n = atol.len();
        let z = || vec![0.0; n];
        Dopri5 {
            rtol,
            atol,
            max_step_s,
            h: 0.0,
            fac_old: 1e-4,
            k1_valid: false,
            k: [z(), z(), z(), z(), z(), z(), z()],
            y_new: z(),
            stage: z(),
            dense: [z(), z(), z(), z(), z()],
            out: z(),
            stats: StepStats::default(),
        }
    }

    /// Step size the controller would try next [s] (0 before the first step).
    pub fn next_step_s(&self) -> f64 {
        self.h
    }

    /// One attempted step of size h from (t, y); returns the scaled error norm.
    fn attempt<S: OdeSystem + ?Sized>(&mut self, sys: &S, t: f64, y: &[f64], h: f64) -> f64 {
        let n = y.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        // Slices of exactly n elements: the bounds checks vanish from the loops.
        let (k1, s) = (&k1[..n], &mut self.stage[..n]);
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
        let yn = &mut self.y_new[..n];
        for i in 0..n {
            yn[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs(t + h, yn, &mut k7[..n]);
        let k7 = &k7[..n];
        self.stats.rhs_evaluations += 6;
        let atol = &self.atol[..n];
        let mut sum = 0.0;
        for i in 0..n {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sk = atol[i] + self.rtol * y[i].abs().max(yn[i].abs());
            sum += (e / sk) * (e / sk);
        }
        (sum / n as f64).sqrt()
    }

    /// Coefficients of the continuous extension over the step just accepted.
    fn prepare_dense(&mut self, y: &[f64], h: f64) {
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let [r1, r2, r3, r4, r5] = &mut self.dense;
        for i in 0..y.len() {
            let dy = self.y_new[i] - y[i];
            let bspl = h * k1[i] - dy;
            r1[i] = y[i];
            r2[i] = dy;
            r3[i] = bspl;
            r4[i] = dy - h * k7[i] - bspl;
            r5[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }

    /// The interpolated state at fraction `theta` in [0, 1] of the last step.
    fn interpolate(&mut self, theta: f64) -> &[f64] {
        let t1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.dense;
        for i in 0..self.out.len() {
            self.out[i] = r1[i] + theta * (r2[i] + t1 * (r3[i] + theta * (r4[i] + t1 * r5[i])));
        }
        &self.out
    }
}

impl Integrator for Dopri5 {
    fn advance<S, F>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64],
        times: &[f64],
        mut on_sample: F,
    ) -> Result<(), IntegrateError>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(usize, f64, &[f64]),
    {
        let n = y.len();
        if self.atol.len() != n {
            // Tolerances were given for another system size: extend with the last one.
            let mut atol = std::mem::take(&mut self.atol);
            atol.resize(n, atol.last().copied().unwrap_or(1e-9));
            *self = Dopri5::new(self.rtol, atol, self.max_step_s);
        }
        let Some(&t_end) = times.last() else {
            return Ok(());
        };
        let mut next = 0;
        while next < times.len() && times[next] <= *t {
            on_sample(next, times[next], y);
            next += 1;
        }
        if !self.k1_valid {
            sys.rhs(*t, y, &mut self.k[0]);
            self.stats.rhs_evaluations += 1;
            self.k1_valid = true;
        }
        if self.h <= 0.0 {
            self.h = self.max_step_s.min(1e-6);
        }
        let mut last_rejected = false;
        while next < times.len() {
            let remaining = t_end - *t;
            let h = self.h.min(self.max_step_s).min(remaining);
            let h_min = 1e-14 * t.abs().max(1.0);
            if h < h_min && h < remaining {
                return Err(IntegrateError::StepTooSmall { t_s: *t, h_s: h });
            }
            let err = self.attempt(sys, *t, y, h);
            if !err.is_finite() {
                // A stage blew up: shrink hard and retry; give up when it cannot help.
                self.stats.rejected += 1;
                self.h = h * MAX_SHRINK;
                last_rejected = true;
                if self.h < h_min {
                    return Err(IntegrateError::Diverged { t_s: *t });
                }
                continue;
            }
            let fac11 = step_factor_power(err, EXPO);
            if err <= 1.0 {
                let grow = (fac11 / step_factor_power(self.fac_old, BETA) / SAFETY)
                    .clamp(1.0 / MAX_GROWTH, 1.0 / MAX_SHRINK);
                let mut h_next = h / grow;
                if last_rejected {
                    h_next = h_next.min(h);
                }
                self.fac_old = err.max(1e-4);
                let t_old = *t;
                *t = if h == remaining { t_end } else { t_old + h };
                // The continuous extension is only needed when an output falls inside.
                if times[next] < *t {
                    self.prepare_dense(y, h);
                }
                y.copy_from_slice(&self.y_new);
                self.k.swap(0, 6);
                self.stats.steps += 1;
                if !sys.admissible(y) {
                    return Err(IntegrateError::Diverged { t_s: *t });
                }
                while next < times.len() && times[next] <= *t {
                    let theta = ((times[next] - t_old) / h).clamp(0.0, 1.0);
                    let ys = if times[next] == *t {
                        &*y
                    } else {
                        self.interpolate(theta)
                    };
                    on_sample(next, times[next], ys);
                    next += 1;
                }
                // Keep the controller's proposal even if this step was cut by t_end.
                if h < remaining || h >= self.h {
                    self.h = h_next;
                }
                last_rejected = false;
            } else {
                self.stats.rejected += 1;
                self.h = h / (fac11 / SAFETY).min(1.0 / MAX_SHRINK);
                last_rejected = true;
            }
        }
        Ok(())
    }

    fn reset(&mut self) {
        self.k1_valid = false;
    }

    fn stats(&self) -> StepStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::step_factor_power;

    #[test]
    fn step_factor_power_matches_powf() {
        for p in [EXPO_TEST, 0.04, 0.2, 1.0] {
            for i in -300..=30 {
                let x = 10f64.powf(f64::from(i) * 0.05) * 1.37;
                let (fast, exact) = (step_factor_power(x, p), x.powf(p));
                assert!(
                    (fast / exact - 1.0).abs() < 1e-6,
                    "{x}^{p}: {fast} vs {exact}"
                );
            }
        }
        assert!(step_factor_power(0.0, 0.17) < 1e-50);
        assert_eq!(step_factor_power(1.0, 0.17), 1.0);
    }

    const EXPO_TEST: f64 = super::EXPO;
}
