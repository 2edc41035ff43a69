//! Turning what arrives on the monitor's inputs into SI values: the shaft speed in any of
//! the supported units, one axis of an IMU, and whether an input has gone stale.

use thiserror::Error;

/// A value the monitor cannot use.
#[derive(Debug, Error, PartialEq)]
pub enum InputError {
    /// The speed unit is not one of `rpm`, `rad/s`, `Hz`.
    #[error("speed unit must be one of rpm, rad/s, Hz; got {0:?}")]
    SpeedUnit(String),
    /// The IMU axis is not one of `x`, `y`, `z`.
    #[error("imu axis must be one of x, y, z; got {0:?}")]
    Axis(String),
    /// The vibration unit is not `m/s^2` or `g`.
    #[error("vibration unit must be m/s^2 or g; got {0:?}")]
    VibrationUnit(String),
    /// A speed that is negative or not finite.
    #[error("shaft speed must be finite and >= 0, got {0}")]
    Speed(f64),
}

/// Unit of a plain-number shaft speed (std_msgs/Float64 input).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedUnit {
    /// Revolutions per minute.
    Rpm,
    /// Radians per second.
    RadPerS,
    /// Revolutions per second.
    Hz,
}

impl SpeedUnit {
    /// Parses `rpm`, `rad/s` or `Hz` (case-insensitive).
    pub fn parse(text: &str) -> Result<SpeedUnit, InputError> {
        match text.to_ascii_lowercase().as_str() {
            "rpm" | "r/min" => Ok(SpeedUnit::Rpm),
            "rad/s" => Ok(SpeedUnit::RadPerS),
            "hz" => Ok(SpeedUnit::Hz),
            _ => Err(InputError::SpeedUnit(text.to_string())),
        }
    }

    /// The speed `value` in this unit as r/min; refuses negative or non-finite values.
    pub fn to_rpm(self, value: f64) -> Result<f64, InputError> {
        if !(value.is_finite() && value >= 0.0) {
            return Err(InputError::Speed(value));
        }
        Ok(match self {
            SpeedUnit::Rpm => value,
            SpeedUnit::RadPerS => value * 60.0 / std::f64::consts::TAU,
            SpeedUnit::Hz => value * 60.0,
        })
    }
}

/// Factor that turns a vibration sample in `unit` into m/s^2.
/// An empty unit is taken as m/s^2 (the message's documented preferred unit).
pub fn vibration_scale(unit: &str) -> Result<f64, InputError> {
    if unit.is_empty() {
        return Ok(1.0);
    }
    crate::diagnosis::Unit::parse(unit)
        .map(crate::diagnosis::Unit::to_m_s2)
        .ok_or_else(|| InputError::VibrationUnit(unit.to_string()))
}

/// The linear-acceleration axis read from sensor_msgs/Imu.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImuAxis {
    /// `linear_acceleration.x`.
    X,
    /// `linear_acceleration.y`.
    Y,
    /// `linear_acceleration.z`.
    Z,
}

impl ImuAxis {
    /// Parses `x`, `y` or `z`.
    pub fn parse(text: &str) -> Result<ImuAxis, InputError> {
        match text {
            "x" => Ok(ImuAxis::X),
            "y" => Ok(ImuAxis::Y),
            "z" => Ok(ImuAxis::Z),
            _ => Err(InputError::Axis(text.to_string())),
        }
    }

    /// The component of `(x, y, z)` on this axis.
    pub fn pick(self, xyz: (f64, f64, f64)) -> f64 {
        match self {
            ImuAxis::X => xyz.0,
            ImuAxis::Y => xyz.1,
            ImuAxis::Z => xyz.2,
        }
    }
}

/// Collects single IMU samples into batches and estimates the rate from their stamps
/// (median spacing of the batch).
#[derive(Debug, Clone, Default)]
pub struct ImuBatcher {
    stamps_s: Vec<f64>,
    values: Vec<f64>,
}

/// A batch assembled from single samples.
#[derive(Debug, Clone, PartialEq)]
pub struct AssembledBatch {
    /// Stamp of the first sample [s].
    pub stamp_s: f64,
    /// Rate estimated from the stamps [Hz].
    pub rate_hz: f64,
    /// The samples [m/s^2].
    pub samples: Vec<f64>,
}

