//! Equations of motion of the bearing: the [`full`] 2 + Nb DOF model, the [`reduced`]
//! 2 DOF model and the optional [`housing`]. Shaft and cage angles are phase
//! accumulators ([`Kinematics`]) so speed may change between integration blocks.

pub mod full;
pub mod housing;
pub mod reduced;
mod static_eq;
pub use static_eq::static_deflection_m as static_eq_deflection;

pub use full::FullModel;
pub use housing::{Housing, HousingParams};
pub use reduced::ReducedModel;

use super::defect::Defect;
use super::error::ModelError;
use super::integrate::OdeSystem;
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

/// Above this angle step the sin/cos caches are refreshed exactly; below, the angle
/// addition with Taylor terms up to d^5 / d^6 is exact to double precision
/// (d^7 / 7! < 3e-16 at 0.02 rad). The right-hand side is called at angle steps of
/// ~1e-3 rad, so one exact `sin_cos` serves tens of calls at a few multiplications each.
const TRIG_REUSE_RAD: f64 = 0.02;

/// Taylor coefficients of sin(d) / d and cos(d) in powers of d^2.
const SIN_TAYLOR: [f64; 3] = [1.0, -1.0 / 6.0, 1.0 / 120.0];
const COS_TAYLOR: [f64; 4] = [1.0, -1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0];

#[inline(always)]
fn small_sin_cos(d: f64) -> (f64, f64) {
    let d2 = d * d;
    // Horner in d^2; the constant coefficients mean no division in the hot path.
    let s = SIN_TAYLOR.iter().rev().fold(0.0, |acc, &c| acc * d2 + c);
    let c = COS_TAYLOR.iter().rev().fold(0.0, |acc, &c| acc * d2 + c);
    (d * s, c)
}

/// sin and cos of the defect profile's argument ([`Defect::profile_argument`]), cached
/// like [`Kinematics::trig`]: between two right-hand side calls the argument moves by
/// a few hundredths of a radian, so one exact `sin_cos` serves several calls.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ProfilePhase(std::cell::Cell<(f64, f64, f64)>);

impl Default for ProfilePhase {
    fn default() -> Self {
        ProfilePhase(std::cell::Cell::new((f64::NAN, 0.0, 0.0)))
    }
}

impl ProfilePhase {
    /// (sin, cos) of `arg`.
    #[inline(always)]
    fn sin_cos(&self, arg: f64) -> (f64, f64) {
        let (a0, s0, c0) = self.0.get();
        let d = arg - a0;
        if d.abs() <= TRIG_REUSE_RAD {
            let (sd, cd) = small_sin_cos(d);
            return (s0 * cd + c0 * sd, c0 * cd - s0 * sd);
        }
        let (s, c) = arg.sin_cos();
        self.0.set((arg, s, c));
        (s, c)
    }
}

/// Shaft and cage angles as accumulators: angle(t) = angle0 + rate (t - t0).
/// Their sines and cosines are cached: the right-hand side is called at times a few
/// microseconds apart, so one exact `sin_cos` pair serves many calls.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// (anchor time, trig at the anchor).
    cache: std::cell::Cell<(f64, Trig)>,
    t0: f64,
    shaft_angle0: f64,
    cage_angle0: f64,
    /// Shaft speed omega_s [rad/s].
    pub shaft_rad_s: f64,
    /// Cage speed omega_c = omega_s (1 - gamma) / 2 [rad/s].
    pub cage_rad_s: f64,
    gamma: f64,
}

