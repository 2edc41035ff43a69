//! The simulator's speed profile and defect growth: pure functions of simulated time.

/// How the shaft speed changes with time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedProfile {
    /// `rpm` all the time.
    Constant,
    /// Linear from `rpm` to `rpm_end` over `period_s`, then `rpm_end`.
    Ramp,
    /// `rpm` for `period_s`, then `rpm_end` for `period_s`, alternating.
    Steps,
    /// Run-up and coast-down: linear from `rpm` to `rpm_end` over `period_s`, back to
    /// `rpm` over the next `period_s`, repeating.
    RunUpCoastDown,
}

impl SpeedProfile {
    /// Parses `constant`, `ramp`, `steps` or `run_up_coast_down`.
    pub fn parse(text: &str) -> Result<SpeedProfile, String> {
        match text {
            "constant" => Ok(SpeedProfile::Constant),
            "ramp" => Ok(SpeedProfile::Ramp),
            "steps" => Ok(SpeedProfile::Steps),
            "run_up_coast_down" => Ok(SpeedProfile::RunUpCoastDown),
            _ => Err(format!(
                "profile must be constant, ramp, steps or run_up_coast_down; got {text:?}"
            )),
        }
    }

    /// Speed at simulated time `t_s` [r/min].
    pub fn rpm_at(self, t_s: f64, rpm: f64, rpm_end: f64, period_s: f64) -> f64 {
        let period = period_s.max(1e-3);
        match self {
            SpeedProfile::Constant => rpm,
            SpeedProfile::Ramp => rpm + (rpm_end - rpm) * (t_s / period).clamp(0.0, 1.0),
            SpeedProfile::Steps => {
                if ((t_s / period).floor() as i64) % 2 == 0 {
                    rpm
                } else {
                    rpm_end
                }
            }
            SpeedProfile::RunUpCoastDown => {
                let phase = (t_s.max(0.0) / period).rem_euclid(2.0);
                let up = if phase <= 1.0 { phase } else { 2.0 - phase };
                rpm + (rpm_end - rpm) * up
            }
        }
    }
}

/// Defect amplitude at `t_s` [um]: `start_um` growing by `growth_um_per_s` (>= 0).
pub fn defect_um_at(t_s: f64, start_um: f64, growth_um_per_s: f64) -> f64 {
    if start_um <= 0.0 && growth_um_per_s <= 0.0 {
        0.0
    } else {
        start_um + growth_um_per_s * t_s.max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles() {
        let p = SpeedProfile::parse("steps").unwrap();
        assert_eq!(p.rpm_at(1.0, 900.0, 1797.0, 5.0), 900.0);
        assert_eq!(p.rpm_at(6.0, 900.0, 1797.0, 5.0), 1797.0);
        assert_eq!(p.rpm_at(11.0, 900.0, 1797.0, 5.0), 900.0);
        let r = SpeedProfile::Ramp;
        assert_eq!(r.rpm_at(2.5, 1000.0, 2000.0, 5.0), 1500.0);
        assert_eq!(r.rpm_at(50.0, 1000.0, 2000.0, 5.0), 2000.0);
        assert_eq!(SpeedProfile::Constant.rpm_at(9.0, 900.0, 0.0, 1.0), 900.0);
        assert!(SpeedProfile::parse("sine").is_err());
        let u = SpeedProfile::parse("run_up_coast_down").unwrap();
        assert_eq!(u.rpm_at(5.0, 600.0, 1800.0, 10.0), 1200.0);
        assert_eq!(u.rpm_at(10.0, 600.0, 1800.0, 10.0), 1800.0);
        assert_eq!(u.rpm_at(17.5, 600.0, 1800.0, 10.0), 900.0);
        assert_eq!(u.rpm_at(20.0, 600.0, 1800.0, 10.0), 600.0);
        assert_eq!(defect_um_at(10.0, 0.0, 0.0), 0.0);
        assert_eq!(defect_um_at(10.0, 1.0, 0.5), 6.0);
    }
}
