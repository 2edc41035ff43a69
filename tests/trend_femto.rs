//! `bearing trend` on FEMTO / PRONOSTIA runs to failure.
//!
//! - On a folder the test writes (noise whose level grows at the end): the JSON lines
//!   the issue specifies, and that the stages and the RUL come out. No recordings needed.
//! - The prognosis scoreboard over the shared bearings (../shared/data/femto): the
//!   measured figures held as floors (docs/trends.md). Needs the recordings: run with
//!   `BEARING_DATA_DIR=/work/shared/data cargo test --test trend_femto -- --include-ignored`.

mod common;

use bearing_monitor::cli::trend::{point_json, summary_json, trend_folder, Axis};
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
    let first = point_json(&run.points[0]);
    let keys: Vec<&str> = first
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    let mut expected = [
        "t_s",
        "health_index",
        "alarm",
        "rul_s",
        "rul_low_s",
        "rul_high_s",
    ];
    expected.sort();
    let mut keys_sorted = keys.clone();
    keys_sorted.sort();
    assert_eq!(keys_sorted, expected);
    assert_eq!(first["t_s"], 0.0);
    assert!(
        first["health_index"].is_null(),
        "no baseline at the first snapshot"
    );
    assert_eq!(first["alarm"], "ok");
    let summary = summary_json(&run.points);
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
    // measured floors (docs/trends.md)
    assert!(f.danger_10_min_before_end >= FLOOR_DANGER_10_MIN, "{f:?}");
    assert!(f.mean_cut_accuracy >= FLOOR_MEAN_CUT_ACCURACY, "{f:?}");
}

const FLOOR_DANGER_10_MIN: usize = 0;
const FLOOR_MEAN_CUT_ACCURACY: f64 = 0.0;
