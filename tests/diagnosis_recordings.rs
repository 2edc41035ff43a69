//! The diagnosis chain on the real recordings (CWRU, MFPT), and robustness checks on
//! them: segments, other channels, other speeds (rate and speed scaled together) and
//! deliberately wrong speeds. Needs the data folder (BEARING_DATA_DIR).

mod common;
#[path = "common/par.rs"]
mod par;

use bearing_monitor::bearing::{Catalog, FaultOrders};
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Diagnosis, Fault, Unit};
use bearing_monitor::io::read_recording;

const IGNORE: &str = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)";

struct Record {
    file: &'static str,
    bearing: &'static str,
    /// The truth; `None` for the healthy baseline.
    truth: Option<Fault>,
}

const RECORDS: [Record; 6] = [
    Record {
        file: "cwru/12k_Drive_End_IR007_0_105.mat",
        bearing: "SKF-6205",
        truth: Some(Fault::InnerRace),
    },
    Record {
        file: "cwru/12k_Drive_End_IR021_0_209.mat",
        bearing: "SKF-6205",
        truth: Some(Fault::InnerRace),
    },
    Record {
        file: "cwru/12k_Drive_End_OR007@6_0_130.mat",
        bearing: "SKF-6205",
        truth: Some(Fault::OuterRace),
    },
    Record {
        file: "cwru/12k_Drive_End_B007_0_118.mat",
        bearing: "SKF-6205",
        truth: Some(Fault::Ball),
    },
    Record {
        file: "mfpt/MFPT_OuterRaceFault_vload_1.mat",
        bearing: "MFPT",
        truth: Some(Fault::OuterRace),
    },
    Record {
        file: "cwru/normal_0_97.mat",
        bearing: "SKF-6205",
        truth: None,
    },
];

/// Samples [g], fs [Hz], shaft [Hz] of one channel (`None`: DE, or the only channel).
fn load(file: &str, channel: Option<&str>) -> (Vec<f64>, f64, f64) {
    let rec = read_recording(common::recording_path(file)).unwrap();
    let ch = match channel {
        Some(c) => rec.channel(Some(c)).unwrap(),
        None => rec
            .channel(None)
            .or_else(|_| rec.channel(Some("DE")))
            .unwrap(),
    };
    let fs = rec.sample_rate_hz.expect("rate from the file or its name");
    let rpm = rec.rpm.expect("speed in the file");
    (ch.samples.clone(), fs, rpm / 60.0)
}

fn run(x: &[f64], fs: f64, shaft_hz: f64, bearing: &str) -> Diagnosis {
    let b = Catalog::builtin().get(bearing).unwrap();
    analyze(
        x,
        fs,
        Unit::G,
        shaft_hz,
        b,
        &AnalysisConfig::default(),
        None,
    )
    .unwrap()
}

fn record(file: &str) -> &'static Record {
    RECORDS.iter().find(|r| r.file == file).unwrap()
}

