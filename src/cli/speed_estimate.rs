//! `bearing diagnose --speed-estimate NOMINAL_RPM`: the shaft speed estimated from the
//! vibration (searched +-15 % around the nameplate speed), for files without a usable
//! speed; the diagnosis then runs at the estimate.

use crate::diagnosis::AnalysisConfig;
use crate::dsp::speed_estimate::{estimate_speed, SpeedEstimate, SpeedSearch};
use anyhow::{bail, Context, Result};
use serde::Serialize;

/// The estimate with what it is compared to.
#[derive(Debug, Clone, Serialize)]
pub struct CliSpeedEstimate {
    /// Estimated shaft speed [r/min].
    pub rpm: f64,
    /// The nameplate speed searched around [r/min] and the relative range.
    pub nominal_rpm: f64,
    pub range: f64,
    /// The speed the file states [r/min], if any (not used for the diagnosis).
    pub file_rpm: Option<f64>,
    pub estimate: SpeedEstimate,
}

/// Estimate the speed of `samples` (rate `fs`) near `nominal_rpm`.
pub fn estimate(
    samples: &[f64],
    fs: f64,
    nominal_rpm: f64,
    file_rpm: Option<f64>,
    config: &AnalysisConfig,
) -> Result<CliSpeedEstimate> {
    if !(nominal_rpm.is_finite() && nominal_rpm > 0.0) {
        bail!("--speed-estimate needs the nameplate speed in r/min (> 0), got {nominal_rpm}");
    }
    let mut search = SpeedSearch::around(nominal_rpm / 60.0);
    search.mains_hz.clone_from(&config.mains_hz);
    let estimate = estimate_speed(samples, fs, &search)
        .with_context(|| format!("estimating the shaft speed near {nominal_rpm} r/min"))?;
    Ok(CliSpeedEstimate {
        rpm: estimate.shaft_hz * 60.0,
        nominal_rpm,
        range: search.range,
        file_rpm,
        estimate,
    })
}

/// One line for the text output.
pub fn describe(e: &CliSpeedEstimate) -> String {
    let mut line = format!(
        "speed estimated from the vibration: {:.1} r/min (searched {:.0}-{:.0} r/min, {} clear {})",
        e.rpm,
        e.nominal_rpm * (1.0 - e.range),
        e.nominal_rpm * (1.0 + e.range),
        e.estimate.clear_harmonics,
        e.estimate.ridge.as_str()
    );
    if let Some(f) = e.file_rpm {
        line.push_str(&format!(
            "; the file states {f:.0} r/min ({:+.2} %)",
            100.0 * (e.rpm - f) / f
        ));
    }
    line
}
