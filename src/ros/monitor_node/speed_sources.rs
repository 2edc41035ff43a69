//! The monitor's speed inputs (`speed_input`, [`SpeedInput`]): their topics, and their
//! messages read into the core's speed samples and pulses (the measured speed track,
//! [`crate::monitor::SpeedTrack`]):
//! - `shaft_speed`: ShaftSpeed [r/min], stamped: interpolated between samples;
//! - `float64`: std_msgs/Float64 in `speed_unit`, no stamp: held until the next;
//! - `joint_state`: sensor_msgs/JointState, the velocity [rad/s] of the joint
//!   `speed_joint` (empty: the first joint with a velocity), stamped;
//! - `tacho`: TachometerPulses, pulse times converted to speed as `tachorpm` does
//!   (missed and spurious pulses repaired), the profile of a window from its pulses;
//! - `estimate`: no speed topic; the speed of each hop comes from the vibration itself
//!   (see [`crate::monitor::channel::speed`]).

use crate::monitor::{InputProblem, SpeedInput, SpeedUnit};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::sensor_msgs::JointState;
use crate::ros::messages::TachometerPulses;

/// The topic the node subscribes to for `input` (relative; none for `estimate`).
pub fn topic(input: SpeedInput) -> Option<&'static str> {
    match input {
        SpeedInput::ShaftSpeed | SpeedInput::Float64 => Some("shaft_speed"),
        SpeedInput::JointState => Some("joint_states"),
        SpeedInput::Tacho => Some("tacho"),
        SpeedInput::Estimate => None,
    }
}

/// A message stamp in seconds, `None` when unset (0): such a speed is held, not placed.
pub fn stamp_s(t: &Time) -> Option<f64> {
    (t.sec != 0 || t.nanosec != 0).then(|| t.to_seconds())
}

/// The shaft speed a JointState carries: |velocity| of the joint `joint` (empty: the
/// first joint that has a velocity), in rad/s.
pub fn joint_speed_rad_s(m: &JointState, joint: &str) -> Result<f64, InputProblem> {
    let index = if joint.is_empty() {
        (!m.velocity.is_empty()).then_some(0)
    } else {
        m.name.iter().position(|n| n == joint)
    };
    let unreadable = |why: String| Err(InputProblem::SpeedUnreadable(why));
    let Some(i) = index else {
        let names: Vec<&str> = m.name.iter().take(8).map(String::as_str).collect();
        return unreadable(if joint.is_empty() {
            "JointState without velocities".to_string()
        } else {
            format!("JointState has no joint {joint:?} (joints: {names:?})")
        });
    };
    match m.velocity.get(i) {
        Some(v) if v.is_finite() => Ok(v.abs()),
        Some(v) => Err(InputProblem::SpeedNotFinite(*v)),
        None => unreadable(format!(
            "JointState joint {} has no velocity ({} velocities for {} names)",
            m.name.get(i).map_or("?", String::as_str),
            m.velocity.len(),
            m.name.len()
        )),
    }
}

/// The speed unit of a JointState velocity.
pub const JOINT_UNIT: SpeedUnit = SpeedUnit::RadPerS;

/// The absolute pulse times [s] of a TachometerPulses message (stamp + offsets).
pub fn pulse_times_s(m: &TachometerPulses) -> Result<Vec<f64>, InputProblem> {
    if m.pulses_per_revolution == 0 {
        return Err(InputProblem::SpeedUnreadable(
            "TachometerPulses with pulses_per_revolution 0".into(),
        ));
    }
    let t0 = m.header.stamp.to_seconds();
    Ok(m.pulse_times_s
        .iter()
        .filter(|t| t.is_finite())
        .map(|t| t0 + t)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::messages::std_msgs::Header;

    #[test]
    fn joint_velocity_by_name_or_first() {
        let m = JointState {
            header: Header::default(),
            name: vec!["wheel".into(), "motor".into()],
            position: vec![],
            velocity: vec![1.0, -188.5],
            effort: vec![],
        };
        assert_eq!(joint_speed_rad_s(&m, "motor"), Ok(188.5));
        assert_eq!(joint_speed_rad_s(&m, ""), Ok(1.0));
        let missing = joint_speed_rad_s(&m, "spindle").unwrap_err();
        assert!(missing.to_string().contains("spindle"), "{missing}");
        let short = JointState {
            velocity: vec![1.0],
            ..m.clone()
        };
        assert!(joint_speed_rad_s(&short, "motor").is_err());
        let rpm = JOINT_UNIT.to_rpm(188.5).unwrap();
        assert!((rpm - 1800.0).abs() < 0.1, "{rpm}");
    }

    #[test]
    fn pulses_are_placed_after_the_stamp() {
        let m = TachometerPulses {
            header: Header::new(Time::from_nanos(10_500_000_000), "shaft"),
            pulses_per_revolution: 1,
            pulse_times_s: vec![0.0, 0.1, f64::NAN],
        };
        let t = pulse_times_s(&m).unwrap();
        assert_eq!(t.len(), 2);
        assert!((t[1] - 10.6).abs() < 1e-9);
        assert!(stamp_s(&Time::default()).is_none());
    }
}
