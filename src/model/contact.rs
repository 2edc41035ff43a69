//! Hertzian point-contact stiffness of the ball-race contacts (Harris; Hamrock & Brewe
//! approximations of the elliptic integrals), Q = K delta^1.5.

use crate::bearing::{Bearing, Material};
use serde::Serialize;

/// Load-deflection constants of one ball's contacts [N/m^1.5].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactStiffness {
    /// Ball - inner race contact.
    pub inner: f64,
    /// Ball - outer race contact.
    pub outer: f64,
    /// Both contacts in series (massless ball): ((1/K_in)^(2/3) + (1/K_out)^(2/3))^(-3/2).
    pub series: f64,
}

impl ContactStiffness {
    /// The contact stiffnesses of `bearing` (balls and rings of the same material).
    pub fn of(bearing: &Bearing) -> ContactStiffness {
        let d = bearing.ball_diameter_m;
        let pitch = bearing.pitch_diameter_m;
        let dc = d * bearing.contact_angle_rad.cos();
        let e = effective_modulus(&bearing.material, &bearing.material);
        // Rolling direction radii: the ball against the convex inner / concave outer ring.
        let rx_in = d * (pitch - dc) / (2.0 * pitch);
        let rx_out = d * (pitch + dc) / (2.0 * pitch);
        let inner = hertz_stiffness(rx_in, groove_radius(d, bearing.conformity_inner), e);
        let outer = hertz_stiffness(rx_out, groove_radius(d, bearing.conformity_outer), e);
        ContactStiffness {
            inner,
            outer,
            series: series_stiffness(inner, outer),
        }
    }
}

/// Effective radius across the groove, Ry = f d / (2 f - 1) [m].
pub fn groove_radius(ball_diameter_m: f64, conformity: f64) -> f64 {
    conformity * ball_diameter_m / (2.0 * conformity - 1.0)
}

/// E' = 2 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2) [Pa].
pub fn effective_modulus(a: &Material, b: &Material) -> f64 {
    let c = |m: &Material| (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus_pa;
    2.0 / (c(a) + c(b))
}

/// Hertz constant K [N/m^1.5] of an elliptical contact with curvature radii `rx_m`
/// (rolling direction) and `ry_m` (across), effective modulus `e_eff_pa`:
/// kappa = 1.0339 (Ry/Rx)^0.636, Ebar = 1.0003 + 0.5968 Rx/Ry,
/// Fbar = 1.5277 + 0.6023 ln(Ry/Rx), K = pi kappa E' sqrt(R Ebar / (4.5 Fbar^3)).
pub fn hertz_stiffness(rx_m: f64, ry_m: f64, e_eff_pa: f64) -> f64 {
    let ratio = ry_m / rx_m;
    let r = 1.0 / (1.0 / rx_m + 1.0 / ry_m);
    let kappa = 1.0339 * ratio.powf(0.6360);
    let e_bar = 1.0003 + 0.5968 / ratio;
    let f_bar = 1.5277 + 0.6023 * ratio.ln();
    std::f64::consts::PI * kappa * e_eff_pa * (r * e_bar / (4.5 * f_bar.powi(3))).sqrt()
}

/// Two Hertz contacts in series: ((1/K_in)^(2/3) + (1/K_out)^(2/3))^(-3/2).
pub fn series_stiffness(k_in: f64, k_out: f64) -> f64 {
    ((1.0 / k_in).powf(2.0 / 3.0) + (1.0 / k_out).powf(2.0 / 3.0)).powf(-1.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    #[test]
    fn series_of_equal_contacts_is_k_over_2_sqrt_2() {
        let k = 1e10;
        assert!((series_stiffness(k, k) - k / 8f64.sqrt()).abs() < 1e-3 * k);
    }

    #[test]
    fn steel_effective_modulus() {
        let m = Material::BEARING_STEEL;
        let e = effective_modulus(&m, &m);
        assert!((e - 208e9 / 0.91).abs() < 1e3, "{e}");
    }

    #[test]
    fn tighter_conformity_is_stiffer() {
        let mut b = Catalog::builtin().get("SKF-6205").unwrap().clone();
        let k52 = ContactStiffness::of(&b).series;
        b.conformity_inner = 0.515;
        b.conformity_outer = 0.515;
        let k515 = ContactStiffness::of(&b).series;
        assert!(k515 > k52, "{k515} vs {k52}");
    }
}
