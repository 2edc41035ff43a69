//! The extended defect: a wavy patch of Nw wavelengths. On the inner race (the article's)
//! it turns with the race, and its depth h(psi) (positive = material removed) is
//! subtracted from the inner contact deflection of the ball at angle psi from the defect
//! centre. On a ball ([`DefectSite::Ball`]) it turns with the ball's spin: psi is then the
//! angle on the ball from its nearer contact (inner or outer), so the patch strikes a race
//! twice per spin turn (2 x BSF), and the ball carries it round at the cage speed.

use super::error::{finite, non_negative, positive, ModelError};
use crate::bearing::Bearing;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Shape of the defect inside its span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DefectProfile {
    /// The article's form: h = Ra sin(2 pi Nw (psi + span/2) / span) (dents and bumps).
    Sine,
    /// Material loss only: h = Ra sin^2(pi Nw (psi + span/2) / span).
    Depression,
}

/// Where the defect is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DefectSite {
    /// On the inner raceway (the article's model).
    #[default]
    InnerRace,
    /// On ball 1's surface, on the great circle its spin traces.
    Ball,
}

/// How long the defect is: either its wavelength on the raceway or its angular span
/// as a fraction of the ball spacing 2 pi / Nb.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DefectExtent {
    /// Wavelength lambda along the inner raceway [m]; span = Nw lambda / r_in.
    WavelengthM(f64),
    /// Span / ball spacing [-], must be < 1.
    SpanFraction(f64),
}

/// The defect as configured (amplitude, waves, extent, position).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefectSpec {
    pub profile: DefectProfile,
    /// Amplitude Ra [m].
    pub amplitude_m: f64,
    /// Number of waves Nw (>= 1).
    pub waves: u32,
    /// `{span_fraction: 0.5}` or `{wavelength_m: 1.0e-3}` in YAML.
    #[serde(with = "serde_norway::with::singleton_map")]
    pub extent: DefectExtent,
    /// Angle of the defect centre at t = 0, in the bearing plane from +x towards
    /// +y (the load direction) [rad]; on a ball, its spin angle from the inner contact.
    pub start_angle_rad: f64,
    /// Inner race (default) or ball. On a ball the extent is the same arc length as on the
    /// inner raceway, measured on the ball (its span in spin angle must stay under pi).
    #[serde(default)]
    pub site: DefectSite,
}

/// A validated defect on a given bearing, ready for the right-hand side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Defect {
    profile: DefectProfile,
    amplitude_m: f64,
    half_span_rad: f64,
    /// Phase rate of the profile, pi Nw / span [1/rad].
    rate: f64,
    /// Centre angle at t = 0 [rad].
    pub start_angle_rad: f64,
    /// Inner race or ball.
    pub site: DefectSite,
    ball_spacing_rad: f64,
    inverse_ball_spacing: f64,
}

impl Defect {
    /// Check `spec` against `bearing`: a span shorter than the ball spacing, finite
    /// positive sizes. Errors name the offending value.
    pub fn new(spec: &DefectSpec, bearing: &Bearing) -> Result<Defect, ModelError> {
        non_negative("defect.amplitude_m", spec.amplitude_m)?;
        finite("defect.start_angle_rad", spec.start_angle_rad)?;
        if spec.waves == 0 {
            return Err(ModelError::InvalidParameter {
                name: "defect.waves",
                requirement: "at least 1",
                value: 0.0,
            });
        }
        // A defect deeper than a tenth of the ball is not a defect but a broken ring.
        if spec.amplitude_m > 0.1 * bearing.ball_diameter_m {
            return Err(ModelError::InvalidParameter {
                name: "defect.amplitude_m",
                requirement: "below a tenth of the ball diameter",
                value: spec.amplitude_m,
            });
        }
        let r_in = bearing.inner_raceway_radius_m();
        let spacing = bearing.ball_spacing_rad();
        let waves = f64::from(spec.waves);
        let span = match spec.extent {
            DefectExtent::WavelengthM(lambda) => {
                positive("defect.wavelength_m", lambda)?;
                waves * lambda / r_in
            }
            DefectExtent::SpanFraction(f) => {
                positive("defect.span_fraction", f)?;
                f * spacing
            }
        };
        if span.is_nan() || span >= spacing {
            return Err(ModelError::DefectTooLong {
                span_deg: span.to_degrees(),
                spacing_deg: spacing.to_degrees(),
                waves: spec.waves,
                wavelength_mm: span * r_in / waves * 1e3,
            });
        }
        // on a ball: the same arc length, in the ball's spin angle
        let span = match spec.site {
            DefectSite::InnerRace => span,
            DefectSite::Ball => span * r_in / (0.5 * bearing.ball_diameter_m),
        };
        if spec.site == DefectSite::Ball && span >= PI {
            return Err(ModelError::InvalidParameter {
                name: "defect.span on the ball",
                requirement:
                    "below pi rad of the ball's spin (the patch would reach both contacts)",
                value: span,
            });
        }
        Ok(Defect {
            profile: spec.profile,
            amplitude_m: spec.amplitude_m,
            half_span_rad: 0.5 * span,
            rate: PI * waves / span,
            start_angle_rad: spec.start_angle_rad.rem_euclid(TAU),
            site: spec.site,
            ball_spacing_rad: spacing,
            inverse_ball_spacing: 1.0 / spacing,
        })
    }

    /// Angular span Delta_psi [rad].
    pub fn span_rad(&self) -> f64 {
        2.0 * self.half_span_rad
    }

    /// Half the span [rad]: balls with |psi| above it do not see the defect.
    #[inline(always)]
    pub fn half_span_rad(&self) -> f64 {
        self.half_span_rad
    }

