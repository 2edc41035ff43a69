//! Model predictions for the diagnosis ([`crate::diagnosis::prediction`]), cached per
//! speed and load bin and computed on a worker thread, so that a speed change never
//! stalls the subscriptions: until a bin is ready the diagnosis runs with the kinematic
//! expectation only (no defect curve) and the reports carry no predicted amplitudes (NaN).

use std::collections::{HashMap, HashSet};
use std::sync::mpsc::{channel, Sender};
use std::sync::{Arc, Mutex};

use crate::bearing::Bearing;
pub use crate::diagnosis::prediction::{
    message_line_name, predict, prediction_config, LineTable, Prediction, CURVE_DEFECTS_M,
    CURVE_DURATION_S, HARMONICS, SIDEBANDS,
};
use crate::monitor::OperatingBin;

struct Request {
    bin: OperatingBin,
    bearing: Bearing,
    rpm: f64,
    load_n: f64,
    sample_rate_hz: f64,
}

#[derive(Default)]
struct CacheState {
    ready: HashMap<(String, OperatingBin), Prediction>,
    pending: HashSet<(String, OperatingBin)>,
    failed: HashSet<(String, OperatingBin)>,
}

/// The cache and its worker thread (or none: [`ExpectationCache::blocking`]).
#[derive(Clone)]
pub struct ExpectationCache {
    state: Arc<Mutex<CacheState>>,
    /// `None`: predictions are computed in the caller, so results do not depend on timing.
    requests: Option<Sender<Request>>,
}

impl ExpectationCache {
    /// Starts the worker thread.
    pub fn start() -> ExpectationCache {
        let state = Arc::new(Mutex::new(CacheState::default()));
        let (requests, rx) = channel::<Request>();
        let worker_state = Arc::clone(&state);
        std::thread::Builder::new()
            .name("model-predictions".into())
            .spawn(move || {
                for r in rx {
                    let key = (r.bearing.id.clone(), r.bin);
                    let result = predict(&r.bearing, r.rpm, r.load_n, r.sample_rate_hz);
                    if let Ok(mut s) = worker_state.lock() {
                        s.pending.remove(&key);
                        match result {
                            Ok(e) => {
                                s.ready.insert(key, e);
                            }
                            Err(e) => {
                                eprintln!("warning: no model prediction at {} r/min: {e}", r.rpm);
                                s.failed.insert(key);
                            }
                        }
                    }
                }
            })
            .ok();
        ExpectationCache {
            state,
            requests: Some(requests),
        }
    }

    /// A cache without a worker: a missing bin is predicted at once, in the caller
    /// (offline replay: deterministic, every hop sees the model's curve).
    pub fn blocking() -> ExpectationCache {
        ExpectationCache {
            state: Arc::new(Mutex::new(CacheState::default())),
            requests: None,
        }
    }

    /// The expectation for this bin if ready; otherwise queues its computation (once)
    /// and returns `None` (the caller then uses the kinematic expectation).
    pub fn get_or_request(
        &self,
        bearing: &Bearing,
        rpm: f64,
        load_n: f64,
        sample_rate_hz: f64,
        (rpm_step, load_step): (f64, f64),
    ) -> Option<Prediction> {
        let bin = OperatingBin::of(rpm, load_n, rpm_step, load_step);
        let key = (bearing.id.clone(), bin);
        let mut s = self.state.lock().ok()?;
        if let Some(e) = s.ready.get(&key) {
            return Some(e.clone());
        }
        if bin.speed > 0 && !s.pending.contains(&key) && !s.failed.contains(&key) {
            let (rpm, load_n) = bin.centre(rpm_step, load_step);
            let Some(requests) = &self.requests else {
                return match predict(bearing, rpm, load_n, sample_rate_hz) {
                    Ok(e) => {
                        s.ready.insert(key, e.clone());
                        Some(e)
                    }
                    Err(e) => {
                        eprintln!("warning: no model prediction at {rpm} r/min: {e}");
                        s.failed.insert(key);
                        None
                    }
                };
            };
            s.pending.insert(key);
            let _ = requests.send(Request {
                bin,
                bearing: bearing.clone(),
                rpm,
                load_n,
                sample_rate_hz,
            });
        }
        None
    }

    /// Number of bins ready.
    pub fn ready_bins(&self) -> usize {
        self.state.lock().map(|s| s.ready.len()).unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    #[test]
    fn prediction_grows_with_the_defect_and_is_cached_off_thread() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let cache = ExpectationCache::start();
        let args = (bearing, 1797.0, 50.0, 12_800.0, (30.0, 25.0));
        assert!(cache
            .get_or_request(args.0, args.1, args.2, args.3, args.4)
            .is_none());
        let start = std::time::Instant::now();
        let e = loop {
            if let Some(p) = cache.get_or_request(args.0, args.1, args.2, args.3, args.4) {
                break p.expectation;
            }
            assert!(start.elapsed().as_secs() < 120, "no prediction after 120 s");
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        assert_eq!(e.family, crate::diagnosis::FaultFamily::InnerRace);
        let small = e.defect_curve.defect_for_amplitude(1e-3).unwrap();
        let large = e.defect_curve.defect_for_amplitude(1.0).unwrap();
        assert!(large > small);
        assert_eq!(cache.ready_bins(), 1);
    }
}
