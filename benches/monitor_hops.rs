//! Monitor throughput and hop latency without DDS (prints figures; not a timed test).
//!
//! Feeds channels of simulated 25.6 kHz vibration (reduced model + housing + noise, as
//! bearing_sim publishes) as VibrationBatch messages through the live monitor's analysis
//! pool (`ros::monitor_node::pool::AnalysisPool`: bounded queues, one MessageMonitor per
//! worker thread, diagnosis on each hop, FaultSeverity and both DiagnosticSpectrum
//! messages built), for each analysis-thread count in BENCH_THREADS (default "1,2"):
//!
//! 1. throughput: every batch as fast as the pool takes them -> channels of 25.6 kHz
//!    sustained in real time (channel-seconds of signal per second);
//! 2. real time: BENCH_CHANNELS channels (default 80) paced at real time for BENCH_SECONDS
//!    (default 10), their streams started evenly spread over one hop (independent
//!    sensors), -> hops analysed vs expected and the hop latency (batch handed to the
//!    pool -> messages built, queueing included) p50 / p99 / max.
//!
//! Each for the analysis modes in BENCH_MODES (default "plain,orders,estimate"): `plain`
//! the defaults (constant speed: no order tracking), `orders` every hop resampled to
//! constant shaft angle (`order_tracking: always`), `estimate` the speed also estimated
//! from the vibration on every hop (`nominal_rpm: 1800`), `orders+estimate` both.
//! BENCH_BEARING (default the simulator's, SKF-6205) is the simulated and monitored
//! bearing: SKF-6203 shows the cost of its longer window (2 s, `monitor::window_length`).
//!
//! Run: `cargo bench --bench monitor_hops` or launch-scripts/bench-monitor.sh.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use bearing_monitor::bearing::Catalog;
use bearing_monitor::model::Simulation;
use bearing_monitor::monitor::ExpectationCache;
use bearing_monitor::monitor::MonitorSettings;
use bearing_monitor::monitor::{hop_stagger, RollingWindow, WindowConfig};
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::monitor_node::clock::MonitorClock;
use bearing_monitor::ros::monitor_node::pool::{AnalysisPool, HopSink, Input};
use bearing_monitor::ros::sim_node::model_config;
use bearing_monitor::ros::sim_node::params::SimSettings;

/// Stamps start here [s] (any positive time).
const T0_S: f64 = 1000.0;

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

struct Signal {
    batches: Vec<Vec<f32>>,
    fs: f64,
    batch: usize,
    rpm: f64,
}

impl Signal {
    fn message(&self, channel: usize, i: usize) -> VibrationBatch {
        let stamp_s = T0_S + (i * self.batch) as f64 / self.fs;
        VibrationBatch {
            header: Header::new(
                Time::from_nanos((stamp_s * 1e9).round() as i64),
                &format!("ch{channel}"),
            ),
            sample_rate: self.fs,
            unit: "m/s^2".into(),
            samples: self.batches[i % self.batches.len()].clone(),
        }
    }

    fn speed(&self) -> Input {
        Input::Speed(ShaftSpeed {
            header: Header::default(),
            rpm: self.rpm,
        })
    }
}

/// What the pool's sink saw: hops, and the latency of each from its batch's hand-over.
struct Seen {
    hops: AtomicU64,
    handed_ns: Vec<Vec<AtomicU64>>,
    latencies_ms: Mutex<Vec<f64>>,
    origin: Instant,
}

