//! `bearing evaluate --monitor`: every labelled case of a manifest played twice in a row
//! through [`MessageMonitor`] (the live node's logic, default parameters), beside
//! `bearing diagnose`'s verdict on the whole record: per record the diagnosis, the
//! monitor's verdicts over the second pass's hops, the first hop naming the truth and the
//! last /diagnostics message; a confusion matrix over hops, wrong-family hops, the
//! healthy checks hop by hop.

use std::path::Path;

use anyhow::{Context, Result};

use crate::diagnosis::Fault;
use crate::evaluation::monitor_board::{MonitorBoard, MonitorCaseResult};
use crate::evaluation::scoreboard::{TRUTH_ROWS, VERDICT_COLUMNS};
use crate::evaluation::{Case, CaseKind, Scoreboard};
use crate::io::read_recording;
use crate::monitor::ExpectationCache;
use crate::monitor::MonitorSettings;
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::std_msgs::Header;
use crate::ros::messages::{FaultSeverity, ShaftSpeed, VibrationBatch};
use crate::ros::monitor_node::message_monitor::MessageMonitor;

use super::evaluate::{evaluate, map_on_threads};
use super::replay::settings_of;

/// Stamp of the first sample of a play [s] (any fixed epoch: the reports are read back
/// relative to it).
pub const PLAY_START_S: f64 = 1_700_000_000.0;

/// Samples per VibrationBatch of a play, and the ShaftSpeed rate [Hz].
const BATCH: usize = 1024;
const SPEED_RATE_HZ: f64 = 10.0;

/// A spoiled-input pattern mixed into a play (robustness tests): 1 batch in 7 all NaN,
/// 1 in 11 empty, 1 in 13 with a negative rate, 1 speed in 17 NaN.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spoil {
    Clean,
    Spoiled,
}

/// Plays `samples` (in `unit`, `g` or `m/s^2`, at `fs`, shaft at `rpm`) `passes` times in a
/// row through a new monitor with `settings`, as VibrationBatch of 1024 samples and
/// ShaftSpeed at 10 Hz on the data's clock; returns every FaultSeverity and the monitor
/// (for its /diagnostics).
pub fn play(
    samples: &[f64],
    fs: f64,
    unit: &str,
    rpm: f64,
    passes: usize,
    settings: &MonitorSettings,
    spoil: Spoil,
) -> Result<(Vec<FaultSeverity>, MessageMonitor)> {
    let mut core = MessageMonitor::new(settings.clone(), ExpectationCache::blocking())
        .map_err(anyhow::Error::msg)?;
    let spoiled = spoil == Spoil::Spoiled;
    let signal = samples.repeat(passes);
    let mut reports = Vec::new();
    let (mut next_speed_s, mut speeds) = (0.0, 0u64);
    let stamp = |t: f64| Time::from_nanos(((PLAY_START_S + t) * 1e9).round() as i64);
    for (k, chunk) in signal.chunks(BATCH).enumerate() {
        let t = (k * BATCH) as f64 / fs;
        while next_speed_s <= t {
            speeds += 1;
            let value = if spoiled && speeds % 17 == 4 {
                f64::NAN
            } else {
                rpm
            };
            let m = ShaftSpeed {
                header: Header::new(stamp(next_speed_s), "shaft"),
                rpm: value,
            };
            core.on_shaft_speed(&m, PLAY_START_S + next_speed_s);
            next_speed_s += 1.0 / SPEED_RATE_HZ;
        }
        let mut m = VibrationBatch {
            header: Header::new(stamp(t), "accel"),
            sample_rate: fs,
            unit: unit.into(),
            samples: chunk.iter().map(|&x| x as f32).collect(),
        };
        if spoiled && k % 7 == 3 {
            m.samples.iter_mut().for_each(|x| *x = f32::NAN);
        } else if spoiled && k % 11 == 5 {
            m.samples.clear();
        } else if spoiled && k % 13 == 8 {
            m.sample_rate = -fs;
        }
        let now = PLAY_START_S + t + chunk.len() as f64 / fs;
        if let Some(out) = core.on_vibration(&m, now, None) {
            reports.push(out.severity);
        }
    }
    Ok((reports, core))
}

/// The time of a report from the start of its play [s].
pub fn report_time_s(m: &FaultSeverity) -> f64 {
    m.header.stamp.to_seconds() - PLAY_START_S
}

/// A case's hops (time, fault), where its second pass starts [s], the last message.
type Played = (Vec<(f64, Fault)>, f64, String);

