//! The monitor's verdict over time (evidence accumulated over hops, alarm hysteresis)
//! with default parameters: on bags of the recordings (needs BEARING_DATA_DIR; ignored
//! by default as in tests/diagnosis_recordings.rs, run with `--ignored`), with spoiled
//! batches mixed in, and on the simulator (healthy, inner race, a speed step).

mod common;

use bearing_monitor::bearing::Catalog;
use bearing_monitor::cli::bag::{write, WriteArgs};
use bearing_monitor::cli::replay::{settings_of, VerdictSummary};
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Unit};
use bearing_monitor::io::read_recording;
use bearing_monitor::model::{DefectSpec, Simulation};
use bearing_monitor::ros::bag::Bag;
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::diagnostic_msgs::DiagnosticStatus;
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{FaultSeverity, ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::monitor_node::core::MonitorCore;
use bearing_monitor::ros::monitor_node::expectations::ExpectationCache;
use bearing_monitor::ros::monitor_node::hop_report::fault_name;
use bearing_monitor::ros::monitor_node::params::MonitorSettings;
use bearing_monitor::ros::replay::{replay, InputTopics, ReplayOutput};
use bearing_monitor::ros::sim_node::model_config;
use bearing_monitor::ros::sim_node::params::SimSettings;
use bearing_monitor::ros::sim_node::profile::SpeedProfile;

const IGNORE: &str = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)";
const START_S: f64 = 1_700_000_000.0;

/// A recording, its channel and bearing as `bearing diagnose` would be called.
struct Case {
    file: String,
    channel: Option<&'static str>,
    bearing: &'static str,
}

fn cases() -> Vec<Case> {
    let dir = common::data_dir();
    let mut out = Vec::new();
    for (folder, channel, bearing) in [
        ("cwru", Some("DE"), "SKF-6205"),
        ("cwru-fe", Some("FE"), "SKF-6203"),
        ("mfpt", None, "MFPT"),
    ] {
        let mut files: Vec<String> = std::fs::read_dir(dir.join(folder))
            .unwrap_or_else(|e| panic!("{folder}: {e}"))
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.ends_with(".mat"))
            .collect();
        files.sort();
        assert!(!files.is_empty(), "no recordings in {folder}");
        out.extend(files.into_iter().map(|f| Case {
            file: format!("{folder}/{f}"),
            channel,
            bearing,
        }));
    }
    out
}

/// `bearing diagnose` on the whole record (the library call) and the record's length [s].
fn diagnose_whole(case: &Case) -> (&'static str, f64) {
    let rec = read_recording(common::recording_path(&case.file)).unwrap();
    let ch = rec.channel(case.channel).unwrap();
    let fs = rec.sample_rate_hz.unwrap();
    let shaft_hz = rec.rpm.unwrap() / 60.0;
    let bearing = Catalog::builtin().get(case.bearing).unwrap();
    let unit = ch.unit.unwrap_or(Unit::G);
    let d = analyze(
        &ch.samples,
        fs,
        unit,
        shaft_hz,
        bearing,
        &AnalysisConfig::default(),
        None,
    )
    .unwrap();
    (fault_name(d.fault), ch.samples.len() as f64 / fs)
}

fn settings(bearing: &str) -> MonitorSettings {
    settings_of(None, &[format!("bearing:={bearing}")]).unwrap()
}

/// The reports of `bearing replay` on a bag of `case` written `repeat` times over.
fn replay_case(case: &Case, repeat: usize, dir: &std::path::Path) -> Vec<FaultSeverity> {
    let args = WriteArgs {
        recording: Some(common::recording_path(&case.file)),
        sim: false,
        out: dir.to_path_buf(),
        bearing: case.bearing.into(),
        channel: case.channel.map(str::to_string),
        rpm: None,
        fs: None,
        batch: 1024,
        frame_id: None,
        speed_rate_hz: 10.0,
        start_s: Some(START_S),
        duration_s: 10.0,
        defect_um: 0.0,
        load_n: 50.0,
        seed: 1,
        repeat,
    };
    write(&args).unwrap();
    let bag = Bag::open(dir).unwrap();
    let mut reports = Vec::new();
    replay(
        &bag,
        &settings(case.bearing),
        &InputTopics::default(),
        "m",
        |_, out| {
            if let ReplayOutput::Severity(m) = out {
                reports.push(m);
            }
            Ok(())
        },
    )
    .unwrap();
    reports
}

