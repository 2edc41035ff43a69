//! `bearing trend` on FEMTO / PRONOSTIA runs to failure.
//!
//! - On a folder the test writes (noise whose level grows at the end): the JSON lines
//!   the issue specifies, and that the stages and the RUL come out. No recordings needed.
//! - The prognosis scoreboard over the shared bearings (../shared/data/femto): the
//!   measured figures held as floors (docs/trends.md). Needs the recordings: run with
//!   `BEARING_DATA_DIR=/work/shared/data cargo test --test integration trend_femto:: -- --include-ignored`.

mod common;

use bearing_monitor::cli::trend::{point_line, summary_line, trend_folder, Axis};
use bearing_monitor::cli::trend_score::score_folders;
use bearing_monitor::dsp::synthetic::white_noise;
use common::TempDir;

/// A synthetic life of `n` snapshots of 2560 rows: white noise of 0.3 g, growing
/// exponentially over the last fifth to about 10 g RMS.
fn write_life(dir: &std::path::Path, n: usize) {
    for k in 0..n {
        let late = k as f64 - 0.8 * n as f64;
        let gain = if late > 0.0 {
            (late * 3.5 / (0.2 * n as f64)).exp()
        } else {
            1.0
        };
        let h = white_noise(2560, 0.3 * gain, k as u64);
        let v = white_noise(2560, 0.3 * gain, 10_000 + k as u64);
        let mut text = String::with_capacity(2560 * 40);
        for (i, (a, b)) in h.iter().zip(&v).enumerate() {
            text.push_str(&format!(
                "9,0,{},{}e+000,{a:.4},{b:.4}\n",
                k * 10 % 60,
                i * 39
            ));
        }
        std::fs::write(dir.join(format!("acc_{:05}.csv", k + 1)), text).unwrap();
    }
}

#[test]
fn json_lines_have_the_issues_fields_and_a_growing_life_ends_in_danger() {
    let tmp = TempDir::new("trend-life");
    write_life(&tmp.0, 300);
    let run = trend_folder(&tmp.0, "PRONOSTIA", 1800.0, Axis::Both, 20.0, 2, false).unwrap();
    assert_eq!(run.points.len(), 300);
    let line = serde_json::to_string(&point_line(&run.points[0])).unwrap();
    // the issue's fields, in its order
    let expected = [
        "t_s",
        "health_index",
        "alarm",
        "rul_s",
        "rul_low_s",
        "rul_high_s",
    ];
    let at: Vec<usize> = expected
        .iter()
        .map(|k| {
            line.find(&format!("\"{k}\":"))
                .unwrap_or_else(|| panic!("{k} in {line}"))
        })
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{line}");
    let first: serde_json::Value = serde_json::from_str(&line).unwrap();
    assert_eq!(first.as_object().unwrap().len(), expected.len());
    assert_eq!(first["t_s"], 0.0);
    assert!(
        first["health_index"].is_null(),
        "no baseline at the first snapshot"
    );
    assert_eq!(first["alarm"], "ok");
    let summary: serde_json::Value =
        serde_json::from_str(&serde_json::to_string(&summary_line(&run.points)).unwrap()).unwrap();
    let s = &summary["summary"];
    assert_eq!(s["snapshots"], 300);
    assert_eq!(s["end_s"], 2990.0);
    let danger = s["first_danger_s"].as_f64().expect("danger before the end");
    let alert = s["first_alert_s"].as_f64().expect("alert before the end");
    assert!(
        alert >= 0.8 * 2990.0 && danger >= alert && danger < 2990.0,
        "{s}"
    );
    assert!(s["rul_s"].as_f64().is_some());
}

