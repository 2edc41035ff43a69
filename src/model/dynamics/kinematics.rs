//! Angles as functions of time: shaft and cage phase accumulators ([`Kinematics`]),
//! the ball on the defect and the defect depth under it ([`ball_on_defect`]), and the
//! memo of both for stages at equal times ([`TimeTermsMemo`]).

use super::sin_cos::sin_cos;
use super::Drive;
use crate::model::defect::Defect;
use std::cell::Cell;
use std::f64::consts::{PI, TAU};

/// Angles and their sines and cosines at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Trig {
    pub shaft_rad: f64,
    pub cage_rad: f64,
    pub sin_shaft: f64,
    pub cos_shaft: f64,
    pub sin_cage: f64,
    pub cos_cage: f64,
}

/// Shaft and cage angles as accumulators: angle(t) = angle0 + rate (t - t0).
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    t0: f64,
    shaft_angle0: f64,
    cage_angle0: f64,
    /// Shaft speed omega_s [rad/s].
    pub shaft_rad_s: f64,
    /// Cage speed omega_c = slip x omega_s (1 - gamma) / 2 [rad/s].
    pub cage_rad_s: f64,
    gamma: f64,
    /// Cage speed / its kinematic (rolling without slip) value; 1 by default.
    cage_slip: f64,
}

impl Kinematics {
    /// At t = 0 both angles are 0 (ball 1 on +x) and the shaft turns at `rpm`.
    pub fn new(rpm: f64, gamma: f64) -> Kinematics {
        let mut k = Kinematics {
            t0: 0.0,
            shaft_angle0: 0.0,
            cage_angle0: 0.0,
            shaft_rad_s: 0.0,
            cage_rad_s: 0.0,
            gamma,
            cage_slip: 1.0,
        };
        k.set_speed(0.0, rpm);
        k
    }

    /// Shaft and cage angles at `t` [rad].
    #[inline(always)]
    pub fn angles(&self, t: f64) -> (f64, f64) {
        let dt = t - self.t0;
        (
            self.shaft_angle0 + self.shaft_rad_s * dt,
            self.cage_angle0 + self.cage_rad_s * dt,
        )
    }

    /// Angles and their sines and cosines at `t`.
    #[inline(always)]
    pub fn trig(&self, t: f64) -> Trig {
        let (shaft, cage) = self.angles(t);
        let (sin_shaft, cos_shaft) = sin_cos(shaft);
        let (sin_cage, cos_cage) = sin_cos(cage);
        Trig {
            shaft_rad: shaft,
            cage_rad: cage,
            sin_shaft,
            cos_shaft,
            sin_cage,
            cos_cage,
        }
    }

    /// From `t` on, turn at `rpm` (angles stay continuous).
    pub fn set_speed(&mut self, t: f64, rpm: f64) {
        let (s, c) = self.angles(t);
        self.t0 = t;
        self.shaft_angle0 = s.rem_euclid(TAU);
        self.cage_angle0 = c.rem_euclid(TAU);
        self.shaft_rad_s = rpm / 60.0 * TAU;
        self.cage_rad_s = self.cage_slip * 0.5 * self.shaft_rad_s * (1.0 - self.gamma);
    }

    /// From `t` on, the cage turns at `slip` x its kinematic speed (angles stay
    /// continuous; later speed changes keep the slip).
    pub fn set_cage_slip(&mut self, t: f64, slip: f64) {
        let rpm = self.shaft_rad_s / TAU * 60.0;
        self.cage_slip = slip;
        self.set_speed(t, rpm);
    }
}

/// angle wrapped into (-pi, pi].
#[inline(always)]
pub(crate) fn wrap_pi(a: f64) -> f64 {
    // Nearest whole turn by truncation (baseline x86-64 has no rounding instruction,
    // and `round` would be a library call in the hot path).
    let turns = a * (1.0 / TAU);
    let k = (turns + 0.5f64.copysign(turns)) as i64 as f64;
    let w = a - TAU * k;
    if w <= -PI {
        w + TAU
    } else if w > PI {
        w - TAU
    } else {
        w
    }
}

/// Ball angle offsets 2 pi j / Nb as (cos, sin), computed once: ball j's direction is
/// the cage direction rotated by its offset, so the right-hand side needs no per-ball
/// sin/cos and no sequential rotation chain.
pub(crate) fn ball_offsets(balls: usize) -> Vec<(f64, f64)> {
    let spacing = TAU / balls.max(1) as f64;
    (0..balls)
        .map(|j| {
            let (s, c) = (j as f64 * spacing).sin_cos();
            (c, s)
        })
        .collect()
}

