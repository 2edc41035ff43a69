//! The monitor node's ROS parameters: declaration (name, default: those of
//! [`MonitorSettings`]), validation (a refused value comes back with the reason), and
//! applying an accepted value to the settings ([`NodeSettings`]); where `trend_db` points.

use ros2_client::ParameterValue;

use crate::monitor::settings::{
    resolve_bearing, MonitorSettings, ORDER_TRACKING, SPEED_INPUTS, VIBRATION_INPUTS,
};
use crate::monitor::{ImuAxis, SpeedUnit};
use crate::ros::node::{catalog_bearing, positive, NodeSettings};

/// The file `trend_db` names (default
/// [`DEFAULT_TREND_DB`](crate::monitor::settings::DEFAULT_TREND_DB)): `None` for ""
/// (no persistence); a leading `$ROS_HOME` is the environment's `ROS_HOME`, else
/// `$HOME/.ros`; a leading `~/` is `$HOME/`.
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

/// Every parameter of the monitor with its default (the defaults of [`MonitorSettings`],
/// documented in params/monitor.yaml), in the order the node declares them.
pub fn declared() -> Vec<(&'static str, ParameterValue)> {
    use ParameterValue::{Boolean, Double, Integer, String as Str};
    let d = MonitorSettings::default();
    let int = |n: usize| Integer(n as i64);
    vec![
        ("bearing", Str(d.bearing)),
        (
            "bearing_geometry",
            ParameterValue::DoubleArray(d.bearing_geometry),
        ),
        ("window_s", Double(d.window_s)),
        ("window_max_s", Double(d.window_max_s)),
        ("hop_s", Double(d.hop_s)),
        ("reliable", Boolean(d.reliable)),
        ("vibration_input", Str(d.vibration_input)),
        // the names ImuAxis::parse and SpeedUnit::parse read (tests: the defaults' names)
        ("imu_axis", Str("z".into())),
        ("imu_batch_size", int(d.imu_batch_size)),
        ("speed_input", Str(d.speed_input)),
        ("speed_unit", Str("rpm".into())),
        ("speed_joint", Str(d.speed_joint)),
        ("nominal_rpm", Double(d.nominal_rpm)),
        ("speed_search_fraction", Double(d.speed_search_fraction)),
        ("order_tracking", Str(d.order_tracking)),
        (
            "order_tracking_speed_change",
            Double(d.order_tracking_speed_change),
        ),
        ("load_n", Double(d.load_n)),
        ("use_model", Boolean(d.use_model)),
        ("model_speed_bin_rpm", Double(d.model_speed_bin_rpm)),
        ("model_load_bin_n", Double(d.model_load_bin_n)),
        ("diagnostics_rate_hz", Double(d.diagnostics_rate_hz)),
        ("stale_timeout_s", Double(d.stale_timeout_s)),
        ("spectrum_max_bins", int(d.spectrum_max_bins)),
        ("publish_spectrum", Boolean(d.publish_spectrum)),
        ("max_batch_samples", int(d.max_batch_samples)),
        ("max_channels", int(d.max_channels)),
        ("input_queue_depth", int(d.input_queue_depth)),
        ("evidence_time_s", Double(d.evidence_time_s)),
        ("long_block_s", Double(d.long_block_s)),
        ("long_block_interval_s", Double(d.long_block_interval_s)),
        ("evidence_speed_jump", Double(d.evidence_speed_jump)),
        ("evidence_load_jump", Double(d.evidence_load_jump)),
        ("alarm_raise_hops", Integer(d.alarm_raise_hops.into())),
        ("alarm_clear_hops", Integer(d.alarm_clear_hops.into())),
        ("warn_defect_um", Double(d.warn_defect_um)),
        ("analysis_threads", int(d.analysis_threads)),
        ("lifecycle", Boolean(d.lifecycle)),
        ("trend_interval_s", Double(d.trend_interval_s)),
        ("trend_db", Str(d.trend_db)),
        ("trend_failure_peak_g", Double(d.trend_failure_peak_g)),
        ("trend_prior_life_s", Double(d.trend_prior_life_s)),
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
