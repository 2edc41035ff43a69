//! The adaptive driver shared by the embedded Runge-Kutta pairs: step-size control
//! (PI controller, Hairer, Norsett & Wanner, "Solving ODEs I", II.4), rejections,
//! output through the pair's continuous extension, and the admissibility check.

use super::{IntegrateError, Integrator, OdeSystem, StepStats};

/// `$body` with `$n` bound to the state size `$len`, as a constant for the bearing
/// models' sizes (4: reduced; 10: reduced with the housing), so the loops over it in
/// inlined code unroll (~5 % of the reduced model's run time).
macro_rules! with_model_sizes {
    ($len:expr, $n:ident => $body:expr) => {
        match $len {
            4 => {
                let $n = 4;
                $body
            }
            10 => {
                let $n = 10;
                $body
            }
            $n => $body,
        }
    };
}
pub(crate) use with_model_sizes;

/// One embedded Runge-Kutta pair with first-same-as-last stages and a continuous
/// extension. The pair owns its stage vectors; [`Adaptive`] owns the control.
pub trait EmbeddedPair {
    /// The error estimate of a step of size h scales as h^ERROR_ORDER.
    const ERROR_ORDER: f64;
    /// Right-hand side evaluations per attempted step (the FSAL one included).
    const EVALUATIONS: u64;
    /// Stage storage for `n` states.
    fn with_dim(n: usize) -> Self;
    /// Storage for f(t, y) at the current point (the first stage).
    fn first_stage(&mut self) -> &mut [f64];
    /// Attempt a step of size `h` from (t, y); leaves the new state in
    /// [`new_state`](EmbeddedPair::new_state) and f there in the last stage, and
    /// returns the RMS over components of `err_i / (atol_i + rtol max(|y_i|, |y_new_i|))`.
    fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64],
        h: f64,
        tolerance: &Tolerance,
    ) -> f64;
    /// The state at the end of the last attempted step.
    fn new_state(&self) -> &[f64];
    /// Accept the last attempt: its last stage becomes the next first stage.
    fn accept(&mut self);
    /// Whether [`interpolate`](EmbeddedPair::interpolate) also yields y' (to one
    /// order less than y); y' at the current point is the first stage either way.
    const DENSE_DERIVATIVE: bool;
    /// Coefficients of the continuous extension over the step just attempted from `y`.
    fn prepare_dense(&mut self, y: &[f64], h: f64);
    /// The interpolated state at fraction `theta` in [0, 1] of that step of size `h`,
    /// and y' there when [`DENSE_DERIVATIVE`](EmbeddedPair::DENSE_DERIVATIVE).
    fn interpolate(&mut self, theta: f64, h: f64) -> (&[f64], Option<&[f64]>);
}

/// The vectors of a pair with `S` stages (the last one FSAL) and `D` coefficient
/// vectors of its continuous extension, each of the system's dimension.
#[derive(Debug, Clone)]
pub struct Stages<const S: usize, const D: usize> {
    pub k: [Vec<f64>; S],
    pub y_new: Vec<f64>,
    pub stage: Vec<f64>,
    pub dense: [Vec<f64>; D],
    pub out: Vec<f64>,
    /// y' of the continuous extension (pairs with a differentiable one).
    pub out_derivative: Vec<f64>,
}

impl<const S: usize, const D: usize> Stages<S, D> {
    /// Zeroed vectors for `n` states.
    pub fn with_dim(n: usize) -> Self {
        Stages {
            k: std::array::from_fn(|_| vec![0.0; n]),
            y_new: vec![0.0; n],
            stage: vec![0.0; n],
            dense: std::array::from_fn(|_| vec![0.0; n]),
            out: vec![0.0; n],
            out_derivative: vec![0.0; n],
        }
    }

    /// The last stage (f at the new state) becomes the first.
    pub fn accept(&mut self) {
        self.k.swap(0, S - 1);
    }
}

/// Mixed absolute / relative error tolerance, one absolute tolerance per component.
#[derive(Debug, Clone)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: Vec<f64>,
}

