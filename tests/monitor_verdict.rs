//! The monitor's scoreboard (`bearing evaluate --monitor`) over every labelled record of
//! the dev set must not fall below the figures the code reaches: every record played
//! twice in a row through the monitor (the live node's logic, default parameters), hop
//! by hop, beside `bearing diagnose`'s verdict on the whole record. The floors are the
//! measured figures (docs/diagnosis-evaluation.md, "The monitor's scoreboard"), not
//! targets. Needs the recordings (ignored by default; `--include-ignored` with
//! BEARING_DATA_DIR). Also: spoiled batches mixed into a looped record do not change the
//! verdict. (The simulator: tests/monitor_verdict_simulated.rs.)

mod common;

use bearing_monitor::bearing::Catalog;
use bearing_monitor::cli::evaluate_monitor::{evaluate_monitor_after, play, report_time_s, Spoil};
use bearing_monitor::cli::replay::settings_of;
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Fault, Unit};
use bearing_monitor::evaluation::monitor_board::{MonitorBoard, MonitorFigures};
use bearing_monitor::evaluation::Part;
use bearing_monitor::io::read_recording;

fn at_least(what: &str, got: usize, floor: usize) {
    assert!(got >= floor, "{what}: {got} < floor {floor}");
}

fn part(board: &MonitorBoard, p: Part) -> &MonitorFigures {
    &board
        .parts
        .iter()
        .find(|(q, _)| *q == p)
        .unwrap_or_else(|| panic!("no {p:?} records"))
        .1
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn the_monitor_scoreboard_holds_its_floors() {
    let manifest = common::data_dir().join("MANIFEST.tsv");
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // evaluate_monitor(&manifest, None, threads, &[]), its first half (the diagnosis
    // scoreboard) shared with diagnosis_evaluation (computed once)
    let diagnosed = crate::support::boards::diagnosis_at_file_speed(&manifest);
    let board = evaluate_monitor_after(diagnosed, &manifest, threads, &[]);
    for r in &board.results {
        assert!(
            r.error.is_none(),
            "{} {}: {:?}",
            r.case.path,
            r.case.channel,
            r.error
        );
        let (k, n) = r.share(r.diagnosis.unwrap_or(Fault::None));
        eprintln!(
            "{:<45} {} truth {:<10} diagnose {:<10} monitor holds it {k}/{n}, wrong-family hops {}",
            r.case.path,
            r.case.channel,
            r.case.truth.name(),
            r.diagnosis.map_or("FAILED", Fault::name),
            r.wrong_family_hops()
        );
    }
    let all = &board.all;
    eprintln!("{all:?}");
    assert_eq!(
        all.fault_records, 70,
        "labelled fault records in the dev set"
    );
    assert_eq!(
        all.healthy_checks, 34,
        "healthy checks (33 fan-end DE + normal 97)"
    );
    assert_eq!(all.failed, 0);
    // No hop of any record names a wrong family; every healthy check `none` on every hop.
    assert_eq!(all.wrong_family_hops, 0, "wrong-family hops");
    assert_eq!(
        all.healthy_all_none, all.healthy_checks,
        "healthy checks not `none` on every hop"
    );
    // Measured (session 13): diagnose right on 49, the monitor holds 47 of them on >= 90 %
    // of the second pass; 3 records disagree, all fan end (6203): OR007@3 299, where the
    // monitor names outer race (the truth) and diagnose says none; OR007@3 300, where
    // diagnose names outer race on 2 of 3 paths at confidence 0.41 and the monitor says
    // none; and ball 288 (new this session: the cage-rate comb with 2 x BSF and its FTF
    // sidebands, just past the pair threshold on the whole record's pre-whitened paths),
    // where the monitor's 10 s blocks and its evidence see the pattern on the raw path
    // only and say none: they straddle the replay's join (measured with `bearing
    // diagnose` on slices of 288: the first 10 s ball 0.67, 9 s from 0.5 s ball 0.66,
    // the first 9 s ball 0.84, the last 10 s none (1 of 3 paths), the 10 s around the
    // join none). Session 12 (diagnose right on 48): held 47, disagree 2; before
    // the long block: held 46, disagree 3 (dev set 144, drive end, outer race: `none` on
    // every hop).
    // Session 15: diagnose right on 50, held 47, disagree 4: the new one is drive-end
    // ball 222, named by diagnose on the whole 10.17 s record (2 x BSF at z 24 on the
    // pre-whitened path) but by none of the monitor's long blocks: they are diagnosed at
    // 2, 4 and 8 s and then at 18 s, a 10 s block across the replay's join, and two in a
    // row must agree (measured with `bearing diagnose` on those four stretches: `none`
    // each; the first 9 and 10 s and the last 10 s: ball): a ball this close to its
    // threshold needs more than one record's length for the monitor to latch it.
    at_least("held by the monitor", all.held, 47);
    assert!(
        all.disagree <= 4,
        "{} records disagree with diagnose",
        all.disagree
    );
    // The checking parts, each held where diagnose is right: drive end (but 222, above)
    // and MFPT.
    let de = part(&board, Part::CwruDriveEnd);
    at_least("cwru-de diagnose right", de.diagnosis_right, 10);
    let lost: Vec<&str> = board
        .results
        .iter()
        .filter(|r| r.case.part == Part::CwruDriveEnd && r.diagnosis_right())
        .filter(|r| !r.holds(r.case.truth))
        .map(|r| r.case.path.as_str())
        .collect();
    assert!(
        lost.iter().all(|p| p.ends_with("_222.mat")),
        "cwru-de: the monitor loses a record diagnose names: {lost:?}"
    );
    let mfpt = part(&board, Part::Mfpt);
    assert_eq!(mfpt.held, 12, "mfpt held");
    at_least("cwru-fe held", part(&board, Part::CwruFanEnd).held, 26);
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn spoiled_batches_do_not_change_the_verdict_on_a_looped_record() {
    let file = "cwru/12k_Drive_End_IR007_0_105.mat";
    let rec = read_recording(common::recording_path(file)).unwrap();
    let x = rec.channel(Some("DE")).unwrap().samples.clone();
    let (fs, rpm) = (rec.sample_rate_hz.unwrap(), rec.rpm.unwrap());
    let bearing = Catalog::builtin().get("SKF-6205").unwrap();
    let config = AnalysisConfig::default();
    let whole = analyze(&x, fs, Unit::G, rpm / 60.0, bearing, &config, None).unwrap();
    let duration_s = x.len() as f64 / fs;
    let settings = settings_of(None, &["bearing:=SKF-6205".to_string()]).unwrap();
    let (clean, _) = play(&x, fs, "g", rpm, 3, &settings, Spoil::Clean).unwrap();
    let (spoiled, _) = play(&x, fs, "g", rpm, 3, &settings, Spoil::Spoiled).unwrap();
    let later = |r: &[bearing_monitor::ros::messages::FaultSeverity]| -> Vec<String> {
        r.iter()
            .filter(|m| report_time_s(m) > duration_s)
            .map(|m| m.fault.clone())
            .collect()
    };
    let (c, s) = (later(&clean), later(&spoiled));
    eprintln!(
        "clean: {} hops, spoiled: {} hops; diagnose says {}",
        c.len(),
        s.len(),
        whole.fault.name()
    );
    // about 30 % of the batches are spoiled: hops come per hop_s of good data
    assert!(
        10 * s.len() >= 6 * c.len(),
        "the spoiled stream gave only {} of {} hops after the first pass",
        s.len(),
        c.len()
    );
    assert!(c.iter().all(|f| f == whole.fault.name()), "clean: {c:?}");
    assert!(s.iter().all(|f| f == whole.fault.name()), "spoiled: {s:?}");
}
