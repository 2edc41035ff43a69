//! Classic fourth-order Runge-Kutta with a fixed step.

use super::{IntegrateError, Integrator, OdeSystem, StepStats};

/// Fixed-step RK4. Between two output times the interval is split into the fewest
/// equal steps not longer than `max_step_s`, so every output time is a step end.
#[derive(Debug, Clone)]
pub struct Rk4 {
    max_step_s: f64,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
    stats: StepStats,
}

impl Rk4 {
    /// RK4 with steps of at most `max_step_s` [s].
    pub fn new(max_step_s: f64) -> Rk4 {
        Rk4 {
            max_step_s,
            k1: Vec::new(),
            k2: Vec::new(),
            k3: Vec::new(),
            k4: Vec::new(),
            tmp: Vec::new(),
            stats: StepStats::default(),
        }
    }

    fn resize(&mut self, n: usize) {
        for v in [
            &mut self.k1,
            &mut self.k2,
            &mut self.k3,
            &mut self.k4,
            &mut self.tmp,
        ] {
            v.resize(n, 0.0);
        }
    }

    fn step<S: OdeSystem + ?Sized>(&mut self, sys: &S, t: f64, h: f64, y: &mut [f64]) {
        let Rk4 {
            k1,
            k2,
            k3,
            k4,
            tmp,
            ..
        } = self;
        sys.rhs(t, y, k1);
        for i in 0..y.len() {
            tmp[i] = y[i] + 0.5 * h * k1[i];
        }
        sys.rhs(t + 0.5 * h, tmp, k2);
        for i in 0..y.len() {
            tmp[i] = y[i] + 0.5 * h * k2[i];
        }
        sys.rhs(t + 0.5 * h, tmp, k3);
        for i in 0..y.len() {
            tmp[i] = y[i] + h * k3[i];
        }
        sys.rhs(t + h, tmp, k4);
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        self.stats.steps += 1;
        self.stats.rhs_evaluations += 4;
    }
}

impl Integrator for Rk4 {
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
        self.resize(y.len());
        for (i, &t_out) in times.iter().enumerate() {
            let span = t_out - *t;
            if span > 0.0 {
                let n = (span / self.max_step_s).ceil().max(1.0);
                let h = span / n;
                let t_start = *t;
                for k in 0..n as u64 {
                    let tk = t_start + k as f64 * h;
                    self.step(sys, tk, h, y);
                    if !sys.admissible(y) {
                        *t = tk + h;
                        return Err(IntegrateError::Diverged { t_s: *t });
                    }
                }
                *t = t_out;
            }
            on_sample(i, t_out, y, None);
        }
        Ok(())
    }

    fn reset(&mut self) {}

    fn stats(&self) -> StepStats {
        self.stats
    }
}