fn t_of(m: &FaultSeverity) -> f64 {
    m.header.stamp.to_seconds() - START_S
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn the_accumulated_verdict_equals_diagnose_by_the_end_and_holds_when_played_again() {
    let _ = IGNORE;
    let tmp = common::TempDir::new("verdict");
    let mut failures = Vec::new();
    let all = cases();
    for (i, case) in all.iter().enumerate() {
        let (whole, duration_s) = diagnose_whole(case);
        let reports = replay_case(case, 2, &tmp.0.join(format!("b{i}")));
        let first_pass: Vec<&FaultSeverity> =
            reports.iter().filter(|m| t_of(m) <= duration_s).collect();
        let second_pass: Vec<&FaultSeverity> =
            reports.iter().filter(|m| t_of(m) > duration_s).collect();
        let end = first_pass.last().map_or("no report", |m| m.fault.as_str());
        let held = second_pass.iter().filter(|m| m.fault == whole).count();
        let mut summary = VerdictSummary::default();
        reports.iter().for_each(|m| summary.add(m));
        eprintln!(
            "{:<45} diagnose {whole:<10} end of pass 1 {end:<10} pass 2 {held}/{} | {}",
            case.file,
            second_pass.len(),
            summary.line()
        );
        if end != whole || held != second_pass.len() || second_pass.is_empty() {
            failures.push(format!(
                "{}: diagnose {whole}, end {end}, pass 2 {held}/{}",
                case.file,
                second_pass.len()
            ));
        }
    }
    // Floor, not target: measured 6 of 62 records where the accumulated verdict (1 s
    // windows averaged) and the whole-record diagnosis part (docs/diagnosis-evaluation.md,
    // "The monitor's verdict"): fan-end ball records that turn inner race on the second
    // pass, OR007@12 2 HP ending inner race, OR007@3 2 HP never outer race. The goal is 0;
    // a change that makes more records disagree fails here.
    eprintln!(
        "{} of {} records disagree:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
    assert!(
        failures.len() <= 6,
        "{} of {} records:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
}

/// Batches of `samples` (unit g) at `fs` starting at `t0`, speeds at 10 Hz, played
/// `passes` times, with a spoiled-batch pattern when `spoil`: 1 batch in 7 all NaN,
/// 1 in 11 empty, 1 in 13 with a negative rate, 1 speed in 17 NaN.
fn feed(
    samples: &[f64],
    fs: f64,
    rpm: f64,
    passes: usize,
    spoil: bool,
    bearing: &str,
) -> Vec<FaultSeverity> {
    let mut core = MonitorCore::new(settings(bearing), ExpectationCache::blocking()).unwrap();
    let batch = 1024;
    let signal = samples.repeat(passes);
    let mut reports = Vec::new();
    let mut next_speed = 0.0;
    let mut speeds = 0u64;
    for (k, chunk) in signal.chunks(batch).enumerate() {
        let t = (k * batch) as f64 / fs;
        while next_speed <= t {
            speeds += 1;
            let value = if spoil && speeds % 17 == 4 {
                f64::NAN
            } else {
                rpm
            };
            let m = ShaftSpeed {
                header: Header::new(
                    Time::from_nanos(((START_S + next_speed) * 1e9) as i64),
                    "shaft",
                ),
                rpm: value,
            };
            core.on_shaft_speed(&m, START_S + next_speed);
            next_speed += 0.1;
        }
        let mut m = VibrationBatch {
            header: Header::new(Time::from_nanos(((START_S + t) * 1e9) as i64), "DE"),
            sample_rate: fs,
            unit: "g".into(),
            samples: chunk.iter().map(|&x| x as f32).collect(),
        };
        if spoil && k % 7 == 3 {
            m.samples.iter_mut().for_each(|x| *x = f32::NAN);
        } else if spoil && k % 11 == 5 {
            m.samples.clear();
        } else if spoil && k % 13 == 8 {
            m.sample_rate = -fs;
        }
        let now = START_S + t + chunk.len() as f64 / fs;
        if let Some(out) = core.on_vibration(&m, now, None) {
            reports.push(out.severity);
        }
    }
    reports
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn spoiled_batches_do_not_change_the_verdict_on_a_looped_record() {
    let case = Case {
        file: "cwru/12k_Drive_End_IR007_0_105.mat".into(),
        channel: Some("DE"),
        bearing: "SKF-6205",
    };
    let (whole, duration_s) = diagnose_whole(&case);
    let rec = read_recording(common::recording_path(&case.file)).unwrap();
    let x = rec.channel(case.channel).unwrap().samples.clone();
    let (fs, rpm) = (rec.sample_rate_hz.unwrap(), rec.rpm.unwrap());
    let clean = feed(&x, fs, rpm, 3, false, case.bearing);
    let spoiled = feed(&x, fs, rpm, 3, true, case.bearing);
    let later = |r: &[FaultSeverity]| -> Vec<String> {
        r.iter()
            .filter(|m| t_of(m) > duration_s)
            .map(|m| m.fault.clone())
            .collect()
    };
    let (c, s) = (later(&clean), later(&spoiled));
    eprintln!(
        "clean: {} hops, spoiled: {} hops; diagnose says {whole}",
        clean.len(),
        spoiled.len()
    );
    // about 30 % of the batches are spoiled: hops come per hop_s of good data
    assert!(
        10 * s.len() >= 6 * c.len(),
        "the spoiled stream gave only {} of {} hops after the first pass",
        s.len(),
        c.len()
    );
    assert!(c.iter().all(|f| f == whole), "clean: {c:?}");
    assert!(s.iter().all(|f| f == whole), "spoiled: {s:?}");
}

/// One hop of a simulated run: time [s], latched fault, the evidence's own verdict and
/// its number of averages (from /diagnostics).
#[derive(Debug)]
struct Hop {
    t: f64,
    fault: String,
    evidence_fault: String,
    averages: f64,
}

fn value<'a>(status: &'a DiagnosticStatus, key: &str) -> &'a str {
    status
        .values
        .iter()
        .find(|kv| kv.key == key)
        .map_or("", |kv| kv.value.as_str())
}

/// The simulator's signal as bearing_sim publishes it (default parameters but for the
/// given ones), into a monitor with default parameters: the hops, the evidence restarts
/// and the last status message.
fn run_sim(s: &SimSettings, duration_s: f64) -> (Vec<Hop>, u64, String) {
    let (hops, status) = run_sim_with(s, duration_s, MonitorSettings::default());
    let restarts = value(&status, "evidence_restarts").parse().unwrap_or(0);
    (hops, restarts, status.message.clone())
}

/// [`run_sim`] into a monitor with `monitor`: the hops and the last status.
fn run_sim_with(
    s: &SimSettings,
    duration_s: f64,
    monitor: MonitorSettings,
) -> (Vec<Hop>, DiagnosticStatus) {
    let bearing = Catalog::builtin().get(&s.bearing).unwrap().clone();
    let mut sim = Simulation::new(&bearing, &model_config(s)).unwrap();
    let mut core = MonitorCore::new(monitor, ExpectationCache::blocking()).unwrap();
    let fs = s.sample_rate;
    let (mut t, mut rpm_now) = (0.0, s.rpm);
    let mut hops = Vec::new();
    if s.defect_um == 0.0 {
        sim.set_defect(None).unwrap();
    } else {
        sim.set_defect(Some(&DefectSpec::with_amplitude(s.defect_um * 1e-6)))
            .unwrap();
    }
    while t < duration_s {
        let rpm = s.profile.rpm_at(t, s.rpm, s.rpm_end, s.profile_period_s);
        if rpm != rpm_now {
            sim.set_speed_rpm(rpm).unwrap();
            rpm_now = rpm;
        }
        let signals = sim.advance(s.batch_size).unwrap();
        let speed = ShaftSpeed {
            header: Header::new(Time::from_nanos(((START_S + t) * 1e9) as i64), "shaft"),
            rpm: rpm_now,
        };
        core.on_shaft_speed(&speed, START_S + t);
        let m = VibrationBatch {
            header: Header::new(Time::from_nanos(((START_S + t) * 1e9) as i64), &s.frame_id),
            sample_rate: fs,
            unit: "m/s^2".into(),
            samples: signals.measured().iter().map(|&x| x as f32).collect(),
        };
        t += s.batch_size as f64 / fs;
        if let Some(out) = core.on_vibration(&m, START_S + t, None) {
            let d = core.diagnostics("m", Time::default(), START_S + t);
            hops.push(Hop {
                t: t_of(&out.severity),
                fault: out.severity.fault.clone(),
                evidence_fault: value(&d.status[0], "evidence_fault").to_string(),
                averages: value(&d.status[0], "evidence_averages")
                    .parse()
                    .unwrap_or(0.0),
            });
        }
    }
    let d = core.diagnostics("m", Time::default(), START_S + t);
    let status = d.status[0].clone();
    if std::env::var_os("VERDICT_DEBUG").is_some() {
        eprintln!("{status:?}");
        for h in &hops {
            eprintln!("{h:?}");
        }
    }
    (hops, status)
}

#[test]
fn demo_inner_race_after_ten_seconds_and_healthy_none_on_every_hop() {
    // launch-scripts/demo.sh: params/sim.yaml, the node defaults with a 5 um defect
    let demo = SimSettings {
        defect_um: 5.0,
        ..SimSettings::default()
    };
    let (hops, _, _) = run_sim(&demo, 25.0);
    let late: Vec<&Hop> = hops.iter().filter(|h| h.t > 10.0).collect();
    assert!(late.len() >= 29, "{hops:?}");
    assert!(late.iter().all(|h| h.fault == "inner_race"), "{hops:?}");
    let healthy = SimSettings {
        defect_um: 0.0,
        ..SimSettings::default()
    };
    let (hops, _, message) = run_sim(&healthy, 25.0);
    // 49 hops in 25 s (1 s window, 0.5 s hop), none failed
    assert!(
        hops.len() >= 48 && hops.iter().all(|h| h.fault == "none"),
        "{hops:?}"
    );
    assert!(
        message.contains("no bearing fault found") && message.contains("ISO zone"),
        "{message}"
    );
}

/// The simulator with a 5 um inner-race defect at 1797 r/min, 1700 after 25 s, 1797 after 50 s.
fn speed_steps() -> SimSettings {
    SimSettings {
        defect_um: 5.0,
        profile: SpeedProfile::Steps,
        rpm: 1797.0,
        rpm_end: 1700.0,
        profile_period_s: 25.0,
        ..SimSettings::default()
    }
}

#[test]
fn a_speed_step_is_analysed_in_orders_and_the_verdict_holds_through_it() {
    // 1797 r/min, then 1700 (5 %), then 1797 again: the windows holding a step vary by
    // more than order_tracking_speed_change, are resampled to constant shaft angle, and
    // the evidence (in orders) goes on through them: inner race on every hop after 10 s
    let steps = speed_steps();
    let (hops, status) = run_sim_with(&steps, 75.0, MonitorSettings::default());
    let tracked: u64 = value(&status, "order_tracked_hops").parse().unwrap();
    eprintln!(
        "{tracked} hops in orders, {} evidence restarts",
        value(&status, "evidence_restarts")
    );
    // each step lies inside one window (the next starts at the step's speed sample)
    assert!(
        tracked >= 2,
        "the step windows were not order-tracked: {tracked}"
    );
    assert!(
        tracked <= 6,
        "constant-speed windows were order-tracked: {tracked}"
    );
    assert_eq!(value(&status, "evidence_restarts"), "0", "{status:?}");
    let late: Vec<&Hop> = hops.iter().filter(|h| h.t > 10.0).collect();
    assert!(late.len() > 120, "{} hops", late.len());
    assert!(late.iter().all(|h| h.fault == "inner_race"), "{late:?}");
}

#[test]
fn without_order_tracking_a_speed_step_restarts_the_evidence_and_the_verdict_returns() {
    // 1797 r/min, then 1700 (5 %), then 1797 again; the measured speed is interpolated
    // across the step, so the window means change by ~2.7 % a hop: evidence_speed_jump
    // 0.02 restarts on them
    let steps = speed_steps();
    let monitor = MonitorSettings {
        order_tracking: "off".into(),
        evidence_speed_jump: 0.02,
        ..MonitorSettings::default()
    };
    let evidence_time_s = monitor.evidence_time_s;
    let (hops, status) = run_sim_with(&steps, 75.0, monitor);
    let restarts: u64 = value(&status, "evidence_restarts").parse().unwrap();
    assert_eq!(value(&status, "order_tracked_hops"), "0");
    assert!(
        restarts >= 2,
        "the steps did not restart the evidence: {restarts}"
    );
    for step_s in [25.0, 50.0] {
        let after: Vec<&Hop> = hops
            .iter()
            .filter(|h| h.t > step_s && h.t <= step_s + 25.0)
            .collect();
        // restarted: a hop just after the step averages one window
        assert!(after.iter().take(3).any(|h| h.averages < 2.0), "{after:?}");
        let back = after
            .iter()
            .position(|h| h.evidence_fault == "inner_race")
            .and_then(|i| after.get(i))
            .map(|h| h.t - step_s);
        eprintln!("step at {step_s} s: evidence says inner_race again after {back:?} s");
        assert!(back.is_some_and(|dt| dt < evidence_time_s), "{after:?}");
        let last = after.last().unwrap();
        assert_eq!(last.fault, "inner_race", "{after:?}");
    }
}
