//! Throughput of the signal chain on one-second blocks at 25.6 kHz, one thread.
//!
//! Prints channels per second (one channel = one 1 s block of 25 600 samples) for
//! welch, the envelope spectrum, the fast kurtogram, and the whole chain
//! (cepstral pre-whitening -> kurtogram -> band -> envelope spectrum -> welch).
//! Options: `--quick` (short runs), `--only NAME` (one figure, e.g. for `perf`).
//! Not a timed test: `cargo bench --bench signal_chain` (see
//! launch-scripts/bench-signal-chain.sh for the side-by-side with numpy/scipy).

use bearing_monitor::dsp::{
    cepstral_prewhiten, envelope_spectrum, kurtogram, synthetic, welch, Window,
};
use std::hint::black_box;
use std::time::{Duration, Instant};

const FS: f64 = 25_600.0;
const N: usize = 25_600;
const SEGMENT: usize = 4096;
const OVERLAP: f64 = 0.5;

/// A bearing-like block: impulses ringing 6.1 kHz at 87 Hz, shaft tones, noise.
fn block(seed: u64) -> Vec<f64> {
    synthetic::sum(&[
        &synthetic::impulse_train_resonance(N, FS, 87.0, 6100.0, 0.03, 1.0),
        &synthetic::tone(N, FS, 29.5, 2.0, 0.0),
        &synthetic::tone(N, FS, 590.0, 1.0, 0.3),
        &synthetic::white_noise(N, 0.3, seed),
    ])
}

fn chain(x: &[f64]) -> usize {
    let xw = cepstral_prewhiten(x).expect("valid block");
    let k = kurtogram(&xw, FS, None).expect("valid block");
    let ses = envelope_spectrum(&xw, FS, k.band()).expect("valid band");
    let w = welch(x, FS, SEGMENT, OVERLAP, Window::Hann).expect("valid block");
    ses.values.len() + w.values.len()
}

/// CPU time of this thread [s] (Linux schedstat, ns resolution); None elsewhere.
fn thread_cpu_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Channels per second, (per wall-clock second, per CPU second of this thread): repeat
/// `f` over the blocks for at least `budget`, best of 3. The CPU-time figure is the
/// per-core throughput even when other processes share the machine.
fn channels_per_s(blocks: &[Vec<f64>], budget: Duration, mut f: impl FnMut(&[f64])) -> (f64, f64) {
    for b in blocks.iter().take(2) {
        f(b); // warm-up: plans made, caches hot
    }
    let (mut wall, mut cpu) = (0.0_f64, 0.0_f64);
    for _ in 0..3 {
        let start = Instant::now();
        let cpu_start = thread_cpu_s();
        let mut count = 0usize;
        while start.elapsed() < budget {
            for b in blocks {
                f(b);
            }
            count += blocks.len();
        }
        wall = wall.max(count as f64 / start.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (cpu_start, thread_cpu_s()) {
            cpu = cpu.max(count as f64 / (b - a).max(1e-9));
        }
    }
    (wall, cpu)
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let budget = Duration::from_millis(if quick { 300 } else { 1500 });
    let blocks: Vec<Vec<f64>> = (0..4).map(block).collect();
    let probe =
        kurtogram(&cepstral_prewhiten(&blocks[0]).expect("block"), FS, None).expect("block");
    println!(
        "rust: 1 s blocks at {FS} Hz, kurtogram max level {}, best band {:.0}..{:.0} Hz (SK {:.2})",
        probe.max_level,
        probe.band().0,
        probe.band().1,
        probe.best.kurtosis
    );
    let only = std::env::args()
        .skip_while(|a| a != "--only")
        .nth(1)
        .unwrap_or_default();
    let wanted = |name: &str| only.is_empty() || only == name;
    let none = (0.0, 0.0);
    let figures = [
        (
            "welch",
            if !wanted("welch") {
                none
            } else {
                channels_per_s(&blocks, budget, |x| {
                    black_box(welch(x, FS, SEGMENT, OVERLAP, Window::Hann).ok());
                })
            },
        ),
        (
            "envelope_spectrum",
            if !wanted("envelope_spectrum") {
                none
            } else {
                channels_per_s(&blocks, budget, |x| {
                    black_box(envelope_spectrum(x, FS, (5000.0, 7200.0)).ok());
                })
            },
        ),
        (
            "kurtogram",
            if !wanted("kurtogram") {
                none
            } else {
                channels_per_s(&blocks, budget, |x| {
                    black_box(kurtogram(x, FS, None).ok());
                })
            },
        ),
        (
            "whole_chain",
            if !wanted("whole_chain") {
                none
            } else {
                channels_per_s(&blocks, budget, |x| {
                    black_box(chain(x));
                })
            },
        ),
    ];
    for (name, (wall, cpu)) in figures.into_iter().filter(|(n, _)| wanted(n)) {
        println!(
            "rust {name:<18} {cpu:>9.1} channels/s per CPU-second  ({:.2} Msamples/s; {wall:.1} per wall-second)",
            cpu * N as f64 / 1e6
        );
    }
}
