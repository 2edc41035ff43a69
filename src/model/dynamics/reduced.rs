//! The reduced 2 DOF model: massless balls, inner and outer contact in series.
//!
//! State: [x, y, x', y', housing...].
//! delta_j = x cos theta_j + y sin theta_j - c - h(psi_j), Q_j = K_tot [delta_j]+^1.5,
//! m_r x'' = -sum Q_j cos theta_j - c_r x' + F_u cos(theta_s),
//! m_r y'' = -sum Q_j sin theta_j - c_r y' + W + F_u sin(theta_s).

use super::{admissible_state, ball_offsets, housing, ContactTotals, Drive, TimeTermsMemo};
use crate::bearing::Bearing;
use crate::model::contact::ContactStiffness;
use crate::model::integrate::OdeSystem;
use std::f64::consts::TAU;

/// The 2 DOF bearing model.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    pub(super) drive: Drive,
    balls: usize,
    pub(super) k_series: f64,
    /// Gap per ball c = Pd / 2 [m].
    pub(super) gap_m: f64,
    spacing_rad: f64,
    offsets: Vec<(f64, f64)>,
    position_limit_m: f64,
    pub(super) time_terms: TimeTermsMemo,
}

impl ReducedModel {
    /// The model of `bearing` with diametral clearance `clearance_m`.
    pub fn new(bearing: &Bearing, clearance_m: f64, drive: Drive) -> Self {
        let spacing = bearing.ball_spacing_rad();
        ReducedModel {
            drive,
            balls: bearing.balls as usize,
            k_series: ContactStiffness::of(bearing).series,
            gap_m: 0.5 * clearance_m,
            spacing_rad: spacing,
            offsets: ball_offsets(bearing.balls as usize),
            position_limit_m: 0.05 * bearing.ball_diameter_m,
            time_terms: TimeTermsMemo::default(),
        }
    }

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
        let d = &self.drive;
        let terms = self.time_terms.at(d, self.balls, t);
        let tr = terms.trig;
        let (x, yy, vx, vy) = (y[0], y[1], y[2], y[3]);
        let (s, c) = (tr.sin_cage, tr.cos_cage);
        // inner and outer contact in series: a depth at either shortens the approach
        let (on_defect, depth) = (terms.on_defect, terms.depth_m + terms.outer_depth_m);
        // Work in the cage frame: u along ball 0, v 90 degrees ahead.
        let (u, v) = (x * c + yy * s, yy * c - x * s);
        let (mut fu, mut fv, mut total, mut max_q) = (0.0, 0.0, 0.0, 0.0_f64);
        for (j, &(cj, sj)) in self.offsets.iter().enumerate() {
            let h = if j == on_defect { depth } else { 0.0 };
            let a = u * cj + v * sj - self.gap_m - h;
            // Only the balls in the load zone touch: no square root for the others.
            if a > 0.0 {
                let q = self.k_series * a * a.sqrt();
                fu += q * cj;
                fv += q * sj;
                if TOTALS {
                    total += q;
                    max_q = max_q.max(q);
                }
            }
        }
        let (fx, fy) = (fu * c - fv * s, fu * s + fv * c);
        let f_u = d.imbalance_kg_m * d.kinematics.shaft_rad_s * d.kinematics.shaft_rad_s;
        let inv_mr = d.inverse_rotor_mass();
        dy[0] = vx;
        dy[1] = vy;
        dy[2] = (-fx - d.rotor_damping_n_s_m * vx + f_u * tr.cos_shaft) * inv_mr;
        dy[3] = (-fy - d.rotor_damping_n_s_m * vy + d.radial_load_n + f_u * tr.sin_shaft) * inv_mr;
        if let Some(h) = &d.housing {
            h.rhs(fx, fy, &y[4..4 + housing::STATES], &mut dy[4..]);
        }
        ContactTotals {
            inner_force_n: total,
            max_ball_load_n: max_q,
        }
    }

    /// Rotor velocities scaled by 2 pi 3 kHz (top of the contact-mode range).
    pub fn tolerance_scales(&self) -> Vec<f64> {
        vec![1.0, 1.0, TAU * 3e3, TAU * 3e3]
    }

    pub(super) fn admissible(&self, y: &[f64]) -> bool {
        admissible_state(y, 2, self.position_limit_m)
    }
}

impl OdeSystem for ReducedModel {
    fn dim(&self) -> usize {
        4 + if self.drive.housing.is_some() {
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
        ReducedModel::admissible(self, y)
    }
}
