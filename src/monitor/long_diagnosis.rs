//! Where the long blocks ([`super::long_block`]) are diagnosed: in the caller
//! ([`LongDiagnoser::inline`]: offline replay and tests, deterministic) or on a worker
//! thread of low priority ([`LongDiagnoser::background`]: the live node, so that a 10 s
//! diagnosis never delays a hop). A job's result goes to the channel's [`LongSlot`],
//! which the channel reads at its next hops.
//!
//! The background queue is bounded: a job that finds it full is not queued, and the
//! block is offered again at the channel's next hop (load is shed, never queued).

use std::sync::mpsc::{sync_channel, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};

use crate::bearing::Bearing;
use crate::diagnosis::{self, AnalysisConfig, Diagnosis, Expectation, Unit};

use super::long_block::LongBlockJob;

/// A finished diagnosis of a long block.
#[derive(Debug, Clone)]
pub struct LongResult {
    /// The block's generation (see [`super::LongBlock::generation`]).
    pub generation: u64,
    /// Stamp of the block's last sample [s] and the block's length [s].
    pub end_s: f64,
    pub len_s: f64,
    /// The diagnosis, or why it failed.
    pub diagnosis: Result<Diagnosis, String>,
    /// Increases with every result written to the slot.
    pub sequence: u64,
}

/// A channel's mailbox for the results of its long blocks.
#[derive(Debug, Clone, Default)]
pub struct LongSlot(Arc<Mutex<Option<LongResult>>>);

impl LongSlot {
    fn put(&self, generation: u64, end_s: f64, len_s: f64, diagnosis: Result<Diagnosis, String>) {
        if let Ok(mut slot) = self.0.lock() {
            let sequence = slot.as_ref().map_or(1, |r| r.sequence + 1);
            *slot = Some(LongResult {
                generation,
                end_s,
                len_s,
                diagnosis,
                sequence,
            });
        }
    }

    /// The newest result, if its sequence is above `seen`.
    pub fn newer_than(&self, seen: u64) -> Option<LongResult> {
        let slot = self.0.lock().ok()?;
        slot.as_ref().filter(|r| r.sequence > seen).cloned()
    }
}

struct Job {
    block: LongBlockJob,
    bearing: Bearing,
    expectation: Option<Expectation>,
    slot: LongSlot,
}

/// The analysis settings of a long block: `bearing diagnose`'s, so that both give the
/// same verdict and severity on the same samples.
pub fn long_block_config() -> AnalysisConfig {
    AnalysisConfig::default()
}

fn run(job: Job) {
    let b = &job.block;
    let d = diagnosis::analyze(
        &b.samples,
        b.fs,
        Unit::MetersPerSecondSquared,
        b.shaft_hz,
        &job.bearing,
        &long_block_config(),
        job.expectation.as_ref(),
    )
    .map_err(|e| format!("long block ({:.1} s): {e}", b.samples.len() as f64 / b.fs));
    let len_s = b.samples.len() as f64 / b.fs;
    job.slot.put(b.generation, b.end_s, len_s, d);
}

/// Runs long-block diagnoses (cheap to clone: clones share the worker).
#[derive(Clone, Default)]
pub struct LongDiagnoser {
    /// `None`: inline, in the caller.
    queue: Option<SyncSender<Job>>,
}

/// Jobs waiting for the background worker at most (the others are offered again later).
const QUEUE_DEPTH: usize = 4;

/// Nice value of the background worker: hops preempt it.
const WORKER_NICE: i32 = 10;

impl LongDiagnoser {
    /// Diagnoses in the caller: results are in the slot when [`LongDiagnoser::submit`]
    /// returns (offline replay, tests: no timing dependence).
    pub fn inline() -> Self {
        LongDiagnoser { queue: None }
    }

    /// Starts a worker thread of low priority (nice 10 on Linux).
    pub fn background() -> Self {
        let (tx, rx) = sync_channel::<Job>(QUEUE_DEPTH);
        let started = std::thread::Builder::new()
            .name("long-blocks".into())
            .spawn(move || {
                lower_this_threads_priority();
                for job in rx {
                    run(job);
                }
            });
        match started {
            Ok(_) => LongDiagnoser { queue: Some(tx) },
            // no thread: diagnose in the caller rather than never
            Err(_) => LongDiagnoser::inline(),
        }
    }

    /// Diagnoses `block` of `bearing` into `slot`. Returns false when the background
    /// queue was full (the job was not taken: offer the block again later).
    pub fn submit(
        &self,
        block: LongBlockJob,
        bearing: &Bearing,
        expectation: Option<&Expectation>,
        slot: &LongSlot,
    ) -> bool {
        let job = Job {
            block,
            bearing: bearing.clone(),
            expectation: expectation.cloned(),
            slot: slot.clone(),
        };
        match &self.queue {
            None => {
                run(job);
                true
            }
            Some(tx) => match tx.try_send(job) {
                Ok(()) => true,
                Err(TrySendError::Full(_)) => false,
                // the worker is gone: diagnose here
                Err(TrySendError::Disconnected(job)) => {
                    run(job);
                    true
                }
            },
        }
    }
}

#[cfg(target_os = "linux")]
fn lower_this_threads_priority() {
    // SAFETY: gettid and setpriority only read their arguments; a failure leaves the
    // thread at the normal priority, which is harmless.
    unsafe {
        let tid = libc::gettid();
        let _ = libc::setpriority(libc::PRIO_PROCESS, tid as libc::id_t, WORKER_NICE);
    }
}

#[cfg(not(target_os = "linux"))]
fn lower_this_threads_priority() {
    let _ = WORKER_NICE;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;
    use crate::dsp::synthetic::white_noise;

    fn job(generation: u64) -> LongBlockJob {
        LongBlockJob {
            generation,
            samples: white_noise(24_000, 0.5, 7),
            fs: 12_000.0,
            shaft_hz: 29.95,
            end_s: 2.0,
        }
    }

    #[test]
    fn inline_and_background_give_the_same_diagnosis() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let inline = LongSlot::default();
        assert!(LongDiagnoser::inline().submit(job(3), bearing, None, &inline));
        let a = inline.newer_than(0).expect("inline: result at once");
        assert_eq!((a.generation, a.sequence, a.len_s), (3, 1, 2.0));
        let background = LongSlot::default();
        let worker = LongDiagnoser::background();
        assert!(worker.submit(job(3), bearing, None, &background));
        let mut b = None;
        for _ in 0..500 {
            b = background.newer_than(0);
            if b.is_some() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let b = b.expect("background: a result within 5 s");
        let (da, db) = (a.diagnosis.unwrap(), b.diagnosis.unwrap());
        assert_eq!(da.fault, db.fault);
        assert_eq!(da.confidence, db.confidence);
        assert!(inline.newer_than(1).is_none(), "a result is new once");
    }

    #[test]
    fn a_failed_diagnosis_comes_back_as_an_error() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let slot = LongSlot::default();
        let mut bad = job(1);
        bad.samples.truncate(10);
        LongDiagnoser::inline().submit(bad, bearing, None, &slot);
        let r = slot.newer_than(0).unwrap();
        assert!(r.diagnosis.unwrap_err().contains("long block"));
    }
}
