//! The monitor's settings: every parameter of the node as a plain value with its
//! default ([`MonitorSettings`]), the settings each part of the monitor derives from them
//! (analysis window, evidence, long block, trend, alarm hysteresis), the choices of the
//! string-valued parameters and the bearing they name ([`resolve_bearing`]).
//! Declaring, validating and applying them as ROS parameters is the node's
//! (`ros::monitor_node::params`).

use crate::bearing::{Bearing, Catalog};
use crate::monitor::{ImuAxis, SpeedUnit};

/// Vibration input types.
pub const VIBRATION_INPUTS: [&str; 2] = ["vibration_batch", "imu"];
/// Speed input types.
pub const SPEED_INPUTS: [&str; 5] = ["shaft_speed", "float64", "joint_state", "tacho", "estimate"];
/// When hops are analysed in orders (resampled to constant shaft angle).
pub const ORDER_TRACKING: [&str; 3] = ["auto", "always", "off"];

/// The default trend store: under `$ROS_HOME` (`~/.ros` when unset), where ROS keeps a
/// node's files (its logs: `$ROS_HOME/log`); the node expands it.
pub const DEFAULT_TREND_DB: &str = "$ROS_HOME/bearing_monitor/trends.sqlite";

/// Where the monitor's shaft speed comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedInput {
    ShaftSpeed,
    Float64,
    JointState,
    Tacho,
    Estimate,
}

impl SpeedInput {
    /// The `speed_input` parameter's value (validated: an unknown one is `shaft_speed`).
    pub fn of(text: &str) -> SpeedInput {
        match text {
            "float64" => SpeedInput::Float64,
            "joint_state" => SpeedInput::JointState,
            "tacho" => SpeedInput::Tacho,
            "estimate" => SpeedInput::Estimate,
            _ => SpeedInput::ShaftSpeed,
        }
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

/// The monitor's settings (the node's parameters: start values, then every accepted set;
/// the defaults here are the parameters' defaults, documented in params/monitor.yaml).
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
    /// The trend store (a leading `$ROS_HOME` or `~/` is expanded by the node; "" = none;
    /// start-up only).
    pub trend_db: String,
    /// The failure threshold on a window's peak [g] (RUL is the time to it).
    pub trend_failure_peak_g: f64,
    /// The population's median life [s] (the RUL while nothing degrades; the age gate of a
    /// sustained departure's danger).
    pub trend_prior_life_s: f64,
}

impl Default for MonitorSettings {
    fn default() -> Self {
        MonitorSettings {
            bearing: "SKF-6205".into(),
            bearing_geometry: Vec::new(),
            window_s: 1.0,
            window_max_s: 2.0,
            hop_s: 0.5,
            reliable: false,
            vibration_input: "vibration_batch".into(),
            imu_axis: ImuAxis::Z,
            imu_batch_size: 256,
            speed_input: "shaft_speed".into(),
            speed_unit: SpeedUnit::Rpm,
            speed_joint: String::new(),
            nominal_rpm: 0.0,
            speed_search_fraction: 0.15,
            order_tracking: "auto".into(),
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
            trend_db: DEFAULT_TREND_DB.into(),
            trend_failure_peak_g: 20.0,
            trend_prior_life_s: 8500.0,
        }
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
                self.trend_failure_peak_g * crate::diagnosis::Unit::G.to_m_s2(),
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
