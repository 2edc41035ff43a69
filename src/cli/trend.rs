//! `bearing trend`: the trend engine over one bearing's folder of FEMTO / PRONOSTIA
//! snapshots (one JSON line per snapshot and a summary, or a PNG), or with `--score`
//! the prognosis scoreboard over several whole lives.

use crate::bearing::Catalog;
use crate::io::femto::{
    clock_disagreements, folder_settings, FemtoFolder, FEMTO_SAMPLE_RATE_HZ,
    PRONOSTIA_REFERENCE_LIFE_S, STANDARD_GRAVITY_M_S2,
};
use crate::trend::{
    indicators, IndicatorBands, Indicators, TrendEngine, TrendPoint, TrendSettings,
};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

#[derive(Args, Debug, Clone)]
pub struct TrendArgs {
    /// Folder(s) of acc_NNNNN.csv snapshots (one bearing each; several with --score).
    pub dirs: Vec<PathBuf>,
    /// Bearing id from the catalog.
    #[arg(long, default_value = "PRONOSTIA")]
    pub bearing: String,
    /// Shaft speed [r/min]. With --score, a folder named BearingC_k takes its PRONOSTIA
    /// condition's speed (C = 1, 2, 3: 1800, 1650, 1500 r/min) when --rpm is not given.
    #[arg(long)]
    pub rpm: Option<f64>,
    /// One JSON line per snapshot, then a summary line.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG of the life: indicators, health index, stages, RUL against the truth.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The failure threshold on the peak acceleration [g] (the PRONOSTIA tests stopped
    /// when the vibration passed 20 g).
    #[arg(long, default_value_t = 20.0)]
    pub failure_peak_g: f64,
    /// The population's median life at this folder's operating condition [s]: the RUL
    /// while nothing degrades, and the age from which a sustained departure is a danger.
    /// Default: PRONOSTIA's, carried to the condition of a folder named BearingC_k (else
    /// condition 1's, 8500 s). Give it for any other rig.
    #[arg(long, conflicts_with = "score")]
    pub prior_life_s: Option<f64>,
    /// Which accelerometer: both (the worse of the two, indicator by indicator), or one.
    #[arg(long, value_enum, default_value_t = Axis::Both)]
    pub axis: Axis,
    /// The prognosis scoreboard over the folders' whole lives (and cuts of them).
    #[arg(long)]
    pub score: bool,
    /// Worker threads (default: the cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Show what a trend store (a monitor's `trend_db`, SQLite) holds: one JSON line per
    /// stored point of every channel, with --plot one PNG per channel (no folder then).
    #[arg(long, conflicts_with = "bag")]
    pub db: Option<PathBuf>,
    /// With --db: also export the stored points as CSV.
    #[arg(long, requires = "db")]
    pub csv: Option<PathBuf>,
    /// The monitor's trend from a bag (rosbag2 MCAP) of a recorded accelerometer topic:
    /// the monitor run offline on it (as `bearing replay`), its trend points per channel
    /// (`-p trend_interval_s:=...`; the bearing is the monitor's `bearing` parameter).
    #[arg(long)]
    pub bag: Option<PathBuf>,
    /// With --bag: the vibration topic (VibrationBatch, or Imu with vibration_input:=imu).
    #[arg(long, default_value = "/vibration", requires = "bag")]
    pub vibration_topic: String,
    /// With --bag: the speed topic (default after speed_input, as `bearing replay`).
    #[arg(long, requires = "bag")]
    pub speed_topic: Option<String>,
    /// With --bag: a monitor parameter file (e.g. params/monitor.yaml).
    #[arg(long, requires = "bag")]
    pub params_file: Option<PathBuf>,
    /// With --bag: a monitor parameter NAME:=VALUE (repeatable; overrides the file).
    #[arg(
        short = 'p',
        long = "param",
        value_name = "NAME:=VALUE",
        requires = "bag"
    )]
    pub params: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Axis {
    Both,
    Horizontal,
    Vertical,
}

/// One folder's run: the trend points, in file order, and what the reader noticed.
#[derive(Debug, Clone)]
pub struct FolderTrend {
    pub dir: PathBuf,
    pub points: Vec<TrendPoint>,
    /// Snapshots whose clock step disagrees with the nominal 10 s (the clock is not used).
    pub clock_disagreements: usize,
    /// Snapshot numbers missing between the first and the last.
    pub missing_numbers: u64,
    /// The baseline at the end of the run (`None` if never learned).
    pub baseline: Option<crate::trend::baseline::Baseline>,
    pub settings: TrendSettings,
}

/// The indicators of every snapshot of `dir` (read and computed on `threads` threads),
/// then the engine over them in file order, with [`folder_settings`].
pub fn trend_folder(
    dir: &Path,
    bearing: &str,
    rpm: f64,
    axis: Axis,
    failure_peak_g: f64,
    threads: usize,
    show_progress: bool,
) -> Result<FolderTrend> {
    let settings = folder_settings(dir, failure_peak_g, PRONOSTIA_REFERENCE_LIFE_S)?;
    trend_folder_with(dir, bearing, rpm, axis, settings, threads, show_progress)
}