impl ImuBatcher {
    /// Adds one sample; returns a batch once `batch_len` (>= 2) samples are in and their
    /// stamps increase.
    pub fn push(&mut self, stamp_s: f64, value: f64, batch_len: usize) -> Option<AssembledBatch> {
        self.stamps_s.push(stamp_s);
        self.values.push(value);
        if self.values.len() < batch_len.max(2) {
            return None;
        }
        let mut steps: Vec<f64> = self.stamps_s.windows(2).map(|w| w[1] - w[0]).collect();
        steps.sort_by(f64::total_cmp);
        let median = steps.get(steps.len() / 2).copied().unwrap_or(0.0);
        let stamp_s = self.stamps_s.first().copied().unwrap_or(stamp_s);
        self.stamps_s.clear();
        let samples = std::mem::take(&mut self.values);
        (median > 0.0 && median.is_finite()).then(|| AssembledBatch {
            stamp_s,
            rate_hz: 1.0 / median,
            samples,
        })
    }
}

/// Tracks when an input last arrived, to report it STALE after a timeout.
#[derive(Debug, Clone, Copy, Default)]
pub struct Freshness {
    last_s: Option<f64>,
}

impl Freshness {
    /// An input arrived at (monotonic) time `now_s`.
    pub fn arrived(&mut self, now_s: f64) {
        self.last_s = Some(now_s);
    }

    /// True when nothing arrived yet or the last arrival is older than `timeout_s`.
    pub fn is_stale(&self, now_s: f64, timeout_s: f64) -> bool {
        self.last_s.is_none_or(|t| now_s - t > timeout_s)
    }

    /// Seconds since the last arrival (`None` before the first).
    pub fn age_s(&self, now_s: f64) -> Option<f64> {
        self.last_s.map(|t| now_s - t)
    }
}

/// Key of the model-prediction cache: speed and load rounded to bins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct OperatingBin {
    /// Speed bin index (speed / bin width, rounded).
    pub speed: i64,
    /// Load bin index.
    pub load: i64,
}

impl OperatingBin {
    /// The bin of `rpm` and `load_n` with bins of `rpm_step` and `load_step_n` (> 0).
    pub fn of(rpm: f64, load_n: f64, rpm_step: f64, load_step_n: f64) -> OperatingBin {
        OperatingBin {
            speed: (rpm / rpm_step.max(1e-9)).round() as i64,
            load: (load_n / load_step_n.max(1e-9)).round() as i64,
        }
    }

    /// The bin's centre speed [r/min] and load [N].
    pub fn centre(self, rpm_step: f64, load_step_n: f64) -> (f64, f64) {
        (self.speed as f64 * rpm_step, self.load as f64 * load_step_n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_units() {
        assert_eq!(SpeedUnit::parse("rpm").unwrap().to_rpm(900.0), Ok(900.0));
        assert_eq!(SpeedUnit::parse("Hz").unwrap().to_rpm(30.0), Ok(1800.0));
        let r = SpeedUnit::parse("rad/s")
            .unwrap()
            .to_rpm(std::f64::consts::TAU)
            .unwrap();
        assert!((r - 60.0).abs() < 1e-12);
        assert!(SpeedUnit::parse("deg/s").is_err());
        assert!(SpeedUnit::Rpm.to_rpm(-1.0).is_err());
        assert!(SpeedUnit::Rpm.to_rpm(f64::NAN).is_err());
    }

    #[test]
    fn imu_batches_take_the_rate_from_the_stamps() {
        let mut b = ImuBatcher::default();
        let mut out = None;
        for k in 0..8 {
            out = b.push(10.0 + k as f64 / 400.0, k as f64, 8);
        }
        let batch = out.unwrap();
        assert!((batch.rate_hz - 400.0).abs() < 1e-6);
        assert_eq!(batch.stamp_s, 10.0);
        assert_eq!(batch.samples.len(), 8);
        assert_eq!(ImuAxis::parse("z").unwrap().pick((1.0, 2.0, 3.0)), 3.0);
        assert!(ImuAxis::parse("w").is_err());
    }

    #[test]
    fn freshness_and_bins() {
        let mut f = Freshness::default();
        assert!(f.is_stale(0.0, 1.0));
        f.arrived(5.0);
        assert!(!f.is_stale(5.5, 1.0));
        assert!(f.is_stale(6.5, 1.0));
        let a = OperatingBin::of(1797.0, 2000.0, 30.0, 500.0);
        assert_eq!(a, OperatingBin::of(1790.0, 2100.0, 30.0, 500.0));
        assert_ne!(a, OperatingBin::of(900.0, 2000.0, 30.0, 500.0));
        assert_eq!(a.centre(30.0, 500.0), (1800.0, 2000.0));
        assert_eq!(vibration_scale("g"), Ok(9.80665));
        assert!(vibration_scale("mm/s").is_err());
    }
}
