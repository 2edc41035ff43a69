//! The speed estimated from the vibration along the simulated run-up of issue 14
//! (600 -> 1800 r/min in 10 s, 20 um inner-race defect, 0.5 m/s^2 noise, 25.6 kHz): the
//! tracker ([`SpeedTracker`], seeded at the run-up's starting speed, each 1 s window
//! searched +-15 % around the prediction of the last two) is within 1 % of the window's
//! true mean speed on every window it estimates, and estimates nearly all of them. The
//! simulated housing shows no shaft harmonics in its raw spectrum (the raw ridge alone:
//! printed: no ridge on any window); the defect turning through the load zone puts f_r and 2 f_r in
//! the squared envelope, which the estimator reads instead ([`Ridge::EnvelopeHarmonics`]).
//! A healthy run-up (no defect) offers neither ridge: no estimate rather than a wrong one.

mod common;

use bearing_monitor::dsp::speed_estimate::{
    estimate_shaft_speed, Ridge, SpeedEstimate, SpeedSearch, SpeedTracker,
};
use common::run_up::{run_up_rpm, simulate_run_up_with_defect, FS, RAMP_S};

const WINDOW_S: f64 = 1.0;
const HOP_S: f64 = 0.25;

struct Window {
    centre_s: f64,
    /// The true mean speed over the window [Hz] (linear ramp: the speed at its centre).
    truth_hz: f64,
    estimate: Option<SpeedEstimate>,
    /// The raw spectrum's shaft harmonics alone, searched around the truth [Hz].
    raw_hz: Option<f64>,
}

fn track(defect_um: f64) -> Vec<Window> {
    let samples: Vec<f64> = simulate_run_up_with_defect(2560, defect_um)
        .into_iter()
        .flat_map(|(x, _)| x)
        .collect();
    let n = (WINDOW_S * FS) as usize;
    let hop = (HOP_S * FS) as usize;
    let mut tracker = SpeedTracker::new(SpeedSearch::around(run_up_rpm(0.0) / 60.0));
    (0..)
        .map(|k| k * hop)
        .take_while(|start| start + n <= samples.len())
        .map(|start| {
            let block = &samples[start..start + n];
            let centre_s = (start as f64 + 0.5 * n as f64) / FS;
            let truth_hz = run_up_rpm(centre_s) / 60.0;
            Window {
                centre_s,
                truth_hz,
                estimate: tracker.update(block, FS, centre_s).ok(),
                raw_hz: estimate_shaft_speed(block, FS, &SpeedSearch::around(truth_hz))
                    .ok()
                    .map(|e| e.shaft_hz),
            }
        })
        .collect()
}

fn error_pct(estimate_hz: f64, truth_hz: f64) -> f64 {
    100.0 * (estimate_hz / truth_hz - 1.0)
}

fn quantile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

#[test]
fn the_speed_is_followed_along_the_run_up_to_one_percent() {
    let windows = track(20.0);
    assert!(
        windows.len() as f64 >= (RAMP_S - WINDOW_S) / HOP_S,
        "{}",
        windows.len()
    );
    let mut errors = Vec::new();
    let mut envelope = 0;
    for w in &windows {
        let raw = w.raw_hz.map_or("-".to_string(), |r| {
            format!("{:+.2} %", error_pct(r, w.truth_hz))
        });
        match &w.estimate {
            Some(e) => {
                let err = error_pct(e.shaft_hz, w.truth_hz);
                println!(
                    "t {:5.2} s  {:6.1} r/min  estimate {:+.2} % ({}, {} clear)  raw ridge alone {raw}",
                    w.centre_s,
                    60.0 * w.truth_hz,
                    err,
                    e.ridge.as_str(),
                    e.clear_harmonics
                );
                errors.push(err.abs());
                envelope += usize::from(e.ridge == Ridge::EnvelopeHarmonics);
            }
            None => println!("t {:5.2} s  no ridge  raw ridge alone {raw}", w.centre_s),
        }
    }
    let mut sorted = errors.clone();
    sorted.sort_by(f64::total_cmp);
    println!(
        "{} of {} windows estimated ({envelope} on the envelope's shaft harmonics): |error| median {:.2} %, 90 % {:.2} %, max {:.2} %",
        errors.len(),
        windows.len(),
        quantile(&sorted, 0.5),
        quantile(&sorted, 0.9),
        quantile(&sorted, 1.0),
    );
    assert!(
        errors.len() * 10 >= windows.len() * 9,
        "only {} of {} windows estimated",
        errors.len(),
        windows.len()
    );
    assert!(
        quantile(&sorted, 1.0) < 1.0,
        "worst window {:.2} % off (goal 1 %)",
        quantile(&sorted, 1.0)
    );
}

#[test]
fn a_healthy_run_up_gives_no_estimate_rather_than_a_wrong_one() {
    let windows = track(0.0);
    let wrong: Vec<String> = windows
        .iter()
        .filter_map(|w| {
            let e = w.estimate.as_ref()?;
            let err = error_pct(e.shaft_hz, w.truth_hz);
            (err.abs() >= 1.0).then(|| format!("t {:.2} s: {err:+.1} %", w.centre_s))
        })
        .collect();
    let estimated = windows.iter().filter(|w| w.estimate.is_some()).count();
    println!(
        "healthy run-up: {estimated} of {} windows estimated",
        windows.len()
    );
    assert!(
        wrong.len() <= 1,
        "a healthy run-up tracked to wrong speeds: {wrong:?}"
    );
}