/// [`trend_folder`] with the engine's settings given.
pub fn trend_folder_with(
    dir: &Path,
    bearing: &str,
    rpm: f64,
    axis: Axis,
    settings: TrendSettings,
    threads: usize,
    show_progress: bool,
) -> Result<FolderTrend> {
    run_engine(
        &folder_indicators(dir, bearing, rpm, axis, threads, show_progress)?,
        settings,
    )
}

/// A folder's snapshots as indicators, in file order.
#[derive(Debug, Clone)]
pub struct FolderIndicators {
    pub dir: PathBuf,
    /// (t_s, indicators, the snapshot's file) per snapshot.
    pub points: Vec<(f64, Indicators, PathBuf)>,
    pub clock_disagreements: usize,
    pub missing_numbers: u64,
}

/// The engine over a folder's indicators.
pub fn run_engine(read: &FolderIndicators, settings: TrendSettings) -> Result<FolderTrend> {
    let mut engine = TrendEngine::new(settings)?;
    let points = read
        .points
        .iter()
        .enumerate()
        .map(|(k, (t_s, ind, path))| {
            engine
                .push(*t_s, ind)
                .with_context(|| format!("{}: snapshot {k}", path.display()))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(FolderTrend {
        dir: read.dir.clone(),
        points,
        clock_disagreements: read.clock_disagreements,
        missing_numbers: read.missing_numbers,
        baseline: engine.state().baseline.clone(),
        settings,
    })
}

/// The indicators of every snapshot of `dir`, read and computed on `threads` threads.
pub fn folder_indicators(
    dir: &Path,
    bearing: &str,
    rpm: f64,
    axis: Axis,
    threads: usize,
    show_progress: bool,
) -> Result<FolderIndicators> {
    if !(rpm.is_finite() && rpm > 0.0) {
        bail!("--rpm must be a finite speed > 0 r/min, got {rpm}");
    }
    let bearing = Catalog::builtin().get(bearing)?;
    let folder = FemtoFolder::open(dir)?;
    let n = folder.files.len();
    let progress = if show_progress {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let next = AtomicUsize::new(0);
    type Read = (usize, Result<(Indicators, Option<f64>)>);
    let results: Mutex<Vec<Read>> = Mutex::new(Vec::with_capacity(n));
    let bands_cache: Mutex<Option<(usize, IndicatorBands)>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..threads.clamp(1, n) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= n {
                    break;
                }
                let r = folder
                    .read(k)
                    .map_err(anyhow::Error::from)
                    .and_then(|snap| {
                        let len = snap.horizontal_g.len();
                        let bands = {
                            let mut cache = bands_cache
                                .lock()
                                .map_err(|_| anyhow::anyhow!("poisoned"))?;
                            match *cache {
                                Some((l, b)) if l == len => b,
                                _ => {
                                    let b = IndicatorBands::new(
                                        bearing,
                                        rpm,
                                        FEMTO_SAMPLE_RATE_HZ,
                                        len,
                                    )?;
                                    *cache = Some((len, b));
                                    b
                                }
                            }
                        };
                        let of = |g: &[f64]| -> Result<Indicators> {
                            let a: Vec<f64> = g.iter().map(|v| v * STANDARD_GRAVITY_M_S2).collect();
                            indicators(&a, &bands)
                                .with_context(|| format!("{}: indicators", snap.path.display()))
                        };
                        let ind = match axis {
                            Axis::Horizontal => of(&snap.horizontal_g)?,
                            Axis::Vertical => of(&snap.vertical_g)?,
                            Axis::Both => of(&snap.horizontal_g)?.worse_of(&of(&snap.vertical_g)?),
                        };
                        Ok((ind, snap.clock_s))
                    });
                progress.inc(1);
                if let Ok(mut v) = results.lock() {
                    v.push((k, r));
                }
            });
        }
    });
    progress.finish_and_clear();
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(k, _)| *k);
    let mut points = Vec::with_capacity(n);
    let mut clocks = Vec::with_capacity(n);
    for (k, r) in results {
        let (ind, clock) = r?;
        points.push((folder.nominal_t_s(k), ind, folder.files[k].1.clone()));
        clocks.push((folder.files[k].0, clock));
    }
    Ok(FolderIndicators {
        dir: dir.to_path_buf(),
        points,
        clock_disagreements: clock_disagreements(&clocks),
        missing_numbers: folder.missing_numbers(),
    })
}

/// The JSON line of one snapshot (fields in the order; `null` where unknown).
#[derive(Debug, Serialize)]
pub struct PointLine {
    pub t_s: f64,
    pub health_index: Option<f64>,
    pub alarm: &'static str,
    pub rul_s: Option<f64>,
    pub rul_low_s: Option<f64>,
    pub rul_high_s: Option<f64>,
}

