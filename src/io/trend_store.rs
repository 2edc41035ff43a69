//! The trend store: each channel's trend points and its engine's state in one embedded
//! SQLite file (rusqlite, SQLite compiled in), so that a monitor killed at any instant
//! and restarted resumes its baseline, alarm latch and degradation model, with no
//! committed point lost and no corrupted file.
//!
//! - **WAL mode, `synchronous = FULL`**: a commit appends to the write-ahead log and
//!   fsyncs it before returning. A killed process (SIGKILL) loses nothing committed even
//!   with `NORMAL`; `FULL` also keeps the last commits through a power cut, and at one
//!   commit per channel every 10 s its fsync costs nothing that matters. A half-written
//!   transaction is rolled back by the next open (SQLite's recovery), never seen.
//! - **One transaction per point**: [`TrendStore::append`] writes the point and the
//!   engine's state together, so the state on disk is always the one after the last
//!   stored point (resuming never replays or skips a point).
//! - **Full disk**: the commit fails (`SQLITE_FULL`), the transaction is rolled back, the
//!   error is returned ([`StoreError`]); the file stays valid, the point is lost and the
//!   caller says so.
//! - **Growth**: [`TrendStore::downsample`] replaces the raw points older than a horizon
//!   by one mean point per `bucket_s` (`level` 1). docs/trends.md gives the measured
//!   bytes per channel-year.

use crate::trend::{AlarmStage, EngineState, Indicators, TrendPoint};
use rusqlite::{params, Connection, OptionalExtension};
use std::path::Path;
use thiserror::Error;

/// Why the store failed.
#[derive(Debug, Error)]
pub enum StoreError {
    #[error("trend store: {0}")]
    Sqlite(#[from] rusqlite::Error),
    #[error("trend store: engine state of channel {channel:?} does not decode: {source}")]
    State {
        channel: String,
        #[source]
        source: serde_json::Error,
    },
    #[error("trend store: schema version {found}, this build knows {SCHEMA_VERSION}")]
    Schema { found: i64 },
}

/// The schema this code writes (2: every indicator, the point's stamp, the channel's
/// origin; a version-1 file, written only by the library's tests, is refused).
pub const SCHEMA_VERSION: i64 = 2;

/// One stored point (NaN-free: unknown values are `None`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StoredPoint {
    pub channel: String,
    /// The point's time from the channel's first point (its age in the engine) [s].
    pub t_s: f64,
    /// The point's own time (the window's end, e.g. Unix or ROS time) [s], where the
    /// writer gave the channel's origin ([`TrendStore::append_at`]).
    pub stamp_s: Option<f64>,
    /// 0: a point as the engine made it; 1: the mean of a downsampled bucket.
    pub level: u8,
    pub health_index: Option<f64>,
    pub alarm: AlarmStage,
    pub rul_s: Option<f64>,
    pub rul_low_s: Option<f64>,
    pub rul_high_s: Option<f64>,
    pub rms_m_s2: f64,
    pub peak_m_s2: f64,
    pub block_peak_m_s2: f64,
    pub crest_factor: f64,
    pub kurtosis: f64,
    pub velocity_rms_m_s: f64,
    pub high_frequency_rms_m_s2: f64,
    pub demodulation_rms_m_s2: f64,
}

impl StoredPoint {
    /// The point's indicators as the engine took them (SQLite keeps the f64 exactly;
    /// the family lines are not stored).
    pub fn indicators(&self) -> Indicators {
        Indicators {
            rms_m_s2: self.rms_m_s2,
            peak_m_s2: self.peak_m_s2,
            block_peak_m_s2: self.block_peak_m_s2,
            crest_factor: self.crest_factor,
            kurtosis: self.kurtosis,
            velocity_rms_m_s: self.velocity_rms_m_s,
            high_frequency_rms_m_s2: self.high_frequency_rms_m_s2,
            demodulation_rms_m_s2: self.demodulation_rms_m_s2,
            family_lines_m2_s4: None,
        }
    }
}

/// What a channel resumes from: the engine's state after its last stored point and the
/// channel's origin (the time of its age 0), if the writer gave one.
#[derive(Debug, Clone, PartialEq)]
pub struct Resume {
    pub state: EngineState,
    pub origin_s: Option<f64>,
}

/// An open store.
pub struct TrendStore {
    conn: Connection,
}

fn stage_code(s: AlarmStage) -> i64 {
    match s {
        AlarmStage::Ok => 0,
        AlarmStage::Alert => 1,
        AlarmStage::Danger => 2,
    }
}

