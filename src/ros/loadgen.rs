//! A load and fault generator for the monitor (the `bearing_loadgen` executable): publishes
//! a cheap synthetic inner-race signal (impulses at BPFI with 0.5 % jitter ringing a 3 kHz
//! resonance, plus noise) on `channels` vibration channels and a shaft speed, paced at `speedup` x real
//! time, and on request spoils every n-th batch or speed sample in one of the ways a
//! broken sensor or a hostile peer would. Used by the soak script and the fault tests.

use std::time::{Duration, Instant};

use crate::bearing::{fault_frequencies, Catalog};
use crate::dsp::synthetic;
use crate::ros::args::RosArgs;
use crate::ros::endpoints::{announce_ready, publisher};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::std_msgs::Header;
use crate::ros::messages::{ShaftSpeed, VibrationBatch};
use crate::ros::node::NodeSetup;
use crate::ros::qos;
use crate::ros::runtime::{runtime, sleep, spawn_spinner};

/// How the generator spoils a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Spoil {
    /// Good data only.
    None,
    /// A NaN and an infinity in the batch.
    Nan,
    /// No samples.
    Empty,
    /// Unit `mm/s`.
    Unit,
    /// Sample rate 0.
    Rate,
    /// 100 000 samples (over `max_batch_samples`).
    Oversize,
    /// The previous batch's stamp again.
    Duplicate,
    /// The signal clipped at half its peak.
    Clipped,
    /// A NaN shaft speed.
    SpeedNan,
    /// A negative shaft speed.
    SpeedNegative,
}

/// The bearing fault the synthetic signal carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SignalFault {
    /// Impulses at BPFI ringing the resonance (the default).
    InnerRace,
    /// Noise only (a healthy bearing).
    None,
}

/// What to generate.
#[derive(Debug, Clone, clap::Args)]
pub struct LoadSpec {
    /// Vibration channels (frame ids ch00, ch01, ...).
    #[arg(long, default_value_t = 1)]
    pub channels: usize,
    /// Sample rate [Hz].
    #[arg(long, default_value_t = 25_600.0)]
    pub sample_rate: f64,
    /// Samples per batch.
    #[arg(long, default_value_t = 2_560)]
    pub batch_size: usize,
    /// Pace at this multiple of real time (10: a burst ten times faster).
    #[arg(long, default_value_t = 1.0)]
    pub speedup: f64,
    /// Stop after this many seconds of signal (0: run until stopped).
    #[arg(long, default_value_t = 0.0)]
    pub duration_s: f64,
    /// Shaft speed [r/min].
    #[arg(long, default_value_t = 1797.0)]
    pub rpm: f64,
    /// Stop publishing the speed after this many seconds of signal (0: never).
    #[arg(long, default_value_t = 0.0)]
    pub speed_stops_s: f64,
    /// The fault in the signal (SKF-6205 at `rpm`).
    #[arg(long, value_enum, default_value_t = SignalFault::InnerRace)]
    pub fault: SignalFault,
    /// Spoil every `spoil_every`-th batch (or speed sample) this way.
    #[arg(long, value_enum, default_value_t = Spoil::None)]
    pub spoil: Spoil,
    /// See `spoil`.
    #[arg(long, default_value_t = 4)]
    pub spoil_every: u64,
    /// Publish each round's channels back to back, as one burst (default: spread evenly
    /// over the batch period; see docs/reliability.md for what a burst costs).
    #[arg(long)]
    pub burst: bool,
}

/// One second of the synthetic signal of one channel [m/s^2] (looped).
fn synthetic_second(fs: f64, rpm: f64, fault: SignalFault, seed: u64) -> Vec<f32> {
    let bpfi_hz = Catalog::builtin()
        .get("SKF-6205")
        .map(|b| fault_frequencies(b, rpm / 60.0))
        .map_or(162.0, |f| f.bpfi_hz);
    let n = fs.round().max(1.0) as usize;
    let rate_hz = match fault {
        SignalFault::InnerRace => bpfi_hz,
        SignalFault::None => 0.0,
    };
    // the impulses jitter as a real bearing's rolling elements slip (0.5 % of a period):
    // a strictly periodic train is a comb of discrete tones, which the pre-whitened
    // paths rightly remove as not impacts
    let ring = synthetic::ImpulseTrain {
        rate_hz,
        resonance_hz: 3000.0,
        damping: 0.05,
        amplitude: 20.0,
        jitter: 0.005,
        seed: seed.wrapping_add(1),
    }
    .samples(n, fs);
    let noise = synthetic::white_noise(n, 2.0, seed);
    synthetic::sum(&[&ring, &noise])
        .into_iter()
        .map(|x| x as f32)
        .collect()
}

