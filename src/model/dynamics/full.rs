//! The article's model: inner race x, y plus one radial DOF z_j per ball (2 + Nb DOF).
//!
//! State: [x, y, z_1..z_Nb, x', y', z_1'..z_Nb', housing...] (m, m/s).
//! delta_in_j = x cos theta_j + y sin theta_j - z_j - c/2 - h(psi_j),
//! delta_out_j = z_j - c/2, Q = K [delta]+^1.5,
//! m_b z_j'' = Q_in - Q_out - c_b z_j' + m_b (D/2) omega_c^2,
//! m_r x'' = -sum Q_in cos theta_j - c_r x' + F_u cos(theta_s),
//! m_r y'' = -sum Q_in sin theta_j - c_r y' + W + F_u sin(theta_s).

use super::{admissible_state, ball_offsets, housing, ContactTotals, Drive, TimeTermsMemo};
use crate::bearing::Bearing;
use crate::model::contact::ContactStiffness;
use crate::model::integrate::OdeSystem;
use std::f64::consts::TAU;

/// The 2 + Nb DOF bearing model.
#[derive(Debug, Clone)]
pub struct FullModel {
    pub(super) drive: Drive,
    balls: usize,
    pub(super) k_in: f64,
    pub(super) k_out: f64,
    /// Gap per contact: c / 2 with c = Pd / 2 [m].
    pub(super) half_gap_m: f64,
    pub(super) ball_mass_kg: f64,
    inverse_ball_mass: f64,
    ball_damping_n_s_m: f64,
    pub(super) half_pitch_m: f64,
    spacing_rad: f64,
    offsets: Vec<(f64, f64)>,
    position_limit_m: f64,
    pub(super) time_terms: TimeTermsMemo,
}

impl FullModel {
    /// The model of `bearing` with diametral clearance `clearance_m` and ball damping.
    pub fn new(bearing: &Bearing, clearance_m: f64, ball_damping_n_s_m: f64, drive: Drive) -> Self {
        let k = ContactStiffness::of(bearing);
        let spacing = bearing.ball_spacing_rad();
        FullModel {
            drive,
            balls: bearing.balls as usize,
            k_in: k.inner,
            k_out: k.outer,
            half_gap_m: 0.25 * clearance_m,
            ball_mass_kg: bearing.ball_mass_kg(),
            inverse_ball_mass: 1.0 / bearing.ball_mass_kg(),
            ball_damping_n_s_m,
            half_pitch_m: 0.5 * bearing.pitch_diameter_m,
            spacing_rad: spacing,
            offsets: ball_offsets(bearing.balls as usize),
            position_limit_m: 0.05 * bearing.ball_diameter_m,
            time_terms: TimeTermsMemo::default(),
        }
    }

    /// Mechanical degrees of freedom, 2 + Nb.
    pub fn dof(&self) -> usize {
        2 + self.balls
    }

    /// Number of balls.
    pub fn balls(&self) -> usize {
        self.balls
    }