impl Kinematics {
    /// At t = 0 both angles are 0 (ball 1 on +x) and the shaft turns at `rpm`.
    pub fn new(rpm: f64, gamma: f64) -> Kinematics {
        let mut k = Kinematics {
            cache: std::cell::Cell::new((f64::NAN, Trig::default())),
            t0: 0.0,
            shaft_angle0: 0.0,
            cage_angle0: 0.0,
            shaft_rad_s: 0.0,
            cage_rad_s: 0.0,
            gamma,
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
        let (t_a, a) = self.cache.get();
        let dt = t - t_a;
        let (ds, dc) = (self.shaft_rad_s * dt, self.cage_rad_s * dt);
        if ds.abs() <= TRIG_REUSE_RAD && dc.abs() <= TRIG_REUSE_RAD {
            let (ss, cs) = small_sin_cos(ds);
            let (sc, cc) = small_sin_cos(dc);
            return Trig {
                shaft_rad: shaft,
                cage_rad: cage,
                sin_shaft: a.sin_shaft * cs + a.cos_shaft * ss,
                cos_shaft: a.cos_shaft * cs - a.sin_shaft * ss,
                sin_cage: a.sin_cage * cc + a.cos_cage * sc,
                cos_cage: a.cos_cage * cc - a.sin_cage * sc,
            };
        }
        let (sin_shaft, cos_shaft) = shaft.sin_cos();
        let (sin_cage, cos_cage) = cage.sin_cos();
        let exact = Trig {
            shaft_rad: shaft,
            cage_rad: cage,
            sin_shaft,
            cos_shaft,
            sin_cage,
            cos_cage,
        };
        self.cache.set((t, exact));
        exact
    }

    /// From `t` on, turn at `rpm` (angles stay continuous).
    pub fn set_speed(&mut self, t: f64, rpm: f64) {
        self.cache.set((f64::NAN, Trig::default()));
        let (s, c) = self.angles(t);
        self.t0 = t;
        self.shaft_angle0 = s.rem_euclid(TAU);
        self.cage_angle0 = c.rem_euclid(TAU);
        self.shaft_rad_s = rpm / 60.0 * TAU;
        self.cage_rad_s = 0.5 * self.shaft_rad_s * (1.0 - self.gamma);
    }
}

/// Loads, rotor and defect shared by both bearing models.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    pub kinematics: Kinematics,
    /// Static radial load W along +y [N].
    pub radial_load_n: f64,
    /// Imbalance m_u e [kg m].
    pub imbalance_kg_m: f64,
    pub rotor_mass_kg: f64,
    pub rotor_damping_n_s_m: f64,
    pub defect: Option<Defect>,
    pub housing: Option<Housing>,
}

impl Drive {
    /// 1 / m_r [1/kg].
    #[inline(always)]
    pub fn inverse_rotor_mass(&self) -> f64 {
        1.0 / self.rotor_mass_kg
    }
}

/// What the output records at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Observation {
    /// Inner race acceleration x, y [m/s^2].
    pub accel_x_m_s2: f64,
    pub accel_y_m_s2: f64,
    /// Housing sensor (resonator) acceleration [m/s^2]; 0 without a housing.
    pub sensor_accel_m_s2: f64,
    /// Sum of the inner contact loads [N].
    pub inner_force_n: f64,
    /// Largest inner contact load [N].
    pub max_ball_load_n: f64,
}

/// Contact totals an evaluation of the right-hand side yields besides dy.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ContactTotals {
    pub inner_force_n: f64,
    pub max_ball_load_n: f64,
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
pub(crate) fn ball_on_defect(
    defect: Option<&Defect>,
    psi0: f64,
    balls: usize,
    phase: &ProfilePhase,
) -> (usize, f64) {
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
        let (s, c) = phase.sin_cos(d.profile_argument(psi));
        (j, d.depth_from_sin_cos(s, c))
    } else {
        (usize::MAX, 0.0)
    }
}

/// Either bearing model behind one interface.
#[derive(Debug, Clone)]
pub enum BearingDynamics {
    Full(FullModel),
    Reduced(ReducedModel),
}

impl BearingDynamics {
    /// The shared drive (speed, loads, defect, housing).
    pub fn drive(&self) -> &Drive {
        match self {
            BearingDynamics::Full(m) => &m.drive,
            BearingDynamics::Reduced(m) => &m.drive,
        }
    }

