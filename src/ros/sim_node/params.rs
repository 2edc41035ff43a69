//! The simulator node's parameters (documented in params/sim.yaml).

use ros2_client::ParameterValue;

use super::profile::SpeedProfile;
use crate::model::DefectSite;
use crate::ros::node::{catalog_bearing, range, NodeSettings};

/// Every parameter with its default.
pub fn declared() -> Vec<(&'static str, ParameterValue)> {
    use ParameterValue::{Boolean, Double, Integer, String as Str};
    vec![
        ("bearing", Str("SKF-6205".into())),
        ("rpm", Double(1797.0)),
        ("rpm_end", Double(900.0)),
        ("profile", Str("constant".into())),
        ("profile_period_s", Double(10.0)),
        ("load_n", Double(50.0)),
        ("defect_um", Double(0.0)),
        ("defect_site", Str("inner_race".into())),
        ("defect_growth_um_per_s", Double(0.0)),
        ("sample_rate", Double(25_600.0)),
        ("batch_size", Integer(2560)),
        ("seed", Integer(1)),
        ("noise_rms_m_s2", Double(2.0)),
        ("housing", Boolean(true)),
        ("frame_id", Str("de_accel".into())),
        ("speed_rate_hz", Double(10.0)),
        ("tacho_pulses_per_rev", Integer(1)),
        ("cage_slip_jitter", Double(0.01)),
        ("cage_slip_correlation_s", Double(0.05)),
    ]
}

/// Refuses values the simulator cannot run with (with the reason).
pub fn validate(name: &str, value: &ParameterValue) -> Result<(), String> {
    use ParameterValue::{Double, Integer, String as Str};
    match (name, value) {
        ("bearing", Str(id)) => catalog_bearing(id),
        ("rpm" | "rpm_end", Double(v)) => range(name, *v, 0.0, 20_000.0),
        ("profile", Str(s)) => SpeedProfile::parse(s).map(|_| ()),
        ("profile_period_s", Double(v)) => range(name, *v, 0.01, 1e6),
        ("load_n", Double(v)) => range(name, *v, 1e-3, 1e6),
        ("defect_um", Double(v)) => range(name, *v, 0.0, 500.0),
        ("defect_growth_um_per_s", Double(v)) => range(name, *v, 0.0, 100.0),
        ("defect_site", Str(s)) => parse_site(s).map(|_| ()),
        ("sample_rate", Double(v)) => range(name, *v, 1000.0, 200_000.0),
        ("batch_size", Integer(n)) if !(64..=16_384).contains(n) => {
            Err(format!("batch_size must be 64..=16384 samples, got {n}"))
        }
        ("seed", Integer(n)) if *n < 0 => Err(format!("seed must be >= 0, got {n}")),
        ("noise_rms_m_s2", Double(v)) => range(name, *v, 0.0, 1e4),
        ("speed_rate_hz", Double(v)) => range(name, *v, 0.1, 1000.0),
        ("tacho_pulses_per_rev", Integer(n)) if !(0..=1024).contains(n) => Err(format!(
            "tacho_pulses_per_rev must be 0 (no tachometer) ..= 1024, got {n}"
        )),
        ("cage_slip_jitter", Double(v)) => range(name, *v, 0.0, 0.1),
        ("cage_slip_correlation_s", Double(v)) => range(name, *v, 1e-3, 100.0),
        _ => Ok(()),
    }
}

/// `inner_race` or `ball`.
pub fn parse_site(s: &str) -> Result<DefectSite, String> {
    match s {
        "inner_race" => Ok(DefectSite::InnerRace),
        "ball" => Ok(DefectSite::Ball),
        _ => Err(format!("defect_site must be inner_race or ball, got {s:?}")),
    }
}

/// The simulator's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSettings {
    /// Catalog id (start-up only).
    pub bearing: String,
    /// Speed [r/min] (start of ramp, first level of steps).
    pub rpm: f64,
    /// End of ramp / second level of steps [r/min].
    pub rpm_end: f64,
    /// Speed profile.
    pub profile: SpeedProfile,
    /// Ramp duration / step length [s].
    pub profile_period_s: f64,
    /// Radial load [N].
    pub load_n: f64,
    /// Inner-race defect amplitude at t = 0 [um]; 0 healthy.
    pub defect_um: f64,
    /// Defect growth [um/s].
    pub defect_growth_um_per_s: f64,
    /// Where the defect is: the inner race or a ball.
    pub defect_site: DefectSite,
    /// Sample rate [Hz] (start-up only).
    pub sample_rate: f64,
    /// Samples per VibrationBatch.
    pub batch_size: usize,
    /// Noise seed (start-up only).
    pub seed: u64,
    /// Sensor noise RMS [m/s^2] (start-up only).
    pub noise_rms_m_s2: f64,
    /// Housing + resonance (start-up only).
    pub housing: bool,
    /// header.frame_id of the batches.
    pub frame_id: String,
    /// ShaftSpeed rate [Hz].
    pub speed_rate_hz: f64,
    /// Tachometer pulses per revolution on `tacho` (0: none published).
    pub tacho_pulses_per_rev: u32,
    /// RMS deviation of the cage slip from 1 (0: the kinematic cage speed).
    pub cage_slip_jitter: f64,
    /// Correlation time of the cage slip's deviation [s].
    pub cage_slip_correlation_s: f64,
}