impl Tolerance {
    /// RMS over components of `err(i) / (atol_i + rtol max(|y_i|, |y_new_i|))`.
    #[inline(always)]
    pub fn scaled_rms(&self, y: &[f64], y_new: &[f64], err: impl Fn(usize) -> f64) -> f64 {
        let n = y.len();
        let (atol, y_new) = (&self.atol[..n], &y_new[..n]);
        // (e_i / scale_i)^2, with a plain comparison, not f64::max: a NaN here makes the
        // norm NaN (the step is rejected).
        #[inline(always)]
        fn square(e: f64, atol: f64, rtol: f64, y: f64, y_new: f64) -> f64 {
            let (a, b) = (y.abs(), y_new.abs());
            let q = e / (atol + rtol * if a > b { a } else { b });
            q * q
        }
        // Four partial sums: independent lanes the compiler can vectorise (the divisions
        // are most of this norm's cost).
        let mut lanes = [0.0; 4];
        let whole = n - n % 4;
        for i in (0..whole).step_by(4) {
            for (l, lane) in lanes.iter_mut().enumerate() {
                let k = i + l;
                *lane += square(err(k), atol[k], self.rtol, y[k], y_new[k]);
            }
        }
        for k in whole..n {
            lanes[k - whole] += square(err(k), atol[k], self.rtol, y[k], y_new[k]);
        }
        (((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) / n as f64).sqrt()
    }
}

const SAFETY: f64 = 0.9;
/// PI controller: the previous error enters with exponent BETA.
const BETA: f64 = 0.04;
const MAX_GROWTH: f64 = 10.0;
const MAX_SHRINK: f64 = 0.2;
/// log2 of the smallest error the PI controller remembers (1e-4).
const LOG2_ERROR_FLOOR: f64 = -13.287_712_379_549_449;

/// log2 x for x >= 0 to ~1e-7 absolute, without a library call (step-size factors need
/// ~3 digits; `powf` costs as much as a reduced-model right-hand side, and the next step
/// waits for this): the exponent bits plus a short atanh series of the mantissa, in
/// Estrin form. Zero and denormals count as 1e-300.
#[inline]
fn fast_log2(x: f64) -> f64 {
    const MANTISSA: u64 = 0x000f_ffff_ffff_ffff;
    const ONE: u64 = 0x3ff0_0000_0000_0000;
    let bits = x.max(1e-300).to_bits();
    let mut exponent = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & MANTISSA) | ONE);
    // m in [sqrt(1/2), sqrt(2)): t below 0.172.
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        exponent += 1;
    }
    // log2 m = 2 atanh(t) / ln 2, t = (m - 1) / (m + 1); atanh(t) / t = 1 + s/3 + s^2/5
    // + s^3/7 with s = t^2, error ~ s^4 / 9 < 1e-7.
    let t = (m - 1.0) / (m + 1.0);
    let s = t * t;
    let series = (1.0 + s * (1.0 / 3.0)) + (s * s) * (1.0 / 5.0 + s * (1.0 / 7.0));
    exponent as f64 + 2.0 * std::f64::consts::LOG2_E * t * series
}

/// 2^y to ~1e-8 relative (|y| < 1000), without a library call: 2^k from the exponent
/// bits, 2^f from a degree-7 polynomial in Estrin form.
#[inline]
fn fast_exp2(y: f64) -> f64 {
    // k = nearest integer to y by truncation (no rounding instruction on baseline
    // x86-64), f in [-1/2, 1/2].
    let k = (y + 0.5f64.copysign(y)) as i64;
    let f = y - k as f64;
    // 2^f = e^z, |z| <= ln 2 / 2: the first omitted term z^8 / 8! is below 6e-9.
    let z = f * std::f64::consts::LN_2;
    let z2 = z * z;
    let low = (1.0 + z) + z2 * (1.0 / 2.0 + z * (1.0 / 6.0));
    let high = (1.0 / 24.0 + z * (1.0 / 120.0)) + z2 * (1.0 / 720.0 + z * (1.0 / 5040.0));
    let two_f = low + (z2 * z2) * high;
    two_f * f64::from_bits(((k.clamp(-1022, 1023) + 1023) as u64) << 52)
}

/// An embedded pair `P` under adaptive step-size control: a step is accepted when its
/// scaled error norm ([`Tolerance::scaled_rms`]) is <= 1; steps never exceed
/// `max_step_s`.
#[derive(Debug, Clone)]
pub struct Adaptive<P> {
    tolerance: Tolerance,
    max_step_s: f64,
    h: f64,
    /// log2 of the error of the last accepted step (the PI controller's memory).
    previous_log2_error: f64,
    first_stage_valid: bool,
    pair: P,
    stats: StepStats,
}

impl<P: EmbeddedPair> Adaptive<P> {
    /// `atol` holds one absolute tolerance per state component.
    pub fn new(rtol: f64, atol: Vec<f64>, max_step_s: f64) -> Adaptive<P> {
        let pair = P::with_dim(atol.len());
        Adaptive {
            tolerance: Tolerance { rtol, atol },
            max_step_s,
            h: 0.0,
            previous_log2_error: LOG2_ERROR_FLOOR,
            first_stage_valid: false,
            pair,
            stats: StepStats::default(),
        }
    }