    /// Mutable drive: change speed, load or defect between blocks.
    pub fn drive_mut(&mut self) -> &mut Drive {
        match self {
            BearingDynamics::Full(m) => &mut m.drive,
            BearingDynamics::Reduced(m) => &mut m.drive,
        }
    }

    /// Accelerations and contact loads at (t, y); `scratch` has [`OdeSystem::dim`] entries.
    pub fn observe(&self, t: f64, y: &[f64], scratch: &mut [f64]) -> Observation {
        let (totals, n_dof) = match self {
            BearingDynamics::Full(m) => (m.evaluate(t, y, scratch), m.dof()),
            BearingDynamics::Reduced(m) => (m.evaluate(t, y, scratch), 2),
        };
        let sensor = match &self.drive().housing {
            Some(_) => scratch[2 * n_dof + housing::SENSOR_VELOCITY],
            None => 0.0,
        };
        Observation {
            accel_x_m_s2: scratch[n_dof],
            accel_y_m_s2: scratch[n_dof + 1],
            sensor_accel_m_s2: sensor,
            inner_force_n: totals.inner_force_n,
            max_ball_load_n: totals.max_ball_load_n,
        }
    }

    /// Per-component factor on the position tolerance: 1 for positions, 2 pi f for
    /// velocities, f the highest mode frequency of that DOF.
    pub fn tolerance_scales(&self) -> Vec<f64> {
        let (n_dof, mut v) = match self {
            BearingDynamics::Full(m) => (m.dof(), m.tolerance_scales()),
            BearingDynamics::Reduced(m) => (2, m.tolerance_scales()),
        };
        debug_assert_eq!(v.len(), 2 * n_dof);
        if let Some(h) = &self.drive().housing {
            v.extend_from_slice(&h.tolerance_scales());
        }
        v
    }

    /// The state at static equilibrium of the healthy bearing under W at t (velocities 0).
    pub fn static_state(&self, t: f64) -> Result<Vec<f64>, ModelError> {
        match self {
            BearingDynamics::Full(m) => static_eq::full(m, t),
            BearingDynamics::Reduced(m) => static_eq::reduced(m, t),
        }
    }
}

impl OdeSystem for BearingDynamics {
    fn dim(&self) -> usize {
        match self {
            BearingDynamics::Full(m) => m.dim(),
            BearingDynamics::Reduced(m) => m.dim(),
        }
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        match self {
            BearingDynamics::Full(m) => m.rhs(t, y, dy),
            BearingDynamics::Reduced(m) => m.rhs(t, y, dy),
        }
    }

    fn admissible(&self, y: &[f64]) -> bool {
        match self {
            BearingDynamics::Full(m) => m.admissible(y),
            BearingDynamics::Reduced(m) => m.admissible(y),
        }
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
    fn cached_profile_phase_matches_the_exact_values() {
        let p = ProfilePhase::default();
        for i in 0..20_000 {
            // Arguments creeping up by 3e-3 rad, now and then jumping back or far ahead.
            let a = 3e-3 * f64::from(i) - if i % 7 == 0 { 0.01 } else { 0.0 }
                + if i % 101 == 0 { 40.0 } else { 0.0 };
            let (s, c) = p.sin_cos(a);
            assert!(
                (s - a.sin()).abs() < 1e-14 && (c - a.cos()).abs() < 1e-14,
                "{a}"
            );
        }
    }

    #[test]
    fn cached_trig_matches_the_exact_values() {
        let k = Kinematics::new(1797.0, 0.2);
        for i in 0..20_000 {
            // Stage times of many small steps, now and then jumping back (outputs).
            let t = 1e-6 * f64::from(i) * 0.37 - if i % 7 == 0 { 3e-6 } else { 0.0 };
            let tr = k.trig(t);
            let (s, c) = k.angles(t);
            assert!((tr.sin_shaft - s.sin()).abs() < 1e-14);
            assert!((tr.cos_shaft - s.cos()).abs() < 1e-14);
            assert!((tr.sin_cage - c.sin()).abs() < 1e-14);
            assert!((tr.cos_cage - c.cos()).abs() < 1e-14);
        }
    }
}
