//! Model predictions for the diagnosis, cached per speed and load bin and computed on a
//! worker thread, so that a speed change never stalls the subscriptions: until a bin is
//! ready the diagnosis runs with the kinematic expectation only (no defect curve) and
//! the reports carry no predicted amplitudes (NaN).
//!
//! A prediction is the model run at the bin's centre for each of [`CURVE_DEFECTS_M`]:
//! the 1..3 x BPFI lines and their +-1, +-2 x f_r sidebands read from each run
//! ([`LineTable`]: amplitude versus defect size per line), and the 1 x BPFI column as the
//! diagnosis's defect curve.

use std::collections::{HashMap, HashSet};
use std::sync::mpsc::{channel, Sender};
use std::sync::{Arc, Mutex};

use crate::bearing::Bearing;
use crate::diagnosis::{DefectCurve, Expectation, FaultFamily};
use crate::model::{expected_lines, simulate, DefectSpec, HousingParams, ModelConfig, ModelKind};
use crate::monitor::OperatingBin;

/// Defect sizes of the predicted amplitude curves [m].
pub const CURVE_DEFECTS_M: [f64; 4] = [1e-6, 2e-6, 5e-6, 10e-6];

/// Simulated seconds per curve point (reduced model + housing: ~40 ms of CPU each). The
/// response is a dense comb of n f_r + m FTF lines, some within 1 Hz of BPFI: read from
/// 1 s the line amplitudes scatter by 2-19 % from one second to the next; 4 s resolve
/// 0.25 Hz and keep them within a few % (a test).
pub const CURVE_DURATION_S: f64 = 4.0;

/// Harmonics of BPFI and shaft sidebands (+-1..SIDEBANDS x f_r) predicted.
pub const HARMONICS: u32 = 3;
pub const SIDEBANDS: u32 = 2;

/// The model configuration used for predictions at `rpm` and `load_n`: the reduced model
/// with the housing, as the simulator runs by default.
pub fn prediction_config(rpm: f64, load_n: f64, sample_rate_hz: f64) -> ModelConfig {
    let mut c = ModelConfig::at(rpm, load_n);
    c.model = ModelKind::Reduced;
    c.housing = Some(HousingParams::default());
    c.output.duration_s = CURVE_DURATION_S;
    c.output.sample_rate_hz = sample_rate_hz;
    c
}

/// The message's name of a model line: `1xBPFI` -> `BPFI`, `2xBPFI-1xFr` -> `2xBPFI-1xFR`.
pub fn message_line_name(model_name: &str) -> String {
    let name = model_name.strip_prefix("1x").unwrap_or(model_name);
    name.replace("xFr", "xFR")
}

/// Predicted amplitudes of the model's lines versus defect size, at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct LineTable {
    /// Defect sizes [m], increasing.
    pub defects_m: Vec<f64>,
    /// Per line: message name (`BPFI`, `BPFI-1xFR`, ...), its order of the shaft speed,
    /// and the acceleration amplitude [m/s^2] at each defect size.
    pub lines: Vec<(String, f64, Vec<f64>)>,
}

impl LineTable {
    /// Amplitudes of every line at `defect_m`: a power law between the table's sizes
    /// (linear where an amplitude is 0), extrapolated with the end segments.
    pub fn at(&self, defect_m: f64) -> Vec<f64> {
        let d = &self.defects_m;
        let n = d.len();
        if n < 2 || defect_m.is_nan() || defect_m <= 0.0 {
            return vec![f64::NAN; self.lines.len()];
        }
        let seg = d.windows(2).position(|w| defect_m <= w[1]).unwrap_or(n - 2);
        let (d0, d1) = (d[seg], d[seg + 1]);
        let x = (defect_m.ln() - d0.ln()) / (d1.ln() - d0.ln());
        self.lines
            .iter()
            .map(|(_, _, a)| {
                let (a0, a1) = (a[seg], a[seg + 1]);
                if a0 > 0.0 && a1 > 0.0 {
                    (a0.ln() + x * (a1.ln() - a0.ln())).exp()
                } else {
                    (a0 + x * (a1 - a0)).max(0.0)
                }
            })
            .collect()
    }
}

/// A model prediction at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// For the diagnosis: the 1 x BPFI amplitude versus defect size.
    pub expectation: Expectation,
    /// Every predicted line versus defect size.
    pub lines: LineTable,
}