fn spoil_batch(b: &mut VibrationBatch, spoil: Spoil, previous: &Time) {
    match spoil {
        Spoil::Nan => {
            if let [a, c, ..] = b.samples.as_mut_slice() {
                *a = f32::NAN;
                *c = f32::INFINITY;
            }
        }
        Spoil::Empty => b.samples.clear(),
        Spoil::Unit => b.unit = "mm/s".into(),
        Spoil::Rate => b.sample_rate = 0.0,
        Spoil::Oversize => b.samples = vec![0.5; 100_000],
        Spoil::Duplicate => b.header.stamp = previous.clone(),
        Spoil::Clipped => {
            let peak = b.samples.iter().fold(0.0_f32, |m, x| m.max(x.abs()));
            for x in &mut b.samples {
                *x = x.clamp(-peak / 2.0, peak / 2.0);
            }
        }
        Spoil::None | Spoil::SpeedNan | Spoil::SpeedNegative => {}
    }
}

/// Runs the generator until `spec.duration_s` of signal went out.
pub fn run(ros: &RosArgs, domain_id: u16, spec: &LoadSpec) -> anyhow::Result<()> {
    let setup = NodeSetup::resolve("bearing_loadgen", ros, domain_id, &[], &|_, _| Ok(()))?;
    let (_context, mut node) =
        setup.create_node(Box::new(|_, _| Ok(())), Box::new(|_, _| Ok(())))?;
    // all channels leave together: the writer's keep-last history must hold them all
    // (with depth 5 all but the last 5 channels of each round are overwritten unsent)
    let vibration = publisher::<VibrationBatch>(
        &mut node,
        &setup,
        ros,
        "vibration",
        &qos::best_effort(2 * spec.channels.max(qos::SENSOR_DATA_DEPTH)),
    )?;
    let speed =
        publisher::<ShaftSpeed>(&mut node, &setup, ros, "shaft_speed", &qos::sensor_data())?;
    let rt = runtime(1)?;
    spawn_spinner(&rt, &mut node)?;
    announce_ready(&node, "");

    let fs = spec.sample_rate;
    let n = spec.batch_size.max(1);
    let signals: Vec<Vec<f32>> = (0..spec.channels)
        .map(|c| synthetic_second(fs, spec.rpm, spec.fault, c as u64 + 1))
        .collect();
    let publish = async {
        // discovery: let the monitor's readers match before the first batch
        sleep(Duration::from_millis(1500)).await;
        let t0_ns = Time::from(node.time_now()).to_nanos();
        let wall0 = Instant::now();
        let (mut k, mut sent, mut speed_k) = (0_u64, 0_u64, 0_u64);
        let mut previous = vec![Time::from_nanos(t0_ns); spec.channels];
        let mut next_speed_s = 0.0;
        loop {
            let t_s = (k as usize * n) as f64 / fs;
            if spec.duration_s > 0.0 && t_s >= spec.duration_s {
                println!("loadgen done batches={sent} signal_s={t_s:.1}");
                return anyhow::Ok(());
            }
            let due = wall0 + Duration::from_secs_f64((t_s + n as f64 / fs) / spec.speedup);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                sleep(wait).await;
            }
            let stamp = Time::from_nanos(t0_ns + (t_s * 1e9) as i64);
            while t_s >= next_speed_s && (spec.speed_stops_s <= 0.0 || t_s < spec.speed_stops_s) {
                next_speed_s += 0.1;
                speed_k += 1;
                let rpm = match spec.spoil {
                    Spoil::SpeedNan if speed_k % spec.spoil_every.max(1) == 0 => f64::NAN,
                    Spoil::SpeedNegative if speed_k % spec.spoil_every.max(1) == 0 => -spec.rpm,
                    _ => spec.rpm,
                };
                let msg = ShaftSpeed {
                    header: Header::new(stamp.clone(), "shaft"),
                    rpm,
                };
                if let Err(e) = speed.publish(msg) {
                    eprintln!("warning: ShaftSpeed not sent: {e:?}");
                }
            }
            for (c, signal) in signals.iter().enumerate() {
                if !spec.burst && c > 0 {
                    // channel c leaves c/channels of a batch period after the round's due time
                    let period_s = n as f64 / fs / spec.speedup;
                    let at =
                        due + Duration::from_secs_f64(period_s * c as f64 / signals.len() as f64);
                    if let Some(wait) = at.checked_duration_since(Instant::now()) {
                        sleep(wait).await;
                    }
                }
                let start = (k as usize * n) % signal.len().max(1);
                let samples = (0..n)
                    .map(|i| {
                        signal
                            .get((start + i) % signal.len())
                            .copied()
                            .unwrap_or(0.0)
                    })
                    .collect();
                let mut batch = VibrationBatch {
                    header: Header::new(stamp.clone(), &format!("ch{c:02}")),
                    sample_rate: fs,
                    unit: "m/s^2".into(),
                    samples,
                };
                if (k + 1) % spec.spoil_every.max(1) == 0 {
                    spoil_batch(&mut batch, spec.spoil, &previous[c]);
                }
                previous[c] = stamp.clone();
                if let Err(e) = vibration.publish(batch) {
                    eprintln!("warning: VibrationBatch not sent: {e:?}");
                }
                sent += 1;
            }
            k += 1;
        }
    };
    rt.block_on(publish)
}
