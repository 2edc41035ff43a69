//! The monitor node's parameters: declaration (name, default), validation (a refused
//! value comes back with the reason) and the settings the node reads.

use ros2_client::ParameterValue;

use crate::bearing::{Bearing, Catalog};
use crate::monitor::{ImuAxis, SpeedUnit};
use crate::ros::node::{catalog_bearing, positive, NodeSettings};

/// Vibration input types.
pub const VIBRATION_INPUTS: [&str; 2] = ["vibration_batch", "imu"];
/// Speed input types.
pub const SPEED_INPUTS: [&str; 5] = ["shaft_speed", "float64", "joint_state", "tacho", "estimate"];
/// When hops are analysed in orders (resampled to constant shaft angle).
pub const ORDER_TRACKING: [&str; 3] = ["auto", "always", "off"];

/// The default trend store: under `$ROS_HOME` (`~/.ros` when unset), where ROS keeps a
/// node's files (its logs: `$ROS_HOME/log`); expanded by [`trend_db_path`].
pub const DEFAULT_TREND_DB: &str = "$ROS_HOME/bearing_monitor/trends.sqlite";

/// The file `trend_db` names: `None` for "" (no persistence); a leading `$ROS_HOME` is
/// the environment's `ROS_HOME`, else `$HOME/.ros`; a leading `~/` is `$HOME/`.
pub fn trend_db_path(value: &str) -> Option<std::path::PathBuf> {
    let home = || std::env::var("HOME").unwrap_or_else(|_| ".".into());
    if value.is_empty() {
        return None;
    }
    let expanded = if let Some(rest) = value.strip_prefix("$ROS_HOME") {
        let ros_home = std::env::var("ROS_HOME")
            .ok()
            .filter(|v| !v.is_empty())
            .unwrap_or_else(|| format!("{}/.ros", home()));
        format!("{ros_home}{rest}")
    } else if let Some(rest) = value.strip_prefix("~/") {
        format!("{}/{rest}", home())
    } else {
        value.to_string()
    };
    Some(expanded.into())
}

/// Every parameter of the monitor with its default (documented in params/monitor.yaml).
pub fn declared() -> Vec<(&'static str, ParameterValue)> {
    use ParameterValue::{Boolean, Double, Integer, String as Str};
    vec![
        ("bearing", Str("SKF-6205".into())),
        ("bearing_geometry", ParameterValue::DoubleArray(Vec::new())),
        ("window_s", Double(1.0)),
        ("window_max_s", Double(2.0)),
        ("hop_s", Double(0.5)),
        ("reliable", Boolean(false)),
        ("vibration_input", Str("vibration_batch".into())),
        ("imu_axis", Str("z".into())),
        ("imu_batch_size", Integer(256)),
        ("speed_input", Str("shaft_speed".into())),
        ("speed_unit", Str("rpm".into())),
        ("speed_joint", Str(String::new())),
        ("nominal_rpm", Double(0.0)),
        ("speed_search_fraction", Double(0.15)),
        ("order_tracking", Str("auto".into())),
        ("order_tracking_speed_change", Double(0.02)),
        ("load_n", Double(50.0)),
        ("use_model", Boolean(true)),
        ("model_speed_bin_rpm", Double(30.0)),
        ("model_load_bin_n", Double(25.0)),
        ("diagnostics_rate_hz", Double(1.0)),
        ("stale_timeout_s", Double(2.0)),
        ("spectrum_max_bins", Integer(4096)),
        ("publish_spectrum", Boolean(true)),
        ("max_batch_samples", Integer(65_536)),
        ("max_channels", Integer(64)),
        ("input_queue_depth", Integer(64)),
        ("evidence_time_s", Double(30.0)),
        ("long_block_s", Double(10.0)),
        ("long_block_interval_s", Double(10.0)),
        ("evidence_speed_jump", Double(0.03)),
        ("evidence_load_jump", Double(0.2)),
        ("alarm_raise_hops", Integer(3)),
        ("alarm_clear_hops", Integer(6)),
        ("warn_defect_um", Double(5.0)),
        ("analysis_threads", Integer(0)),
        ("lifecycle", Boolean(false)),
        ("trend_interval_s", Double(10.0)),
        ("trend_db", Str(DEFAULT_TREND_DB.into())),
        ("trend_failure_peak_g", Double(20.0)),
        ("trend_prior_life_s", Double(8500.0)),
    ]
}

