//! `bearing trend --score DIR...`: the prognosis scoreboard over whole runs to failure
//! (the last snapshot of each folder is its end of life): lead times of `alert` and
//! `danger`, alarms in the first half, the PHM 2012 accuracy of the RUL at cuts.

use super::trend::{trend_folder, Axis, TrendArgs};
use crate::evaluation::prognosis::{figures, score_life, LifeScore, PrognosisFigures};
use crate::io::femto::pronostia_rpm;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The scoreboard of several lives.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PrognosisBoard {
    pub lives: Vec<LifeScore>,
    pub figures: PrognosisFigures,
}

/// Scores each folder (a whole life), `threads` folders at a time. A folder's speed is
/// `rpm`, else its PRONOSTIA condition's.
pub fn score_folders(
    dirs: &[PathBuf],
    bearing: &str,
    rpm: Option<f64>,
    axis: Axis,
    failure_peak_g: f64,
    threads: usize,
) -> Result<PrognosisBoard> {
    if dirs.is_empty() {
        bail!("--score needs at least one folder of snapshots");
    }
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Result<LifeScore>)>> = Mutex::new(Vec::new());
    // folders in parallel, each read on one thread: the folders outnumber the cores
    std::thread::scope(|s| {
        for _ in 0..threads.clamp(1, dirs.len()) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(dir) = dirs.get(i) else { break };
                let r = score_one(dir, bearing, rpm, axis, failure_peak_g);
                if let Ok(mut v) = results.lock() {
                    v.push((i, r));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(i, _)| *i);
    let lives = results
        .into_iter()
        .map(|(_, r)| r)
        .collect::<Result<Vec<_>>>()?;
    let figures = figures(&lives);
    Ok(PrognosisBoard { lives, figures })
}

fn score_one(
    dir: &Path,
    bearing: &str,
    rpm: Option<f64>,
    axis: Axis,
    failure_peak_g: f64,
) -> Result<LifeScore> {
    let rpm = rpm.or_else(|| pronostia_rpm(dir)).with_context(|| {
        format!(
            "{}: no --rpm, and the folder is not named BearingC_k",
            dir.display()
        )
    })?;
    let run = trend_folder(dir, bearing, rpm, axis, failure_peak_g, 1, false)?;
    let name = dir.file_name().map_or_else(
        || dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    Ok(score_life(&name, &run.points))
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.0}"))
}

pub fn run(args: &TrendArgs, threads: usize) -> Result<()> {
    let board = score_folders(
        &args.dirs,
        &args.bearing,
        args.rpm,
        args.axis,
        args.failure_peak_g,
        threads,
    )?;
    if args.json {
        println!("{}", serde_json::to_string(&board)?);
        return Ok(());
    }
    println!(
        "{:<12} {:>6} {:>7} {:>11} {:>11} {:>10} {:>10}  cuts (fraction: true RUL / estimate -> accuracy)",
        "bearing", "points", "end_s", "alert_lead", "danger_lead", "alert_1st", "danger_1st"
    );
    for l in &board.lives {
        let cuts: Vec<String> = l
            .cuts
            .iter()
            .map(|c| {
                format!(
                    "{:.2}: {:.0}/{} -> {:.2}",
                    c.fraction,
                    c.true_rul_s,
                    opt(c.rul_s),
                    c.accuracy
                )
            })
            .collect();
        println!(
            "{:<12} {:>6} {:>7.0} {:>11} {:>11} {:>10} {:>10}  {}  mean {:.3}",
            l.name,
            l.points,
            l.end_s,
            opt(l.alert_lead_s),
            opt(l.danger_lead_s),
            if l.alert_in_first_half { "yes" } else { "no" },
            if l.danger_in_first_half { "yes" } else { "no" },
            cuts.join(", "),
            l.mean_cut_accuracy
        );
    }
    let f = &board.figures;
    println!(
        "{} lives: danger before the end {}, >= 10 min before {}; danger in the first half {}, alert in the first half {}; mean cut accuracy {:.3}",
        f.lives,
        f.danger_before_end,
        f.danger_10_min_before_end,
        f.danger_in_first_half,
        f.alert_in_first_half,
        f.mean_cut_accuracy
    );
    if let Some(path) = &args.plot {
        eprintln!(
            "note: --plot is for one folder; {} not written with --score",
            path.display()
        );
    }
    Ok(())
}
