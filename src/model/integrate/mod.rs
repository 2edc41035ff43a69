//! Explicit ODE integrators for the bearing equations: fixed-step [`Rk4`] and two
//! embedded pairs under one [`adaptive`] step-size control: [`Dopri5`]
//! (Dormand-Prince 5(4)) and [`Rk43`] (RK4 with an FSAL 3rd-order estimate). Both sample the solution at given
//! output times through a callback, never allocate while stepping, and stop with a
//! typed error when the state leaves the admissible range.

pub mod adaptive;
mod dopri5;
mod rk4;
pub mod rk43;

pub use super::error::IntegrateError;
pub use dopri5::Dopri5;
pub use rk4::Rk4;
pub use rk43::Rk43;

/// A first-order system y' = f(t, y).
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Write f(t, y) into `dy` (both of length [`dim`](OdeSystem::dim)). Must not allocate.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// Whether `y` is physical (finite, positions in range); integrators stop with
    /// [`IntegrateError::Diverged`] otherwise.
    fn admissible(&self, y: &[f64]) -> bool {
        y.iter().all(|v| v.is_finite())
    }
}

/// Work counters of an integrator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct StepStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive methods).
    pub rejected: u64,
    /// Right-hand side evaluations.
    pub rhs_evaluations: u64,
}