/// Refuses values the monitor cannot work with; the reason goes back to the caller.
pub fn validate(name: &str, value: &ParameterValue) -> Result<(), String> {
    use ParameterValue::{Double, Integer, String as Str};
    match (name, value) {
        ("bearing", Str(id)) => catalog_bearing(id),
        ("bearing_geometry", ParameterValue::DoubleArray(g)) => {
            resolve_bearing("SKF-6205", g).map(|_| ())
        }
        ("window_s", Double(v)) => positive(name, *v, 60.0),
        ("window_max_s", Double(v)) => positive(name, *v, 60.0),
        ("hop_s", Double(v)) => positive(name, *v, 60.0),
        ("load_n", Double(v)) => positive(name, *v, 1e6),
        ("model_speed_bin_rpm", Double(v)) => positive(name, *v, 1e4),
        ("model_load_bin_n", Double(v)) => positive(name, *v, 1e6),
        ("diagnostics_rate_hz", Double(v)) => positive(name, *v, 100.0),
        ("stale_timeout_s", Double(v)) => positive(name, *v, 3600.0),
        ("spectrum_max_bins", Integer(n)) if !(64..=32_768).contains(n) => {
            Err(format!("spectrum_max_bins must be 64..=32768, got {n}"))
        }
        ("imu_batch_size", Integer(n)) if !(16..=65_536).contains(n) => {
            Err(format!("imu_batch_size must be 16..=65536, got {n}"))
        }
        ("max_batch_samples", Integer(n)) if !(16..=1_048_576).contains(n) => {
            Err(format!("max_batch_samples must be 16..=1048576, got {n}"))
        }
        ("max_channels", Integer(n)) if !(1..=1024).contains(n) => {
            Err(format!("max_channels must be 1..=1024, got {n}"))
        }
        ("input_queue_depth", Integer(n)) if !(1..=10_000).contains(n) => {
            Err(format!("input_queue_depth must be 1..=10000, got {n}"))
        }
        ("evidence_time_s", Double(v)) if !(v.is_finite() && (0.0..=3600.0).contains(v)) => Err(
            format!("evidence_time_s must be 0..=3600 s (0: no accumulation), got {v}"),
        ),
        ("evidence_speed_jump", Double(v)) => {
            positive(name, *v, crate::diagnosis::evidence::MAX_DRIFT)
        }
        ("evidence_load_jump", Double(v)) => positive(name, *v, 10.0),
        ("long_block_s", Double(v)) if !(v.is_finite() && (0.0..=60.0).contains(v)) => Err(
            format!("long_block_s must be 0 (no long block) ..= 60 s, got {v}"),
        ),
        ("long_block_interval_s", Double(v)) => positive(name, *v, 600.0),
        ("alarm_raise_hops" | "alarm_clear_hops", Integer(n)) if !(1..=1000).contains(n) => {
            Err(format!("{name} must be 1..=1000, got {n}"))
        }
        ("warn_defect_um", Double(v)) => positive(name, *v, 1e4),
        ("speed_joint", Str(s)) if s.len() > 256 || s.chars().any(char::is_control) => Err(
            format!("speed_joint must be a joint name (<= 256 characters, no control characters), got {s:?}"),
        ),
        ("nominal_rpm", Double(v)) if !(v.is_finite() && (0.0..=1e5).contains(v)) => Err(format!(
            "nominal_rpm must be 0 (not set) ..= 1e5 r/min, got {v}"
        )),
        ("speed_search_fraction", Double(v)) if !(*v > 0.0 && *v < 0.5) => Err(format!(
            "speed_search_fraction must be in (0, 0.5), got {v}"
        )),
        ("order_tracking", Str(s)) if !ORDER_TRACKING.contains(&s.as_str()) => Err(format!(
            "order_tracking must be one of {ORDER_TRACKING:?}, got {s:?}"
        )),
        ("order_tracking_speed_change", Double(v)) => positive(name, *v, 1.0),
        ("analysis_threads", Integer(n)) if !(0..=256).contains(n) => Err(format!(
            "analysis_threads must be 0 (the cores) ..= 256, got {n}"
        )),
        ("vibration_input", Str(s)) if !VIBRATION_INPUTS.contains(&s.as_str()) => Err(format!(
            "vibration_input must be one of {VIBRATION_INPUTS:?}, got {s:?}"
        )),
        ("speed_input", Str(s)) if !SPEED_INPUTS.contains(&s.as_str()) => Err(format!(
            "speed_input must be one of {SPEED_INPUTS:?}, got {s:?}"
        )),
        ("trend_interval_s", Double(v)) => positive(name, *v, 86_400.0),
        ("trend_failure_peak_g", Double(v)) => positive(name, *v, 1e4),
        ("trend_prior_life_s", Double(v)) if !(v.is_finite() && (60.0..=1e10).contains(v)) => {
            Err(format!("trend_prior_life_s must be 60 ..= 1e10 s, got {v}"))
        }
        ("trend_db", Str(s)) if s.chars().any(char::is_control) || s.len() > 4096 => Err(
            format!("trend_db must be a file path (<= 4096 characters, no control characters) or \"\", got {s:?}"),
        ),
        ("imu_axis", Str(s)) => ImuAxis::parse(s)
            .map(|_| ())
            .map_err(|e| format!("{name}: {e}")),
        ("speed_unit", Str(s)) => SpeedUnit::parse(s)
            .map(|_| ())
            .map_err(|e| format!("{name}: {e}")),
        _ => Ok(()),
    }
}

