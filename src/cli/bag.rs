//! `bearing bag write | info`: rosbag2 MCAP bags of `vibration` and `shaft_speed` from a
//! recording file or from the simulator, and what a bag holds.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};

use crate::bearing::Catalog;
use crate::io::read_recording_at;
use crate::model::Simulation;
use crate::ros::bag::{Bag, BagInfo, BagWriter, OfferedQos};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::std_msgs::Header;
use crate::ros::messages::{ShaftSpeed, VibrationBatch};
use crate::ros::sim_node::model_config;
use crate::ros::sim_node::params::SimSettings;

/// Topic of the vibration batches in a bag.
pub const VIBRATION_TOPIC: &str = "/vibration";
/// Topic of the shaft speed in a bag.
pub const SPEED_TOPIC: &str = "/shaft_speed";

#[derive(Subcommand, Debug)]
pub enum BagCommand {
    /// Write a bag of /vibration (VibrationBatch) and /shaft_speed (ShaftSpeed) from a
    /// recording (--recording) or from the simulator (--sim).
    Write(WriteArgs),
    /// Topics, types, counts, time span and QoS of a bag.
    Info(InfoArgs),
}

#[derive(Args, Debug)]
pub struct WriteArgs {
    /// Recording: .mat (CWRU, MFPT), .wav or .csv.
    #[arg(long, conflicts_with = "sim", required_unless_present = "sim")]
    pub recording: Option<PathBuf>,
    /// Run the simulator (model::Simulation, as bearing_sim) instead of reading a file.
    #[arg(long)]
    pub sim: bool,
    /// Output bag folder (must not exist, or be empty).
    #[arg(long)]
    pub out: PathBuf,
    /// Bearing id from the catalog (the simulated bearing; stored in the bag's custom data).
    #[arg(long, default_value = "SKF-6205")]
    pub bearing: String,
    /// Recording channel: exact name or DE / FE / BA / gs. Default: the only one, else DE.
    #[arg(long)]
    pub channel: Option<String>,
    /// Shaft speed [r/min] (overrides the file's; the simulator's speed).
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Sample rate [Hz] (overrides the file's; the simulator's, default 25600).
    #[arg(long, allow_negative_numbers = true)]
    pub fs: Option<f64>,
    /// Samples per VibrationBatch.
    #[arg(long, default_value_t = 1024)]
    pub batch: usize,
    /// header.frame_id of the batches (default: the channel asked for, else `de_accel`).
    #[arg(long)]
    pub frame_id: Option<String>,
    /// ShaftSpeed messages per second.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub speed_rate_hz: f64,
    /// Time of the first sample [s since the epoch] (default: now).
    #[arg(long, allow_negative_numbers = true)]
    pub start_s: Option<f64>,
    /// Simulated duration [s] (--sim).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub duration_s: f64,
    /// Simulated inner-race defect [um] (--sim; 0 healthy).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub defect_um: f64,
    /// Simulated radial load [N] (--sim).
    #[arg(long, default_value_t = 50.0, allow_negative_numbers = true)]
    pub load_n: f64,
    /// Noise seed (--sim).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the signal this many times back to back (stamps go on: a plant signal that
    /// continues), 1..=1000.
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
}

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// Bag folder (or one .mcap file).
    pub bag: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `bearing bag ...`.
pub fn run(command: &BagCommand) -> Result<()> {
    match command {
        BagCommand::Write(args) => {
            let info = write(args)?;
            println!(
                "wrote {} ({} messages, {:.3} s)",
                args.out.display(),
                info.message_count,
                info.duration_ns as f64 * 1e-9
            );
            Ok(())
        }
        BagCommand::Info(args) => info(&args.bag, args.json),
    }
}

/// A signal to write: samples in `unit`, at `fs`, with the shaft speed.
struct Source {
    samples: Vec<f64>,
    unit: &'static str,
    fs: f64,
    rpm: f64,
    frame_id: String,
    origin: String,
}

