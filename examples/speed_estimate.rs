//! The speed estimated from the vibration on the CWRU recordings, whole records and
//! 1 s windows (the monitor's), against the speed stored in each file: prints the error
//! per record and its distribution, and the time per estimate; then the simulated
//! run-up of issue 14 (600 -> 1800 r/min in 10 s, 20 um inner-race defect), tracked on
//! 1 s windows every 0.25 s from its starting speed: the error distribution along it.
//!
//!     cargo run --release --example speed_estimate [-- DATA_DIR [FILE_FILTER]]
//!
//! DATA_DIR defaults to $BEARING_DATA_DIR, else ../shared/data.

use bearing_monitor::bearing::Catalog;
use bearing_monitor::dsp::speed_estimate::SpeedTracker;
use bearing_monitor::dsp::speed_estimate::{
    estimate_shaft_speed, estimate_speed, Ridge, SpeedSearch,
};
use bearing_monitor::io::read_recording;
use bearing_monitor::ros::sim_node::params::SimSettings;
use bearing_monitor::ros::sim_node::shaft::simulate_along;
use bearing_monitor::ros::sim_node::{model_config, shaft_for};
use std::path::PathBuf;
use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let dir = args
        .next()
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("BEARING_DATA_DIR").map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("../shared/data"));
    let filter = args.next().unwrap_or_default();
    let mut files: Vec<PathBuf> = ["cwru", "cwru-fe"]
        .iter()
        .filter_map(|d| std::fs::read_dir(dir.join(d)).ok())
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .filter(|p| p.to_string_lossy().contains(&filter))
        .collect();
    files.sort();
    anyhow::ensure!(
        !files.is_empty(),
        "no CWRU .mat files under {}",
        dir.display()
    );
    let search = SpeedSearch::around(1800.0 / 60.0);
    let (mut whole, mut windows, mut seconds, mut estimates) = (vec![], vec![], 0.0, 0);
    let (mut envelope_windows, mut no_ridge) = (0usize, 0usize);
    for path in &files {
        let rec = read_recording(path)?;
        let (Some(fs), Some(truth)) = (rec.sample_rate_hz, rec.rpm) else {
            continue;
        };
        let fan_end = path.to_string_lossy().contains("Fan_End");
        for name in ["DE", "FE"] {
            let Ok(ch) = rec.channel(Some(name)) else {
                continue;
            };
            let e = estimate_shaft_speed(&ch.samples, fs, &search)?;
            let err = 100.0 * (e.shaft_hz * 60.0 - truth) / truth;
            let n = fs as usize;
            let mut errs = Vec::new();
            for block in ch.samples.chunks_exact(n) {
                let t = Instant::now();
                let w = estimate_speed(block, fs, &search);
                if w.as_ref()
                    .is_ok_and(|w| w.ridge == Ridge::EnvelopeHarmonics)
                {
                    envelope_windows += 1;
                }
                seconds += t.elapsed().as_secs_f64();
                estimates += 1;
                match w {
                    Ok(w) => errs.push(100.0 * (w.shaft_hz * 60.0 - truth) / truth),
                    Err(_) => no_ridge += 1,
                }
            }
            let worst = errs.iter().map(|e| e.abs()).fold(0.0, f64::max);
            println!(
                "{:<34} {name} file {truth:5.0} r/min: whole {:8.2} r/min ({err:+.3} %), {} clear harmonics; 1 s windows worst {worst:.3} %",
                path.file_name().unwrap_or_default().to_string_lossy(),
                e.shaft_hz * 60.0,
                e.clear_harmonics,
            );
            if (name == "FE") == fan_end {
                whole.push(err.abs());
                windows.extend(errs.iter().map(|e| e.abs()));
            }
        }
    }
    for (label, v) in [("whole records", &mut whole), ("1 s windows", &mut windows)] {
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        println!(
            "{label} ({} estimates, the record's own channel): |error| median {:.3} %, 90 % {:.3} %, 99 % {:.3} %, max {:.3} %",
            v.len(),
            q(0.5),
            q(0.9),
            q(0.99),
            q(1.0)
        );
    }
    println!(
        "1 s windows (both channels, {estimates}): {envelope_windows} read on the envelope's shaft harmonics, {no_ridge} without a ridge"
    );
    println!(
        "time per 1 s window estimate: {:.2} ms",
        1e3 * seconds / estimates.max(1) as f64
    );
    simulated_run_up()
}

/// The error distribution of the tracker along the simulated run-up.
fn simulated_run_up() -> anyhow::Result<()> {
    let fs = 25_600.0;
    let rpm_at = |t: f64| 600.0 + 120.0 * t.clamp(0.0, 10.0);
    let settings = SimSettings {
        rpm: 600.0,
        load_n: 200.0,
        defect_um: 20.0,
        noise_rms_m_s2: 0.5,
        sample_rate: fs,
        tacho_pulses_per_rev: 0,
        // as tests/common/run_up.rs: the tracker against the shaft, without cage slip
        cage_slip_jitter: 0.0,
        ..SimSettings::default()
    };
    let bearing = Catalog::builtin().get(&settings.bearing)?;
    let shaft = shaft_for(&settings)?;
    let samples: Vec<f64> = simulate_along(
        bearing,
        &model_config(&settings),
        shaft,
        (2560, 100),
        rpm_at,
    )?
    .into_iter()
    .flat_map(|(x, _)| x)
    .collect();
    let (n, hop) = (25_600, 6_400);
    let mut tracker = SpeedTracker::new(SpeedSearch::around(10.0));
    let (mut errors, mut windows) = (Vec::new(), 0);
    for start in (0..=samples.len() - n).step_by(hop) {
        let centre = (start as f64 + 0.5 * n as f64) / fs;
        windows += 1;
        if let Ok(e) = tracker.update(&samples[start..start + n], fs, centre) {
            errors.push((100.0 * (e.shaft_hz * 60.0 / rpm_at(centre) - 1.0)).abs());
        }
    }
    errors.sort_by(f64::total_cmp);
    anyhow::ensure!(!errors.is_empty(), "no estimate along the simulated run-up");
    let q = |p: f64| errors[((errors.len() - 1) as f64 * p).round() as usize];
    println!(
        "simulated run-up 600 -> 1800 r/min, 1 s windows: {} of {windows} estimated, |error| median {:.3} %, 90 % {:.3} %, max {:.3} %",
        errors.len(),
        q(0.5),
        q(0.9),
        q(1.0)
    );
    Ok(())
}
