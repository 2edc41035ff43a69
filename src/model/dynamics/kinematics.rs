//! Angles as functions of time: shaft and cage phase accumulators ([`Kinematics`]),
//! the ball on the defect and the defect depth under it ([`ball_on_defect`]), and the
//! memo of both for stages at equal times ([`TimeTermsMemo`]).

use super::sin_cos::sin_cos;
use super::Drive;
use crate::model::defect::{Defect, DefectSite};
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

/// Shaft, cage and ball-spin angles as accumulators: angle(t) = angle0 + rate (t - t0).
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    t0: f64,
    shaft_angle0: f64,
    cage_angle0: f64,
    spin_angle0: f64,
    /// Shaft speed omega_s [rad/s].
    pub shaft_rad_s: f64,
    /// Cage speed omega_c = slip x omega_s (1 - gamma) / 2 [rad/s].
    pub cage_rad_s: f64,
    gamma: f64,
    /// Cage speed / its kinematic (rolling without slip) value; 1 by default.
    cage_slip: f64,
    /// Ball spin speed relative to the cage, rolling on the inner race:
    /// (omega_s - omega_c) (1 - gamma) / gamma [rad/s] (2 pi BSF at no slip).
    pub spin_rad_s: f64,
}

impl Kinematics {
    /// At t = 0 both angles are 0 (ball 1 on +x) and the shaft turns at `rpm`.
    pub fn new(rpm: f64, gamma: f64) -> Kinematics {
        let mut k = Kinematics {
            t0: 0.0,
            shaft_angle0: 0.0,
            cage_angle0: 0.0,
            spin_angle0: 0.0,
            shaft_rad_s: 0.0,
            cage_rad_s: 0.0,
            gamma,
            cage_slip: 1.0,
            spin_rad_s: 0.0,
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

    /// Ball spin angle at `t`, relative to the cage [rad] (continuous across speed
    /// changes, as the other two).
    #[inline(always)]
    pub fn spin_rad(&self, t: f64) -> f64 {
        self.spin_angle0 + self.spin_rad_s * (t - self.t0)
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
        self.rebase(t);
        self.shaft_rad_s = rpm / 60.0 * TAU;
        self.set_dependent_rates();
    }

    /// From `t` on, the cage turns at `slip` x its kinematic speed (angles stay
    /// continuous; later speed changes keep the slip).
    pub fn set_cage_slip(&mut self, t: f64, slip: f64) {
        self.rebase(t);
        self.cage_slip = slip;
        self.set_dependent_rates();
    }

    /// Move the accumulators' origin to `t` (each angle wrapped into [0, 2 pi)).
    fn rebase(&mut self, t: f64) {
        let (s, c) = self.angles(t);
        let spin = self.spin_rad(t);
        self.t0 = t;
        self.shaft_angle0 = s.rem_euclid(TAU);
        self.cage_angle0 = c.rem_euclid(TAU);
        self.spin_angle0 = spin.rem_euclid(TAU);
    }

    /// The cage and spin speeds from the shaft speed and the cage slip.
    fn set_dependent_rates(&mut self) {
        self.cage_rad_s = self.cage_slip * 0.5 * self.shaft_rad_s * (1.0 - self.gamma);
        self.spin_rad_s = if self.gamma > 0.0 {
            (self.shaft_rad_s - self.cage_rad_s) * (1.0 - self.gamma) / self.gamma
        } else {
            0.0
        };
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

/// A defect on ball 0 at spin angle `spin` from its inner contact (wrapped into (-pi, pi]):
/// ball 0 with the depth at its inner contact and at its outer contact (one of them 0;
/// both when the patch is at neither contact).
#[inline(always)]
pub(crate) fn ball_defect_depths(d: &Defect, spin: f64) -> (usize, f64, f64) {
    let (psi, outer) = if spin.abs() <= 0.5 * PI {
        (spin, false)
    } else {
        (wrap_pi(spin - PI), true)
    };
    if psi.abs() > d.half_span_rad() {
        return (usize::MAX, 0.0, 0.0);
    }
    let (s, c) = sin_cos(d.profile_argument(psi));
    let h = d.depth_from_sin_cos(s, c);
    if outer {
        (0, 0.0, h)
    } else {
        (0, h, 0.0)
    }
}

/// What the right-hand side needs from t alone: the angles with their sines and
/// cosines, and the ball on the defect with the depth under it at its inner contact
/// (`depth_m`) and at its outer contact (`outer_depth_m`: a defect on a ball only).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TimeTerms {
    pub trig: Trig,
    pub on_defect: usize,
    pub depth_m: f64,
    pub outer_depth_m: f64,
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
        let (on_defect, depth_m, outer_depth_m) = match &drive.defect {
            Some(def) if def.site == DefectSite::Ball => ball_defect_depths(
                def,
                wrap_pi(drive.kinematics.spin_rad(t) - def.start_angle_rad),
            ),
            Some(def) => {
                let (j, h) = ball_on_defect(
                    Some(def),
                    wrap_pi(trig.cage_rad - def.start_angle_rad - trig.shaft_rad),
                    balls,
                );
                (j, h, 0.0)
            }
            None => (usize::MAX, 0.0, 0.0),
        };
        let terms = TimeTerms {
            trig,
            on_defect,
            depth_m,
            outer_depth_m,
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
    fn a_ball_defect_meets_the_inner_and_the_outer_race_in_turn_at_twice_bsf() {
        use crate::bearing::{fault_frequencies, Catalog};
        use crate::model::DefectSpec;
        let b = Catalog::builtin().get("SKF-6205").unwrap();
        let spec = DefectSpec {
            site: DefectSite::Ball,
            ..DefectSpec::with_amplitude(5e-6)
        };
        let d = Defect::new(&spec, b).unwrap();
        let mut k = Kinematics::new(1797.0, b.gamma());
        let bsf = fault_frequencies(b, 1797.0 / 60.0).bsf_hz;
        assert!((k.spin_rad_s / TAU / bsf - 1.0).abs() < 1e-12);
        // contacts over 1 s, a speed change (angles continuous) half way
        let (mut events, mut last) = (Vec::new(), 0);
        for i in 0..200_000 {
            let t = f64::from(i) * 5e-6;
            if i == 100_000 {
                k.set_speed(t, 1797.0);
            }
            let (j, inner, outer) = ball_defect_depths(&d, wrap_pi(k.spin_rad(t)));
            let now = match (j, inner != 0.0, outer != 0.0) {
                // off the patch, or where its profile crosses zero
                (usize::MAX, false, false) | (0, false, false) => 0,
                (0, true, false) => 1,
                (0, false, true) => 2,
                other => panic!("{other:?}"),
            };
            if now != 0 && now != last {
                events.push(now);
            }
            if now != 0 {
                last = now;
            }
        }
        assert!(events.windows(2).all(|w| w[0] != w[1]), "{events:?}");
        let per_race = events.len() as f64 / 2.0;
        assert!(
            (per_race - bsf).abs() <= 1.0,
            "{} contacts, BSF {bsf}",
            events.len()
        );
    }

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