fn pool(
    settings: &MonitorSettings,
    cache: &ExpectationCache,
    threads: usize,
    seen: &Arc<Seen>,
    signal: &Signal,
) -> anyhow::Result<AnalysisPool> {
    let (seen, fs, batch) = (Arc::clone(seen), signal.fs, signal.batch);
    let sink: HopSink = Arc::new(move |out| {
        seen.hops.fetch_add(1, Ordering::Relaxed);
        let channel: usize = out.severity.header.frame_id[2..].parse().unwrap_or(0);
        let end_s = out.severity.header.stamp.to_seconds() - T0_S;
        let last_batch = ((end_s * fs / batch as f64).round() as usize).saturating_sub(1);
        let handed = seen.handed_ns[channel]
            .get(last_batch)
            .map_or(0, |a| a.load(Ordering::Relaxed));
        let latency_ms =
            (seen.origin.elapsed().as_nanos() as u64).saturating_sub(handed) as f64 * 1e-6;
        if let Ok(mut l) = seen.latencies_ms.lock() {
            l.push(latency_ms);
        }
    });
    AnalysisPool::start(
        settings,
        Arc::new(Mutex::new(settings.clone())),
        cache,
        threads,
        32,
        Arc::new(MonitorClock::new(false)),
        sink,
    )
    .map_err(|e| anyhow::anyhow!(e))
}

fn seen(channels: usize, batches: usize) -> Arc<Seen> {
    Arc::new(Seen {
        hops: AtomicU64::new(0),
        handed_ns: (0..channels)
            .map(|_| (0..batches).map(|_| AtomicU64::new(0)).collect())
            .collect(),
        latencies_ms: Mutex::new(Vec::new()),
        origin: Instant::now(),
    })
}