/// `bearing trend DIR --json`'s first point and summary (`--prior-life-s` when given).
fn cli_run(
    dir: &std::path::Path,
    prior_life_s: Option<&str>,
) -> (serde_json::Value, serde_json::Value) {
    let mut args = vec!["trend", dir.to_str().unwrap(), "--rpm", "1800", "--json"];
    if let Some(life) = prior_life_s {
        args.extend(["--prior-life-s", life]);
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_bearing"))
        .args(&args)
        .output()
        .expect("bearing runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (
        lines[lines.len() / 2].clone(),
        lines[lines.len() - 1].clone(),
    )
}

#[test]
fn the_prior_life_given_sets_the_rul_while_nothing_degrades() {
    let tmp = TempDir::new("trend-prior-life");
    write_life(&tmp.0, 120);
    // mid-life (flat: the growth starts at 80 %), the RUL is the population's
    let (default_mid, _) = cli_run(&tmp.0, None);
    let (long_mid, long_summary) = cli_run(&tmp.0, Some("100000"));
    let (short_rul, long_rul) = (
        default_mid["rul_s"].as_f64().expect("a RUL"),
        long_mid["rul_s"].as_f64().expect("a RUL"),
    );
    assert!(
        long_rul > 5.0 * short_rul && long_rul > 50_000.0,
        "default {default_mid}, --prior-life-s 100000 {long_mid}"
    );
    assert_eq!(long_summary["summary"]["snapshots"], 120);
    // a life that is no life is refused, saying why
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_bearing"))
        .args([
            "trend",
            tmp.0.to_str().unwrap(),
            "--rpm",
            "1800",
            "--prior-life-s",
            "0",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--prior-life-s"));
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn the_shared_femto_lives_hold_their_floors() {
    let root = common::data_dir().join("femto/Learning_set");
    let dirs: Vec<_> = ["Bearing1_2", "Bearing2_2", "Bearing3_1"]
        .iter()
        .map(|b| root.join(b))
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let board = score_folders(&dirs, "PRONOSTIA", None, Axis::Both, 20.0, threads)
        .unwrap_or_else(|e| panic!("{e:#}"));
    for l in &board.lives {
        eprintln!(
            "{}: alert lead {:?} s, danger lead {:?} s, alert/danger in first half {}/{}, cut accuracy {:.3}",
            l.name, l.alert_lead_s, l.danger_lead_s, l.alert_in_first_half, l.danger_in_first_half, l.mean_cut_accuracy
        );
    }
    let f = &board.figures;
    assert_eq!(f.lives, 3);
    assert_eq!(
        f.danger_before_end, 3,
        "danger before the end on every life"
    );
    assert_eq!(
        f.danger_in_first_half, 0,
        "danger in the first half of a life"
    );
    // measured floors (docs/trends.md): lives with danger >= 10 min before the end,
    // the mean challenge accuracy over the 18 cuts
    assert!(f.danger_10_min_before_end >= 2, "{f:?}");
    assert!(f.mean_cut_accuracy >= 0.39, "{f:?}");
    // per bearing: (alert lead, danger lead) floors [s], measured 920/920, 6060/3790, 140/140
    // (Bearing1_2's danger from the sustained departure at the age failures are due)
    for (name, alert, danger) in [
        ("Bearing1_2", 880.0, 880.0),
        ("Bearing2_2", 6000.0, 3600.0),
        ("Bearing3_1", 120.0, 120.0),
    ] {
        let l = board.lives.iter().find(|l| l.name == name).unwrap();
        assert!(
            l.alert_lead_s.is_some_and(|s| s >= alert),
            "{name}: alert lead {:?} < {alert}",
            l.alert_lead_s
        );
        assert!(
            l.danger_lead_s.is_some_and(|s| s >= danger),
            "{name}: danger lead {:?} < {danger}",
            l.danger_lead_s
        );
    }
    // only Bearing2_2's mid-life rise (RMS x 3 from a third of its life) alerts in the first half
    assert!(f.alert_in_first_half <= 1, "{f:?}");
    // per bearing: the mean cut accuracy, measured 0.464, 0.379, 0.389
    for (name, accuracy) in [
        ("Bearing1_2", 0.44),
        ("Bearing2_2", 0.35),
        ("Bearing3_1", 0.36),
    ] {
        let l = board.lives.iter().find(|l| l.name == name).unwrap();
        assert!(
            l.mean_cut_accuracy >= accuracy,
            "{name}: cut accuracy {:.3} < {accuracy}",
            l.mean_cut_accuracy
        );
    }
}
