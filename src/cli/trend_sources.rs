//! `bearing trend --db FILE` (what a monitor node stored: JSON lines, CSV, the plot per
//! channel) and `bearing trend --bag BAG` (the monitor's trend from a recorded
//! accelerometer topic: the monitor run offline on the bag, [`crate::ros::replay`], its
//! trend points printed and plotted as for a FEMTO folder).

use super::trend::{point_line, summary_line, summary_text, PointLine, SummaryLine, TrendArgs};
use super::trend_plot::{plot, PlotContext};
use crate::io::trend_store::{StoredPoint, TrendStore};
use crate::ros::bag::Bag;
use crate::ros::replay::{replay, InputTopics, ReplayOutput};
use crate::trend::baseline::{median, Baseline};
use crate::trend::{RulEstimate, TrendPoint, TrendSettings};
use anyhow::{bail, Context, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The engine's defaults (smoothing, alert level) for the plots.
fn defaults() -> TrendSettings {
    TrendSettings::new(10.0, 196.133)
}

/// The plot of channel `channel`: `base` itself for a single channel, else `base` with
/// the channel's name (`/` as `_`) before the extension.
fn plot_path(base: &Path, channel: &str, several: bool) -> PathBuf {
    if !several {
        return base.to_path_buf();
    }
    let stem = base
        .file_stem()
        .map_or("trend".into(), |s| s.to_string_lossy());
    let tag: String = channel
        .trim_start_matches('/')
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    base.with_file_name(format!("{stem}-{tag}.png"))
}

/// Stored points as the plot reads them: the smoothed values are the running medians of
/// `smoothing` raw points (as the engine smoothed them; a downsampled point is its own).
pub fn trend_points(stored: &[StoredPoint], smoothing: usize) -> Vec<TrendPoint> {
    let mut recent: Vec<[f64; 7]> = Vec::new();
    stored
        .iter()
        .map(|p| {
            let indicators = p.indicators();
            let values = indicators.values();
            let smoothed = if p.level == 0 {
                recent.push(values);
                if recent.len() > smoothing.max(1) {
                    recent.remove(0);
                }
                std::array::from_fn(|i| {
                    median(&mut recent.iter().map(|v| v[i]).collect::<Vec<_>>())
                })
            } else {
                values
            };
            TrendPoint {
                t_s: p.t_s,
                indicators,
                smoothed,
                z: None,
                health_index: p.health_index,
                alarm: p.alarm,
                rul: RulEstimate {
                    rul_s: p.rul_s,
                    low_s: p.rul_low_s,
                    high_s: p.rul_high_s,
                },
            }
        })
        .collect()
}

/// One channel's plot; `settings` the engine's (the monitor's for a bag, the defaults
/// for a store, which does not keep them).
fn plot_channel(
    path: &Path,
    title: &str,
    baseline: Option<&Baseline>,
    failure_peak_g: f64,
    settings: &TrendSettings,
    points: &[TrendPoint],
) -> Result<()> {
    let ctx = PlotContext {
        title,
        baseline,
        failure_peak_g,
        settings,
        life_complete: false,
    };
    plot(path, &ctx, points)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// `bearing trend --db FILE [--csv OUT] [--plot PNG]`: every stored point of every
/// channel as JSON lines (and CSV rows), and one plot per channel.
pub fn show_store(args: &TrendArgs, db: &Path) -> Result<()> {
    if !db.is_file() {
        bail!("{}: no such trend store", db.display());
    }
    let store = TrendStore::open(db).with_context(|| format!("opening {}", db.display()))?;
    let mut writer = match &args.csv {
        Some(path) => Some(
            ::csv::Writer::from_path(path)
                .with_context(|| format!("creating {}", path.display()))?,
        ),
        None => None,
    };
    let channels = store.channels()?;
    let mut out = std::io::stdout().lock();
    for channel in &channels {
        let stored = store.points(channel)?;
        for p in &stored {
            writeln!(out, "{}", serde_json::to_string(p)?)?;
            if let Some(w) = writer.as_mut() {
                w.serialize(p)?;
            }
        }
        if let Some(base) = &args.plot {
            let baseline = store.load(channel)?.and_then(|s| s.baseline);
            let points = trend_points(&stored, defaults().smoothing_points);
            let path = plot_path(base, channel, channels.len() > 1);
            let title = format!(
                "{}  channel {channel}  ({} points)",
                db.display(),
                stored.len()
            );
            plot_channel(
                &path,
                &title,
                baseline.as_ref(),
                args.failure_peak_g,
                &defaults(),
                &points,
            )?;
        }
    }
    if let Some(mut w) = writer {
        w.flush()?;
    }
    Ok(())
}

/// A `--json` line of a bag's trend: the channel and the point's fields.
#[derive(Serialize)]
struct ChannelLine<'a> {
    channel: &'a str,
    #[serde(flatten)]
    point: PointLine,
}

/// The summary line of a bag's channel.
#[derive(Serialize)]
struct ChannelSummary<'a> {
    channel: &'a str,
    #[serde(flatten)]
    summary: SummaryLine,
}

