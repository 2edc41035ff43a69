//! `bearing evaluate`: the diagnosis over every labelled record of a manifest, as a
//! scoreboard (per-record table, confusion matrix, recall, wrong families, healthy
//! checks), text or JSON, and a PNG of the confusion matrix and the score margins.

use crate::bearing::Catalog;
use crate::diagnosis::decision::PathSignal;
use crate::diagnosis::families::LineKind;
use crate::diagnosis::{self, AnalysisConfig, Diagnosis, Fault, FaultFamily};
use crate::evaluation::scoreboard::{Figures, TRUTH_ROWS, VERDICT_COLUMNS};
use crate::evaluation::{
    parse_manifest, plan, Case, CaseKind, CaseResult, Scoreboard, DRIVE_END_DURING_FAN_END_IR,
};
use crate::io::{read_recording, Recording};
use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

#[derive(Args, Debug)]
pub struct EvaluateArgs {
    /// Manifest of labelled recordings (paths relative to its folder).
    #[arg(long, default_value = "../shared/data/MANIFEST.tsv")]
    pub manifest: PathBuf,
    /// Only records whose path contains this text (e.g. `cwru-fe/`, `mfpt/`).
    #[arg(long)]
    pub only: Option<String>,
    /// Print one JSON object (the scoreboard with every record) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG: confusion matrix and per-record score margins.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Worker threads (default: the cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Give the diagnosis the file's shaft speed x this factor (robustness to a speed
    /// input that is a little off, e.g. 0.99: the fault lines then sit 1 % from where
    /// the given speed puts them).
    #[arg(long, default_value_t = 1.0)]
    pub rpm_scale: f64,
    /// The monitor's scoreboard instead: every record played twice through the monitor
    /// (the live node's logic, default parameters), hop by hop, beside `bearing
    /// diagnose`'s verdict on the whole record.
    #[arg(long)]
    pub monitor: bool,
    /// With --monitor: a monitor parameter instead of its default, as `-p` gives it to
    /// `bearing_monitor` (`long_block_s:=0`); repeatable.
    #[arg(short = 'p', long = "param", value_name = "NAME:=VALUE")]
    pub params: Vec<String>,
}

/// Read and plan the manifest, diagnose every case (at the file's speed x `rpm_scale`),
/// score.
pub fn evaluate(
    manifest: &Path,
    only: Option<&str>,
    threads: usize,
    rpm_scale: f64,
) -> Result<Scoreboard> {
    if !(rpm_scale.is_finite() && (0.5..=2.0).contains(&rpm_scale)) {
        bail!("rpm scale must be in [0.5, 2], got {rpm_scale}");
    }
    let text = std::fs::read_to_string(manifest)
        .with_context(|| format!("reading manifest {}", manifest.display()))?;
    let rows = parse_manifest(&text).with_context(|| format!("in {}", manifest.display()))?;
    let folder = manifest.parent().unwrap_or(Path::new("."));
    let cases: Vec<Case> = plan(&rows)
        .into_iter()
        .filter(|c| only.is_none_or(|o| c.path.contains(o)))
        .collect();
    if cases.is_empty() {
        bail!("{}: no labelled record to evaluate", manifest.display());
    }
    let results = map_on_threads(&cases, threads, |case| run_case(folder, case, rpm_scale));
    Ok(Scoreboard::new(results))
}

/// `f` of every item on `threads` threads (each takes the next item), the results in the
/// items' order, with a progress bar on stderr.
pub fn map_on_threads<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::with_capacity(items.len()));
    let progress = indicatif::ProgressBar::new(items.len() as u64);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                let r = f(item);
                progress.inc(1);
                if let Ok(mut v) = results.lock() {
                    v.push((i, r));
                }
            });
        }
    });
    progress.finish_and_clear();
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(i, _)| *i);
    results.into_iter().map(|(_, r)| r).collect()
}

