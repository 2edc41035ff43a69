//! What a new user meets first on the command line (issue 15): errors that state the path
//! and the cause once, negative numbers that reach the range checks, a CSV time column
//! read with its rounding in mind and `--fs` overriding it, and texts that explain
//! themselves (which part drives the level, families detected vs the verdict, the
//! noise-free simulated CSV).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bearing_monitor::dsp::synthetic::{impulse_train_resonance, sum, white_noise};

const BEARING: &str = env!("CARGO_BIN_EXE_bearing");

struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        let dir = std::env::temp_dir().join(format!("first-hour-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn bearing(args: &[&str]) -> Output {
    Command::new(BEARING)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("bearing runs")
}

/// `bearing diagnose CSV --bearing SKF-6205 --rpm 1797 EXTRA...`
fn diagnose(csv: &str, extra: &[&str]) -> Output {
    let args = ["diagnose", csv, "--bearing", "SKF-6205", "--rpm", "1797"];
    bearing(&[&args[..], extra].concat())
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// An inner-race-like signal at 12 kHz, SKF-6205 at 1797 r/min (BPFI 162.19 Hz).
fn signal(n: usize, fs: f64) -> Vec<f64> {
    let noise = white_noise(n, 0.5, 7);
    let impulses = impulse_train_resonance(n, fs, 162.19, 3000.0, 0.05, 4.0);
    sum(&[&noise, &impulses])
}

/// A CSV with a time column of `decimals` decimals and an `accel [m/s^2]` column.
fn write_csv(path: &Path, fs: f64, decimals: usize, time_of: impl Fn(usize) -> f64) {
    let x = signal(24_000, fs);
    let mut out = String::from("time_s,accel [m/s^2]\n");
    for (i, v) in x.iter().enumerate() {
        out.push_str(&format!("{:.*},{v:.6}\n", decimals, time_of(i)));
    }
    std::fs::write(path, out).unwrap();
}

fn json_of(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

#[test]
fn a_missing_file_is_named_once_with_its_cause_once() {
    let tmp = TempDir::new("missing");
    let path = tmp.0.join("nope.mat");
    let path_text = path.display().to_string();
    let out = bearing(&["diagnose", &path_text, "--bearing", "SKF-6205"]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert_eq!(err.matches(&path_text).count(), 1, "{err}");
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    // a mistyped parameter file: the same
    let out = bearing(&[
        "replay",
        &tmp.0.display().to_string(),
        "--params-file",
        "params/monitr.yaml",
    ]);
    let err = text(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("params/monitr.yaml"), "{err}");
    assert!(err.matches("os error 2").count() <= 1, "{err}");
    assert!(err.matches("params/monitr.yaml").count() <= 1, "{err}");
}

#[test]
fn negative_numbers_reach_the_range_checks() {
    let tmp = TempDir::new("negative");
    let csv = tmp.0.join("x.csv");
    write_csv(&csv, 12_000.0, 9, |i| i as f64 / 12_000.0);
    let csv = csv.display().to_string();
    for rpm in [["--rpm", "-5"], ["--rpm=-5", "--no-model"]] {
        let mut args = vec!["diagnose", &csv, "--bearing", "SKF-6205"];
        args.extend(rpm);
        let out = bearing(&args);
        let err = text(&out.stderr);
        assert!(!out.status.success());
        assert!(
            err.contains("shaft speed must be a finite speed > 0 r/min, got -5"),
            "{err}"
        );
    }
}

#[test]
fn a_csv_time_column_with_6_decimals_at_12_khz_is_read() {
    let tmp = TempDir::new("decimals");
    let csv = tmp.0.join("six.csv");
    write_csv(&csv, 12_000.0, 6, |i| i as f64 / 12_000.0);
    let csv = csv.display().to_string();
    let d = json_of(&diagnose(&csv, &["--no-model", "--json"]));
    let fs = d["fs_hz"].as_f64().unwrap();
    assert!((fs - 12_000.0).abs() < 0.5, "fs {fs}");
    // a missing row is still found
    let gap = tmp.0.join("gap.csv");
    write_csv(&gap, 12_000.0, 6, |i| {
        (i + usize::from(i >= 5000)) as f64 / 12_000.0
    });
    let gap = gap.display().to_string();
    let out = diagnose(&gap, &["--no-model"]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("line 5002"),
        "{}",
        text(&out.stderr)
    );
    // --fs overrides the column, even a broken one
    let d = json_of(&diagnose(&gap, &["--fs", "12000", "--no-model", "--json"]));
    assert_eq!(d["fs_hz"].as_f64(), Some(12_000.0));
}

#[test]
fn the_text_says_why_and_keeps_families_apart_from_the_verdict() {
    let tmp = TempDir::new("text");
    let csv = tmp.0.join("ir.csv");
    write_csv(&csv, 12_000.0, 9, |i| i as f64 / 12_000.0);
    let csv = csv.display().to_string();
    let out = diagnose(&csv, &["--no-model"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("fault: inner_race"), "{stdout}");
    assert!(stdout.contains("  why: "), "{stdout}");
    assert!(stdout.contains("from the fault part"), "{stdout}");
    assert!(stdout.contains("DETECTED: the verdict"), "{stdout}");
    for line in stdout.lines().filter(|l| l.contains("DETECTED")) {
        assert!(line.contains("inner_race"), "{line}");
    }
    assert!(stdout.contains("m/s^2 (peak"), "{stdout}");
}

#[test]
fn a_noise_free_simulated_csv_says_what_it_is() {
    let tmp = TempDir::new("sim");
    let csv = tmp.0.join("h.csv").display().to_string();
    let out = bearing(&[
        "simulate",
        "--bearing",
        "SKF-6205",
        "--rpm",
        "1797",
        "--defect-um",
        "0",
        "--duration-s",
        "0.5",
        "--csv",
        &csv,
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("noise-free model output"));
    let out = diagnose(&csv, &["--channel", "accel_y_m_s2", "--no-model"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("file says: bearing simulate: noise-free model output"),
        "{stdout}"
    );
    if !stdout.contains("fault: none") {
        assert!(
            stdout.contains("is the model's physics, not a plant's fault"),
            "{stdout}"
        );
    }
}
