//! Why a model run could not be set up or completed.

use crate::bearing::BearingError;
use crate::dsp::DspError;
use thiserror::Error;

/// Failure of an ODE integration: the solution left the physical range.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IntegrateError {
    /// The state became non-finite or absurd (a position beyond its limit).
    #[error(
        "integration diverged at t = {t_s:.6e} s (non-finite or absurd state); \
         the step is too large for the stiffest mode: reduce the step or tolerance"
    )]
    Diverged { t_s: f64 },
    /// The adaptive step controller needed a step below the smallest allowed.
    #[error("step size {h_s:.3e} s at t = {t_s:.6e} s is below the minimum: the problem is too stiff or singular")]
    StepTooSmall { t_s: f64, h_s: f64 },
}

/// Every error the model library returns.
#[derive(Debug, Error, PartialEq)]
pub enum ModelError {
    #[error("model parameter `{name}` must be {requirement}, got {value}")]
    InvalidParameter {
        name: &'static str,
        requirement: &'static str,
        value: f64,
    },
    #[error(
        "defect span {span_deg:.2} deg ({waves} waves of {wavelength_mm:.4} mm) is not shorter \
         than the ball spacing {spacing_deg:.2} deg: an extended defect must fit between two balls"
    )]
    DefectTooLong {
        span_deg: f64,
        spacing_deg: f64,
        waves: u32,
        wavelength_mm: f64,
    },
    #[error("model configuration is not valid YAML of the expected form: {0}")]
    Parse(String),
    #[error(transparent)]
    Bearing(#[from] BearingError),
    #[error("static equilibrium not found: {0}")]
    StaticEquilibrium(String),
    #[error(transparent)]
    Integration(#[from] IntegrateError),
    #[error("reading the spectral lines: {0}")]
    Lines(#[from] DspError),
}

/// `Ok(())` when `value` is finite and > 0, else an [`ModelError::InvalidParameter`].
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            requirement: "finite and > 0",
            value,
        })
    }
}

/// `Ok(())` when `value` is finite and >= 0.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            requirement: "finite and >= 0",
            value,
        })
    }
}

/// `Ok(())` when `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            requirement: "finite",
            value,
        })
    }
}
