//! The monitor's trend store (`trend_db`): the stored trends read at configure (so that
//! each channel resumes its baseline, stage, degradation model and age), and every new
//! point written off the hop path by one writer thread that owns the SQLite connection.
//!
//! Off the hop path: the analysis worker hands a point to the writer through a bounded
//! queue with `try_send` (never waits); the writer commits point and engine state in one
//! transaction (WAL, `synchronous = FULL`: an fsync per point). A full queue (the disk
//! stalled for [`QUEUE_DEPTH`] points) or a failed commit (disk full, file removed,
//! read-only) loses that point from the store only: it was published, the engine goes
//! on in memory, the store keeps the last committed point and its state (a restart
//! resumes from there). Every channel's /diagnostics status then turns WARN and says how
//! many points were not stored and why, until a commit succeeds again.
//!
//! Keys: a channel is stored as `<namespace>/<frame_id>` (`/line1/pump3/de_accel`), so
//! that monitors of several machines can share one file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::Context;

use crate::io::trend_store::TrendStore;
use crate::monitor::{TrendResume, TrendUpdate};
use crate::ros::messages::diagnostic_msgs::DiagnosticStatus;

/// Points the writer's queue holds (at one point per channel every 10 s: 64 channels for
/// 40 s of a stalled disk).
pub const QUEUE_DEPTH: usize = 256;
/// Raw points are kept this long; older ones are merged into [`DOWNSAMPLE_BUCKET_S`]
/// means (docs/trends.md: the growth per channel and year) [s].
pub const RAW_KEEP_S: f64 = 30.0 * 86_400.0;
/// The bucket of downsampled points [s].
pub const DOWNSAMPLE_BUCKET_S: f64 = 600.0;
/// A channel is downsampled at most this often [s of its age].
const DOWNSAMPLE_EVERY_S: f64 = 86_400.0;

/// What the writer has done, for /diagnostics.
#[derive(Debug, Default, Clone)]
pub struct StoreHealth {
    /// Points committed since the start.
    pub written: u64,
    /// Points whose commit failed.
    pub failed: u64,
    /// Points shed because the queue was full.
    pub shed: u64,
    /// The newest failure, cleared by the next successful commit.
    pub error: Option<String>,
    /// Commit time of the newest point and the largest so far [ms].
    pub last_write_ms: f64,
    pub max_write_ms: f64,
}

/// The node's handle on the store's writer thread.
pub struct TrendWriter {
    path: PathBuf,
    queue: SyncSender<(String, TrendUpdate)>,
    health: Arc<Mutex<StoreHealth>>,
}

/// The store key of channel `frame_id` of a node in `namespace`.
pub fn store_key(namespace: &str, frame_id: &str) -> String {
    format!("{}/{frame_id}", namespace.trim_end_matches('/'))
}

