//! ROS message types as serde structs, generated at build time by `build.rs` (with
//! [`super::msg_definition`]) from the `.msg` files: the project's `msg/*.msg` become
//! [`bearing_monitor_msgs`], and the vendored copies of the standard definitions in
//! `ros/vendor_msgs/` become [`std_msgs`], [`builtin_interfaces`], [`diagnostic_msgs`],
//! [`sensor_msgs`], [`geometry_msgs`] and [`rosgraph_msgs`]. Field order is wire order.
//!
//! Each struct implements [`RosMessage`] (its ROS type name) and `ros2_client::Message`;
//! `.msg` constants are associated consts (`FaultSeverity::ERROR`).

use ros2_client::MessageTypeName;

/// A message type with its ROS name (`<package>/msg/<NAME>`).
pub trait RosMessage: ros2_client::Message {
    /// ROS package, e.g. `bearing_monitor_msgs`.
    const PACKAGE: &'static str;
    /// Message name, e.g. `VibrationBatch`.
    const NAME: &'static str;

    /// The type name to create a topic with; on DDS it becomes
    /// `<package>::msg::dds_::<NAME>_`.
    fn type_name() -> MessageTypeName {
        MessageTypeName::new(Self::PACKAGE, Self::NAME)
    }
}

include!(concat!(env!("OUT_DIR"), "/ros_messages.rs"));

pub use bearing_monitor_msgs::{
    ConditionTrend, DiagnosticSpectrum, FaultSeverity, ShaftSpeed, TachometerPulses, VibrationBatch,
};

impl builtin_interfaces::Time {
    /// The time `nanos` nanoseconds after the epoch (negative before it), as ROS splits
    /// it: `nanosec` in 0..1e9 and `sec` rounded down. Saturates outside the i32 range.
    pub fn from_nanos(nanos: i64) -> Self {
        let sec = nanos.div_euclid(1_000_000_000);
        let nanosec = nanos.rem_euclid(1_000_000_000) as u32;
        match i32::try_from(sec) {
            Ok(sec) => Self { sec, nanosec },
            Err(_) if sec < 0 => Self {
                sec: i32::MIN,
                nanosec: 0,
            },
            Err(_) => Self {
                sec: i32::MAX,
                nanosec: 999_999_999,
            },
        }
    }

    /// Nanoseconds since the epoch.
    pub fn to_nanos(&self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// Seconds since the epoch [s].
    pub fn to_seconds(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

impl From<ros2_client::ROSTime> for builtin_interfaces::Time {
    fn from(t: ros2_client::ROSTime) -> Self {
        Self::from_nanos(t.to_nanos())
    }
}

impl std_msgs::Header {
    /// A header stamped `stamp` in the frame `frame_id`.
    pub fn new(stamp: impl Into<builtin_interfaces::Time>, frame_id: &str) -> Self {
        Self {
            stamp: stamp.into(),
            frame_id: frame_id.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_names_and_constants_come_from_msg() {
        assert_eq!(VibrationBatch::PACKAGE, "bearing_monitor_msgs");
        assert_eq!(FaultSeverity::NAME, "FaultSeverity");
        assert_eq!(
            (FaultSeverity::OK, FaultSeverity::WARN, FaultSeverity::ERROR),
            (0, 1, 2)
        );
        assert_eq!(
            (
                DiagnosticSpectrum::RAW,
                DiagnosticSpectrum::ENVELOPE,
                DiagnosticSpectrum::MODEL
            ),
            (0, 1, 2)
        );
        assert_eq!(diagnostic_msgs::DiagnosticStatus::STALE, 3);
        assert_eq!(diagnostic_msgs::DiagnosticArray::NAME, "DiagnosticArray");
        // the scalar default of geometry_msgs/Quaternion (w = 1)
        assert_eq!(geometry_msgs::Quaternion::default().w, 1.0);
        assert_eq!(sensor_msgs::Imu::default().orientation_covariance, [0.0; 9]);
    }

    /// The generated structs follow msg/ field by field and in order: compare the field
    /// order of a serialized message (serde_norway keeps it) with a fresh parse of the file.
    #[test]
    fn generated_fields_follow_the_msg_files() {
        fn keys<T: serde::Serialize>(msg: T) -> Vec<String> {
            let value = serde_norway::to_value(msg).unwrap();
            let mapping = value.as_mapping().unwrap();
            mapping
                .keys()
                .map(|k| k.as_str().unwrap().to_string())
                .collect()
        }
        let msgs = [
            ("VibrationBatch", keys(VibrationBatch::default())),
            ("ShaftSpeed", keys(ShaftSpeed::default())),
            ("FaultSeverity", keys(FaultSeverity::default())),
            ("DiagnosticSpectrum", keys(DiagnosticSpectrum::default())),
            ("ConditionTrend", keys(ConditionTrend::default())),
        ];
        for (name, have) in msgs {
            let path = format!("{}/msg/{name}.msg", env!("CARGO_MANIFEST_DIR"));
            let text = std::fs::read_to_string(&path).unwrap();
            let def =
                super::super::msg_definition::parse_message("bearing_monitor_msgs", name, &text)
                    .unwrap();
            let want: Vec<&str> = def.fields.iter().map(|f| f.name.as_str()).collect();
            assert_eq!(have, want, "{name}: fields differ from {path}");
            assert!(want.len() >= 2, "{name}: too few fields parsed");
        }
        // FaultSeverity: the header and the 18 fields of the design card
        assert_eq!(keys(FaultSeverity::default()).len(), 19);
    }

    #[test]
    fn time_splits_like_ros() {
        let t = builtin_interfaces::Time::from_nanos(-1_700_000_000);
        assert_eq!((t.sec, t.nanosec), (-2, 300_000_000));
        assert_eq!(t.to_nanos(), -1_700_000_000);
        let t = builtin_interfaces::Time::from_nanos(1_700_000_000);
        assert_eq!((t.sec, t.nanosec), (1, 700_000_000));
        assert_eq!(builtin_interfaces::Time::from_nanos(i64::MAX).sec, i32::MAX);
    }
}