fn recording_source(path: &Path, args: &WriteArgs) -> Result<Source> {
    let rec =
        read_recording_at(path, args.fs).with_context(|| format!("reading {}", path.display()))?;
    let channel = match rec.channel(args.channel.as_deref()) {
        Ok(c) => c,
        Err(e) if args.channel.is_none() => rec.channel(Some("DE")).map_err(|_| e)?,
        Err(e) => return Err(e.into()),
    };
    let unit = match channel.unit {
        Some(unit) => unit.symbol(),
        None => bail!(
            "the unit of channel {} is not stated in the file (the bag must carry one)",
            channel.name
        ),
    };
    let fs = args.fs.or(rec.sample_rate_hz).with_context(|| {
        format!(
            "{} does not state its sample rate: pass --fs HZ",
            path.display()
        )
    })?;
    let rpm = args.rpm.or(rec.rpm).with_context(|| {
        format!(
            "{} does not state the shaft speed: pass --rpm R",
            path.display()
        )
    })?;
    Ok(Source {
        samples: channel.samples.clone(),
        unit,
        fs,
        rpm,
        frame_id: args
            .frame_id
            .clone()
            .or_else(|| args.channel.clone())
            .unwrap_or_else(|| "de_accel".into()),
        origin: format!("{} {}", path.display(), channel.name),
    })
}

fn sim_source(args: &WriteArgs) -> Result<Source> {
    let mut s = SimSettings {
        bearing: args.bearing.clone(),
        defect_um: args.defect_um,
        load_n: args.load_n,
        seed: args.seed,
        ..SimSettings::default()
    };
    if let Some(rpm) = args.rpm {
        s.rpm = rpm;
    }
    if let Some(fs) = args.fs {
        s.sample_rate = fs;
    }
    if !(args.duration_s.is_finite() && args.duration_s > 0.0 && args.duration_s <= 3600.0) {
        bail!(
            "--duration-s must be 0 < s <= 3600, got {}",
            args.duration_s
        );
    }
    let bearing = Catalog::builtin().get(&s.bearing)?.clone();
    let mut sim = Simulation::new(&bearing, &model_config(&s)).context("model configuration")?;
    let n = (args.duration_s * s.sample_rate).round() as usize;
    let signals = sim.advance(n).context("simulation")?;
    Ok(Source {
        samples: signals.measured().to_vec(),
        unit: "m/s^2",
        fs: s.sample_rate,
        rpm: s.rpm,
        frame_id: args.frame_id.clone().unwrap_or_else(|| s.frame_id.clone()),
        origin: format!(
            "simulation {} at {} r/min, defect {} um, load {} N, seed {}",
            s.bearing, s.rpm, s.defect_um, s.load_n, s.seed
        ),
    })
}