impl TrendWriter {
    /// Opens (creating its folder and file if missing) the store at `path`, reads the
    /// stored trends of the channels in `namespace` (by frame_id) and starts the writer.
    /// A channel whose stored state does not decode starts afresh (warned on stderr).
    pub fn open(
        path: &Path,
        namespace: &str,
    ) -> anyhow::Result<(TrendWriter, BTreeMap<String, TrendResume>)> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("trend_db: creating {}", dir.display()))?;
        }
        let store = TrendStore::open(path)
            .with_context(|| format!("trend_db: opening {}", path.display()))?;
        TrendWriter::start(store, path, namespace)
    }

    /// [`open`](Self::open) on a store already open.
    pub fn start(
        mut store: TrendStore,
        path: &Path,
        namespace: &str,
    ) -> anyhow::Result<(TrendWriter, BTreeMap<String, TrendResume>)> {
        let prefix = store_key(namespace, "");
        let mut resume = BTreeMap::new();
        for key in store.channels()? {
            let Some(frame) = key.strip_prefix(&prefix) else {
                continue;
            };
            match store.resume(&key) {
                Ok(Some(r)) => {
                    let r = TrendResume {
                        state: r.state,
                        origin_s: r.origin_s,
                    };
                    resume.insert(frame.to_string(), r);
                }
                Ok(None) => {}
                Err(e) => eprintln!("warning: trend_db: {key}: not resumed: {e}"),
            }
        }
        let (queue, rx) = sync_channel::<(String, TrendUpdate)>(QUEUE_DEPTH);
        let health = Arc::new(Mutex::new(StoreHealth::default()));
        let h = Arc::clone(&health);
        std::thread::Builder::new()
            .name("trend-store".into())
            .spawn(move || {
                let mut downsampled: BTreeMap<String, f64> = BTreeMap::new();
                while let Ok((key, u)) = rx.recv() {
                    let started = Instant::now();
                    let r = store.append_at(&key, Some(u.origin_s), &u.point, &u.state);
                    let ms = started.elapsed().as_secs_f64() * 1e3;
                    let t = u.point.t_s;
                    let last = downsampled.entry(key.clone()).or_insert(f64::NEG_INFINITY);
                    let merged = if r.is_ok() && t - *last >= DOWNSAMPLE_EVERY_S {
                        *last = t;
                        store
                            .downsample(&key, t - RAW_KEEP_S, DOWNSAMPLE_BUCKET_S)
                            .err()
                    } else {
                        None
                    };
                    let Ok(mut h) = h.lock() else { return };
                    match r.map_err(|e| e.to_string()) {
                        Ok(()) => {
                            h.written += 1;
                            h.last_write_ms = ms;
                            h.max_write_ms = h.max_write_ms.max(ms);
                            h.error = merged.map(|e| format!("downsampling: {e}"));
                        }
                        Err(e) => {
                            h.failed += 1;
                            h.error = Some(e);
                        }
                    }
                }
            })
            .context("cannot start the trend-store thread")?;
        let writer = TrendWriter {
            path: path.to_path_buf(),
            queue,
            health,
        };
        Ok((writer, resume))
    }

    /// Hands the point `u` of channel `key` to the writer; never waits (a full queue
    /// sheds the point, counted).
    pub fn submit(&self, key: String, u: TrendUpdate) {
        if let Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) =
            self.queue.try_send((key, u))
        {
            if let Ok(mut h) = self.health.lock() {
                h.shed += 1;
                h.error = Some("the store's queue was full (the disk is too slow)".into());
            }
        }
    }

    /// What the writer has done so far.
    pub fn health(&self) -> StoreHealth {
        self.health.lock().map(|h| h.clone()).unwrap_or_default()
    }

    /// Adds the store's key values to a channel's status; WARN (at least) while the
    /// newest write failed.
    pub fn annotate(&self, mut s: DiagnosticStatus) -> DiagnosticStatus {
        let h = self.health();
        if let Some(e) = &h.error {
            if s.level < DiagnosticStatus::WARN {
                s.level = DiagnosticStatus::WARN;
            }
            s.message = format!(
                "trend store: {} points not stored ({e}) | {}",
                h.failed + h.shed,
                s.message
            );
        }
        s.with_value("trend_db", self.path.display())
            .with_value("trend_points_stored", h.written)
            .with_value("trend_points_not_stored", h.failed + h.shed)
            .with_value("trend_store_write_ms", format!("{:.2}", h.last_write_ms))
            .with_value("trend_store_write_max_ms", format!("{:.2}", h.max_write_ms))
    }
}

/// The node's trend persistence: none (`trend_db: ""`), a running writer, or a store
/// that could not be opened (the monitor runs on, its trends in memory, and says so).
pub enum TrendPersistence {
    Off,
    Open(TrendWriter),
    Failed { path: PathBuf, error: String },
}

impl TrendPersistence {
    /// Opens `trend_db` (see [`super::params::trend_db_path`]) for the node in
    /// `namespace`; the stored trends to resume come back with it.
    pub fn open(trend_db: &str, namespace: &str) -> (Self, BTreeMap<String, TrendResume>) {
        let Some(path) = super::params::trend_db_path(trend_db) else {
            return (TrendPersistence::Off, BTreeMap::new());
        };
        match TrendWriter::open(&path, namespace) {
            Ok((w, resume)) => (TrendPersistence::Open(w), resume),
            Err(e) => {
                let error = crate::cli::error_line::error_line(&e);
                eprintln!("warning: trends are not stored: {error}");
                (TrendPersistence::Failed { path, error }, BTreeMap::new())
            }
        }
    }