    /// Ball spacing 2 pi / Nb of the bearing it was made for [rad].
    #[inline(always)]
    pub fn ball_spacing_rad(&self) -> f64 {
        self.ball_spacing_rad
    }

    /// 1 / ball spacing [1/rad].
    #[inline(always)]
    pub fn inverse_ball_spacing(&self) -> f64 {
        self.inverse_ball_spacing
    }

    /// Amplitude Ra [m].
    pub fn amplitude_m(&self) -> f64 {
        self.amplitude_m
    }

    /// Depth h(psi) [m] at angle `psi_rad` from the defect centre, in (-pi, pi].
    #[inline]
    pub fn depth_m(&self, psi_rad: f64) -> f64 {
        if psi_rad.abs() > self.half_span_rad {
            return 0.0;
        }
        let (s, c) = self.profile_argument(psi_rad).sin_cos();
        self.depth_from_sin_cos(s, c)
    }

    /// The argument 2 pi Nw (psi + span/2) / span [rad] whose sine and cosine give the
    /// depth inside the span ([`depth_from_sin_cos`](Defect::depth_from_sin_cos)).
    #[inline(always)]
    pub fn profile_argument(&self, psi_rad: f64) -> f64 {
        2.0 * self.rate * (psi_rad + self.half_span_rad)
    }

    /// Depth [m] inside the span from sin and cos of the profile argument:
    /// Ra sin (sine), Ra (1 - cos) / 2 = Ra sin^2(argument / 2) (depression).
    #[inline(always)]
    pub fn depth_from_sin_cos(&self, sin_arg: f64, cos_arg: f64) -> f64 {
        match self.profile {
            DefectProfile::Sine => self.amplitude_m * sin_arg,
            DefectProfile::Depression => 0.5 * self.amplitude_m * (1.0 - cos_arg),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    fn spec(extent: DefectExtent) -> DefectSpec {
        DefectSpec {
            profile: DefectProfile::Depression,
            amplitude_m: 5e-6,
            waves: 3,
            extent,
            start_angle_rad: 0.0,
            site: DefectSite::InnerRace,
        }
    }

    #[test]
    fn depression_is_zero_at_the_edges_and_ra_at_wave_crests() {
        let b = Catalog::builtin().get("DFM-85").unwrap();
        let d = Defect::new(&spec(DefectExtent::SpanFraction(0.5)), b).unwrap();
        let half = d.span_rad() / 2.0;
        assert!(d.depth_m(-half).abs() < 1e-18 && d.depth_m(half).abs() < 1e-15);
        assert_eq!(d.depth_m(half * 1.01), 0.0);
        // Three waves: crests at -half + span/6 * (1, 3, 5).
        let crest = -half + d.span_rad() / 6.0;
        assert!((d.depth_m(crest) - 5e-6).abs() < 1e-15);
        assert!((d.depth_m(0.0) - 5e-6).abs() < 1e-15, "{}", d.depth_m(0.0));
    }

    #[test]
    fn sine_profile_has_dents_and_bumps() {
        let b = Catalog::builtin().get("DFM-85").unwrap();
        let mut s = spec(DefectExtent::SpanFraction(0.5));
        s.profile = DefectProfile::Sine;
        let d = Defect::new(&s, b).unwrap();
        let quarter_wave = d.span_rad() / 12.0;
        let edge = -d.span_rad() / 2.0;
        assert!((d.depth_m(edge + quarter_wave) - 5e-6).abs() < 1e-15);
        assert!((d.depth_m(edge + 3.0 * quarter_wave) + 5e-6).abs() < 1e-15);
    }

    #[test]
    fn wavelength_sets_the_span_and_too_long_is_rejected() {
        let b = Catalog::builtin().get("DFM-85").unwrap();
        let r_in = b.inner_raceway_radius_m();
        let d = Defect::new(&spec(DefectExtent::WavelengthM(1e-3)), b).unwrap();
        assert!((d.span_rad() - 3e-3 / r_in).abs() < 1e-12);
        // 3 waves of 4 mm on a 9.1 mm radius: 1.32 rad > 2 pi / 7 = 0.898 rad.
        let err = Defect::new(&spec(DefectExtent::WavelengthM(4e-3)), b).unwrap_err();
        assert!(matches!(err, ModelError::DefectTooLong { .. }), "{err}");
        assert!(err.to_string().contains("ball spacing"));
        assert!(Defect::new(&spec(DefectExtent::SpanFraction(1.0)), b).is_err());
        assert!(Defect::new(&spec(DefectExtent::SpanFraction(f64::NAN)), b).is_err());
        let mut s = spec(DefectExtent::SpanFraction(0.5));
        s.waves = 0;
        assert!(Defect::new(&s, b).is_err());
        s.waves = 3;
        s.amplitude_m = -1e-6;
        assert!(Defect::new(&s, b).is_err());
    }

    #[test]
    fn on_a_ball_the_arc_length_is_kept_and_half_a_turn_is_refused() {
        let b = Catalog::builtin().get("SKF-6205").unwrap();
        let mut s = spec(DefectExtent::WavelengthM(0.5e-3));
        let race = Defect::new(&s, b).unwrap();
        s.site = DefectSite::Ball;
        let ball = Defect::new(&s, b).unwrap();
        let arc = race.span_rad() * b.inner_raceway_radius_m();
        assert!((ball.span_rad() * 0.5 * b.ball_diameter_m - arc).abs() < 1e-15);
        s.extent = DefectExtent::WavelengthM(5e-3); // 15 mm of a 24.9 mm circumference
        let err = Defect::new(&s, b).unwrap_err();
        assert!(err.to_string().contains("ball"), "{err}");
    }
}
