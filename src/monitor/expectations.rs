//! Model predictions for the diagnosis ([`crate::diagnosis::prediction`]), cached per
//! speed and load bin and computed on a worker thread, so that a speed change never
//! stalls the subscriptions: until a bin is ready the diagnosis runs with the kinematic
//! expectation only (no defect curve) and the reports carry no predicted amplitudes (NaN).
//!
//! A prediction is a pure function of the bearing's geometry, the bin's centre speed and
//! load and the sample rate (its key here, all four). The blocking caches of one process
//! (replay, `bearing evaluate --monitor`: many records at the same few speeds) share one
//! store, so that a bin is simulated once per process, not once per record.

use std::collections::{HashMap, HashSet};
use std::sync::mpsc::{channel, Sender};
use std::sync::{Arc, Mutex, OnceLock};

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

/// What a prediction depends on: the bearing (its whole definition, not only its id: a
/// parameter file may define an id again), the bin, and the sample rate's bits.
#[derive(Clone, PartialEq, Eq, Hash)]
struct Key {
    bearing: String,
    bin: OperatingBin,
    sample_rate_bits: u64,
}

impl Key {
    fn of(bearing: &Bearing, bin: OperatingBin, sample_rate_hz: f64) -> Key {
        Key {
            bearing: format!("{bearing:?}"),
            bin,
            sample_rate_bits: sample_rate_hz.to_bits(),
        }
    }
}

/// At most this many bins are kept by the process-wide store of the blocking caches
/// (each a few kB); when full it starts again empty.
const SHARED_BINS_MAX: usize = 1024;

#[derive(Default)]
struct CacheState {
    ready: HashMap<Key, Prediction>,
    pending: HashSet<Key>,
    failed: HashSet<Key>,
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
                    let key = Key::of(&r.bearing, r.bin, r.sample_rate_hz);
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

    /// Predictions computed in the caller, in the process-wide store every blocking
    /// cache shares (see the module's note): results do not depend on timing, and a bin
    /// is simulated once per process.
    pub fn blocking() -> ExpectationCache {
        static SHARED: OnceLock<Arc<Mutex<CacheState>>> = OnceLock::new();
        ExpectationCache {
            state: Arc::clone(SHARED.get_or_init(Default::default)),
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
        let key = Key::of(bearing, bin, sample_rate_hz);
        let mut s = self.state.lock().ok()?;
        if let Some(e) = s.ready.get(&key) {
            return Some(e.clone());
        }
        if bin.speed > 0 && !s.pending.contains(&key) && !s.failed.contains(&key) {
            let (rpm, load_n) = bin.centre(rpm_step, load_step);
            let Some(requests) = &self.requests else {
                // computed without the lock: the other users of the store (replays on
                // other threads) go on meanwhile; two that want the same bin at once
                // both compute it, to the same result
                drop(s);
                let result = predict(bearing, rpm, load_n, sample_rate_hz);
                let mut s = self.state.lock().ok()?;
                if s.ready.len() + s.failed.len() >= SHARED_BINS_MAX {
                    s.ready.clear();
                    s.failed.clear();
                }
                return match result {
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

    #[test]
    fn blocking_caches_share_a_bin_and_tell_sample_rates_and_bearings_apart() {
        let catalog = Catalog::builtin();
        let bearing = catalog.get("SKF-6205").unwrap();
        // a bin no other test asks for (the store is the process's)
        let steps = (30.0, 25.0);
        let first = ExpectationCache::blocking()
            .get_or_request(bearing, 1377.0, 50.0, 12_000.0, steps)
            .unwrap();
        let again = ExpectationCache::blocking()
            .get_or_request(bearing, 1383.0, 50.0, 12_000.0, steps)
            .unwrap();
        assert_eq!(first, again, "the same bin from another blocking cache");
        let other_rate = ExpectationCache::blocking()
            .get_or_request(bearing, 1377.0, 50.0, 48_000.0, steps)
            .unwrap();
        assert_eq!(
            other_rate,
            predict(bearing, 1380.0, 50.0, 48_000.0).unwrap()
        );
        assert_ne!(
            other_rate, first,
            "another sample rate is another prediction"
        );
        let mut renamed = catalog.get("SKF-6203").unwrap().clone();
        renamed.id = bearing.id.clone();
        let other_bearing = ExpectationCache::blocking()
            .get_or_request(&renamed, 1377.0, 50.0, 12_000.0, steps)
            .unwrap();
        assert_ne!(
            other_bearing.lines, first.lines,
            "another geometry under the same id is another prediction"
        );
    }
}