fn stage_of(code: i64) -> AlarmStage {
    match code {
        0 => AlarmStage::Ok,
        1 => AlarmStage::Alert,
        _ => AlarmStage::Danger,
    }
}

impl TrendStore {
    /// Opens (or creates) the store at `path`.
    pub fn open(path: &Path) -> Result<TrendStore, StoreError> {
        let conn = Connection::open(path)?;
        conn.busy_timeout(std::time::Duration::from_secs(5))?;
        conn.pragma_update(None, "journal_mode", "WAL")?;
        conn.pragma_update(None, "synchronous", "FULL")?;
        conn.execute_batch(
            "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value INTEGER NOT NULL);
             CREATE TABLE IF NOT EXISTS points (
                 channel TEXT NOT NULL, level INTEGER NOT NULL, t_s REAL NOT NULL,
                 stamp_s REAL, health_index REAL, alarm INTEGER NOT NULL,
                 rul_s REAL, rul_low_s REAL, rul_high_s REAL,
                 rms REAL NOT NULL, peak REAL NOT NULL, block_peak REAL NOT NULL,
                 crest_factor REAL NOT NULL, kurtosis REAL NOT NULL,
                 velocity_rms REAL NOT NULL, high_frequency_rms REAL NOT NULL,
                 demodulation_rms REAL NOT NULL,
                 PRIMARY KEY (channel, level, t_s)) WITHOUT ROWID;
             CREATE TABLE IF NOT EXISTS engine_state (
                 channel TEXT PRIMARY KEY, t_s REAL NOT NULL, origin_s REAL,
                 state TEXT NOT NULL);",
        )?;
        let found: Option<i64> = conn
            .query_row("SELECT value FROM meta WHERE key = 'schema'", [], |r| {
                r.get(0)
            })
            .optional()?;
        match found {
            None => {
                conn.execute(
                    "INSERT INTO meta (key, value) VALUES ('schema', ?1)",
                    [SCHEMA_VERSION],
                )?;
            }
            Some(v) if v == SCHEMA_VERSION => {}
            Some(found) => return Err(StoreError::Schema { found }),
        }
        Ok(TrendStore { conn })
    }

    /// Stores `point` of `channel` and the engine's `state` after it, in one transaction.
    /// A point already stored at that time is replaced (a replay after a restart).
    pub fn append(
        &mut self,
        channel: &str,
        point: &TrendPoint,
        state: &EngineState,
    ) -> Result<(), StoreError> {
        self.append_at(channel, None, point, state)
    }