    /// Ball angle of ball 0 (cage angle) and spacing: for the static solver.
    pub(super) fn ball_angles(&self, t: f64) -> impl Iterator<Item = f64> + '_ {
        let (_, cage) = self.drive.kinematics.angles(t);
        (0..self.balls).map(move |j| cage + j as f64 * self.spacing_rad)
    }

    /// dy = f(t, y); returns the contact totals when `TOTALS` (else zeros: the
    /// integrators do not need them).
    #[inline]
    pub(crate) fn evaluate<const TOTALS: bool>(
        &self,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) -> ContactTotals {
        let nb = self.balls;
        let n = 2 + nb;
        let d = &self.drive;
        let terms = self.time_terms.at(d, nb, t);
        let tr = terms.trig;
        let (x, yy, vx, vy) = (y[0], y[1], y[n], y[n + 1]);
        let z = &y[2..n];
        let vz = &y[n + 2..2 * n];
        let (pos_dot, rest) = dy.split_at_mut(n);
        pos_dot.copy_from_slice(&y[n..2 * n]);
        let (acc, housing_dot) = rest.split_at_mut(n);
        let (rotor_acc, ball_acc) = acc.split_at_mut(2);
        let (s, c) = (tr.sin_cage, tr.cos_cage);
        let (on_defect, depth, outer_depth) = (terms.on_defect, terms.depth_m, terms.outer_depth_m);
        let centrifugal = self.half_pitch_m * d.kinematics.cage_rad_s * d.kinematics.cage_rad_s;
        let inv_mb = self.inverse_ball_mass;
        let g = self.half_gap_m;
        // Cage frame: u along ball 0, v 90 degrees ahead.
        let (u, v) = (x * c + yy * s, yy * c - x * s);
        let (mut fu, mut fv, mut hu, mut hv) = (0.0, 0.0, 0.0, 0.0);
        let (mut total, mut max_q) = (0.0, 0.0_f64);
        let balls = self.offsets.iter().zip(z).zip(vz).zip(ball_acc.iter_mut());
        for (j, (((&(cj, sj), &zj), &vj), aj)) in balls.enumerate() {
            let h = if j == on_defect { depth } else { 0.0 };
            let a = u * cj + v * sj - zj - g - h;
            let b = zj - g - if j == on_defect { outer_depth } else { 0.0 };
            // Balls out of the load zone have an open inner contact: no square root.
            let q_in = if a > 0.0 {
                self.k_in * a * a.sqrt()
            } else {
                0.0
            };
            let q_out = if b > 0.0 {
                self.k_out * b * b.sqrt()
            } else {
                0.0
            };
            *aj = (q_in - q_out - self.ball_damping_n_s_m * vj) * inv_mb + centrifugal;
            fu += q_in * cj;
            fv += q_in * sj;
            hu += q_out * cj;
            hv += q_out * sj;
            if TOTALS {
                total += q_in;
                max_q = max_q.max(q_in);
            }
        }
        let (fx, fy) = (fu * c - fv * s, fu * s + fv * c);
        let f_u = d.imbalance_kg_m * d.kinematics.shaft_rad_s * d.kinematics.shaft_rad_s;
        let inv_mr = d.inverse_rotor_mass();
        rotor_acc[0] = (-fx - d.rotor_damping_n_s_m * vx + f_u * tr.cos_shaft) * inv_mr;
        rotor_acc[1] =
            (-fy - d.rotor_damping_n_s_m * vy + d.radial_load_n + f_u * tr.sin_shaft) * inv_mr;
        if let Some(h) = &d.housing {
            let (hx, hy) = (hu * c - hv * s, hu * s + hv * c);
            h.rhs(hx, hy, &y[2 * n..2 * n + housing::STATES], housing_dot);
        }
        ContactTotals {
            inner_force_n: total,
            max_ball_load_n: max_q,
        }
    }

    /// Per-component tolerance factors: rotor velocities 2 pi 3 kHz, balls 2 pi 60 kHz
    /// (the top of the contact and ball-mode ranges).
    pub fn tolerance_scales(&self) -> Vec<f64> {
        let n = self.dof();
        let mut v = vec![1.0; 2 * n];
        v[n] = TAU * 3e3;
        v[n + 1] = TAU * 3e3;
        for s in &mut v[n + 2..] {
            *s = TAU * 60e3;
        }
        v
    }

    pub(super) fn admissible(&self, y: &[f64]) -> bool {
        admissible_state(y, self.dof(), self.position_limit_m)
    }
}

impl OdeSystem for FullModel {
    fn dim(&self) -> usize {
        2 * self.dof()
            + if self.drive.housing.is_some() {
                housing::STATES
            } else {
                0
            }
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.evaluate::<false>(t, y, dy);
    }

    fn admissible(&self, y: &[f64]) -> bool {
        FullModel::admissible(self, y)
    }
}