/// Diagnose `channel` of a recording read once, as catalog bearing `bearing`, at the
/// file's speed x `rpm_scale`.
fn diagnose_channel(
    rec: &Recording,
    channel: &str,
    bearing: &str,
    rpm_scale: f64,
) -> Result<Diagnosis> {
    let path = rec.source.display();
    let signal = rec.channel(Some(channel))?;
    let fs = rec
        .sample_rate_hz
        .with_context(|| format!("{path}: no sample rate"))?;
    let rpm = rec.rpm.with_context(|| format!("{path}: no shaft speed"))?;
    let bearing = Catalog::builtin().get(bearing)?;
    let unit = signal.unit.unwrap_or(diagnosis::Unit::G);
    Ok(diagnosis::analyze(
        &signal.samples,
        fs,
        unit,
        rpm * rpm_scale / 60.0,
        bearing,
        &AnalysisConfig::default(),
        None,
    )?)
}

/// The strongest 1 x BPFI line over the pre-whitened paths [dB over the local floor].
fn bpfi_snr_db(d: &Diagnosis) -> f64 {
    d.paths
        .iter()
        .filter(|p| p.signal == PathSignal::Prewhitened)
        .flat_map(|p| p.families.iter())
        .filter(|f| f.family == FaultFamily::InnerRace)
        .flat_map(|f| f.lines.iter())
        .filter(|l| l.kind == LineKind::Harmonic { h: 1 })
        .map(|l| l.snr_db)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// For an investigated drive-end channel (`de_6205`: its own diagnosis, DE as SKF-6205):
/// where each bearing's BPFI is strongest. A line transmitted from one end is weaker at
/// the other; two sources, one at each end, show each bearing's BPFI strongest on its own
/// accelerometer.
fn localisation(rec: &Recording, de_6205: &Diagnosis, rpm_scale: f64) -> Result<String> {
    let snr = |channel, bearing| -> Result<f64> {
        Ok(bpfi_snr_db(&diagnose_channel(
            rec, channel, bearing, rpm_scale,
        )?))
    };
    let de_6205 = bpfi_snr_db(de_6205);
    let fe_6205 = snr("FE", "SKF-6205")?;
    let (fe_6203, de_6203) = (snr("FE", "SKF-6203")?, snr("DE", "SKF-6203")?);
    Ok(format!(
        "1xBPFI over floor: 6205 (drive end) DE {de_6205:.1} dB, FE {fe_6205:.1} dB; \
         6203 (fan end) FE {fe_6203:.1} dB, DE {de_6203:.1} dB"
    ))
}

fn run_case(folder: &Path, case: &Case, rpm_scale: f64) -> CaseResult {
    let diagnosed = read_recording(folder.join(&case.path))
        .map_err(anyhow::Error::from)
        .and_then(|rec| {
            let d = diagnose_channel(&rec, case.channel, case.bearing, rpm_scale)?;
            let note = (case.kind == CaseKind::Investigate)
                .then(|| localisation(&rec, &d, rpm_scale).unwrap_or_else(|e| format!("{e:#}")));
            Ok((d, note))
        });
    match diagnosed {
        Ok((d, note)) => CaseResult {
            note,
            case: case.clone(),
            verdict: Some(d.fault),
            confidence: d.confidence,
            margin: margin(&d, case.truth),
            reason: d.reason.clone(),
            paths: d
                .paths
                .iter()
                .map(|p| (p.name.clone(), p.verdict.fault))
                .collect(),
            error: None,
        },
        Err(e) => CaseResult {
            note: None,
            case: case.clone(),
            verdict: None,
            confidence: 0.0,
            margin: 0.0,
            reason: String::new(),
            paths: Vec::new(),
            error: Some(format!("{e:#}")),
        },
    }
}

/// Truth family score minus the best other family's, on the path where it is largest;
/// for `none`, minus the best detected family score (0 when nothing is detected).
fn margin(d: &Diagnosis, truth: Fault) -> f64 {
    let per_path = d.paths.iter().map(|p| {
        let truth_score = p
            .scores
            .iter()
            .filter(|(f, _, _)| Fault::from(*f) == truth)
            .map(|s| s.2)
            .fold(0.0, f64::max);
        let other = p
            .scores
            .iter()
            .filter(|(f, detected, _)| {
                Fault::from(*f) != truth && (truth != Fault::None || *detected)
            })
            .map(|s| s.2)
            .fold(0.0, f64::max);
        truth_score - other
    });
    per_path.fold(f64::NEG_INFINITY, f64::max).max(-1e3)
}

pub fn run(args: &EvaluateArgs) -> Result<()> {
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if args.monitor {
        if args.rpm_scale != 1.0 {
            bail!("--rpm-scale is for the diagnosis scoreboard, not with --monitor");
        }
        let board = super::evaluate_monitor::evaluate_monitor(
            &args.manifest,
            args.only.as_deref(),
            threads,
            &args.params,
        )?;
        if let Some(path) = &args.plot {
            super::evaluate_monitor_plot::plot(path, &board)?;
        }
        if args.json {
            println!("{}", serde_json::to_string_pretty(&board)?);
        } else {
            super::evaluate_monitor::print_text(&board);
        }
        return Ok(());
    }
    let board = evaluate(
        &args.manifest,
        args.only.as_deref(),
        threads,
        args.rpm_scale,
    )?;
    if let Some(path) = &args.plot {
        super::evaluate_plot::plot(path, &board)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&board)?);
    } else {
        if args.rpm_scale != 1.0 {
            println!(
                "speed given to the diagnosis: the file's x {} (--rpm-scale)",
                args.rpm_scale
            );
        }
        print_text(&board);
    }
    Ok(())
}

