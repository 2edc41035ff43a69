use super::*;
use crate::monitor::settings::DEFAULT_TREND_DB;

#[test]
fn defaults_pass_and_bad_values_are_refused_with_a_reason() {
    for (name, value) in declared() {
        assert_eq!(validate(name, &value), Ok(()), "{name}");
    }
    let e = validate("hop_s", &ParameterValue::Double(0.0)).unwrap_err();
    assert!(e.contains("hop_s"), "{e}");
    assert!(validate("bearing", &ParameterValue::String("NOPE-1".into())).is_err());
    assert!(validate("speed_unit", &ParameterValue::String("deg".into())).is_err());
    let mut s = MonitorSettings::default();
    assert_eq!(s.bearing, "SKF-6205");
    s.apply("speed_unit", &ParameterValue::String("Hz".into()));
    let custom = resolve_bearing("SKF-6205", &[9.0, 7.94e-3, 39.04e-3, 0.0]).unwrap();
    assert_eq!(custom.balls, 9);
    assert!(resolve_bearing("SKF-6205", &[9.0, 7.94e-3]).is_err());
    assert!(resolve_bearing("SKF-6205", &[9.5, 7.94e-3, 39.04e-3, 0.0]).is_err());
    assert!(resolve_bearing("SKF-6205", &[9.0, 50e-3, 39.04e-3, 0.0]).is_err());
    assert_eq!(s.speed_unit, SpeedUnit::Hz);
}

#[test]
fn every_parameter_with_an_invalid_value_has_a_refusal() {
    use ParameterValue::{DoubleArray, Integer, String as Str};
    let d = ParameterValue::Double;
    let refused: Vec<(&str, ParameterValue)> = vec![
        ("bearing", Str("NOPE-1".into())),
        ("bearing_geometry", DoubleArray(vec![9.0])),
        ("window_s", d(0.0)),
        ("window_max_s", d(61.0)),
        ("hop_s", d(-1.0)),
        ("vibration_input", Str("can_bus".into())),
        ("imu_axis", Str("w".into())),
        ("imu_batch_size", Integer(1)),
        ("speed_input", Str("encoder".into())),
        ("speed_unit", Str("deg/s".into())),
        ("speed_joint", Str("motor\n".into())),
        ("nominal_rpm", d(-1.0)),
        ("speed_search_fraction", d(0.5)),
        ("order_tracking", Str("sometimes".into())),
        ("order_tracking_speed_change", d(0.0)),
        ("load_n", d(f64::NAN)),
        ("model_speed_bin_rpm", d(0.0)),
        ("model_load_bin_n", d(-5.0)),
        ("diagnostics_rate_hz", d(1e6)),
        ("stale_timeout_s", d(f64::INFINITY)),
        ("spectrum_max_bins", Integer(1 << 20)),
        ("max_batch_samples", Integer(0)),
        ("max_channels", Integer(0)),
        ("input_queue_depth", Integer(-3)),
        ("evidence_time_s", d(-1.0)),
        ("evidence_speed_jump", d(0.5)),
        ("evidence_load_jump", d(0.0)),
        ("long_block_s", d(-1.0)),
        ("long_block_interval_s", d(0.0)),
        ("alarm_raise_hops", Integer(0)),
        ("alarm_clear_hops", Integer(5000)),
        ("warn_defect_um", d(0.0)),
        ("analysis_threads", Integer(-1)),
        ("trend_interval_s", d(0.0)),
        ("trend_db", Str("trends\n.sqlite".into())),
        ("trend_failure_peak_g", d(-20.0)),
        ("trend_prior_life_s", d(1.0)),
    ];
    for (name, value) in &refused {
        let reason = validate(name, value).expect_err(name);
        let named = reason.contains(name) || (*name == "bearing" && reason.contains("NOPE-1"));
        assert!(named, "{name}: the reason does not name it: {reason}");
    }
    // booleans have no invalid value (a wrong type is refused by NodeSetup); every
    // other parameter must be in the table above
    for (name, value) in declared() {
        let covered = refused.iter().any(|(n, _)| *n == name);
        assert!(
            covered || matches!(value, ParameterValue::Boolean(_)),
            "{name} has no refusal test"
        );
    }
}

#[test]
fn the_trend_store_defaults_under_ros_home() {
    let s = MonitorSettings::default();
    assert_eq!(s.trend_db, DEFAULT_TREND_DB);
    assert_eq!(trend_db_path(""), None);
    assert_eq!(
        trend_db_path("/var/lib/x.sqlite").as_deref(),
        Some(std::path::Path::new("/var/lib/x.sqlite"))
    );
    // $ROS_HOME or ~/.ros: the path ends the same way, absolute when HOME is
    let p = trend_db_path(DEFAULT_TREND_DB).unwrap();
    assert!(p.ends_with("bearing_monitor/trends.sqlite"), "{p:?}");
    assert!(!p.to_string_lossy().contains('$'), "{p:?}");
    assert!(crate::trend::TrendEngine::new(s.trend()).is_ok());
}

/// The declared defaults are the settings' defaults: applied to settings that differ in
/// every field, they give `MonitorSettings::default()` back (the two names written out,
/// `imu_axis` and `speed_unit`, included).
#[test]
fn the_declared_defaults_are_the_settings_defaults() {
    let mut s = MonitorSettings {
        bearing: "SKF-6203".into(),
        bearing_geometry: vec![9.0, 7.94e-3, 39.04e-3, 0.0],
        window_s: 3.0,
        window_max_s: 4.0,
        hop_s: 0.25,
        reliable: true,
        vibration_input: "imu".into(),
        imu_axis: ImuAxis::X,
        imu_batch_size: 17,
        speed_input: "tacho".into(),
        speed_unit: SpeedUnit::Hz,
        speed_joint: "motor".into(),
        nominal_rpm: 1.0,
        speed_search_fraction: 0.2,
        order_tracking: "off".into(),
        order_tracking_speed_change: 0.5,
        load_n: 1.0,
        use_model: false,
        model_speed_bin_rpm: 1.0,
        model_load_bin_n: 1.0,
        diagnostics_rate_hz: 2.0,
        stale_timeout_s: 3.0,
        spectrum_max_bins: 65,
        publish_spectrum: false,
        max_batch_samples: 17,
        max_channels: 2,
        input_queue_depth: 2,
        evidence_time_s: 1.0,
        evidence_speed_jump: 0.1,
        evidence_load_jump: 0.1,
        long_block_s: 1.0,
        long_block_interval_s: 1.0,
        alarm_raise_hops: 1,
        alarm_clear_hops: 1,
        warn_defect_um: 1.0,
        analysis_threads: 1,
        lifecycle: true,
        trend_interval_s: 1.0,
        trend_db: String::new(),
        trend_failure_peak_g: 1.0,
        trend_prior_life_s: 100.0,
    };
    for (name, value) in declared() {
        s.apply(name, &value);
    }
    assert_eq!(s, MonitorSettings::default());
}