/// The monitored bearing: catalog entry `id`, with its geometry replaced by `geometry`
/// when that is `[balls, ball_diameter_m, pitch_diameter_m, contact_angle_deg]` (empty:
/// the catalog's).
pub fn resolve_bearing(id: &str, geometry: &[f64]) -> Result<Bearing, String> {
    let mut b = Catalog::builtin()
        .get(id)
        .map_err(|e| format!("bearing: {e}"))?
        .clone();
    match geometry {
        [] => {}
        [n, d, pitch, angle_deg] => {
            if !(n.fract() == 0.0 && (3.0..=100.0).contains(n)) {
                return Err(format!("bearing_geometry: balls must be an integer 3..=100, got {n}"));
            }
            if !(angle_deg.is_finite() && (0.0..=60.0).contains(angle_deg)) {
                return Err(format!("bearing_geometry: contact angle must be 0..=60 deg, got {angle_deg}"));
            }
            b.balls = *n as u32;
            b.ball_diameter_m = *d;
            b.pitch_diameter_m = *pitch;
            b.contact_angle_rad = angle_deg.to_radians();
            b.validate().map_err(|e| format!("bearing_geometry: {e}"))?;
        }
        _ => {
            return Err(format!(
                "bearing_geometry must be [] or [balls, ball_diameter_m, pitch_diameter_m, contact_angle_deg], got {} values",
                geometry.len()
            ))
        }
    }
    Ok(b)
}