    /// [`append`](Self::append) for a channel whose age 0 is at `origin_s` (its points'
    /// stamps are `origin_s + t_s`; the origin is stored with the state).
    pub fn append_at(
        &mut self,
        channel: &str,
        origin_s: Option<f64>,
        point: &TrendPoint,
        state: &EngineState,
    ) -> Result<(), StoreError> {
        let json = serde_json::to_string(state).map_err(|source| StoreError::State {
            channel: channel.into(),
            source,
        })?;
        let finite = |v: Option<f64>| v.filter(|x| x.is_finite());
        let i = &point.indicators;
        let tx = self.conn.transaction()?;
        tx.execute(
            "INSERT OR REPLACE INTO points
             VALUES (?1, 0, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
            params![
                channel,
                point.t_s,
                origin_s.map(|o| o + point.t_s),
                finite(point.health_index),
                stage_code(point.alarm),
                finite(point.rul.rul_s),
                finite(point.rul.low_s),
                finite(point.rul.high_s),
                i.rms_m_s2,
                i.peak_m_s2,
                i.block_peak_m_s2,
                i.crest_factor,
                i.kurtosis,
                i.velocity_rms_m_s,
                i.high_frequency_rms_m_s2,
                i.demodulation_rms_m_s2
            ],
        )?;
        tx.execute(
            "INSERT OR REPLACE INTO engine_state VALUES (?1, ?2, ?3, ?4)",
            params![channel, point.t_s, origin_s, json],
        )?;
        tx.commit()?;
        Ok(())
    }

    /// The engine state stored last for `channel` (resume with `TrendEngine::resume`).
    pub fn load(&self, channel: &str) -> Result<Option<EngineState>, StoreError> {
        Ok(self.resume(channel)?.map(|r| r.state))
    }

    /// The engine state stored last for `channel` and the channel's origin.
    pub fn resume(&self, channel: &str) -> Result<Option<Resume>, StoreError> {
        let row: Option<(String, Option<f64>)> = self
            .conn
            .query_row(
                "SELECT state, origin_s FROM engine_state WHERE channel = ?1",
                [channel],
                |r| Ok((r.get(0)?, r.get(1)?)),
            )
            .optional()?;
        row.map(|(t, origin_s)| {
            serde_json::from_str(&t)
                .map(|state| Resume { state, origin_s })
                .map_err(|source| StoreError::State {
                    channel: channel.into(),
                    source,
                })
        })
        .transpose()
    }

    /// The channels with stored points or state.
    pub fn channels(&self) -> Result<Vec<String>, StoreError> {
        let mut q = self.conn.prepare(
            "SELECT channel FROM points UNION SELECT channel FROM engine_state ORDER BY 1",
        )?;
        let rows = q.query_map([], |r| r.get(0))?;
        Ok(rows.collect::<Result<_, _>>()?)
    }

    /// Every stored point of `channel`, in time order (downsampled ones included).
    pub fn points(&self, channel: &str) -> Result<Vec<StoredPoint>, StoreError> {
        let mut q = self.conn.prepare(
            "SELECT channel, t_s, stamp_s, level, health_index, alarm, rul_s, rul_low_s,
                    rul_high_s, rms, peak, block_peak, crest_factor, kurtosis, velocity_rms,
                    high_frequency_rms, demodulation_rms
             FROM points WHERE channel = ?1 ORDER BY t_s, level",
        )?;
        let rows = q.query_map([channel], |r| {
            Ok(StoredPoint {
                channel: r.get(0)?,
                t_s: r.get(1)?,
                stamp_s: r.get(2)?,
                level: r.get(3)?,
                health_index: r.get(4)?,
                alarm: stage_of(r.get(5)?),
                rul_s: r.get(6)?,
                rul_low_s: r.get(7)?,
                rul_high_s: r.get(8)?,
                rms_m_s2: r.get(9)?,
                peak_m_s2: r.get(10)?,
                block_peak_m_s2: r.get(11)?,
                crest_factor: r.get(12)?,
                kurtosis: r.get(13)?,
                velocity_rms_m_s: r.get(14)?,
                high_frequency_rms_m_s2: r.get(15)?,
                demodulation_rms_m_s2: r.get(16)?,
            })
        })?;
        Ok(rows.collect::<Result<_, _>>()?)
    }

    /// Replaces the raw points of `channel` before `before_s` by one point per `bucket_s`
    /// (level 1: the means, the largest window peak, the worst alarm, the smallest RUL of each bucket), in one
    /// transaction. Returns the raw points removed.
    pub fn downsample(
        &mut self,
        channel: &str,
        before_s: f64,
        bucket_s: f64,
    ) -> Result<usize, StoreError> {
        let tx = self.conn.transaction()?;
        tx.execute(
            "INSERT OR REPLACE INTO points
             SELECT channel, 1, MIN(t_s), MIN(stamp_s), AVG(health_index), MAX(alarm),
                    MIN(rul_s), MIN(rul_low_s), MIN(rul_high_s),
                    AVG(rms), MAX(peak), AVG(block_peak), AVG(crest_factor), AVG(kurtosis),
                    AVG(velocity_rms), AVG(high_frequency_rms), AVG(demodulation_rms)
             FROM points WHERE channel = ?1 AND level = 0 AND t_s < ?2
             GROUP BY CAST(t_s / ?3 AS INTEGER)",
            params![channel, before_s, bucket_s],
        )?;
        let removed = tx.execute(
            "DELETE FROM points WHERE channel = ?1 AND level = 0 AND t_s < ?2",
            params![channel, before_s],
        )?;
        tx.commit()?;
        Ok(removed)
    }

    /// Moves the write-ahead log into the main file and truncates it (SQLite does this
    /// on its own every 1000 pages; call it to measure the file or before a copy).
    pub fn checkpoint(&self) -> Result<(), StoreError> {
        self.conn
            .query_row("PRAGMA wal_checkpoint(TRUNCATE)", [], |_| Ok(()))?;
        Ok(())
    }

    /// Caps the file at `pages` pages (`PRAGMA max_page_count`, this connection only):
    /// past it a commit fails with `SQLITE_FULL` as on a full disk (to test that path).
    pub fn limit_pages(&self, pages: u64) -> Result<(), StoreError> {
        self.conn
            .query_row(&format!("PRAGMA max_page_count = {pages}"), [], |_| Ok(()))?;
        Ok(())
    }

    /// `PRAGMA integrity_check`: "ok" for a sound file.
    pub fn integrity_check(&self) -> Result<String, StoreError> {
        Ok(self
            .conn
            .query_row("PRAGMA integrity_check", [], |r| r.get(0))?)
    }
}
