//! The geometry of a deep-groove ball bearing, in SI units.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Elastic and inertial properties shared by the balls and the rings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Young's modulus [Pa].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio [-].
    pub poisson_ratio: f64,
    /// Density [kg/m^3].
    pub density_kg_m3: f64,
}

impl Material {
    /// Through-hardened bearing steel (AISI 52100).
    pub const BEARING_STEEL: Material = Material {
        youngs_modulus_pa: 208e9,
        poisson_ratio: 0.3,
        density_kg_m3: 7850.0,
    };
}

/// A rolling-element bearing: everything the model and the diagnosis need to know.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bearing {
    /// Catalog id, e.g. `SKF-6205`.
    pub id: String,
    /// Number of rolling elements.
    pub balls: u32,
    /// Ball diameter d [m].
    pub ball_diameter_m: f64,
    /// Pitch diameter D [m].
    pub pitch_diameter_m: f64,
    /// Contact angle alpha [rad].
    pub contact_angle_rad: f64,
    /// Inner groove radius / ball diameter [-] (typically 0.515-0.53).
    pub conformity_inner: f64,
    /// Outer groove radius / ball diameter [-].
    pub conformity_outer: f64,
    /// Diametral (catalog radial internal) clearance Pd [m]; the per-ball gap is Pd / 2.
    pub diametral_clearance_m: f64,
    /// Ball and ring material.
    pub material: Material,
}

/// Why a bearing description is not physical.
#[derive(Debug, Error, PartialEq)]
pub enum BearingError {
    #[error("bearing `{id}`: {field} must be {requirement}, got {value}")]
    Invalid {
        id: String,
        field: &'static str,
        requirement: &'static str,
        value: f64,
    },
    #[error("bearing `{id}`: {balls} balls of {ball_mm:.3} mm do not fit on a {pitch_mm:.3} mm pitch circle")]
    BallsDoNotFit {
        id: String,
        balls: u32,
        ball_mm: f64,
        pitch_mm: f64,
    },
}

impl Bearing {
    /// gamma = d cos(alpha) / D, the ratio every fault frequency depends on.
    pub fn gamma(&self) -> f64 {
        self.ball_diameter_m * self.contact_angle_rad.cos() / self.pitch_diameter_m
    }

    /// Inner raceway radius at the contact, r_in = (D - d cos alpha) / 2 [m].
    pub fn inner_raceway_radius_m(&self) -> f64 {
        0.5 * (self.pitch_diameter_m - self.ball_diameter_m * self.contact_angle_rad.cos())
    }

    /// Mass of one ball [kg].
    pub fn ball_mass_kg(&self) -> f64 {
        self.material.density_kg_m3 * std::f64::consts::PI / 6.0 * self.ball_diameter_m.powi(3)
    }

    /// Angular spacing of the balls, 2 pi / Nb [rad].
    pub fn ball_spacing_rad(&self) -> f64 {
        2.0 * std::f64::consts::PI / f64::from(self.balls.max(1))
    }

    /// Check that the description is physical; every constructor path calls this.
    pub fn validate(&self) -> Result<(), BearingError> {
        let bad = |field, requirement, value: f64| BearingError::Invalid {
            id: self.id.clone(),
            field,
            requirement,
            value,
        };
        let positive = |field, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(bad(field, "finite and > 0", value))
            }
        };
        if self.balls < 3 {
            return Err(bad("balls", "at least 3", f64::from(self.balls)));
        }
        positive("ball_diameter", self.ball_diameter_m)?;
        positive("pitch_diameter", self.pitch_diameter_m)?;
        positive("youngs_modulus", self.material.youngs_modulus_pa)?;
        positive("density", self.material.density_kg_m3)?;
        let nu = self.material.poisson_ratio;
        if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
            return Err(bad("poisson_ratio", "in [0, 0.5)", nu));
        }
        let alpha = self.contact_angle_rad;
        if !(alpha.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&alpha)) {
            return Err(bad(
                "contact_angle",
                "in [0, 90) degrees",
                alpha.to_degrees(),
            ));
        }
        for (field, f) in [
            ("conformity_inner", self.conformity_inner),
            ("conformity_outer", self.conformity_outer),
        ] {
            if !(f.is_finite() && f > 0.5 && f < 1.0) {
                return Err(bad(field, "in (0.5, 1.0)", f));
            }
        }
        let c = self.diametral_clearance_m;
        if !(c.is_finite() && c >= 0.0 && c < 0.1 * self.ball_diameter_m) {
            return Err(bad("diametral_clearance", ">= 0 and < d / 10", c));
        }
        if self.ball_diameter_m >= self.pitch_diameter_m {
            return Err(bad(
                "ball_diameter",
                "smaller than the pitch diameter",
                self.ball_diameter_m,
            ));
        }
        // Neighbouring ball centres are D sin(pi / Nb) apart; they must not overlap.
        let spacing = self.pitch_diameter_m * (std::f64::consts::PI / f64::from(self.balls)).sin();
        if spacing <= self.ball_diameter_m {
            return Err(BearingError::BallsDoNotFit {
                id: self.id.clone(),
                balls: self.balls,
                ball_mm: self.ball_diameter_m * 1e3,
                pitch_mm: self.pitch_diameter_m * 1e3,
            });
        }
        Ok(())
    }
}