    /// Step size the controller would try next [s] (0 before the first step).
    pub fn next_step_s(&self) -> f64 {
        self.h
    }
}

impl<P: EmbeddedPair> Integrator for Adaptive<P> {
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
        F: FnMut(usize, f64, &[f64], Option<&[f64]>),
    {
        let n = y.len();
        if self.tolerance.atol.len() != n {
            // Tolerances were given for another system size: extend with the last one.
            let mut atol = std::mem::take(&mut self.tolerance.atol);
            atol.resize(n, atol.last().copied().unwrap_or(1e-9));
            *self = Adaptive::new(self.tolerance.rtol, atol, self.max_step_s);
        }
        let Some(&t_end) = times.last() else {
            return Ok(());
        };
        if !self.first_stage_valid {
            sys.rhs(*t, y, self.pair.first_stage());
            self.stats.rhs_evaluations += 1;
            self.first_stage_valid = true;
        }
        let mut next = 0;
        while next < times.len() && times[next] <= *t {
            let f = &*self.pair.first_stage();
            on_sample(next, times[next], y, P::DENSE_DERIVATIVE.then_some(f));
            next += 1;
        }
        if self.h <= 0.0 {
            self.h = self.max_step_s.min(1e-6);
        }
        let exponent = 1.0 / P::ERROR_ORDER - 0.75 * BETA;
        let mut last_rejected = false;
        while next < times.len() {
            let remaining = t_end - *t;
            let h = self.h.min(self.max_step_s).min(remaining);
            let h_min = 1e-14 * t.abs().max(1.0);
            if h < h_min && h < remaining {
                return Err(IntegrateError::StepTooSmall { t_s: *t, h_s: h });
            }
            let err = self.pair.attempt(sys, *t, y, h, &self.tolerance);
            self.stats.rhs_evaluations += P::EVALUATIONS;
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
            // PI control: h_new = h SAFETY err^-exponent err_previous^BETA, from one
            // log2 per step.
            let log2_error = fast_log2(err);
            if err > 1.0 {
                self.stats.rejected += 1;
                let shrink = fast_exp2(exponent * log2_error) / SAFETY;
                self.h = h / shrink.min(1.0 / MAX_SHRINK);
                last_rejected = true;
                continue;
            }
            let grow = (fast_exp2(exponent * log2_error - BETA * self.previous_log2_error)
                / SAFETY)
                .clamp(1.0 / MAX_GROWTH, 1.0 / MAX_SHRINK);
            let mut h_next = h / grow;
            if last_rejected {
                h_next = h_next.min(h);
            }
            self.previous_log2_error = log2_error.max(LOG2_ERROR_FLOOR);
            let t_old = *t;
            *t = if h == remaining { t_end } else { t_old + h };
            // The continuous extension is only needed when an output falls inside.
            if times[next] < *t {
                self.pair.prepare_dense(y, h);
            }
            y.copy_from_slice(self.pair.new_state());
            self.pair.accept();
            self.stats.steps += 1;
            if !sys.admissible(y) {
                return Err(IntegrateError::Diverged { t_s: *t });
            }
            while next < times.len() && times[next] <= *t {
                let theta = ((times[next] - t_old) / h).clamp(0.0, 1.0);
                let (ys, dy) = if times[next] == *t {
                    // f at the step's end is the next first stage.
                    let f = &*self.pair.first_stage();
                    (&*y, P::DENSE_DERIVATIVE.then_some(f))
                } else {
                    self.pair.interpolate(theta, h)
                };
                on_sample(next, times[next], ys, dy);
                next += 1;
            }
            // Keep the controller's proposal even if this step was cut by t_end.
            if h < remaining || h >= self.h {
                self.h = h_next;
            }
            last_rejected = false;
        }
        Ok(())
    }

    fn reset(&mut self) {
        self.first_stage_valid = false;
    }

    fn stats(&self) -> StepStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::{fast_exp2, fast_log2, LOG2_ERROR_FLOOR};

    #[test]
    fn fast_log2_and_exp2_match_the_library() {
        for i in -300..=30 {
            let x = 10f64.powf(f64::from(i) * 0.05) * 1.37;
            assert!((fast_log2(x) - x.log2()).abs() < 1e-7, "log2 {x}");
        }
        for i in -400..=400 {
            let y = f64::from(i) * 0.037;
            assert!((fast_exp2(y) / y.exp2() - 1.0).abs() < 1e-7, "exp2 {y}");
        }
        assert!(fast_log2(0.0) < -990.0);
        assert_eq!(fast_log2(1.0), 0.0);
        assert_eq!(fast_exp2(0.0), 1.0);
        assert!((LOG2_ERROR_FLOOR - 1e-4f64.log2()).abs() < 1e-12);
    }
}
