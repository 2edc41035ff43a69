//! The scoreboard over the labelled dev set (every row of MANIFEST.tsv, as `bearing
//! evaluate` runs it) must not fall below the figures the code reaches: a change that
//! loses records, or names a wrong family, fails here. The floors are the measured
//! figures (see docs/diagnosis-evaluation.md for their history), not targets.
//! Needs the recordings: run with
//! `BEARING_DATA_DIR=/work/shared/data cargo test --test integration diagnosis_evaluation:: -- --include-ignored`.

mod common;

use bearing_monitor::cli::evaluate::evaluate;
use bearing_monitor::diagnosis::Fault;
use bearing_monitor::evaluation::scoreboard::Figures;
use bearing_monitor::evaluation::{CaseKind, Part};

fn recall(f: &Figures, family: Fault) -> (usize, usize) {
    f.recall
        .iter()
        .find(|r| r.family == family)
        .map_or((0, 0), |r| (r.right, r.total))
}

fn at_least(what: &str, got: usize, floor: usize) {
    assert!(got >= floor, "{what}: {got} < floor {floor}");
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn the_dev_set_scoreboard_holds_its_floors() {
    let manifest = common::data_dir().join("MANIFEST.tsv");
    // evaluate(&manifest, None, cores, 1.0), shared with monitor_verdict (computed once)
    let board = crate::support::boards::diagnosis_at_file_speed(&manifest);
    for r in &board.results {
        assert!(
            r.error.is_none(),
            "{} {}: {:?}",
            r.case.path,
            r.case.channel,
            r.error
        );
    }
    let all = &board.all;
    assert_eq!(
        all.fault_records, 70,
        "labelled fault records in the dev set"
    );
    assert_eq!(
        all.healthy_checks, 34,
        "healthy checks (33 fan-end DE + normal 97)"
    );
    // No wrong family anywhere, every healthy check `none`.
    assert_eq!(all.wrong_family, 0, "wrong families");
    assert_eq!(
        all.healthy_none, all.healthy_checks,
        "healthy checks not `none`"
    );
    // measured (session 15, 70 records): right 50, IR 21/21, OR 27/34, ball 2/15: fan-end
    // B014 2 HP, 288 (the cage-rate comb with 2 x BSF and its +FTF sideband, session 13)
    // and drive-end B021 0 HP, 222 (2 x BSF at z 24 past the single-line threshold 14.8,
    // its 2nd harmonic at z 7.7 past the conditional 5.7)
    at_least("all right", all.right, 50);
    at_least("inner race right", recall(all, Fault::InnerRace).0, 21);
    at_least("outer race right", recall(all, Fault::OuterRace).0, 27);
    at_least("ball right", recall(all, Fault::Ball).0, 2);
    let named = |path: &str| {
        board
            .results
            .iter()
            .find(|r| r.case.path.ends_with(path) && r.case.kind == CaseKind::Fault)
            .and_then(|r| r.verdict)
    };
    assert_eq!(named("_222.mat"), Some(Fault::Ball), "drive-end ball 222");
    let part = |p: Part| {
        &board
            .parts
            .iter()
            .find(|(q, _)| *q == p)
            .unwrap_or_else(|| panic!("no {p:?} records"))
            .1
    };
    // The tuning part and the checking parts, each held.
    at_least("cwru-fe right", part(Part::CwruFanEnd).right, 28);
    at_least("cwru-de right", part(Part::CwruDriveEnd).right, 10);
    at_least("mfpt right", part(Part::Mfpt).right, 12);
    // The investigated drive-end channels carry their localisation evidence.
    let investigated: Vec<_> = board
        .results
        .iter()
        .filter(|r| r.case.kind == CaseKind::Investigate)
        .collect();
    assert_eq!(investigated.len(), 12);
    assert!(investigated.iter().all(|r| r
        .note
        .as_deref()
        .is_some_and(|n| n.contains("6205 (drive end) DE"))));
}

/// A speed input 1 % off (a drive's set point, a file's nominal rpm): the diagnosis
/// refines the speed from the shaft harmonics, so no family changes and no record is
/// lost beyond one (measured: 41-42 right, 0 wrong at x0.98..x1.02; without the
/// refinement x0.995 named fan-end IR021 0 HP outer race).
#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn the_dev_set_scoreboard_holds_with_the_speed_one_percent_off() {
    let manifest = common::data_dir().join("MANIFEST.tsv");
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    for scale in [0.99, 1.01] {
        let board = evaluate(&manifest, None, threads, scale).unwrap_or_else(|e| panic!("{e:#}"));
        let all = &board.all;
        eprintln!(
            "rpm x{scale}: right {} wrong {} healthy none {}/{}",
            all.right, all.wrong_family, all.healthy_none, all.healthy_checks
        );
        assert_eq!(all.wrong_family, 0, "rpm x{scale}: wrong families");
        assert_eq!(
            all.healthy_none, all.healthy_checks,
            "rpm x{scale}: healthy checks not `none`"
        );
        at_least(&format!("rpm x{scale}: all right"), all.right, 41);
    }
}