/// Writes the bag `args` describe; returns what it holds.
pub fn write(args: &WriteArgs) -> Result<BagInfo> {
    let mut source = match &args.recording {
        Some(path) => recording_source(path, args)?,
        None => sim_source(args)?,
    };
    if !(1..=1000).contains(&args.repeat) {
        bail!("--repeat must be 1..=1000, got {}", args.repeat);
    }
    source.samples = source.samples.repeat(args.repeat);
    if !(source.fs.is_finite() && source.fs > 0.0) {
        bail!(
            "sample rate must be a finite rate > 0 Hz, got {}",
            source.fs
        );
    }
    if !(source.rpm.is_finite() && source.rpm >= 0.0) {
        bail!(
            "shaft speed must be finite and >= 0 r/min, got {}",
            source.rpm
        );
    }
    if !(1..=1 << 20).contains(&args.batch) {
        bail!("--batch must be 1..=1048576 samples, got {}", args.batch);
    }
    if !(args.speed_rate_hz.is_finite() && args.speed_rate_hz > 0.0) {
        bail!("--speed-rate-hz must be > 0, got {}", args.speed_rate_hz);
    }
    let start_s = match args.start_s {
        Some(t) if t.is_finite() && (0.0..4e9).contains(&t) => t,
        Some(t) => bail!("--start-s must be 0 <= t < 4e9 s, got {t}"),
        None => std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs_f64())
            .unwrap_or(0.0),
    };
    let t0_ns = (start_s * 1e9).round() as u64;
    let at = |seconds: f64| t0_ns + (seconds * 1e9).round() as u64;

    let mut bag = BagWriter::create(&args.out)?;
    bag.add_topic::<VibrationBatch>(VIBRATION_TOPIC, OfferedQos::sensor_data())?;
    bag.add_topic::<ShaftSpeed>(SPEED_TOPIC, OfferedQos::sensor_data())?;
    bag.set_custom_data("bearing", &args.bearing);
    bag.set_custom_data("source", &source.origin);
    let duration_s = source.samples.len() as f64 / source.fs;
    let speed_count = (duration_s * args.speed_rate_hz).ceil().max(1.0) as usize;
    let mut speeds = (0..speed_count)
        .map(|j| j as f64 / args.speed_rate_hz)
        .peekable();
    for (k, block) in source.samples.chunks(args.batch).enumerate() {
        let t = (k * args.batch) as f64 / source.fs;
        // speeds up to this batch first, so the monitor knows the speed at its first hop
        while let Some(ts) = speeds.next_if(|ts| *ts <= t) {
            let stamp = at(ts);
            let msg = ShaftSpeed {
                header: Header::new(Time::from_nanos(stamp as i64), "shaft"),
                rpm: source.rpm,
            };
            bag.write(SPEED_TOPIC, stamp, &msg)?;
        }
        let stamp = at(t);
        let msg = VibrationBatch {
            header: Header::new(Time::from_nanos(stamp as i64), &source.frame_id),
            sample_rate: source.fs,
            unit: source.unit.into(),
            samples: block.iter().map(|&x| x as f32).collect(),
        };
        bag.write(VIBRATION_TOPIC, stamp, &msg)?;
    }
    Ok(bag.finish()?)
}

fn info(path: &Path, json: bool) -> Result<()> {
    let bag = Bag::open(path)?;
    let (first, last) = match (bag.messages.first(), bag.messages.last()) {
        (Some(a), Some(b)) => (a.log_time_ns, b.log_time_ns),
        _ => (0, 0),
    };
    if json {
        let topics: Vec<serde_json::Value> = bag
            .topics
            .iter()
            .map(|t| {
                serde_json::json!({
                    "name": t.name,
                    "type": t.type_name,
                    "count": t.message_count,
                    "message_encoding": t.message_encoding,
                    "definition_encoding": t.definition_encoding,
                    "offered_qos_profiles": t.offered_qos_yaml,
                })
            })
            .collect();
        let out = serde_json::json!({
            "path": path.display().to_string(),
            "messages": bag.messages.len(),
            "start_ns": first,
            "end_ns": last,
            "duration_s": (last - first) as f64 * 1e-9,
            "ros_distro": bag.info.as_ref().map(|i| i.ros_distro.clone()),
            "topics": topics,
        });
        println!("{out}");
        return Ok(());
    }
    println!("bag:       {}", path.display());
    if let Some(i) = &bag.info {
        println!(
            "metadata:  ros_distro `{}`, files {:?}",
            i.ros_distro, i.files
        );
    }
    println!("messages:  {}", bag.messages.len());
    println!(
        "span:      {:.9} .. {:.9} s ({:.3} s)",
        first as f64 * 1e-9,
        last as f64 * 1e-9,
        (last - first) as f64 * 1e-9
    );
    for t in &bag.topics {
        let qos = t
            .offered_qos()
            .first()
            .map(|q| {
                format!(
                    "{}, depth {}",
                    if q.reliable {
                        "reliable"
                    } else {
                        "best effort"
                    },
                    q.depth
                )
            })
            .unwrap_or_else(|| "no QoS".into());
        println!(
            "topic:     {} | {} | {} msgs | {} | {qos}",
            t.name, t.type_name, t.message_count, t.message_encoding
        );
    }
    Ok(())
}