fn wait_for(seen: &Seen, hops: u64, limit: Duration) {
    let start = Instant::now();
    while seen.hops.load(Ordering::Relaxed) < hops && start.elapsed() < limit {
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Hops the monitor owes for `channels` streams of `signal` on `threads` workers: each
/// worker's k-th channel (channels are dealt to the workers in turn) has its first hop
/// staggered by `hop_stagger(k)`, so the count is the windows' own, batch by batch.
fn expected_hops(
    settings: &MonitorSettings,
    window_s: f64,
    channels: usize,
    threads: usize,
    signal: &Signal,
) -> u64 {
    let zeros = vec![0.0; signal.batch];
    (0..channels)
        .map(|c| {
            let mut window = RollingWindow::new(WindowConfig {
                window_s,
                hop_s: settings.hop_s,
                first_hop_delay: hop_stagger(c / threads.max(1)),
                ..WindowConfig::default()
            });
            (0..signal.batches.len())
                .filter(|&i| {
                    let stamp_s = (i * signal.batch) as f64 / signal.fs;
                    window.push(stamp_s, signal.fs, &zeros).is_ok()
                        && window.take_if_due().is_some()
                })
                .count() as u64
        })
        .sum()
}

fn main() -> anyhow::Result<()> {
    let seconds: f64 = env("BENCH_SECONDS", 10.0);
    let channels: usize = env("BENCH_CHANNELS", 80);
    let threads: Vec<usize> = env("BENCH_THREADS", "1,2".to_string())
        .split(',')
        .filter_map(|t| t.trim().parse().ok())
        .collect();
    let modes: Vec<String> = env("BENCH_MODES", "plain,orders,estimate".to_string())
        .split(',')
        .map(|m| m.trim().to_string())
        .collect();
    let defaults = SimSettings::default();
    let sim_settings = SimSettings {
        defect_um: 5.0,
        bearing: env("BENCH_BEARING", defaults.bearing.clone()),
        ..defaults
    };
    let bearing = Catalog::builtin().get(&sim_settings.bearing)?.clone();
    let mut sim = Simulation::new(&bearing, &model_config(&sim_settings))?;
    let (fs, batch) = (sim_settings.sample_rate, sim_settings.batch_size);
    let n_batches = (seconds * fs / batch as f64).ceil() as usize;
    let signal = Signal {
        batches: (0..n_batches)
            .map(|_| {
                sim.advance(batch)
                    .map(|s| s.measured().iter().map(|&x| x as f32).collect())
            })
            .collect::<Result<_, _>>()?,
        fs,
        batch,
        rpm: sim_settings.rpm,
    };
    let signal_s = (n_batches * batch) as f64 / fs;
    let base = MonitorSettings {
        max_channels: channels.max(1),
        bearing: sim_settings.bearing.clone(),
        ..MonitorSettings::default()
    };
    let settings = &base;
    let window_s = settings.analysis_window_s(&bearing);
    let cache = ExpectationCache::start();
    // let the model prediction for this bin land first (it is off the receive path anyway)
    while cache
        .get_or_request(
            &bearing,
            signal.rpm,
            settings.load_n,
            fs,
            (settings.model_speed_bin_rpm, settings.model_load_bin_n),
        )
        .is_none()
    {
        std::thread::sleep(Duration::from_millis(20));
    }
    println!(
        "monitor bench: 25.6 kHz channels, {signal_s:.1} s of signal, window {} s, hop {} s, {} cores",
        window_s,
        settings.hop_s,
        bearing_monitor::ros::runtime::cores()
    );

    for (mode, &t) in modes
        .iter()
        .flat_map(|m| threads.iter().map(move |t| (m, t)))
    {
        let mut settings = base.clone();
        if mode.contains("orders") {
            settings.order_tracking = "always".into();
        }
        if mode.contains("estimate") {
            settings.nominal_rpm = 1800.0;
        }
        // 1. throughput
        let tp_channels = channels.clamp(1, 32);
        let s = seen(tp_channels, n_batches);
        let p = pool(&settings, &cache, t, &s, &signal)?;
        let started = Instant::now();
        for i in 0..n_batches {
            p.dispatch_blocking(signal.speed());
            for c in 0..tp_channels {
                s.handed_ns[c][i].store(s.origin.elapsed().as_nanos() as u64, Ordering::Relaxed);
                p.dispatch_blocking(Input::Vibration(signal.message(c, i), Instant::now()));
            }
        }
        let expected = expected_hops(&settings, window_s, tp_channels, t, &signal);
        wait_for(&s, expected, Duration::from_secs(600));
        let busy_s = started.elapsed().as_secs_f64();
        println!(
            "mode={mode} threads={t} throughput: {tp_channels} channels x {signal_s:.1} s in {busy_s:.2} s, hops {}/{expected} -> {:.1} channels of 25.6 kHz sustained",
            s.hops.load(Ordering::Relaxed),
            tp_channels as f64 * signal_s / busy_s
        );
        drop(p);

        // 2. real time, streams spread over one hop
        let s = seen(channels, n_batches);
        let p = pool(&settings, &cache, t, &s, &signal)?;
        let period = Duration::from_secs_f64(batch as f64 / fs);
        let mut events: Vec<(Duration, usize, usize)> = (0..channels)
            .flat_map(|c| {
                let offset = Duration::from_secs_f64(settings.hop_s * c as f64 / channels as f64);
                (0..n_batches).map(move |i| (offset + period * (i as u32 + 1), c, i))
            })
            .collect();
        events.sort();
        let wall0 = Instant::now();
        let mut next_speed = Duration::ZERO;
        for (due, c, i) in events {
            if let Some(wait) = (wall0 + due).checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
            if due >= next_speed {
                next_speed = due + period;
                p.dispatch_blocking(signal.speed());
            }
            s.handed_ns[c][i].store(s.origin.elapsed().as_nanos() as u64, Ordering::Relaxed);
            p.dispatch_blocking(Input::Vibration(signal.message(c, i), Instant::now()));
        }
        let expected = expected_hops(&settings, window_s, channels, t, &signal);
        wait_for(&s, expected, Duration::from_secs(30));
        let late_s = wall0.elapsed().as_secs_f64() - signal_s - settings.hop_s;
        let mut l = s.latencies_ms.lock().map(|l| l.clone()).unwrap_or_default();
        l.sort_by(f64::total_cmp);
        let q = |p: f64| {
            l.get(((l.len().max(1) - 1) as f64 * p).round() as usize)
                .copied()
                .unwrap_or(f64::NAN)
        };
        let hops = s.hops.load(Ordering::Relaxed);
        println!(
            "mode={mode} threads={t} real time: {channels} channels, hops {hops}/{expected} ({} dropped), hop latency [ms] p50 {:.2} p99 {:.2} max {:.2}, finished {:.2} s after the last batch was due",
            expected.saturating_sub(hops),
            q(0.5),
            q(0.99),
            q(1.0),
            late_s.max(0.0)
        );
    }
    Ok(())
}