/// The ball nearest the defect and the defect depth under it [m] (0 when no ball is
/// inside the span). `psi0` is ball 0's angle from the defect centre.
#[inline(always)]
pub(crate) fn ball_on_defect(defect: Option<&Defect>, psi0: f64, balls: usize) -> (usize, f64) {
    let Some(d) = defect else {
        return (usize::MAX, 0.0);
    };
    let spacing = d.ball_spacing_rad();
    // psi0 is in (-pi, pi], so the nearest ball index is in [-Nb/2, Nb/2].
    let r = -psi0 * d.inverse_ball_spacing();
    let k = (r + 0.5f64.copysign(r)) as i64;
    let j = (if k < 0 { k + balls as i64 } else { k }).clamp(0, balls as i64 - 1) as usize;
    // Ball j sits k spacings ahead of ball 0 (modulo a whole turn): its angle from the
    // defect centre is psi0 + k spacing, already in [-spacing/2, spacing/2] (no wrap).
    let psi = psi0 + k as f64 * spacing;
    if psi.abs() <= d.half_span_rad() {
        let (s, c) = sin_cos(d.profile_argument(psi));
        (j, d.depth_from_sin_cos(s, c))
    } else {
        (usize::MAX, 0.0)
    }
}

/// What the right-hand side needs from t alone: the angles with their sines and
/// cosines, and the ball on the defect with the depth under it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TimeTerms {
    pub trig: Trig,
    pub on_defect: usize,
    pub depth_m: f64,
}

/// The [`TimeTerms`] of the last time asked for: Runge-Kutta stages at equal times
/// (RK4's two midpoints; the last stage and the next step's first) compute them once.
/// The models clear it whenever their drive may change.
#[derive(Debug, Clone, Default)]
pub(crate) struct TimeTermsMemo {
    last: Cell<Option<(f64, TimeTerms)>>,
}

impl TimeTermsMemo {
    /// The time terms of `drive` with `balls` balls at `t`.
    #[inline(always)]
    pub fn at(&self, drive: &Drive, balls: usize, t: f64) -> TimeTerms {
        if let Some((t_last, terms)) = self.last.get() {
            if t_last == t {
                return terms;
            }
        }
        let trig = drive.kinematics.trig(t);
        let (on_defect, depth_m) = match &drive.defect {
            Some(def) => ball_on_defect(
                Some(def),
                wrap_pi(trig.cage_rad - def.start_angle_rad - trig.shaft_rad),
                balls,
            ),
            None => (usize::MAX, 0.0),
        };
        let terms = TimeTerms {
            trig,
            on_defect,
            depth_m,
        };
        self.last.set(Some((t, terms)));
        terms
    }

    /// Forget the last time (the drive changed).
    pub fn clear(&self) {
        self.last.set(None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_is_in_minus_pi_pi() {
        for a in [-10.0, -PI, 0.0, PI, 3.5, 100.0] {
            let w = wrap_pi(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn speed_change_keeps_angles_continuous() {
        let mut k = Kinematics::new(600.0, 0.3);
        let before = k.angles(0.37);
        k.set_speed(0.37, 1200.0);
        let after = k.angles(0.37);
        assert!((before.0.rem_euclid(TAU) - after.0).abs() < 1e-12);
        assert!((before.1.rem_euclid(TAU) - after.1).abs() < 1e-12);
        assert!((k.shaft_rad_s - 40.0 * PI).abs() < 1e-12);
        assert!((k.cage_rad_s - 20.0 * PI * 0.7).abs() < 1e-12);
    }

    #[test]
    fn cage_slip_scales_the_cage_speed_only_and_survives_a_speed_change() {
        let mut k = Kinematics::new(600.0, 0.3);
        let before = k.angles(0.2);
        k.set_cage_slip(0.2, 0.99);
        let after = k.angles(0.2);
        assert!((before.1.rem_euclid(TAU) - after.1).abs() < 1e-12);
        assert!((k.shaft_rad_s - 20.0 * PI).abs() < 1e-12);
        assert!((k.cage_rad_s - 0.99 * 10.0 * PI * 0.7).abs() < 1e-12);
        k.set_speed(0.3, 1200.0);
        assert!((k.cage_rad_s - 0.99 * 20.0 * PI * 0.7).abs() < 1e-12);
    }

    #[test]
    fn trig_matches_the_exact_values() {
        let k = Kinematics::new(1797.0, 0.2);
        for i in 0..20_000 {
            // Stage times of full-model steps (~4e-7 s) and reduced-model steps (~1e-4
            // s), now and then jumping back (outputs).
            let t = if i < 10_000 {
                1e-6 * f64::from(i) * 0.37 - if i % 7 == 0 { 3e-6 } else { 0.0 }
            } else {
                3e-5 * f64::from(i - 10_000) - if i % 7 == 0 { 1e-4 } else { 0.0 }
            };
            let tr = k.trig(t);
            let (s, c) = k.angles(t);
            // The angles themselves carry rounding of ~1e-16 per radian of angle.
            let tol = 1e-14 * s.abs().max(1.0);
            assert!((tr.sin_shaft - s.sin()).abs() < tol, "{t}");
            assert!((tr.cos_shaft - s.cos()).abs() < tol, "{t}");
            assert!((tr.sin_cage - c.sin()).abs() < tol, "{t}");
            assert!((tr.cos_cage - c.cos()).abs() < tol, "{t}");
        }
    }
}
