//! Speed from the vibration alone against the speed stored in every CWRU record of the
//! data folder (drive end cwru/ and fan end cwru-fe/): within 0.5 % of `X<nnn>RPM`,
//! searched +-15 % around a 1800 r/min nameplate with 50 and 60 Hz mains excluded.
//! Needs the data folder (BEARING_DATA_DIR).
//!
//! One record's stored speed contradicts its own load: 12k_Fan_End_IR007_1_279 (1 HP)
//! stores 1732 r/min, the 3 HP speed; both its accelerometers (drive end and fan end,
//! 6-7 clear shaft harmonics each) turn at 1774 r/min, the speed of the other 1 HP
//! records. For it the estimate is held to the median stored speed of the records at the
//! same load instead, and the test says so.

mod common;

use bearing_monitor::dsp::speed_estimate::{estimate_shaft_speed, SpeedSearch};
use bearing_monitor::io::read_recording;

const NAMEPLATE_RPM: f64 = 1800.0;

const STORED_SPEED_CONTRADICTS_LOAD: [&str; 1] = ["cwru-fe/12k_Fan_End_IR007_1_279.mat"];

/// Median `rpm_in_file` of the other fan-end records at the load of `path` (the load is
/// the second-last `_` field of a CWRU name: `12k_Fan_End_IR007_1_279` -> 1 HP).
fn same_load_median_rpm(path: &str) -> f64 {
    let load = |p: &str| p.rsplit('_').nth(1).map(str::to_string);
    let mut speeds: Vec<f64> = common::manifest()
        .into_iter()
        .filter(|e| e.path.starts_with("cwru-fe/") && e.path != path && load(&e.path) == load(path))
        .map(|e| e.rpm_in_file)
        .collect();
    assert!(speeds.len() >= 5, "too few records at the load of {path}");
    speeds.sort_by(f64::total_cmp);
    speeds[speeds.len() / 2]
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn speed_estimate_is_within_half_a_percent_on_every_cwru_record() {
    let mut errors = Vec::new();
    let mut failures = Vec::new();
    for entry in common::manifest()
        .into_iter()
        .filter(|e| e.path.starts_with("cwru/") || e.path.starts_with("cwru-fe/"))
    {
        let rec = read_recording(common::recording_path(&entry.path)).unwrap();
        let fs = rec.sample_rate_hz.expect("CWRU rate from the file name");
        let truth_rpm = rec.rpm.expect("CWRU files store X<nnn>RPM");
        // the accelerometer the record is about: fan end for cwru-fe/, else drive end
        let channel = if entry.path.starts_with("cwru-fe/") {
            "FE"
        } else {
            "DE"
        };
        let ch = rec.channel(Some(channel)).unwrap();
        let search = SpeedSearch::around(NAMEPLATE_RPM / 60.0);
        let rpm = match estimate_shaft_speed(&ch.samples, fs, &search) {
            Ok(e) => e.shaft_hz * 60.0,
            Err(e) => {
                failures.push(format!("{}: {e}", entry.path));
                continue;
            }
        };
        let truth_rpm = if STORED_SPEED_CONTRADICTS_LOAD.contains(&entry.path.as_str()) {
            let same_load = same_load_median_rpm(&entry.path);
            eprintln!(
                "NOTE {}: stored {truth_rpm} r/min contradicts its load; checked against the \
                 median stored speed at that load, {same_load} r/min",
                entry.path
            );
            same_load
        } else {
            truth_rpm
        };
        let err = (rpm - truth_rpm) / truth_rpm;
        eprintln!(
            "{:<40} {channel} file {truth_rpm:6.0} r/min, estimate {rpm:8.2} r/min, error {:+.3} %",
            entry.path,
            100.0 * err
        );
        if err.abs() > 0.005 {
            failures.push(format!("{}: {rpm:.1} vs {truth_rpm} r/min", entry.path));
        }
        errors.push(err.abs());
    }
    assert!(
        errors.len() + failures.len() >= 40,
        "too few CWRU records found"
    );
    errors.sort_by(f64::total_cmp);
    let pct = |q: f64| 100.0 * errors[((errors.len() - 1) as f64 * q).round() as usize];
    eprintln!(
        "{} records: |error| median {:.3} %, 90 % {:.3} %, max {:.3} %",
        errors.len(),
        pct(0.5),
        pct(0.9),
        pct(1.0)
    );
    assert!(failures.is_empty(), "beyond 0.5 %: {failures:#?}");
}
