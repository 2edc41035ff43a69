//! Property-based fuzzing (bounded: 1024 cases each, about a second in all) of what
//! reaches the nodes from outside: the CDR decoding of every message type the nodes
//! subscribe to (the generated serde types fed valid, mutated and random bytes), the
//! parameter-file parser and the `--ros-args` parser. None may panic; whatever decodes
//! must pass the monitor's input checks without panicking either.

use bearing_monitor::monitor::{
    check_assembled_batch, check_vibration_batch, continuity_problem, BatchLimits, ImuBatcher,
    RollingWindow, SpeedFilter, SpeedLimits, SpeedUnit, WindowConfig,
};
use bearing_monitor::ros::args::parse_ros_args;
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::geometry_msgs::Vector3;
use bearing_monitor::ros::messages::sensor_msgs::Imu;
use bearing_monitor::ros::messages::std_msgs::{Float64, Header};
use bearing_monitor::ros::messages::{ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::params_file::parse_params_yaml;
use proptest::prelude::*;
use ros2_client::dds::rustdds::no_key::{DeserializerAdapter, SerializerAdapter};
use ros2_client::dds::rustdds::{
    CDRDeserializerAdapter, CDRSerializerAdapter, RepresentationIdentifier,
};

const ENCODINGS: [RepresentationIdentifier; 2] = [
    RepresentationIdentifier::CDR_LE,
    RepresentationIdentifier::CDR_BE,
];

fn encode<T: serde::Serialize>(value: &T) -> Vec<u8> {
    CDRSerializerAdapter::<T>::to_bytes(value)
        .expect("a message serializes")
        .to_vec()
}

fn decode<T: serde::de::DeserializeOwned + 'static>(
    bytes: &[u8],
    encoding: RepresentationIdentifier,
) -> Option<T> {
    CDRDeserializerAdapter::<T>::from_bytes(bytes, encoding).ok()
}

/// Feeds a decoded batch through the monitor's checks and a window, as the node does.
fn monitor_accepts_or_refuses(batch: &VibrationBatch) {
    let limits = BatchLimits::default();
    let stamp = batch.header.stamp.to_seconds();
    if let Ok(checked) = check_vibration_batch(
        stamp,
        batch.sample_rate,
        &batch.unit,
        &batch.samples,
        &limits,
    ) {
        assert!(checked.samples.iter().all(|x| x.is_finite()));
        let mut w = RollingWindow::new(WindowConfig::default());
        for k in 0..3 {
            let r = w.push(stamp + k as f64 * 0.01, batch.sample_rate, &checked.samples);
            let _ = continuity_problem(&r, batch.sample_rate);
            if let Some((_, block)) = w.take_if_due() {
                assert!(block.iter().all(|x| x.is_finite()));
            }
        }
    }
}

fn header() -> impl Strategy<Value = Header> {
    (any::<i32>(), any::<u32>(), "[a-z_]{0,12}").prop_map(|(sec, nanosec, frame_id)| Header {
        stamp: Time { sec, nanosec },
        frame_id,
    })
}

fn finite() -> impl Strategy<Value = f64> {
    -1e9..1e9f64
}

