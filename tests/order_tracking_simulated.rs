//! Variable speed on the project's own model (issue 14): a run-up 600 -> 1800 r/min in
//! 10 s with an inner-race defect, simulated as the bearing_sim node does (the model's
//! shaft angle is the integral of the speed; tachometer pulses from that angle).
//! - In orders (resampled to constant shaft angle with the speed the simulator
//!   publishes, ShaftSpeed at 10 Hz, or with its tachometer pulses) the 1 s windows of the
//!   run-up name inner race or none, never another fault; inner race in at least a third
//!   of them (measured: 10 and 9 of 19, the misses mostly below 900 r/min).
//! - The constant-speed envelope spectrum of the same window smears the BPFI line over
//!   many bins; in orders it is one line.
//! - The pulses give the speed to 0.1 %, and the same verdicts as ShaftSpeed.

mod common;

use bearing_monitor::bearing::{Catalog, FaultOrders};
use bearing_monitor::diagnosis::{analyze_order_tracked, AnalysisConfig, Fault, Unit};
use bearing_monitor::dsp::envelope_spectrum;
use bearing_monitor::dsp::order_tracking::{
    envelope_order_spectrum, profile_from_pulses, SpeedProfile,
};
use bearing_monitor::dsp::Spectrum;
use common::run_up::{run_up_rpm, simulate_run_up as simulate, FS, RAMP_S as DURATION_S};

const WINDOW_S: f64 = 1.0;

struct RunUp {
    samples: Vec<f64>,
    pulses: Vec<f64>,
    /// What the simulator publishes as ShaftSpeed: the speed every 0.1 s.
    shaft_speed: SpeedProfile,
}

fn simulate_run_up() -> RunUp {
    let mut samples = Vec::new();
    let mut pulses = Vec::new();
    for (x, p) in simulate(2560) {
        samples.extend(x);
        pulses.extend(p);
    }
    let times: Vec<f64> = (0..=100).map(|i| 0.1 * i as f64).collect();
    let hz: Vec<f64> = times.iter().map(|&t| run_up_rpm(t) / 60.0).collect();
    RunUp {
        samples,
        pulses,
        shaft_speed: SpeedProfile::from_samples(&times, &hz).unwrap(),
    }
}

/// Bins within `region` of `centre` [axis units] above half the strongest one there.
fn bins_above_half(s: &Spectrum, centre: f64, region: f64) -> usize {
    let range = s.bins_in(centre - region, centre + region);
    let v = &s.values[range];
    let peak = v.iter().copied().fold(0.0, f64::max);
    v.iter().filter(|&&x| x > 0.5 * peak).count()
}

/// The strongest bin within `region` of `centre` over the median of that region.
fn contrast(s: &Spectrum, centre: f64, region: f64) -> f64 {
    let mut v = s.values[s.bins_in(centre - region, centre + region)].to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() - 1] / v[v.len() / 2]
}

#[test]
fn a_run_up_with_an_inner_race_defect_is_diagnosed_in_orders() {
    let run = simulate_run_up();
    let bearing = Catalog::builtin().get("SKF-6205").unwrap();
    let bpfi = FaultOrders::of(bearing).bpfi;
    let tacho = profile_from_pulses(&run.pulses, 1).unwrap();
    let n = (WINDOW_S * FS) as usize;
    let config = AnalysisConfig::default();

    // tachometer: speed to 0.1 % along the run-up
    let worst_tacho = (1..100)
        .map(|i| {
            let t = 0.1 * i as f64;
            (tacho.shaft_hz_at(t) * 60.0 / run_up_rpm(t) - 1.0).abs()
        })
        .fold(0.0, f64::max);
    eprintln!("tachometer speed: worst error {:.4} %", 100.0 * worst_tacho);
    assert!(worst_tacho < 1e-3, "tacho error {worst_tacho}");

    let (mut inner_speed, mut inner_tacho, mut others, mut windows) = (0, 0, Vec::new(), 0);
    let mut t0 = 0.0;
    while t0 + WINDOW_S <= DURATION_S + 1e-9 {
        let first = (t0 * FS).round() as usize;
        let block = &run.samples[first..first + n];
        windows += 1;
        let mut faults = Vec::new();
        for profile in [&run.shaft_speed, &tacho] {
            let d = analyze_order_tracked(
                block,
                FS,
                t0,
                profile,
                Unit::MetersPerSecondSquared,
                bearing,
                &config,
                None,
            )
            .unwrap();
            faults.push(d.fault);
        }
        eprintln!(
            "window {t0:4.1}-{:4.1} s ({:4.0}-{:4.0} r/min): ShaftSpeed {:?}, tacho {:?}",
            t0 + WINDOW_S,
            run_up_rpm(t0),
            run_up_rpm(t0 + WINDOW_S),
            faults[0],
            faults[1]
        );
        inner_speed += usize::from(faults[0] == Fault::InnerRace);
        inner_tacho += usize::from(faults[1] == Fault::InnerRace);
        others.extend(
            faults
                .into_iter()
                .filter(|f| !matches!(f, Fault::InnerRace | Fault::None)),
        );
        t0 += 0.5 * WINDOW_S;
    }
    eprintln!(
        "inner race in {inner_speed} (ShaftSpeed) and {inner_tacho} (tacho) of {windows} windows"
    );
    assert!(others.is_empty(), "another fault named: {others:?}");
    // accumulated over the run-up: inner race is the only fault ever named, in at least
    // a third of the windows (the low-speed start, where the impacts are weak, is none)
    assert!(
        3 * inner_speed >= windows,
        "ShaftSpeed: {inner_speed} of {windows}"
    );
    assert!(
        3 * inner_tacho >= windows,
        "tacho: {inner_tacho} of {windows}"
    );
    assert!(
        inner_tacho.abs_diff(inner_speed) <= 1,
        "tacho and ShaftSpeed disagree"
    );

    // one window mid-run (1140 -> 1260 r/min): the BPFI line in Hz and in orders
    let (t0, band) = (4.5, (4000.0, 12_000.0));
    let first = (t0 * FS) as usize;
    let block = &run.samples[first..first + n];
    let in_hz = envelope_spectrum(block, FS, band).unwrap();
    let in_orders = envelope_order_spectrum(block, FS, t0, &run.shaft_speed, band, 20.0).unwrap();
    let mean_hz = in_orders.mean_shaft_hz;
    let hz_bins = bins_above_half(&in_hz, bpfi * mean_hz, 0.08 * bpfi * mean_hz);
    let order_bins = bins_above_half(&in_orders.spectrum, bpfi, 0.08 * bpfi);
    let hz_contrast = contrast(&in_hz, bpfi * mean_hz, 0.08 * bpfi * mean_hz);
    let order_contrast = contrast(&in_orders.spectrum, bpfi, 0.08 * bpfi);
    eprintln!(
        "BPFI line above half its peak: {hz_bins} bins in Hz, {order_bins} in orders; \
         peak / median of +-8 %: {hz_contrast:.1} in Hz, {order_contrast:.1} in orders"
    );
    assert!(
        order_bins <= 3,
        "in orders the BPFI line is one line: {order_bins} bins"
    );
    assert!(hz_bins > order_bins, "in Hz it is smeared: {hz_bins} bins");
    assert!(
        order_contrast > 1.5 * hz_contrast,
        "the smeared line stands out less"
    );
}