fn verdict_text(r: &CaseResult) -> &'static str {
    r.verdict.map_or("FAILED", Fault::name)
}

fn outcome(r: &CaseResult) -> &'static str {
    match r.case.kind {
        CaseKind::Investigate => "see note",
        _ if r.verdict.is_none() => "FAILED",
        _ if r.right() => "ok",
        _ if r.wrong_family() => "WRONG FAMILY",
        _ => "miss",
    }
}

fn print_figures(name: &str, f: &Figures) {
    println!(
        "{name:<8} fault records {:>2}: right {:>2}, wrong family {}, none {}, failed {} | {} | healthy checks none {}/{}",
        f.fault_records,
        f.right,
        f.wrong_family,
        f.none,
        f.failed,
        f.recall_text(),
        f.healthy_none,
        f.healthy_checks
    );
}

fn print_text(board: &Scoreboard) {
    println!(
        "{:<46} {:<3} {:<9} {:<11} {:<11} {:>6} {:>7}  outcome",
        "record", "ch", "bearing", "truth", "verdict", "conf", "margin"
    );
    for r in &board.results {
        let name = r.case.path.rsplit('/').next().unwrap_or(&r.case.path);
        println!(
            "{:<46} {:<3} {:<9} {:<11} {:<11} {:>6.2} {:>7.1}  {}",
            name,
            r.case.channel,
            r.case.bearing,
            Fault::name(r.case.truth),
            verdict_text(r),
            r.confidence,
            r.margin,
            outcome(r)
        );
        if let Some(e) = &r.error {
            println!("    error: {e}");
        }
        if let Some(n) = &r.note {
            println!("    {n}");
        }
    }
    println!();
    println!("confusion matrix (fault records; rows truth, columns verdict):");
    let mut header = format!("{:<12}", "");
    for c in VERDICT_COLUMNS {
        header.push_str(&format!("{:>11}", Fault::name(c)));
    }
    header.push_str(&format!("{:>11}", "failed"));
    println!("{header}");
    for (t, row) in TRUTH_ROWS.iter().zip(&board.confusion) {
        let mut line = format!("{:<12}", Fault::name(*t));
        for n in row {
            line.push_str(&format!("{n:>11}"));
        }
        println!("{line}");
    }
    println!();
    print_figures("all", &board.all);
    for (part, f) in &board.parts {
        print_figures(part.name(), f);
    }
    let investigated: Vec<&CaseResult> = board
        .results
        .iter()
        .filter(|r| r.case.kind == CaseKind::Investigate)
        .collect();
    if !investigated.is_empty() {
        let named = investigated
            .iter()
            .filter(|r| r.verdict == Some(Fault::InnerRace))
            .count();
        println!(
            "not counted: DE channel of {} fan-end inner-race records ({} say inner_race): {}",
            investigated.len(),
            named,
            DRIVE_END_DURING_FAN_END_IR
        );
    }
}