/// The monitor's settings as the node reads them (start values, then every accepted set).
#[derive(Debug, Clone, PartialEq)]
pub struct MonitorSettings {
    /// Catalog id of the monitored bearing.
    pub bearing: String,
    /// Geometry override (see [`resolve_bearing`]).
    pub bearing_geometry: Vec<f64>,
    /// Shortest analysis window [s] (see [`MonitorSettings::analysis_window_s`]).
    pub window_s: f64,
    /// Longest analysis window [s].
    pub window_max_s: f64,
    /// Time between analyses [s].
    pub hop_s: f64,
    /// Reliable instead of sensor-data QoS on the inputs (start-up only).
    pub reliable: bool,
    /// `vibration_batch` or `imu` (start-up only).
    pub vibration_input: String,
    /// IMU axis read.
    pub imu_axis: ImuAxis,
    /// IMU samples per assembled batch.
    pub imu_batch_size: usize,
    /// `shaft_speed` or `float64` (start-up only).
    pub speed_input: String,
    /// Unit of a float64 speed.
    pub speed_unit: SpeedUnit,
    /// JointState joint whose velocity is the shaft speed (empty: the first with one).
    pub speed_joint: String,
    /// Nameplate speed [r/min] around which the speed is estimated from the vibration
    /// (0: no estimate, unless `speed_input` is `estimate`, which needs it).
    pub nominal_rpm: f64,
    /// Relative half-width of the estimate's search around the nameplate speed.
    pub speed_search_fraction: f64,
    /// `auto`, `always` or `off`: when hops are analysed in orders.
    pub order_tracking: String,
    /// Speed change within a window ((max - min) / mean) above which `auto` tracks orders.
    pub order_tracking_speed_change: f64,
    /// Radial load for the model prediction [N].
    pub load_n: f64,
    /// Compute model predictions (else kinematic expectation only).
    pub use_model: bool,
    /// Speed bin of the model cache [r/min].
    pub model_speed_bin_rpm: f64,
    /// Load bin of the model cache [N].
    pub model_load_bin_n: f64,
    /// /diagnostics publishing rate [Hz].
    pub diagnostics_rate_hz: f64,
    /// No input for this long: STALE [s].
    pub stale_timeout_s: f64,
    /// Most bins per DiagnosticSpectrum.
    pub spectrum_max_bins: usize,
    /// Publish `spectrum`.
    pub publish_spectrum: bool,
    /// Larger vibration batches are dropped.
    pub max_batch_samples: usize,
    /// Most vibration channels (frame ids); batches of further frames are dropped.
    pub max_channels: usize,
    /// History depth of the input readers (start-up only).
    pub input_queue_depth: usize,
    /// Forgetting time of the accumulated evidence [s] (0: each window alone).
    pub evidence_time_s: f64,
    /// Relative speed change between hops that restarts the evidence.
    pub evidence_speed_jump: f64,
    /// Relative load change between hops that restarts the evidence.
    pub evidence_load_jump: f64,
    /// The long block diagnosed as `bearing diagnose` would [s]; 0: none.
    pub long_block_s: f64,
    /// New samples between two diagnoses of a full long block [s].
    pub long_block_interval_s: f64,
    /// Consecutive hops before a fault or a higher level is raised.
    pub alarm_raise_hops: u32,
    /// Consecutive hops before a fault is cleared or a level lowered.
    pub alarm_clear_hops: u32,
    /// Defect size [um] of the expected lines when no equivalent defect is estimated.
    pub warn_defect_um: f64,
    /// Analysis worker threads, 0 = one per core (start-up only).
    pub analysis_threads: usize,
    /// Start as a managed (lifecycle) node, unconfigured (start-up only).
    pub lifecycle: bool,
    /// Data time between two trend points of a channel [s].
    pub trend_interval_s: f64,
    /// The trend store (see [`trend_db_path`]; "" = none; start-up only).
    pub trend_db: String,
    /// The failure threshold on a window's peak [g] (RUL is the time to it).
    pub trend_failure_peak_g: f64,
    /// The population's median life [s] (the RUL while nothing degrades; the age gate of a
    /// sustained departure's danger).
    pub trend_prior_life_s: f64,
}

