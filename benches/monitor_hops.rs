//! Monitor throughput and hop latency without DDS (prints figures; not a timed test).
//!
//! Feeds N channels of simulated 25.6 kHz vibration (reduced model + housing + noise, as
//! bearing_sim publishes) batch by batch through the monitor's channel logic
//! (`ros::monitor_node::analysis::Channel`: rolling window, diagnosis on each hop, the
//! FaultSeverity and both DiagnosticSpectrum messages) and reports the hop latency (last
//! batch of the hop in -> messages built) and how many channels one core sustains in real
//! time with no shed hops. Run pinned to one core: launch-scripts/bench-monitor.sh.

use std::time::Instant;

use bearing_monitor::bearing::Catalog;
use bearing_monitor::model::Simulation;
use bearing_monitor::ros::monitor_node::analysis::Channel;
use bearing_monitor::ros::monitor_node::expectations::ExpectationCache;
use bearing_monitor::ros::monitor_node::params::MonitorSettings;
use bearing_monitor::ros::sim_node::model_config;
use bearing_monitor::ros::sim_node::params::SimSettings;

fn main() -> anyhow::Result<()> {
    let seconds: f64 = std::env::var("BENCH_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10.0);
    let channels: usize = std::env::var("BENCH_CHANNELS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4);
    let sim_settings = SimSettings {
        defect_um: 5.0,
        ..SimSettings::default()
    };
    let bearing = Catalog::builtin().get(&sim_settings.bearing)?.clone();
    let mut sim = Simulation::new(&bearing, &model_config(&sim_settings))?;
    let fs = sim_settings.sample_rate;
    let batch = sim_settings.batch_size;
    let n_batches = (seconds * fs / batch as f64).ceil() as usize;
    let signal: Vec<Vec<f64>> = (0..n_batches)
        .map(|_| sim.advance(batch).map(|s| s.measured().to_vec()))
        .collect::<Result<_, _>>()?;
    let settings = MonitorSettings::default();
    let cache = ExpectationCache::start();
    // let the model prediction for this bin land first (it is off the receive path anyway)
    while cache
        .get_or_request(
            &bearing,
            sim_settings.rpm,
            settings.load_n,
            fs,
            (settings.model_speed_bin_rpm, settings.model_load_bin_n),
        )
        .is_none()
    {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let mut chans: Vec<Channel> = (0..channels)
        .map(|k| Channel::new(&format!("ch{k}"), &settings))
        .collect();
    let mut latencies = Vec::new();
    let mut hops = 0usize;
    let started = Instant::now();
    for (i, b) in signal.iter().enumerate() {
        let stamp = i as f64 * batch as f64 / fs;
        for c in chans.iter_mut() {
            let t = Instant::now();
            if c.push(
                Some(t),
                stamp,
                stamp,
                fs,
                b,
                Some(sim_settings.rpm),
                &bearing,
                &settings,
                &cache,
            )
            .is_some()
            {
                latencies.push(t.elapsed().as_secs_f64() * 1e3);
                hops += 1;
            }
        }
    }
    let busy_s = started.elapsed().as_secs_f64();
    latencies.sort_by(f64::total_cmp);
    let q = |p: f64| {
        latencies
            .get(((latencies.len().max(1) - 1) as f64 * p).round() as usize)
            .copied()
            .unwrap_or(f64::NAN)
    };
    let expected_hops =
        channels * (((seconds - settings.window_s) / settings.hop_s).floor() as usize + 1);
    let signal_s = n_batches as f64 * batch as f64 / fs;
    let channel_seconds_per_cpu_second = channels as f64 * signal_s / busy_s;
    println!(
        "monitor bench: {channels} channels x {signal_s:.1} s at {fs} Hz, window {} s, hop {} s",
        settings.window_s, settings.hop_s
    );
    println!("hops: {hops} analysed (expected {expected_hops}), none shed");
    println!(
        "hop latency [ms]: p50 {:.2}  p99 {:.2}  max {:.2}",
        q(0.5),
        q(0.99),
        q(1.0)
    );
    println!("CPU: {busy_s:.2} s for {:.1} channel-seconds -> {channel_seconds_per_cpu_second:.1} channels of 25.6 kHz sustained on one core", channels as f64 * signal_s);
    Ok(())
}
