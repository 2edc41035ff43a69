//! The model configuration: operating point, rotor, damping, clearance, defect, housing,
//! integrator and output. Defaults live in `params/model.yaml` (compiled in).

use super::defect::{Defect, DefectSpec};
use super::dynamics::HousingParams;
use super::error::{non_negative, positive, ModelError};
use crate::bearing::Bearing;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

const DEFAULTS_YAML: &str = include_str!("../../params/model.yaml");

/// Which equations of motion to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// 2 + Nb DOF: inner race x, y and each ball's radial displacement.
    Full,
    /// 2 DOF: massless balls, inner and outer contact in series.
    Reduced,
}

/// Shaft speed and the static radial load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingPoint {
    /// Shaft (inner race) speed [r/min], >= 0.
    pub rpm: f64,
    /// Radial load W along +y [N], > 0.
    pub radial_load_n: f64,
}

/// The rotor carried by the inner race.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorParams {
    /// Mass of inner race and rotor moving with it [kg].
    pub mass_kg: f64,
    /// Viscous damping c_r on x and y [N s/m].
    pub damping_n_s_m: f64,
    /// Imbalance m_u e [kg m]; force m_u e omega_s^2 rotating with the shaft.
    pub imbalance_kg_m: f64,
}

/// Integration method and its accuracy settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum IntegratorConfig {
    /// Classic fixed-step 4th-order Runge-Kutta; the step is shortened to divide the
    /// output sample interval exactly.
    Rk4 { step_s: f64 },
    /// Dormand-Prince 5(4) with embedded error control and dense output.
    Dopri5(StepControl),
    /// Classic RK4 with an embedded 3rd-order (FSAL) error estimate and Hermite output:
    /// the cheaper method where the step is held by stability (the full model).
    Rk43(StepControl),
}

/// Accuracy settings of an adaptive method. Per component the error must stay below
/// atol_i + rtol |y_i|, atol_i = `atol_position_m` for positions and
/// `atol_position_m` x 2 pi x (that DOF's highest mode frequency) for velocities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepControl {
    pub rtol: f64,
    pub atol_position_m: f64,
    /// Longest step [s].
    pub max_step_s: f64,
}

impl IntegratorConfig {
    /// The integrator `model` runs with when the configuration names none
    /// (`integrator_defaults` in params/model.yaml).
    pub fn default_for(model: ModelKind) -> IntegratorConfig {
        let d = &defaults().integrator_defaults;
        match model {
            ModelKind::Full => d.full,
            ModelKind::Reduced => d.reduced,
        }
    }

    /// The step control of the first model default that `is_method` accepts, e.g.
    /// `|d| matches!(d, IntegratorConfig::Dopri5(_))`: a method's documented tolerances.
    pub fn default_step_control(
        is_method: impl Fn(&IntegratorConfig) -> bool,
    ) -> Option<StepControl> {
        [ModelKind::Full, ModelKind::Reduced]
            .into_iter()
            .map(IntegratorConfig::default_for)
            .find(is_method)
            .and_then(|d| d.step_control())
    }

    /// The step control of an adaptive method (`None` for fixed-step RK4).
    pub fn step_control(&self) -> Option<StepControl> {
        match *self {
            IntegratorConfig::Rk4 { .. } => None,
            IntegratorConfig::Dopri5(c) | IntegratorConfig::Rk43(c) => Some(c),
        }
    }
}

/// The default integrator of each model.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntegratorDefaults {
    full: IntegratorConfig,
    reduced: IntegratorConfig,
}

/// What to record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Output sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Recorded duration after the transient [s].
    pub duration_s: f64,
    /// Simulated and discarded before recording [s].
    pub transient_s: f64,
    /// Also record the inner-race contact loads (one more right-hand side evaluation
    /// per sample: the accelerations alone come free from the integrator's continuous
    /// extension with DOPRI5). Optional in a configuration, default false.
    #[serde(default)]
    pub contact_loads: bool,
}

/// White Gaussian noise on the housing sensor, from a seeded generator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseParams {
    pub rms_m_s2: f64,
    pub seed: u64,
}