impl Default for MonitorSettings {
    fn default() -> Self {
        let mut s = MonitorSettings {
            bearing: String::new(),
            bearing_geometry: Vec::new(),
            window_s: 1.0,
            window_max_s: 2.0,
            hop_s: 0.5,
            reliable: false,
            vibration_input: String::new(),
            imu_axis: ImuAxis::Z,
            imu_batch_size: 256,
            speed_input: String::new(),
            speed_unit: SpeedUnit::Rpm,
            speed_joint: String::new(),
            nominal_rpm: 0.0,
            speed_search_fraction: 0.15,
            order_tracking: String::new(),
            order_tracking_speed_change: 0.02,
            load_n: 50.0,
            use_model: true,
            model_speed_bin_rpm: 30.0,
            model_load_bin_n: 25.0,
            diagnostics_rate_hz: 1.0,
            stale_timeout_s: 2.0,
            spectrum_max_bins: 4096,
            publish_spectrum: true,
            max_batch_samples: 65_536,
            max_channels: 64,
            input_queue_depth: 64,
            evidence_time_s: 30.0,
            evidence_speed_jump: 0.03,
            evidence_load_jump: 0.2,
            long_block_s: 10.0,
            long_block_interval_s: 10.0,
            alarm_raise_hops: 3,
            alarm_clear_hops: 6,
            warn_defect_um: 5.0,
            analysis_threads: 0,
            lifecycle: false,
            trend_interval_s: 10.0,
            trend_db: String::new(),
            trend_failure_peak_g: 20.0,
            trend_prior_life_s: 8500.0,
        };
        for (name, value) in declared() {
            s.apply(name, &value);
        }
        s
    }
}

impl MonitorSettings {
    /// The analysis window for `bearing` [s]: `window_s`, lengthened (to whole hops, at
    /// most `window_max_s`) where its race lines lie close to shaft harmonics, at the
    /// nominal speed (else [`crate::monitor::window_length::REFERENCE_RPM`]).
    pub fn analysis_window_s(&self, bearing: &Bearing) -> f64 {
        let rpm = if self.nominal_rpm > 0.0 {
            self.nominal_rpm
        } else {
            crate::monitor::window_length::REFERENCE_RPM
        };
        crate::monitor::analysis_window_s(
            bearing,
            rpm,
            crate::monitor::WindowLimits {
                shortest_s: self.window_s,
                longest_s: self.window_max_s,
                hop_s: self.hop_s,
            },
        )
    }

    /// The evidence accumulation settings.
    pub fn evidence(&self) -> crate::diagnosis::evidence::EvidenceConfig {
        crate::diagnosis::evidence::EvidenceConfig {
            time_s: self.evidence_time_s,
            speed_jump: self.evidence_speed_jump,
            load_jump: self.evidence_load_jump,
        }
    }

    /// The long block's lengths: `long_block_s` every `long_block_interval_s`, from twice
    /// `window_s` (a channel's: twice its analysis window), restarted when the speed moves
    /// by `order_tracking_speed_change`.
    pub fn long_block(&self) -> crate::monitor::LongBlockConfig {
        crate::monitor::LongBlockConfig {
            block_s: self.long_block_s,
            interval_s: self.long_block_interval_s,
            min_s: 2.0 * self.window_s,
            max_speed_change: self.order_tracking_speed_change,
        }
    }

    /// The trend engine's settings: one point every `trend_interval_s`, failure at
    /// `trend_failure_peak_g`, the population prior's life `trend_prior_life_s`; the
    /// rest as docs/trends.md (counts in points).
    pub fn trend(&self) -> crate::trend::TrendSettings {
        crate::trend::TrendSettings {
            prior_life_s: self.trend_prior_life_s,
            ..crate::trend::TrendSettings::new(
                self.trend_interval_s,
                self.trend_failure_peak_g * crate::io::femto::STANDARD_GRAVITY_M_S2,
            )
        }
    }

    /// The alarm hysteresis.
    pub fn hysteresis(&self) -> crate::monitor::Hysteresis {
        crate::monitor::Hysteresis {
            raise_hops: self.alarm_raise_hops,
            clear_hops: self.alarm_clear_hops,
        }
    }
}