/// A one-step method that advances (t, y) and reports the solution at output times.
pub trait Integrator {
    /// Advance from `*t` through each time of `times` (increasing, > `*t` except that
    /// the first may equal it), calling `on_sample(i, times[i], y_at_time, dy)`, where
    /// `dy` is y' there from the method's continuous extension when that is accurate
    /// to one order less than y ([`Dopri5`]: the derivative of its 4th-order
    /// continuous extension), else `None` (evaluate f for it). On return `*t` is the
    /// last time and `y` the state there.
    fn advance<S, F>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64],
        times: &[f64],
        on_sample: F,
    ) -> Result<(), IntegrateError>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(usize, f64, &[f64], Option<&[f64]>);

    /// Forget cached derivatives (call after the system's parameters changed).
    fn reset(&mut self);

    /// Work done so far.
    fn stats(&self) -> StepStats;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Undamped oscillator x'' = -w^2 x.
    struct Oscillator(f64);
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -self.0 * self.0 * y[0];
        }
    }

    /// Largest error of the sampled x = cos(w t) and, where the method reports one, of
    /// the sampled x' / w = -sin(w t).
    fn max_errors<I: Integrator>(integ: &mut I, w: f64) -> (f64, Option<f64>) {
        let times: Vec<f64> = (0..=100).map(|i| i as f64 * 0.0101).collect();
        let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
        let (mut err, mut err_dy): (f64, Option<f64>) = (0.0, None);
        integ
            .advance(&Oscillator(w), &mut t, &mut y, &times, |_, t, y, dy| {
                err = err.max((y[0] - (w * t).cos()).abs());
                if let Some(dy) = dy {
                    let e = (dy[0] / w + (w * t).sin()).abs();
                    err_dy = Some(err_dy.unwrap_or(0.0).max(e));
                }
            })
            .unwrap();
        assert!((t - 1.01).abs() < 1e-15);
        (err, err_dy)
    }

    fn max_error<I: Integrator>(integ: &mut I, w: f64) -> f64 {
        max_errors(integ, w).0
    }

    #[test]
    fn rk4_is_fourth_order() {
        let w = 50.0;
        let e1 = max_error(&mut Rk4::new(1e-3), w);
        let e2 = max_error(&mut Rk4::new(5e-4), w);
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.3, "order {order} ({e1:e}, {e2:e})");
    }

    #[test]
    fn dopri5_meets_its_tolerance_including_dense_output() {
        let w = 50.0;
        let loose = max_error(&mut Dopri5::new(1e-5, vec![1e-8; 2], 1.0), w);
        let tight = max_error(&mut Dopri5::new(1e-8, vec![1e-11; 2], 1.0), w);
        assert!(loose < 1e-3, "{loose}");
        assert!(tight < loose / 50.0, "{tight} vs {loose}");
    }

    #[test]
    fn dopri5_reports_the_derivative_of_its_dense_output() {
        let w = 50.0;
        let derivative_error = |rtol: f64, atol: f64| {
            let (e, e_dy) = max_errors(&mut Dopri5::new(rtol, vec![atol; 2], 1.0), w);
            (e, e_dy.expect("DOPRI5 reports y'"))
        };
        let (loose, loose_dy) = derivative_error(1e-5, 1e-8);
        let (_, tight_dy) = derivative_error(1e-8, 1e-11);
        // The derivative is one order below the solution: within a few times its error,
        // and it converges as the tolerance tightens.
        assert!(loose_dy < 10.0 * loose.max(1e-6), "{loose_dy} vs {loose}");
        assert!(tight_dy < loose_dy / 20.0, "{tight_dy} vs {loose_dy}");
        // Pairs whose extension is only cubic Hermite leave y' to the caller.
        assert!(max_errors(&mut Rk43::new(1e-5, vec![1e-8; 2], 1.0), w)
            .1
            .is_none());
        assert!(max_errors(&mut Rk4::new(1e-3), w).1.is_none());
    }

    #[test]
    fn rk43_meets_its_tolerance_including_dense_output() {
        let w = 50.0;
        let loose = max_error(&mut Rk43::new(1e-5, vec![1e-8; 2], 1.0), w);
        let tight = max_error(&mut Rk43::new(1e-8, vec![1e-11; 2], 1.0), w);
        assert!(loose < 1e-3, "{loose}");
        assert!(tight < loose / 50.0, "{tight} vs {loose}");
    }

    #[test]
    fn rk43_error_estimate_is_third_order() {
        // One step from (1, 0): the estimate y4 - y3 scales as h^4.
        use adaptive::{EmbeddedPair, Tolerance};
        let sys = Oscillator(1.0);
        let unit = Tolerance {
            rtol: 0.0,
            atol: vec![1.0; 2],
        };
        let estimate = |h: f64| {
            let mut pair = rk43::Rk43Pair::with_dim(2);
            sys.rhs(0.0, &[1.0, 0.0], pair.first_stage());
            pair.attempt(&sys, 0.0, &[1.0, 0.0], h, &unit)
        };
        for h in [0.1, 0.05, 0.02] {
            let order = (estimate(h) / estimate(h / 2.0)).log2();
            assert!((order - 4.0).abs() < 0.1, "h {h}: order {order}");
        }
        // And the solution itself is 4th order: its one-step error scales as h^5 (in the
        // velocity; the position's h^5 term vanishes for this oscillator).
        let one_step_error = |h: f64| {
            let mut pair = rk43::Rk43Pair::with_dim(2);
            sys.rhs(0.0, &[1.0, 0.0], pair.first_stage());
            pair.attempt(&sys, 0.0, &[1.0, 0.0], h, &unit);
            (pair.new_state()[1] + h.sin()).abs()
        };
        let order = (one_step_error(0.1) / one_step_error(0.05)).log2();
        assert!((order - 5.0).abs() < 0.2, "order {order}");
    }

    #[test]
    fn too_large_steps_diverge_with_a_time() {
        // h w = 10 is far outside RK4's stability region.
        let times: Vec<f64> = (1..=1000).map(|i| i as f64 * 0.01).collect();
        let (mut t, mut y) = (0.0, vec![1.0, 0.0]);
        let err = Rk4::new(1e-2)
            .advance(&Oscillator(1000.0), &mut t, &mut y, &times, |_, _, _, _| {})
            .unwrap_err();
        match err {
            IntegrateError::Diverged { t_s } => assert!(t_s > 0.0 && t_s <= 10.0, "{t_s}"),
            e => panic!("{e}"),
        }
    }
}