/// Everything a model run needs besides the bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    pub model: ModelKind,
    pub operating_point: OperatingPoint,
    pub rotor: RotorParams,
    /// Viscous damping c_b on each ball's radial motion [N s/m] (full model).
    pub ball_damping_n_s_m: f64,
    /// Diametral clearance Pd [m]; `None`: the bearing's. The per-ball gap is Pd / 2,
    /// shared equally by the inner and the outer contact.
    pub diametral_clearance_m: Option<f64>,
    pub defect: Option<DefectSpec>,
    pub housing: Option<HousingParams>,
    /// `None`: the model's default ([`IntegratorConfig::default_for`]).
    pub integrator: Option<IntegratorConfig>,
    pub output: OutputConfig,
    pub sensor_noise: NoiseParams,
}

/// Steps below 1 ns would take hours per simulated second: refused.
const MIN_STEP_S: f64 = 1e-9;

fn at_least(name: &'static str, value: f64, min: f64) -> Result<(), ModelError> {
    if value.is_finite() && value >= min {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            requirement: "finite and >= 1e-9 s",
            value,
        })
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DefaultsFile {
    config: ModelConfig,
    integrator_defaults: IntegratorDefaults,
    defect_defaults: DefectSpec,
    housing_defaults: HousingParams,
}

fn defaults() -> &'static DefaultsFile {
    static DEFAULTS: OnceLock<DefaultsFile> = OnceLock::new();
    DEFAULTS.get_or_init(|| {
        serde_norway::from_str(DEFAULTS_YAML)
            .expect("params/model.yaml is checked by the unit tests")
    })
}

impl Default for ModelConfig {
    /// The documented defaults of `params/model.yaml`.
    fn default() -> Self {
        defaults().config.clone()
    }
}

impl DefectSpec {
    /// The default defect shape of `params/model.yaml` with amplitude `ra_m`.
    pub fn with_amplitude(ra_m: f64) -> DefectSpec {
        DefectSpec {
            amplitude_m: ra_m,
            ..defaults().defect_defaults
        }
    }
}

impl Default for HousingParams {
    /// The documented housing of `params/model.yaml`.
    fn default() -> Self {
        defaults().housing_defaults
    }
}

impl ModelConfig {
    /// Parse a configuration in the form of the `config:` section of `params/model.yaml`.
    pub fn from_yaml_str(text: &str) -> Result<ModelConfig, ModelError> {
        serde_norway::from_str(text).map_err(|e| ModelError::Parse(e.to_string()))
    }

    /// The defaults at another operating point.
    pub fn at(rpm: f64, radial_load_n: f64) -> ModelConfig {
        ModelConfig {
            operating_point: OperatingPoint { rpm, radial_load_n },
            ..ModelConfig::default()
        }
    }

    /// The integrator this configuration runs with.
    pub fn integrator_in_use(&self) -> IntegratorConfig {
        self.integrator
            .unwrap_or_else(|| IntegratorConfig::default_for(self.model))
    }

    /// Diametral clearance used with `bearing` [m].
    pub fn clearance_m(&self, bearing: &Bearing) -> f64 {
        self.diametral_clearance_m
            .unwrap_or(bearing.diametral_clearance_m)
    }