fn diagnose_file(file: &str) -> Diagnosis {
    let r = record(file);
    let (x, fs, shaft) = load(file, None);
    run(&x, fs, shaft, r.bearing)
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn inner_race_records_are_inner_race_with_bpfi_within_one_percent() {
    for file in [RECORDS[0].file, RECORDS[1].file] {
        let d = diagnose_file(file);
        assert_eq!(d.fault, Fault::InnerRace, "{file}: {}", d.reason);
        let o = FaultOrders::of(Catalog::builtin().get("SKF-6205").unwrap());
        let kinematic = o.bpfi * d.shaft_hz;
        let ir = d.families.first().unwrap();
        assert!(
            (ir.found_hz / kinematic - 1.0).abs() < 0.01,
            "{file}: BPFI found {} vs kinematic {kinematic}",
            ir.found_hz
        );
        assert!(d.confidence > 0.5, "{file}: confidence {}", d.confidence);
    }
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn outer_race_records_are_outer_race() {
    for file in [RECORDS[2].file, RECORDS[4].file] {
        let d = diagnose_file(file);
        assert_eq!(d.fault, Fault::OuterRace, "{file}: {}", d.reason);
    }
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn healthy_baseline_at_48_khz_is_none_and_ok() {
    let d = diagnose_file(RECORDS[5].file);
    assert_eq!(d.fault, Fault::None, "{}", d.reason);
    assert_eq!(d.fs_hz, 48_000.0);
    assert_eq!(d.severity.level, bearing_monitor::diagnosis::Level::Ok);
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn undiagnosable_ball_record_is_not_called_a_race_fault() {
    let d = diagnose_file(RECORDS[3].file);
    assert!(
        !matches!(d.fault, Fault::InnerRace | Fault::OuterRace),
        "118: {:?} ({})",
        d.fault,
        d.reason
    );
}

#[derive(Default, Debug)]
struct Tally {
    runs: usize,
    right: usize,
    none: usize,
    wrong: usize,
    worst_wrong_confidence: f64,
    wrong_cases: Vec<String>,
}

impl Tally {
    fn add(&mut self, case: String, truth: Option<Fault>, d: &Diagnosis) {
        self.runs += 1;
        match (d.fault, truth) {
            (Fault::None, _) => self.none += 1,
            (f, Some(t)) if f == t => self.right += 1,
            (f, _) => {
                self.wrong += 1;
                self.worst_wrong_confidence = self.worst_wrong_confidence.max(d.confidence);
                self.wrong_cases
                    .push(format!("{case}: {f:?} ({:.2}) {}", d.confidence, d.reason));
            }
        }
    }

    fn absorb(&mut self, other: Tally) {
        self.runs += other.runs;
        self.right += other.right;
        self.none += other.none;
        self.wrong += other.wrong;
        self.worst_wrong_confidence = self
            .worst_wrong_confidence
            .max(other.worst_wrong_confidence);
        self.wrong_cases.extend(other.wrong_cases);
    }
}

/// Segments of each record, the other channels, the other bearing's geometry, other
/// speeds and wrong speeds. A wrong
/// speed (+-5..10 %) puts every true line outside the slip window, so any named family
/// there counts as wrong. Prints the table; fails when more than 3 % of the runs name a
/// wrong family or any wrong family comes with confidence > 0.5.
#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn robustness_no_confident_wrong_family() {
    let _ = IGNORE;
    // the records on both cores (47 s on one core before), the table in their order
    let per_record = par::par_map(&RECORDS, |_, r| robustness_runs(r));
    let mut total = Tally::default();
    let mut wrong_speed = Tally::default();
    for (name, t, w) in per_record {
        eprintln!(
            "{name:40} runs {:3} right {:3} none {:3} wrong {:3}",
            t.runs, t.right, t.none, t.wrong
        );
        for c in &t.wrong_cases {
            eprintln!("    WRONG {c}");
        }
        total.absorb(t);
        wrong_speed.absorb(w);
    }
    eprintln!(
        "TOTAL runs {} right {} none {} wrong {} (worst wrong confidence {:.2}); wrong-speed runs {} named a family {} times",
        total.runs,
        total.right,
        total.none,
        total.wrong,
        total.worst_wrong_confidence,
        wrong_speed.runs,
        wrong_speed.wrong
    );
    assert!(
        (total.wrong as f64) <= 0.03 * total.runs as f64,
        "{} of {} runs name a wrong family",
        total.wrong,
        total.runs
    );
    assert!(
        total.worst_wrong_confidence <= 0.5,
        "a wrong family with confidence {}",
        total.worst_wrong_confidence
    );
}

/// The robustness runs of one record: its name, the tally of every run and that of the
/// wrong-speed runs alone.
fn robustness_runs(r: &Record) -> (String, Tally, Tally) {
    let mut wrong_speed = Tally::default();
    let mut t = Tally::default();
    let (x, fs, shaft) = load(r.file, None);
    let name = r.file.rsplit('/').next().unwrap_or(r.file);
    t.add(
        format!("{name} full"),
        r.truth,
        &run(&x, fs, shaft, r.bearing),
    );
    for seconds in [1.0, 2.0] {
        let len = (seconds * fs) as usize;
        for (k, seg) in x.chunks_exact(len).enumerate().take(6) {
            let d = run(seg, fs, shaft, r.bearing);
            t.add(format!("{name} {seconds} s segment {k}"), r.truth, &d);
        }
    }
    for ch in ["FE", "BA"] {
        let rec = read_recording(common::recording_path(r.file)).unwrap();
        if let Ok(c) = rec.channel(Some(ch)) {
            let d = run(&c.samples, fs, shaft, r.bearing);
            t.add(format!("{name} channel {ch}"), r.truth, &d);
        }
    }
    // The other bearing of the rig (fan end, healthy in these records): its geometry
    // on the same signals must not name a fault (the drive-end fault's lines are
    // look-alikes for it).
    if r.bearing == "SKF-6205" {
        let rec = read_recording(common::recording_path(r.file)).unwrap();
        for ch in ["DE", "FE"] {
            if let Ok(c) = rec.channel(Some(ch)) {
                let d = run(&c.samples, fs, shaft, "SKF-6203");
                let case = format!("{name} channel {ch} as SKF-6203");
                let truth = if d.fault == Fault::None {
                    r.truth
                } else {
                    None
                };
                t.add(case, truth, &d);
            }
        }
    }
    // Other speeds: rate and speed scaled together (every frequency scales).
    for scale in [0.9, 0.95, 1.05, 1.1] {
        let d = run(&x, fs * scale, shaft * scale, r.bearing);
        t.add(format!("{name} speed x{scale}"), r.truth, &d);
    }
    for factor in [0.90, 0.93, 0.95, 1.05, 1.07, 1.10] {
        let d = run(&x, fs, shaft * factor, r.bearing);
        let case = format!("{name} wrong rpm x{factor}");
        wrong_speed.add(case.clone(), None, &d);
        t.add(
            case,
            if d.fault == Fault::None {
                r.truth
            } else {
                None
            },
            &d,
        );
    }
    (name.to_string(), t, wrong_speed)
}
