//! Static equilibrium of the healthy bearing under the radial load W: Newton on the
//! inner race position (x, y) with the analytic tangent stiffness (nalgebra 2x2 solve)
//! and backtracking; in the full model each ball's radial position is solved inside
//! (bisection on a monotone function), including its centrifugal force.

use super::{housing, FullModel, ReducedModel};
use crate::model::contact::series_stiffness;
use crate::model::error::ModelError;
use nalgebra::{Matrix2, Vector2};

/// One contact law: load and tangent stiffness at approach `a` = x cos + y sin [m].
trait ContactLaw {
    fn load_and_stiffness(&self, a: f64) -> (f64, f64);
}

/// Full model: a ball between two contacts with its centrifugal force.
struct BallPair {
    k_in: f64,
    k_out: f64,
    half_gap: f64,
    centrifugal_n: f64,
}

impl BallPair {
    /// Ball position z with Q_in + F_c = Q_out.
    fn ball_position(&self, a: f64) -> f64 {
        let g = self.half_gap;
        let balance = |z: f64| {
            let u = a - g - z;
            let v = z - g;
            let q_in = if u > 0.0 {
                self.k_in * u * u.sqrt()
            } else {
                0.0
            };
            let q_out = if v > 0.0 {
                self.k_out * v * v.sqrt()
            } else {
                0.0
            };
            q_in - q_out + self.centrifugal_n
        };
        let (mut lo, mut hi) = (
            g,
            (a - g).max(g) + (self.centrifugal_n / self.k_out).powf(2.0 / 3.0) + 1e-12,
        );
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if balance(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-16 {
                break;
            }
        }
        0.5 * (lo + hi)
    }
}

impl ContactLaw for BallPair {
    fn load_and_stiffness(&self, a: f64) -> (f64, f64) {
        let z = self.ball_position(a);
        let u = a - self.half_gap - z;
        let v = z - self.half_gap;
        if u <= 0.0 || v <= 0.0 {
            return (0.0, 0.0);
        }
        let (ki, ko) = (1.5 * self.k_in * u.sqrt(), 1.5 * self.k_out * v.sqrt());
        (self.k_in * u * u.sqrt(), ki * ko / (ki + ko))
    }
}

/// Reduced model: one series contact.
struct SeriesContact {
    k: f64,
    gap: f64,
}

impl ContactLaw for SeriesContact {
    fn load_and_stiffness(&self, a: f64) -> (f64, f64) {
        let d = a - self.gap;
        if d <= 0.0 {
            (0.0, 0.0)
        } else {
            (self.k * d * d.sqrt(), 1.5 * self.k * d.sqrt())
        }
    }
}

/// Newton for sum_j Q_j (cos, sin) = (0, W) from above the load zone.
fn solve_rotor<L: ContactLaw>(
    law: &L,
    angles: &[f64],
    load_n: f64,
    start_y: f64,
) -> Result<Vector2<f64>, ModelError> {
    let trig: Vec<(f64, f64)> = angles.iter().map(|a| a.sin_cos()).collect();
    let residual = |p: &Vector2<f64>| {
        let (mut r, mut j) = (Vector2::new(0.0, -load_n), Matrix2::zeros());
        for &(s, c) in &trig {
            let (q, k) = law.load_and_stiffness(p.x * c + p.y * s);
            r += Vector2::new(q * c, q * s);
            j += Matrix2::new(c * c, c * s, s * c, s * s) * k;
        }
        (r, j)
    };
    let mut p = Vector2::new(0.0, start_y);
    let (mut r, mut jac) = residual(&p);
    for _ in 0..200 {
        if r.norm() <= 1e-10 * load_n {
            return Ok(p);
        }
        let Some(inv) = jac
            .try_inverse()
            .filter(|m| m.iter().all(|v| v.is_finite()))
        else {
            // Fewer than two balls in contact: move further into the load.
            p.y = 2.0 * p.y.abs().max(1e-9);
            (r, jac) = residual(&p);
            continue;
        };
        let step = inv * r;
        let mut lambda = 1.0;
        loop {
            let trial = p - step * lambda;
            let (rt, jt) = residual(&trial);
            if rt.norm() < r.norm() || lambda < 1e-6 {
                p = trial;
                (r, jac) = (rt, jt);
                break;
            }
            lambda *= 0.5;
        }
    }
    if r.norm() <= 1e-6 * load_n {
        Ok(p)
    } else {
        Err(ModelError::StaticEquilibrium(format!(
            "Newton did not converge: residual {:.3e} N under {load_n} N",
            r.norm()
        )))
    }
}