/// The inner-race prediction at one operating point (blocking: call off the receive path).
pub fn predict(
    bearing: &Bearing,
    rpm: f64,
    load_n: f64,
    sample_rate_hz: f64,
) -> Result<Prediction, String> {
    let config = prediction_config(rpm, load_n, sample_rate_hz);
    let shape = config
        .defect
        .unwrap_or_else(|| DefectSpec::with_amplitude(0.0));
    let mut table: Vec<(String, f64, Vec<f64>)> = Vec::new();
    for &ra in &CURVE_DEFECTS_M {
        let cfg = ModelConfig {
            defect: Some(DefectSpec {
                amplitude_m: ra,
                ..shape
            }),
            ..config.clone()
        };
        let r = simulate(bearing, &cfg).map_err(|e| e.to_string())?;
        let fr = r.frequencies.shaft_hz;
        let read = expected_lines(
            r.signals.measured(),
            r.sample_rate_hz,
            r.frequencies.bpfi_hz,
            fr,
            HARMONICS,
            SIDEBANDS,
        )
        .map_err(|e| e.to_string())?;
        if table.is_empty() {
            table = read
                .iter()
                .map(|l| (message_line_name(&l.name), l.hz / fr, Vec::new()))
                .collect();
        }
        if read.len() != table.len() {
            return Err("the model's lines changed between defect sizes".into());
        }
        for (row, l) in table.iter_mut().zip(&read) {
            row.2.push(l.amplitude);
        }
    }
    let fundamental = table
        .iter()
        .find(|(name, _, _)| name == "BPFI")
        .ok_or("no BPFI line predicted")?;
    let mut points: Vec<(f64, f64)> = CURVE_DEFECTS_M
        .iter()
        .copied()
        .zip(fundamental.2.iter().copied())
        .collect();
    // a defect deeper than the contact deflection unloads the ball and the line stops
    // growing: the curve the diagnosis inverts is the increasing part
    let increasing = 1 + points.windows(2).take_while(|w| w[1].1 > w[0].1).count();
    points.truncate(increasing);
    let curve = DefectCurve::new(&points).map_err(|e| format!("{e:?}"))?;
    Ok(Prediction {
        expectation: Expectation {
            family: FaultFamily::InnerRace,
            defect_curve: curve,
        },
        lines: LineTable {
            defects_m: CURVE_DEFECTS_M.to_vec(),
            lines: table,
        },
    })
}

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
        assert_eq!(e.family, FaultFamily::InnerRace);
        let small = e.defect_curve.defect_for_amplitude(1e-3).unwrap();
        let large = e.defect_curve.defect_for_amplitude(1.0).unwrap();
        assert!(large > small);
        assert_eq!(cache.ready_bins(), 1);
    }

    fn line(p: &Prediction, name: &str, defect_m: f64) -> f64 {
        let i = p.lines.lines.iter().position(|l| l.0 == name).unwrap();
        p.lines.at(defect_m)[i]
    }

    #[test]
    fn predicted_lines_follow_the_model_in_speed_load_and_defect() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let fs = 12_000.0;
        let base = predict(bearing, 1800.0, 50.0, fs).unwrap();
        let names: Vec<&str> = base.lines.lines.iter().map(|l| l.0.as_str()).collect();
        for want in [
            "BPFI",
            "2xBPFI",
            "3xBPFI",
            "BPFI-1xFR",
            "BPFI+2xFR",
            "3xBPFI-2xFR",
        ] {
            assert!(names.contains(&want), "{want} not in {names:?}");
        }
        // at a table size the prediction is what one model run reads there
        let mut cfg = prediction_config(1800.0, 50.0, fs);
        cfg.defect = Some(DefectSpec::with_amplitude(CURVE_DEFECTS_M[2]));
        let r = simulate(bearing, &cfg).unwrap();
        let f = &r.frequencies;
        let direct = expected_lines(r.signals.measured(), fs, f.bpfi_hz, f.shaft_hz, 2, 1).unwrap();
        let d2 = direct
            .iter()
            .find(|l| l.name == "2xBPFI")
            .unwrap()
            .amplitude;
        assert!((line(&base, "2xBPFI", CURVE_DEFECTS_M[2]) / d2 - 1.0).abs() < 1e-9);
        // grows with the defect; changes with speed and load as separate model runs say
        let (small, large) = (line(&base, "BPFI", 2e-6), line(&base, "BPFI", 8e-6));
        assert!(large > 1.5 * small, "{small} {large}");
        let slow = predict(bearing, 1200.0, 50.0, fs).unwrap();
        let loaded = predict(bearing, 1800.0, 400.0, fs).unwrap();
        for (other, what) in [(&slow, "speed"), (&loaded, "load")] {
            let a = line(other, "BPFI", 5e-6);
            let b = line(&base, "BPFI", 5e-6);
            assert!((a / b - 1.0).abs() > 0.05, "{what}: {a} vs {b}");
        }
    }

    #[test]
    fn predicted_amplitudes_are_stable_in_the_record_length() {
        // the 1 x BPFI amplitude from 4 s and from 6 s of the model agree within a few %
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let mut cfg = prediction_config(1797.0, 50.0, 12_000.0);
        cfg.defect = Some(DefectSpec::with_amplitude(5e-6));
        let read = |duration_s: f64| {
            let mut c = cfg.clone();
            c.output.duration_s = duration_s;
            let r = simulate(bearing, &c).unwrap();
            let f = &r.frequencies;
            expected_lines(r.signals.measured(), 12_000.0, f.bpfi_hz, f.shaft_hz, 2, 1).unwrap()
        };
        let (a, b) = (read(CURVE_DURATION_S), read(1.5 * CURVE_DURATION_S));
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x.amplitude / y.amplitude - 1.0).abs() < 0.05,
                "{}: {} vs {}",
                x.name,
                x.amplitude,
                y.amplitude
            );
        }
    }
}