fn vibration_batch() -> impl Strategy<Value = VibrationBatch> {
    (
        header(),
        finite(),
        prop_oneof!["m/s\\^2", "g", ".{0,8}"],
        prop::collection::vec(-1e6f32..1e6, 0..300),
    )
        .prop_map(|(header, sample_rate, unit, samples)| VibrationBatch {
            header,
            sample_rate,
            unit,
            samples,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, ..ProptestConfig::default() })]

    #[test]
    fn vibration_batches_round_trip_and_survive_mutation(
        batch in vibration_batch(),
        flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..8),
        cut in any::<prop::sample::Index>(),
    ) {
        let bytes = encode(&batch);
        let back: Option<VibrationBatch> = decode(&bytes, RepresentationIdentifier::CDR_LE);
        prop_assert_eq!(back.as_ref(), Some(&batch));
        let mut mutated = bytes.clone();
        for (at, value) in &flips {
            let i = at.index(mutated.len());
            mutated[i] ^= value;
        }
        let truncated = &bytes[..cut.index(bytes.len() + 1)];
        for input in [&mutated[..], truncated] {
            for enc in ENCODINGS {
                if let Some(m) = decode::<VibrationBatch>(input, enc) {
                    monitor_accepts_or_refuses(&m);
                }
            }
        }
    }

    #[test]
    fn random_bytes_never_panic_any_subscribed_decoder(
        bytes in prop::collection::vec(any::<u8>(), 0..512),
    ) {
        for enc in ENCODINGS {
            if let Some(m) = decode::<VibrationBatch>(&bytes, enc) {
                monitor_accepts_or_refuses(&m);
            }
            if let Some(s) = decode::<ShaftSpeed>(&bytes, enc) {
                let _ = SpeedFilter::default().check(s.rpm, SpeedUnit::Rpm, &SpeedLimits::default());
            }
            if let Some(f) = decode::<Float64>(&bytes, enc) {
                let _ = SpeedFilter::default().check(f.data, SpeedUnit::RadPerS, &SpeedLimits::default());
            }
            if let Some(imu) = decode::<Imu>(&bytes, enc) {
                let mut batcher = ImuBatcher::default();
                let t = imu.header.stamp.to_seconds();
                for k in 0..20 {
                    let z = imu.linear_acceleration.z;
                    if let Some(b) = batcher.push(t + k as f64 * 1e-3, z, 16) {
                        let _ = check_assembled_batch(b.stamp_s, b.rate_hz, b.samples, &BatchLimits::default());
                    }
                }
            }
        }
    }

    #[test]
    fn speed_and_imu_messages_round_trip(
        h in header(),
        rpm in any::<f64>(),
        xyz in (finite(), finite(), finite()),
    ) {
        let s = ShaftSpeed { header: h.clone(), rpm };
        let back: ShaftSpeed = decode(&encode(&s), RepresentationIdentifier::CDR_LE).unwrap();
        prop_assert_eq!(back.rpm.to_bits(), rpm.to_bits());
        let imu = Imu {
            header: h,
            linear_acceleration: Vector3 { x: xyz.0, y: xyz.1, z: xyz.2 },
            ..Imu::default()
        };
        let back: Imu = decode(&encode(&imu), RepresentationIdentifier::CDR_LE).unwrap();
        prop_assert_eq!(back, imu);
        // a speed message of any value: refused or accepted, never a panic or a bad value
        if let Ok(a) = SpeedFilter::default().check(rpm, SpeedUnit::Rpm, &SpeedLimits::default()) {
            prop_assert!(a.rpm.is_finite() && a.rpm >= 0.0);
        }
    }

    #[test]
    fn parameter_files_of_random_text_never_panic(text in "(?s).{0,400}") {
        let _ = parse_params_yaml(&text, "/test/bearing_monitor");
    }

    #[test]
    fn parameter_files_of_yaml_like_text_never_panic(
        lines in prop::collection::vec(
            (0usize..4, prop_oneof![
                Just("/**:".to_string()),
                Just("bearing_monitor:".to_string()),
                Just("ros__parameters:".to_string()),
                Just("test:".to_string()),
                "[a-z_]{1,10}: (-?[0-9]{1,4}(\\.[0-9]{0,3})?|true|no|~|\"[a-z]{0,5}\"|\\[[0-9., a-z]{0,12}\\]|\\{\\}|&a|\\*a|!!binary aGk=)",
                "- [a-z0-9.]{0,6}",
                "[a-z_:{}\\[\\],&*!|>-]{0,12}",
            ]),
            0..16,
        ),
    ) {
        let text: String = lines
            .iter()
            .map(|(indent, l)| format!("{}{l}\n", "  ".repeat(*indent)))
            .collect();
        let _ = parse_params_yaml(&text, "/test/bearing_monitor");
        let _ = parse_params_yaml(&text, "/bearing_monitor");
    }

    #[test]
    fn ros_args_of_any_tokens_never_panic(
        tokens in prop::collection::vec(
            prop_oneof![
                Just("--ros-args".to_string()),
                Just("--".to_string()),
                Just("-p".to_string()),
                Just("-r".to_string()),
                Just("--params-file".to_string()),
                Just("--log-level".to_string()),
                Just("--remap".to_string()),
                Just("--param".to_string()),
                "[a-z_/~.]{0,8}:=[a-z0-9_/.\\[\\], -]{0,10}",
                "__(ns|node|name|log_level):=[a-z/]{0,6}",
                ".{0,12}",
            ],
            0..12,
        ),
    ) {
        if let Ok(parsed) = parse_ros_args(tokens) {
            for (name, _) in &parsed.ros.parameters {
                prop_assert!(!name.is_empty());
            }
        }
    }
}