    /// Stores the point `u` of channel `frame_id` (of the node in `namespace`).
    pub fn submit(&self, namespace: &str, frame_id: &str, u: TrendUpdate) {
        if let TrendPersistence::Open(w) = self {
            w.submit(store_key(namespace, frame_id), u);
        }
    }

    /// A channel's status with the store's state (WARN when it cannot store).
    pub fn annotate(&self, s: DiagnosticStatus) -> DiagnosticStatus {
        match self {
            TrendPersistence::Off => s.with_value("trend_db", ""),
            TrendPersistence::Open(w) => w.annotate(s),
            TrendPersistence::Failed { path, error } => {
                let mut s = s.with_value("trend_db", path.display());
                s.level = s.level.max(DiagnosticStatus::WARN);
                s.message = format!(
                    "trend store not open, trends not kept: {error} | {}",
                    s.message
                );
                s
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::monitor::TrendFeed;
    use crate::trend::TrendSettings;

    fn update(feed: &mut TrendFeed, k: usize) -> TrendUpdate {
        let bearing = crate::bearing::Catalog::builtin().get("SKF-6205").unwrap();
        let w: Vec<f64> = (0..4096)
            .map(|i| ((i * 7919 + k * 104_729) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let end = 100.0 + 10.0 * k as f64;
        feed.on_window(end, &w, 12_000.0, 30.0, bearing)
            .unwrap()
            .unwrap()
    }

    fn wait_for(writer: &TrendWriter, done: impl Fn(&StoreHealth) -> bool) -> StoreHealth {
        for _ in 0..500 {
            let h = writer.health();
            if done(&h) {
                return h;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        writer.health()
    }

    /// A full disk (the file capped with max_page_count): the commit fails, the point
    /// is counted as not stored, /diagnostics turns WARN and says why; nothing panics,
    /// and what was committed before resumes.
    #[test]
    fn a_full_store_is_a_warn_in_diagnostics_and_keeps_what_was_committed() {
        let dir = std::env::temp_dir().join(format!("trend-writer-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let path = dir.join("sub/trends.sqlite");
        let mut feed = TrendFeed::new(TrendSettings::new(10.0, 196.133), 10.0, None).unwrap();
        let (writer, resume) = TrendWriter::open(&path, "/line1").unwrap();
        assert!(
            resume.is_empty() && path.exists(),
            "the folder and file are created"
        );
        writer.submit(store_key("/line1", "de"), update(&mut feed, 0));
        let h = wait_for(&writer, |h| h.written == 1);
        assert!(h.written == 1 && h.error.is_none(), "{h:?}");
        let ok = writer.annotate(DiagnosticStatus::new(
            DiagnosticStatus::OK,
            "m",
            "fine",
            "de",
        ));
        assert_eq!(ok.level, DiagnosticStatus::OK);
        assert_eq!(ok.value("trend_points_stored"), Some("1"));
        drop(writer);

        // the same file, now full
        let store = TrendStore::open(&path).unwrap();
        let pages: u64 = std::fs::metadata(&path).unwrap().len() / 4096 + 1;
        store.limit_pages(pages).unwrap();
        let (writer, resume) = TrendWriter::start(store, &path, "/line1").unwrap();
        assert_eq!(resume.len(), 1, "the committed channel resumes");
        // one point at a time until a commit fails (then nothing else is queued)
        let mut h = writer.health();
        for k in 1..200 {
            writer.submit(store_key("/line1", "de"), update(&mut feed, k));
            h = wait_for(&writer, |h| h.written + h.failed == k as u64);
            if h.failed > 0 {
                break;
            }
        }
        assert!(h.failed > 0 && h.written >= 1, "{h:?}");
        let s = writer.annotate(DiagnosticStatus::new(
            DiagnosticStatus::OK,
            "m",
            "fine",
            "de",
        ));
        assert_eq!(s.level, DiagnosticStatus::WARN);
        assert!(
            s.message.contains("not stored") && s.message.contains("full"),
            "{}",
            s.message
        );
        assert_ne!(s.value("trend_points_not_stored"), Some("0"));
        drop(writer);
        let store = TrendStore::open(&path).unwrap();
        assert_eq!(store.integrity_check().unwrap(), "ok");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
