//! The speed estimated from the vibration on the CWRU recordings, whole records and
//! 1 s windows (the monitor's), against the speed stored in each file: prints the error
//! per record and its distribution, and the time per estimate.
//!
//!     cargo run --release --example speed_estimate [-- DATA_DIR [FILE_FILTER]]
//!
//! DATA_DIR defaults to $BEARING_DATA_DIR, else ../shared/data.

use bearing_monitor::dsp::speed_estimate::{estimate_shaft_speed, SpeedSearch};
use bearing_monitor::io::read_recording;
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
                let w = estimate_shaft_speed(block, fs, &search);
                seconds += t.elapsed().as_secs_f64();
                estimates += 1;
                errs.push(w.map_or(f64::NAN, |w| 100.0 * (w.shaft_hz * 60.0 - truth) / truth));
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
        "time per 1 s window estimate: {:.2} ms",
        1e3 * seconds / estimates.max(1) as f64
    );
    Ok(())
}