impl Default for SimSettings {
    fn default() -> Self {
        let mut s = SimSettings {
            bearing: String::new(),
            rpm: 0.0,
            rpm_end: 0.0,
            profile: SpeedProfile::Constant,
            profile_period_s: 1.0,
            load_n: 1.0,
            defect_um: 0.0,
            defect_growth_um_per_s: 0.0,
            defect_site: DefectSite::InnerRace,
            sample_rate: 1.0,
            batch_size: 64,
            seed: 0,
            noise_rms_m_s2: 0.0,
            housing: true,
            frame_id: String::new(),
            speed_rate_hz: 1.0,
            tacho_pulses_per_rev: 0,
            cage_slip_jitter: 0.0,
            cage_slip_correlation_s: 1.0,
        };
        for (n, v) in declared() {
            s.apply(n, &v);
        }
        s
    }
}

impl NodeSettings for SimSettings {
    fn apply(&mut self, name: &str, value: &ParameterValue) {
        use ParameterValue::{Boolean, Double, Integer, String as Str};
        match (name, value) {
            ("bearing", Str(s)) => self.bearing.clone_from(s),
            ("rpm", Double(v)) => self.rpm = *v,
            ("rpm_end", Double(v)) => self.rpm_end = *v,
            ("profile", Str(s)) => {
                if let Ok(p) = SpeedProfile::parse(s) {
                    self.profile = p;
                }
            }
            ("profile_period_s", Double(v)) => self.profile_period_s = *v,
            ("load_n", Double(v)) => self.load_n = *v,
            ("defect_um", Double(v)) => self.defect_um = *v,
            ("defect_growth_um_per_s", Double(v)) => self.defect_growth_um_per_s = *v,
            ("defect_site", Str(s)) => {
                if let Ok(site) = parse_site(s) {
                    self.defect_site = site;
                }
            }
            ("sample_rate", Double(v)) => self.sample_rate = *v,
            ("batch_size", Integer(n)) => self.batch_size = (*n).max(64) as usize,
            ("seed", Integer(n)) => self.seed = (*n).max(0) as u64,
            ("noise_rms_m_s2", Double(v)) => self.noise_rms_m_s2 = *v,
            ("housing", Boolean(b)) => self.housing = *b,
            ("frame_id", Str(s)) => self.frame_id.clone_from(s),
            ("speed_rate_hz", Double(v)) => self.speed_rate_hz = *v,
            ("tacho_pulses_per_rev", Integer(n)) => {
                self.tacho_pulses_per_rev = (*n).clamp(0, 1024) as u32
            }
            ("cage_slip_jitter", Double(v)) => self.cage_slip_jitter = *v,
            ("cage_slip_correlation_s", Double(v)) => self.cage_slip_correlation_s = *v,
            _ => {}
        }
    }
}

/// Parameters fixed at start-up: a set to another value is refused.
pub const START_ONLY: [&str; 6] = [
    "bearing",
    "defect_site",
    "sample_rate",
    "seed",
    "noise_rms_m_s2",
    "housing",
];

#[cfg(test)]
mod tests {
    use super::*;
    use ParameterValue::{Boolean, Double, Integer, String as Str};

    /// params/sim.yaml, the file the README and the launch scripts give the node.
    const SIM_YAML: &str = include_str!("../../../params/sim.yaml");

    #[test]
    fn defaults_pass_and_bad_values_are_refused_with_their_name() {
        for (name, value) in declared() {
            assert_eq!(validate(name, &value), Ok(()), "{name}");
        }
        for (name, bad) in [
            ("cage_slip_jitter", Double(0.2)),
            ("cage_slip_jitter", Double(-0.01)),
            ("cage_slip_correlation_s", Double(0.0)),
            ("defect_site", Str("outer_race".into())),
            ("defect_um", Double(-1.0)),
            ("batch_size", Integer(10)),
        ] {
            let e = validate(name, &bad).unwrap_err();
            assert!(e.contains(name), "{e}");
        }
        let s = SimSettings::default();
        assert_eq!(
            (s.cage_slip_jitter, s.cage_slip_correlation_s),
            (0.01, 0.05)
        );
    }

    #[test]
    fn the_parameter_file_sets_every_parameter_and_the_node_defaults_but_the_defect() {
        let doc: serde_norway::Value = serde_norway::from_str(SIM_YAML).unwrap();
        let file = &doc["/**"]["ros__parameters"];
        let names: Vec<&str> = declared().iter().map(|(n, _)| *n).collect();
        for (name, default) in declared() {
            let v = &file[name];
            let same = match &default {
                Double(d) => v.as_f64() == Some(*d),
                Integer(i) => v.as_i64() == Some(*i),
                Boolean(b) => v.as_bool() == Some(*b),
                Str(s) => v.as_str() == Some(s.as_str()),
                _ => false,
            };
            // the file runs the demo: a 5 um defect on the node's healthy default
            assert!(
                same || name == "defect_um",
                "{name}: file {v:?}, node {default:?}"
            );
        }
        assert_eq!(file["defect_um"].as_f64(), Some(5.0));
        let listed = file.as_mapping().map_or(0, |m| m.len());
        assert_eq!(
            listed,
            names.len(),
            "params/sim.yaml sets a parameter the node lacks"
        );
    }
}
