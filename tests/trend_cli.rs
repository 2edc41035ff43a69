//! `bearing trend --db FILE` (what a monitor stored: JSON lines, CSV, one plot per
//! channel) and `bearing trend --bag BAG` (the monitor's trend from a recorded
//! accelerometer topic). No recordings needed: the store is written through the library
//! as the node writes it, the bag by `bearing bag write --sim`.

mod common;

use bearing_monitor::io::trend_store::TrendStore;
use bearing_monitor::trend::{Indicators, TrendEngine, TrendSettings};
use common::TempDir;
use std::process::Command;

const BEARING: &str = env!("CARGO_BIN_EXE_bearing");

fn indicators(k: usize, gain: f64) -> Indicators {
    let w = gain * (1.0 + 0.03 * ((k * 7919) % 13) as f64 / 13.0);
    Indicators {
        rms_m_s2: 3.0 * w,
        peak_m_s2: 10.0 * w,
        block_peak_m_s2: 8.0 * w,
        crest_factor: 2.7,
        kurtosis: 3.0,
        velocity_rms_m_s: 1e-3 * w,
        high_frequency_rms_m_s2: w,
        demodulation_rms_m_s2: 0.5 * w,
        family_lines_m2_s4: None,
    }
}

fn run(args: &[&str]) -> (String, String) {
    let out = Command::new(BEARING)
        .args(args)
        .output()
        .expect("bearing runs");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    );
    assert!(out.status.success(), "bearing {args:?}: {stderr}");
    (stdout, stderr)
}

#[test]
fn a_store_prints_exports_and_plots_per_channel() {
    let tmp = TempDir::new("trend-cli-db");
    let db = tmp.0.join("trends.sqlite");
    let mut store = TrendStore::open(&db).unwrap();
    // two channels of a node in /line1: 300 healthy points, then 100 at 3 x the levels
    for (channel, n) in [("/line1/de_accel", 400usize), ("/line1/fe_accel", 50)] {
        let mut e = TrendEngine::new(TrendSettings::new(10.0, 196.133)).unwrap();
        for k in 0..n {
            let gain = if k < 300 { 1.0 } else { 3.0 };
            let p = e.push(k as f64 * 10.0, &indicators(k, gain)).unwrap();
            store
                .append_at(channel, Some(1.7e9), &p, e.state())
                .unwrap();
        }
    }
    drop(store);
    let (csv, png) = (tmp.0.join("t.csv"), tmp.0.join("t.png"));
    let args = [
        "trend",
        "--db",
        db.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ];
    let (stdout, _) = run(&[&args[..], &["--plot", png.to_str().unwrap()]].concat());
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 450);
    let last_de = &lines[399];
    assert_eq!(last_de["channel"], "/line1/de_accel");
    assert_eq!(last_de["stamp_s"], 1.7e9 + 3990.0);
    assert_ne!(last_de["alarm"], "ok", "{last_de}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().count(), 451, "header + one row per point");
    assert!(rows
        .lines()
        .next()
        .unwrap()
        .contains("demodulation_rms_m_s2"));
    for tag in ["line1_de_accel", "line1_fe_accel"] {
        let p = tmp.0.join(format!("t-{tag}.png"));
        let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(
            bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"),
            "{}",
            p.display()
        );
    }
    // not a store: an error, not a panic
    let out = Command::new(BEARING)
        .args(["trend", "--db", csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("error"));
}

#[test]
fn a_bag_gives_the_monitors_trend_of_its_windows() {
    let tmp = TempDir::new("trend-cli-bag");
    let bag = tmp.0.join("healthy");
    run(&[
        "bag",
        "write",
        "--sim",
        "--duration-s",
        "45",
        "--out",
        bag.to_str().unwrap(),
    ]);
    let png = tmp.0.join("bag.png");
    let (stdout, _) = run(&[
        "trend",
        "--bag",
        bag.to_str().unwrap(),
        "-p",
        "trend_interval_s:=1",
        "-p",
        "use_model:=false",
        "--json",
        "--plot",
        png.to_str().unwrap(),
    ]);
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let (summary, points) = lines.split_last().unwrap();
    // a point every 1 s of bag time from the first full window (1 s) on
    assert!(points.len() >= 40, "{} points", points.len());
    assert!(points.iter().all(|p| p["channel"] == "de_accel"));
    let t: Vec<f64> = points.iter().map(|p| p["t_s"].as_f64().unwrap()).collect();
    // the first hop at or after each whole interval from the first point (hops every
    // 0.5 s, on the bag's 0.04 s batches)
    assert!(
        t.iter()
            .enumerate()
            .all(|(k, t)| *t >= k as f64 && *t < k as f64 + 0.6),
        "{t:?}"
    );
    // the baseline is learned from the first 30 points; a healthy bearing stays `ok`
    assert!(points[..30].iter().all(|p| p["health_index"].is_null()));
    assert!(points[30..]
        .iter()
        .all(|p| p["health_index"].as_f64().unwrap().abs() < 4.0));
    assert!(points.iter().all(|p| p["alarm"] == "ok"));
    assert!(points.iter().all(|p| p["rul_s"].as_f64().unwrap() > 0.0));
    assert_eq!(summary["channel"], "de_accel");
    assert_eq!(summary["summary"]["snapshots"], points.len());
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
}