impl NodeSettings for MonitorSettings {
    fn apply(&mut self, name: &str, value: &ParameterValue) {
        use ParameterValue::{Boolean, Double, Integer, String as Str};
        match (name, value) {
            ("bearing", Str(s)) => self.bearing.clone_from(s),
            ("bearing_geometry", ParameterValue::DoubleArray(g)) => {
                self.bearing_geometry.clone_from(g)
            }
            ("window_s", Double(v)) => self.window_s = *v,
            ("window_max_s", Double(v)) => self.window_max_s = *v,
            ("hop_s", Double(v)) => self.hop_s = *v,
            ("reliable", Boolean(b)) => self.reliable = *b,
            ("vibration_input", Str(s)) => self.vibration_input.clone_from(s),
            ("imu_axis", Str(s)) => {
                if let Ok(a) = ImuAxis::parse(s) {
                    self.imu_axis = a;
                }
            }
            ("imu_batch_size", Integer(n)) => self.imu_batch_size = (*n).max(16) as usize,
            ("speed_input", Str(s)) => self.speed_input.clone_from(s),
            ("speed_unit", Str(s)) => {
                if let Ok(u) = SpeedUnit::parse(s) {
                    self.speed_unit = u;
                }
            }
            ("speed_joint", Str(s)) => self.speed_joint.clone_from(s),
            ("nominal_rpm", Double(v)) => self.nominal_rpm = *v,
            ("speed_search_fraction", Double(v)) => self.speed_search_fraction = *v,
            ("order_tracking", Str(s)) => self.order_tracking.clone_from(s),
            ("order_tracking_speed_change", Double(v)) => self.order_tracking_speed_change = *v,
            ("load_n", Double(v)) => self.load_n = *v,
            ("use_model", Boolean(b)) => self.use_model = *b,
            ("model_speed_bin_rpm", Double(v)) => self.model_speed_bin_rpm = *v,
            ("model_load_bin_n", Double(v)) => self.model_load_bin_n = *v,
            ("diagnostics_rate_hz", Double(v)) => self.diagnostics_rate_hz = *v,
            ("stale_timeout_s", Double(v)) => self.stale_timeout_s = *v,
            ("spectrum_max_bins", Integer(n)) => self.spectrum_max_bins = (*n).max(64) as usize,
            ("publish_spectrum", Boolean(b)) => self.publish_spectrum = *b,
            ("max_batch_samples", Integer(n)) => self.max_batch_samples = (*n).max(16) as usize,
            ("max_channels", Integer(n)) => self.max_channels = (*n).max(1) as usize,
            ("input_queue_depth", Integer(n)) => self.input_queue_depth = (*n).max(1) as usize,
            ("evidence_time_s", Double(v)) => self.evidence_time_s = *v,
            ("evidence_speed_jump", Double(v)) => self.evidence_speed_jump = *v,
            ("evidence_load_jump", Double(v)) => self.evidence_load_jump = *v,
            ("long_block_s", Double(v)) => self.long_block_s = *v,
            ("long_block_interval_s", Double(v)) => self.long_block_interval_s = *v,
            ("alarm_raise_hops", Integer(n)) => self.alarm_raise_hops = (*n).clamp(1, 1000) as u32,
            ("alarm_clear_hops", Integer(n)) => self.alarm_clear_hops = (*n).clamp(1, 1000) as u32,
            ("warn_defect_um", Double(v)) => self.warn_defect_um = *v,
            ("analysis_threads", Integer(n)) => self.analysis_threads = (*n).clamp(0, 256) as usize,
            ("lifecycle", Boolean(b)) => self.lifecycle = *b,
            ("trend_interval_s", Double(v)) => self.trend_interval_s = *v,
            ("trend_db", Str(s)) => self.trend_db.clone_from(s),
            ("trend_failure_peak_g", Double(v)) => self.trend_failure_peak_g = *v,
            ("trend_prior_life_s", Double(v)) => self.trend_prior_life_s = *v,
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests;