/// `bearing trend --bag BAG`: the monitor (settings from `--params-file` and `-p`, as
/// `bearing replay`) over the bag; each channel's trend points printed and plotted.
pub fn run_bag(args: &TrendArgs, bag_path: &Path) -> Result<()> {
    let settings = super::replay::settings_of(args.params_file.as_ref(), &args.params)?;
    let bag = Bag::open(bag_path)?;
    let defaults_topics = InputTopics::for_speed_input(&settings.speed_input);
    let topics = InputTopics {
        vibration: args.vibration_topic.clone(),
        imu: args.vibration_topic.clone(),
        shaft_speed: args
            .speed_topic
            .clone()
            .unwrap_or(defaults_topics.shaft_speed),
    };
    type Channel = (Vec<TrendPoint>, Option<Baseline>, f64);
    let mut channels: BTreeMap<String, Channel> = BTreeMap::new();
    replay(&bag, &settings, &topics, "bearing_monitor", |_, out| {
        if let ReplayOutput::Trend(t) = out {
            let c = channels
                .entry(t.message.header.frame_id.clone())
                .or_default();
            c.0.push(t.update.point);
            c.1 = t.update.state.baseline;
            c.2 = t.message.failure_peak_m_s2;
        }
        Ok(())
    })
    .map_err(|e| anyhow::anyhow!("{}: {e}", bag_path.display()))?;
    if channels.is_empty() {
        bail!(
            "{}: no trend point (the bag holds less than one full window of {}, or no speed)",
            bag_path.display(),
            topics.vibration
        );
    }
    let mut out = std::io::stdout().lock();
    for (channel, (points, baseline, failure)) in &channels {
        let summary = summary_line(points);
        if args.json {
            for p in points {
                let line = ChannelLine {
                    channel,
                    point: point_line(p),
                };
                writeln!(out, "{}", serde_json::to_string(&line)?)?;
            }
            let line = ChannelSummary { channel, summary };
            writeln!(out, "{}", serde_json::to_string(&line)?)?;
        } else {
            let what = format!(
                "{} points every {} s, last at",
                summary.summary.snapshots, settings.trend_interval_s
            );
            let text = summary_text(&summary.summary, &what, "point");
            writeln!(out, "{channel}: {text}")?;
        }
        if let Some(base) = &args.plot {
            let path = plot_path(base, channel, channels.len() > 1);
            let title = format!(
                "{}  {} channel {channel}  ({}, every {} s)",
                bag_path.display(),
                topics.vibration,
                settings.bearing,
                settings.trend_interval_s
            );
            let g = failure / crate::io::femto::STANDARD_GRAVITY_M_S2;
            plot_channel(
                &path,
                &title,
                baseline.as_ref(),
                g,
                &settings.trend(),
                points,
            )?;
        }
    }
    Ok(())
}
