//! The monitor's long block: on a stationary signal the verdict and its figures
//! (confidence, severity) come from `analyze()` on the channel's newest 10 s, the call
//! `bearing diagnose` makes on a record. (The block's schedule and its restarts on a
//! speed change: the unit tests of src/monitor/long_block.rs.)

use bearing_monitor::bearing::{fault_frequencies, Catalog};
use bearing_monitor::cli::evaluate_monitor::{play, report_time_s, Spoil};
use bearing_monitor::cli::replay::settings_of;
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Unit};
use bearing_monitor::dsp::synthetic::{sum, white_noise, ImpulseTrain};
use bearing_monitor::ros::messages::builtin_interfaces::Time;

const FS: f64 = 12_000.0;
const RPM: f64 = 1797.0;

/// An outer-race-like impulse train at BPFO (0.5 % jitter) in white noise [g].
fn outer_race(seconds: f64) -> Vec<f64> {
    let bearing = Catalog::builtin().get("SKF-6205").unwrap();
    let bpfo = fault_frequencies(bearing, RPM / 60.0).bpfo_hz;
    let n = (seconds * FS) as usize;
    let ring = ImpulseTrain {
        rate_hz: bpfo,
        resonance_hz: 3000.0,
        damping: 0.05,
        amplitude: 1.5,
        jitter: 0.005,
        seed: 4,
    }
    .samples(n, FS);
    sum(&[&ring, &white_noise(n, 0.3, 9)])
}

#[test]
fn the_verdict_in_force_is_the_diagnosis_of_the_newest_long_block() {
    let x = outer_race(21.0);
    let params = [
        "bearing:=SKF-6205".to_string(),
        "use_model:=false".to_string(),
    ];
    let settings = settings_of(None, &params).unwrap();
    let (reports, core) = play(&x, FS, "g", RPM, 1, &settings, Spoil::Clean).unwrap();
    // what the monitor holds: the samples as the messages carry them (f32), in m/s^2
    let held: Vec<f64> = x.iter().map(|&v| f64::from(v as f32) * 9.80665).collect();
    let bearing = Catalog::builtin().get("SKF-6205").unwrap();
    let config = AnalysisConfig::default();
    // the diagnoses of every full 10 s block ending at a hop
    let blocks: Vec<(f64, f64, &'static str)> = reports
        .iter()
        .map(report_time_s)
        .filter(|&t| t >= 17.5)
        .map(|t| {
            let end = (t * FS).round() as usize + 1;
            let block = &held[end - (10.0 * FS) as usize..end];
            let d = analyze(
                block,
                FS,
                Unit::MetersPerSecondSquared,
                RPM / 60.0,
                bearing,
                &config,
                None,
            )
            .unwrap();
            (t, d.confidence, d.fault.name())
        })
        .collect();
    assert!(blocks.iter().all(|b| b.2 == "outer_race"), "{blocks:?}");
    // from the first full block diagnosed on (18 s: 2, 4, 8 s, then every 10 s), every
    // report's confidence is that of a 10 s block's diagnosis at or before it
    let late: Vec<_> = reports.iter().filter(|m| report_time_s(m) > 18.5).collect();
    assert!(late.len() >= 4, "{} reports after 18.5 s", late.len());
    for m in late {
        let t = report_time_s(m);
        assert_eq!(m.fault, "outer_race", "at {t:.2} s");
        let same = blocks
            .iter()
            .any(|b| b.0 <= t + 1e-9 && (b.1 - m.confidence).abs() < 1e-9);
        assert!(
            same,
            "at {t:.2} s: confidence {} is no 10 s block's diagnosis {blocks:?}",
            m.confidence
        );
        // no model, no severity estimate: not known, NaN (never a stand-in 0)
        assert!(m.equivalent_defect_um.is_nan());
    }
    let d = core.diagnostics("m", Time::default(), 1_700_000_021.0);
    let value = |key: &str| {
        d.status[0]
            .values
            .iter()
            .find(|kv| kv.key == key)
            .map(|kv| kv.value.clone())
    };
    assert_eq!(value("long_block_fault").as_deref(), Some("outer_race"));
    assert_eq!(value("long_block_s").as_deref(), Some("10.0"));
}