/// The summary of a run: the stages' first times and the RUL made at the last point.
#[derive(Debug, Serialize)]
pub struct Summary {
    pub snapshots: usize,
    pub end_s: Option<f64>,
    pub first_alert_s: Option<f64>,
    pub first_danger_s: Option<f64>,
    pub rul_s: Option<f64>,
    pub rul_low_s: Option<f64>,
    pub rul_high_s: Option<f64>,
}

/// The last line of `--json`.
#[derive(Debug, Serialize)]
pub struct SummaryLine {
    pub summary: Summary,
}

/// The JSON line of one point (serialise it for the line: a `serde_json::Value`
/// would sort the keys).
pub fn point_line(p: &TrendPoint) -> PointLine {
    let finite = |v: Option<f64>| v.filter(|x| x.is_finite());
    PointLine {
        t_s: p.t_s,
        health_index: finite(p.health_index),
        alarm: p.alarm.name(),
        rul_s: finite(p.rul.rul_s),
        rul_low_s: finite(p.rul.low_s),
        rul_high_s: finite(p.rul.high_s),
    }
}

/// The summary in words: `<what> T s; first alert A s, first danger D s; RUL at the last
/// <point> R s [low .. high]` (`-` where not known).
pub fn summary_text(s: &Summary, what: &str, point: &str) -> String {
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.0}"));
    format!(
        "{what} {} s; first alert {} s, first danger {} s; RUL at the last {point} {} s [{} .. {}]",
        f(s.end_s),
        f(s.first_alert_s),
        f(s.first_danger_s),
        f(s.rul_s),
        f(s.rul_low_s),
        f(s.rul_high_s)
    )
}

/// The summary line.
pub fn summary_line(points: &[TrendPoint]) -> SummaryLine {
    let first = |stage| points.iter().find(|p| p.alarm >= stage).map(|p| p.t_s);
    let last = points.last();
    SummaryLine {
        summary: Summary {
            snapshots: points.len(),
            end_s: last.map(|p| p.t_s),
            first_alert_s: first(crate::trend::AlarmStage::Alert),
            first_danger_s: first(crate::trend::AlarmStage::Danger),
            rul_s: last.and_then(|p| p.rul.rul_s),
            rul_low_s: last.and_then(|p| p.rul.low_s),
            rul_high_s: last.and_then(|p| p.rul.high_s),
        },
    }
}

pub fn run(args: &TrendArgs) -> Result<()> {
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if let Some(db) = &args.db {
        return super::trend_sources::show_store(args, db);
    }
    if let Some(bag) = &args.bag {
        return super::trend_sources::run_bag(args, bag);
    }
    if args.score {
        return super::trend_score::run(args, threads);
    }
    let [dir] = args.dirs.as_slice() else {
        bail!("give one folder of snapshots (several only with --score)");
    };
    let rpm = args
        .rpm
        .context("--rpm is needed (the shaft speed in r/min, e.g. 1800)")?;
    let mut settings = folder_settings(dir, args.failure_peak_g, PRONOSTIA_REFERENCE_LIFE_S)?;
    if let Some(life_s) = args.prior_life_s {
        if !(life_s.is_finite() && life_s > 0.0) {
            bail!("--prior-life-s must be a life in seconds > 0, got {life_s}");
        }
        settings.prior_life_s = life_s;
    }
    let run = trend_folder_with(dir, &args.bearing, rpm, args.axis, settings, threads, true)?;
    if run.clock_disagreements > 0 || run.missing_numbers > 0 {
        eprintln!(
            "note: {}: {} snapshot clock steps disagree with the nominal 10 s, {} snapshot numbers missing; times follow the file numbers",
            dir.display(),
            run.clock_disagreements,
            run.missing_numbers
        );
    }
    if let Some(path) = &args.plot {
        let title = format!("{}  ({}, {rpm} r/min)", dir.display(), args.bearing);
        let ctx = super::trend_plot::PlotContext {
            title: &title,
            baseline: run.baseline.as_ref(),
            failure_peak_g: args.failure_peak_g,
            settings: &run.settings,
            life_complete: true,
        };
        super::trend_plot::plot(path, &ctx, &run.points)?;
    }
    let summary = summary_line(&run.points);
    if args.json {
        let mut out = std::io::stdout().lock();
        for p in &run.points {
            writeln!(out, "{}", serde_json::to_string(&point_line(p))?)?;
        }
        writeln!(out, "{}", serde_json::to_string(&summary)?)?;
    } else {
        let what = format!("{} snapshots, end", summary.summary.snapshots);
        println!(
            "{}: {}",
            dir.display(),
            summary_text(&summary.summary, &what, "snapshot")
        );
    }
    Ok(())
}