fn play_case(
    folder: &Path,
    case: &Case,
    diagnosis: Option<Fault>,
    params: &[String],
) -> MonitorCaseResult {
    let played = (|| -> Result<Played> {
        let rec = read_recording(folder.join(&case.path))?;
        let ch = rec.channel(Some(case.channel))?;
        let fs = rec.sample_rate_hz.context("no sample rate")?;
        let rpm = rec.rpm.context("no shaft speed")?;
        let unit = match ch.unit.unwrap_or(crate::diagnosis::Unit::G) {
            crate::diagnosis::Unit::G => "g",
            crate::diagnosis::Unit::MetersPerSecondSquared => "m/s^2",
        };
        let mut given = vec![format!("bearing:={}", case.bearing)];
        given.extend(params.iter().cloned());
        let settings = settings_of(None, &given)?;
        let (reports, core) = play(&ch.samples, fs, unit, rpm, 2, &settings, Spoil::Clean)?;
        let hops = reports
            .iter()
            .map(|m| {
                (
                    report_time_s(m),
                    Fault::from_name(&m.fault).unwrap_or(Fault::None),
                )
            })
            .collect();
        let end = reports
            .last()
            .map_or(PLAY_START_S, |m| m.header.stamp.to_seconds());
        let d = core.diagnostics("bearing_monitor", Time::default(), end);
        let reason = d
            .status
            .first()
            .map_or(String::new(), |s| s.message.clone());
        Ok((hops, ch.samples.len() as f64 / fs, reason))
    })();
    let (hops, second_pass_from_s, reason, error) = match played {
        Ok((h, from, reason)) => (h, from, reason, None),
        Err(e) => (Vec::new(), 0.0, String::new(), Some(format!("{e:#}"))),
    };
    MonitorCaseResult {
        case: case.clone(),
        diagnosis,
        hops,
        second_pass_from_s,
        reason,
        error,
    }
}

/// `bearing diagnose` on every case (the diagnosis scoreboard), then every case played
/// twice through the monitor (default parameters, but `params`: `NAME:=VALUE`), on
/// `threads` threads.
pub fn evaluate_monitor(
    manifest: &Path,
    only: Option<&str>,
    threads: usize,
    params: &[String],
) -> Result<MonitorBoard> {
    let diagnosed = evaluate(manifest, only, threads, 1.0)?;
    Ok(evaluate_monitor_after(
        &diagnosed, manifest, threads, params,
    ))
}

/// [`evaluate_monitor`]'s second half: every case of `diagnosed` (the diagnosis
/// scoreboard of `manifest` at the file's speed, `evaluate(manifest, only, threads, 1.0)`)
/// played twice through the monitor, beside its verdict. For a caller that has that
/// scoreboard already (the tests share one).
pub fn evaluate_monitor_after(
    diagnosed: &Scoreboard,
    manifest: &Path,
    threads: usize,
    params: &[String],
) -> MonitorBoard {
    let folder = manifest.parent().unwrap_or(Path::new("."));
    let results = map_on_threads(&diagnosed.results, threads, |r| {
        play_case(folder, &r.case, r.verdict, params)
    });
    MonitorBoard::new(results)
}

/// The board as text: a line per record, the confusion matrix over hops, the figures.
pub fn print_text(board: &MonitorBoard) {
    println!(
        "{:<44} {:<3} {:<11} {:<11} {:<28} {:>7}  reason",
        "record", "ch", "truth", "diagnose", "monitor, 2nd pass (hops)", "first"
    );
    for r in &board.results {
        let name = r.case.path.rsplit('/').next().unwrap_or(&r.case.path);
        let mut counts: Vec<String> = VERDICT_COLUMNS
            .iter()
            .filter_map(|&f| {
                let (k, _) = r.share(f);
                (k > 0).then(|| format!("{} {k}", f.name()))
            })
            .collect();
        if counts.is_empty() {
            counts.push("no hop".into());
        }
        let first = r
            .first_right_s()
            .map_or("-".to_string(), |t| format!("{t:.1} s"));
        let counted = r.case.kind != CaseKind::Investigate;
        let flag = match (counted, r.holds_diagnosis()) {
            (false, _) => " (investigated: not counted)",
            (true, false) => " DISAGREES",
            (true, true) => "",
        };
        let wrong = match r.wrong_family_hops() {
            n if n > 0 && counted => format!(" WRONG FAMILY x{n}"),
            _ => String::new(),
        };
        println!(
            "{:<44} {:<3} {:<11} {:<11} {:<28} {:>7}  {}{flag}{wrong}",
            name,
            r.case.channel,
            r.case.truth.name(),
            r.diagnosis.map_or("FAILED", Fault::name),
            counts.join(", "),
            first,
            r.error.as_deref().unwrap_or(short_reason(&r.reason)),
        );
    }
    println!();
    println!(
        "confusion matrix (second-pass hops of the fault records; rows truth, columns monitor):"
    );
    let mut header = format!("{:<12}", "");
    for c in VERDICT_COLUMNS {
        header.push_str(&format!("{:>11}", c.name()));
    }
    println!("{header}");
    for (t, row) in TRUTH_ROWS.iter().zip(&board.confusion) {
        let mut line = format!("{:<12}", t.name());
        for n in row {
            line.push_str(&format!("{n:>11}"));
        }
        println!("{line}");
    }
    println!();
    let line = |name: &str, f: &crate::evaluation::monitor_board::MonitorFigures| {
        println!(
            "{name:<8} fault records {:>2}: diagnose right {:>2}, held by the monitor {:>2} | disagree {} | hops right {}/{} | wrong-family hops {} on {} records | healthy checks none on every hop {}/{} | failed {}",
            f.fault_records, f.diagnosis_right, f.held, f.disagree, f.hops_right, f.hops,
            f.wrong_family_hops, f.wrong_family_records, f.healthy_all_none, f.healthy_checks, f.failed
        )
    };
    line("all", &board.all);
    for (part, f) in &board.parts {
        line(part.name(), f);
    }
}

/// The part of a /diagnostics message that says why (the long block's and the evidence's
/// reasons), shortened for the table.
fn short_reason(message: &str) -> &str {
    let from = message.find('[').unwrap_or(0);
    let text = &message[from..];
    match text.char_indices().nth(160) {
        Some((end, _)) => &text[..end],
        None => text,
    }
}
