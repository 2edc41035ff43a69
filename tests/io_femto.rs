//! The FEMTO / PRONOSTIA folder reader on folders the test writes itself: both
//! separators, exponents like `e+005`, a wrong clock, a missing file, files sorted by
//! number, broken files named in the error. No recordings needed.

mod common;

use bearing_monitor::io::femto::{clock_disagreements, FemtoFolder, FEMTO_SNAPSHOT_SPACING_S};
use common::TempDir;
use std::path::Path;

/// One snapshot of `rows` rows stamped at `clock_s` (seconds of the day), the
/// horizontal axis `value` and the vertical `-value`.
fn snapshot(clock_s: f64, rows: usize, value: f64, sep: char, exponent_digits: usize) -> String {
    let mut out = String::new();
    for r in 0..rows {
        let t = clock_s + r as f64 / 25_600.0;
        let (h, m, s) = (
            (t / 3600.0).floor(),
            ((t % 3600.0) / 60.0).floor(),
            (t % 60.0).floor(),
        );
        let us = (t.fract() * 1e6).round();
        let us = if exponent_digits == 3 {
            // 1.9691e+005, as the other bearings' files have it
            let e = format!("{us:.4e}");
            let (mant, exp) = e.split_once('e').unwrap();
            format!("{mant}e+{:03}", exp.parse::<i32>().unwrap())
        } else {
            format!("{us:.4e}")
        };
        out.push_str(&format!(
            "{h}{sep}{m}{sep}{s}{sep}{us}{sep}{value}{sep}{}\n",
            -value
        ));
    }
    out
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn both_separators_exponents_and_a_wrong_clock_read_in_file_order() {
    let tmp = TempDir::new("femto");
    let t0 = 9.0 * 3600.0;
    write(&tmp.0, "acc_00001.csv", &snapshot(t0, 2560, 0.5, ',', 2));
    write(
        &tmp.0,
        "acc_00002.csv",
        &snapshot(t0 + 10.0, 2560, 0.25, ';', 3),
    );
    // a wrong clock: an hour off
    write(
        &tmp.0,
        "acc_00003.csv",
        &snapshot(t0 + 3620.0, 2560, 1.0, ';', 3),
    );
    write(
        &tmp.0,
        "acc_00004.csv",
        &snapshot(t0 + 30.0, 2560, 2.0, ',', 2),
    );
    // a gap: 5 is lost; 10 sorts after 6 by number, not by name
    write(
        &tmp.0,
        "acc_00006.csv",
        &snapshot(t0 + 50.0, 2560, 3.0, ',', 2),
    );
    write(
        &tmp.0,
        "acc_10.csv",
        &snapshot(t0 + 90.0, 2560, 4.0, ',', 2),
    );
    write(&tmp.0, "temp_00001.csv", "not a snapshot");
    let folder = FemtoFolder::open(&tmp.0).unwrap();
    let numbers: Vec<u64> = folder.files.iter().map(|f| f.0).collect();
    assert_eq!(numbers, [1, 2, 3, 4, 6, 10]);
    assert_eq!(folder.missing_numbers(), 4);
    let snaps: Vec<_> = (0..folder.files.len())
        .map(|k| folder.read(k).unwrap())
        .collect();
    assert_eq!(snaps[1].horizontal_g.len(), 2560);
    assert_eq!(snaps[1].horizontal_g[0], 0.25);
    assert_eq!(snaps[1].vertical_g[10], -0.25);
    assert!((snaps[1].clock_s.unwrap() - (t0 + 10.0)).abs() < 1e-3);
    // the nominal time follows the numbers, whatever the clock says
    assert_eq!(folder.nominal_t_s(2), 2.0 * FEMTO_SNAPSHOT_SPACING_S);
    assert_eq!(folder.nominal_t_s(4), 5.0 * FEMTO_SNAPSHOT_SPACING_S);
    assert_eq!(folder.nominal_t_s(5), 9.0 * FEMTO_SNAPSHOT_SPACING_S);
    let clocks: Vec<_> = snaps.iter().map(|s| (s.number, s.clock_s)).collect();
    // the steps into and out of snapshot 3
    assert_eq!(clock_disagreements(&clocks), 2);
}

#[test]
fn broken_folders_and_files_are_errors_that_name_them() {
    let tmp = TempDir::new("femto-bad");
    let e = FemtoFolder::open(&tmp.0).unwrap_err().to_string();
    assert!(e.contains("no acc_NNNNN.csv"), "{e}");
    assert!(FemtoFolder::open(&tmp.0.join("absent")).is_err());
    write(&tmp.0, "acc_00001.csv", &snapshot(0.0, 100, 0.5, ',', 2));
    write(&tmp.0, "acc_00002.csv", "1,2,3,4,0.5\n");
    write(&tmp.0, "acc_002.csv", &snapshot(0.0, 100, 0.5, ',', 2));
    let e = FemtoFolder::open(&tmp.0).unwrap_err().to_string();
    assert!(e.contains("appears twice"), "{e}");
    std::fs::remove_file(tmp.0.join("acc_002.csv")).unwrap();
    let folder = FemtoFolder::open(&tmp.0).unwrap();
    let e = folder.read(1).unwrap_err().to_string();
    assert!(e.contains("acc_00002.csv") && e.contains("line 1"), "{e}");
    assert!(folder.read(7).is_err());
}