    /// Check every value against `bearing`; errors name the parameter.
    pub fn validate(&self, bearing: &Bearing) -> Result<(), ModelError> {
        bearing.validate()?;
        non_negative("operating_point.rpm", self.operating_point.rpm)?;
        // Above ~60 000 r/min a small bearing is far outside any catalogue speed limit.
        if self.operating_point.rpm > 60_000.0 {
            return Err(ModelError::InvalidParameter {
                name: "operating_point.rpm",
                requirement: "at most 60000 r/min",
                value: self.operating_point.rpm,
            });
        }
        positive(
            "operating_point.radial_load_n",
            self.operating_point.radial_load_n,
        )?;
        positive("rotor.mass_kg", self.rotor.mass_kg)?;
        non_negative("rotor.damping_n_s_m", self.rotor.damping_n_s_m)?;
        non_negative("rotor.imbalance_kg_m", self.rotor.imbalance_kg_m)?;
        non_negative("ball_damping_n_s_m", self.ball_damping_n_s_m)?;
        let c = self.clearance_m(bearing);
        non_negative("diametral_clearance_m", c)?;
        if c >= 0.1 * bearing.ball_diameter_m {
            return Err(ModelError::InvalidParameter {
                name: "diametral_clearance_m",
                requirement: "below a tenth of the ball diameter",
                value: c,
            });
        }
        if let Some(spec) = &self.defect {
            Defect::new(spec, bearing)?;
        }
        if let Some(h) = &self.housing {
            h.validate()?;
        }
        match self.integrator_in_use() {
            IntegratorConfig::Rk4 { step_s } => {
                at_least("integrator.step_s", step_s, MIN_STEP_S)?;
            }
            IntegratorConfig::Dopri5(c) | IntegratorConfig::Rk43(c) => {
                positive("integrator.rtol", c.rtol)?;
                positive("integrator.atol_position_m", c.atol_position_m)?;
                at_least("integrator.max_step_s", c.max_step_s, MIN_STEP_S)?;
            }
        }
        let out = &self.output;
        positive("output.sample_rate_hz", out.sample_rate_hz)?;
        positive("output.duration_s", out.duration_s)?;
        non_negative("output.transient_s", out.transient_s)?;
        // 1e9 samples would be 8 GB per signal: refuse rather than exhaust memory.
        let samples = out.duration_s * out.sample_rate_hz;
        if !(16.0..=1e8).contains(&samples) {
            return Err(ModelError::InvalidParameter {
                name: "output.duration_s x output.sample_rate_hz",
                requirement: "between 16 and 1e8 samples",
                value: samples,
            });
        }
        non_negative("sensor_noise.rms_m_s2", self.sensor_noise.rms_m_s2)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    #[test]
    fn defaults_parse_and_validate() {
        let b = Catalog::builtin().get("DFM-85").unwrap();
        let c = ModelConfig::default();
        c.validate(b).unwrap();
        assert_eq!(c.operating_point.radial_load_n, 50.0);
        assert!(c.defect.is_none());
        let d = DefectSpec::with_amplitude(4.1135e-6);
        assert_eq!(d.waves, 3);
        Defect::new(&d, b).unwrap();
        HousingParams::default().validate().unwrap();
    }

    #[test]
    fn a_user_file_round_trips_and_bad_values_are_named() {
        let b = Catalog::builtin().get("SKF-6205").unwrap();
        let text = serde_norway::to_string(&ModelConfig::default()).unwrap();
        let mut c = ModelConfig::from_yaml_str(&text).unwrap();
        assert_eq!(c, ModelConfig::default());
        c.rotor.mass_kg = -1.0;
        let err = c.validate(b).unwrap_err().to_string();
        assert!(err.contains("rotor.mass_kg"), "{err}");
        c.rotor.mass_kg = 1.0;
        c.operating_point.radial_load_n = f64::INFINITY;
        assert!(c.validate(b).is_err());
        assert!(ModelConfig::from_yaml_str("model: fast").is_err());
    }

    #[test]
    fn integrator_sections_parse_and_refuse_unknown_keys() {
        let parse = |text: &str| serde_norway::from_str::<IntegratorConfig>(text);
        let rk43 = "{method: rk43, rtol: 1.0e-6, atol_position_m: 1.0e-11, max_step_s: 2.0e-4}";
        assert_eq!(
            parse(rk43).unwrap(),
            IntegratorConfig::Rk43(StepControl {
                rtol: 1e-6,
                atol_position_m: 1e-11,
                max_step_s: 2e-4
            })
        );
        assert_eq!(
            parse("{method: rk4, step_s: 1.0e-6}").unwrap(),
            IntegratorConfig::Rk4 { step_s: 1e-6 }
        );
        for bad in [
            "{method: rk4, step_s: 1.0e-6, rtol: 1.0e-6}",
            "{method: dopri5, rtol: 1.0e-6, atol_position_m: 1.0e-11, max_step_s: 2.0e-4, \
             step_s: 1.0}",
            "{method: rk45, rtol: 1.0e-6}",
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
        // Each model's default, and null means it.
        assert!(matches!(
            IntegratorConfig::default_for(ModelKind::Full),
            IntegratorConfig::Rk43(_)
        ));
        let c =
            ModelConfig::from_yaml_str(&serde_norway::to_string(&ModelConfig::default()).unwrap())
                .unwrap();
        assert_eq!(c.integrator, None);
        assert_eq!(
            c.integrator_in_use(),
            IntegratorConfig::default_for(c.model)
        );
    }
}