/// Static state of the full model at time `t` (ball angles at t).
pub(super) fn full(m: &FullModel, t: f64) -> Result<Vec<f64>, ModelError> {
    let d = &m.drive;
    let wc = d.kinematics.cage_rad_s;
    let law = BallPair {
        k_in: m.k_in,
        k_out: m.k_out,
        half_gap: m.half_gap_m,
        centrifugal_n: m.ball_mass_kg * m.half_pitch_m * wc * wc,
    };
    let angles: Vec<f64> = m.ball_angles(t).collect();
    let k = series_stiffness(m.k_in, m.k_out);
    let start = 2.0 * (2.0 * m.half_gap_m + (d.radial_load_n / k).powf(2.0 / 3.0));
    let p = solve_rotor(&law, &angles, d.radial_load_n, start)?;
    let n = m.dof();
    let mut y = vec![0.0; 2 * n];
    y[0] = p.x;
    y[1] = p.y;
    let (mut hx, mut hy) = (0.0, 0.0);
    for (j, th) in angles.iter().enumerate() {
        let (s, c) = th.sin_cos();
        let z = law.ball_position(p.x * c + p.y * s);
        y[2 + j] = z;
        let v = z - m.half_gap_m;
        let q_out = if v > 0.0 { m.k_out * v * v.sqrt() } else { 0.0 };
        hx += q_out * c;
        hy += q_out * s;
    }
    if let Some(h) = &d.housing {
        y.extend_from_slice(&h.static_state(hx, hy));
    }
    debug_assert_eq!(y.len(), 2 * n + d.housing.map_or(0, |_| housing::STATES));
    Ok(y)
}

/// Static state of the reduced model at time `t`.
pub(super) fn reduced(m: &ReducedModel, t: f64) -> Result<Vec<f64>, ModelError> {
    let d = &m.drive;
    let law = SeriesContact {
        k: m.k_series,
        gap: m.gap_m,
    };
    let angles: Vec<f64> = m.ball_angles(t).collect();
    let start = 2.0 * (m.gap_m + (d.radial_load_n / m.k_series).powf(2.0 / 3.0));
    let p = solve_rotor(&law, &angles, d.radial_load_n, start)?;
    let mut y = vec![p.x, p.y, 0.0, 0.0];
    if let Some(h) = &d.housing {
        y.extend_from_slice(&h.static_state(0.0, d.radial_load_n));
    }
    Ok(y)
}

/// Radial deflection of the inner race [m] of `bearing` under `load_n` along +y, from
/// the reduced (series-contact) static problem with diametral clearance `clearance_m`,
/// one ball at the load line.
pub fn static_deflection_m(
    bearing: &crate::bearing::Bearing,
    clearance_m: f64,
    load_n: f64,
) -> Result<f64, ModelError> {
    let law = SeriesContact {
        k: crate::model::contact::ContactStiffness::of(bearing).series,
        gap: 0.5 * clearance_m,
    };
    let angles: Vec<f64> = (0..bearing.balls)
        .map(|j| std::f64::consts::FRAC_PI_2 + f64::from(j) * bearing.ball_spacing_rad())
        .collect();
    let start = 2.0 * (law.gap + (load_n / law.k).powf(2.0 / 3.0));
    Ok(solve_rotor(&law, &angles, load_n, start)?.norm())
}
