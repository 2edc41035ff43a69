//! The trend store (src/io/trend_store.rs): a resumed engine continues exactly; a writer
//! killed with SIGKILL, many times, loses no committed point and leaves a file that
//! passes `PRAGMA integrity_check`; the growth per channel-year with downsampling.
//! No recordings needed.

mod common;

use bearing_monitor::io::trend_store::TrendStore;
use bearing_monitor::trend::{Indicators, TrendEngine, TrendPoint, TrendSettings};
use common::TempDir;
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

/// The environment variable that makes `child_writer` the writing child.
const CHILD_DB: &str = "BEARING_TREND_STORE_CHILD_DB";

fn indicators(k: usize) -> Indicators {
    let w = 1.0 + 0.03 * ((k * 7919) % 13) as f64 / 13.0;
    Indicators {
        rms_m_s2: 3.0 * w,
        peak_m_s2: 10.0 * w,
        block_peak_m_s2: 8.0 * w,
        crest_factor: 2.7 * w,
        kurtosis: 3.0 * w,
        velocity_rms_m_s: 1e-3 * w,
        high_frequency_rms_m_s2: w,
        demodulation_rms_m_s2: 0.5 * w,
        family_lines_m2_s4: None,
    }
}

fn settings() -> TrendSettings {
    TrendSettings::new(10.0, 196.133)
}

/// Resumes channel `ch` from `store` (or starts it) and returns the engine and the
/// index of the next point.
fn resume(store: &TrendStore, ch: &str) -> (TrendEngine, usize) {
    match store.load(ch).unwrap() {
        Some(state) => {
            let next = state
                .last_t_s
                .map_or(0, |t| (t / 10.0).round() as usize + 1);
            (TrendEngine::resume(settings(), state).unwrap(), next)
        }
        None => (TrendEngine::new(settings()).unwrap(), 0),
    }
}

#[test]
fn a_resumed_engine_continues_as_if_never_stopped() {
    let tmp = TempDir::new("trend-store");
    let db = tmp.0.join("trend.db");
    let mut whole = TrendEngine::new(settings()).unwrap();
    let expected: Vec<TrendPoint> = (0..400)
        .map(|k| whole.push(k as f64 * 10.0, &indicators(k)).unwrap())
        .collect();
    for stop in [0usize, 37, 250, 399] {
        let _ = std::fs::remove_file(&db);
        {
            let mut store = TrendStore::open(&db).unwrap();
            let mut e = TrendEngine::new(settings()).unwrap();
            for k in 0..=stop {
                let p = e.push(k as f64 * 10.0, &indicators(k)).unwrap();
                store.append("ch0", &p, e.state()).unwrap();
            }
        }
        let mut store = TrendStore::open(&db).unwrap();
        let (mut e, next) = resume(&store, "ch0");
        assert_eq!(next, stop + 1);
        for (k, want) in expected.iter().enumerate().skip(next) {
            let p = e.push(k as f64 * 10.0, &indicators(k)).unwrap();
            assert_eq!(p.alarm, want.alarm);
            assert_eq!(p.health_index, want.health_index);
            assert_eq!(p.rul, want.rul);
            store.append("ch0", &p, e.state()).unwrap();
        }
        let stored = store.points("ch0").unwrap();
        assert_eq!(stored.len(), 400);
        assert_eq!(store.channels().unwrap(), ["ch0"]);
        assert_eq!(store.integrity_check().unwrap(), "ok");
    }
    // `bearing trend --db FILE --csv OUT` exports what was stored
    let csv = tmp.0.join("points.csv");
    let args = bearing_monitor::cli::trend::TrendArgs {
        dirs: Vec::new(),
        bearing: "PRONOSTIA".into(),
        rpm: None,
        json: false,
        plot: None,
        failure_peak_g: 20.0,
        prior_life_s: None,
        axis: bearing_monitor::cli::trend::Axis::Both,
        score: false,
        threads: None,
        db: Some(db.clone()),
        csv: Some(csv.clone()),
        bag: None,
        vibration_topic: "/vibration".into(),
        speed_topic: None,
        params_file: None,
        params: Vec::new(),
    };
    bearing_monitor::cli::trend::run(&args).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 401, "a header and 400 points");
    assert!(
        text.starts_with("channel,t_s,stamp_s,level,health_index,alarm,"),
        "{}",
        &text[..80]
    );
    args_missing_db_is_an_error(&tmp.0);
}

fn args_missing_db_is_an_error(dir: &std::path::Path) {
    let args = bearing_monitor::cli::trend::TrendArgs {
        dirs: Vec::new(),
        bearing: "PRONOSTIA".into(),
        rpm: None,
        json: false,
        plot: None,
        failure_peak_g: 20.0,
        prior_life_s: None,
        axis: bearing_monitor::cli::trend::Axis::Both,
        score: false,
        threads: None,
        db: Some(dir.join("absent.db")),
        csv: None,
        bag: None,
        vibration_topic: "/vibration".into(),
        speed_topic: None,
        params_file: None,
        params: Vec::new(),
    };
    let e = bearing_monitor::cli::trend::run(&args)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no such trend store"), "{e}");
}

/// The child: appends points of channel `ch0` forever (resuming what is stored) and
/// prints the time of each committed point. Does nothing unless run by the parent.
#[test]
fn child_writer() {
    let Some(db) = std::env::var_os(CHILD_DB) else {
        return;
    };
    let mut store = TrendStore::open(std::path::Path::new(&db)).unwrap();
    let (mut e, mut k) = resume(&store, "ch0");
    let mut out = std::io::stdout().lock();
    loop {
        let p = e.push(k as f64 * 10.0, &indicators(k)).unwrap();
        store.append("ch0", &p, e.state()).unwrap();
        writeln!(out, "committed {}", p.t_s).unwrap();
        out.flush().unwrap();
        k += 1;
    }
}

/// `child_writer`'s name as the test harness knows it: its module path without the
/// crate's name (`trend_store::child_writer` in the suite binary, tests/README.md).
fn child_writer_name() -> String {
    match module_path!().split_once("::") {
        Some((_, module)) => format!("{module}::child_writer"),
        None => "child_writer".to_string(),
    }
}

#[test]
fn sigkill_mid_write_loses_no_committed_point_and_never_corrupts() {
    let tmp = TempDir::new("trend-kill");
    let db = tmp.0.join("trend.db");
    let exe = std::env::current_exe().unwrap();
    let mut committed: Vec<f64> = Vec::new();
    for round in 0..25u64 {
        let mut child = Command::new(&exe)
            .args([
                child_writer_name().as_str(),
                "--exact",
                "--nocapture",
                "--test-threads",
                "1",
            ])
            .env(CHILD_DB, &db)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let stdout = child.stdout.take().unwrap();
        let mut lines = BufReader::new(stdout).lines();
        // let it commit a few points (more each round), then SIGKILL it mid-write
        let wanted = 3 + (round * 7919 % 40) as usize;
        let mut seen = 0;
        while seen < wanted {
            let Some(Ok(line)) = lines.next() else { break };
            if let Some(t) = line.strip_prefix("committed ") {
                committed.push(t.parse().unwrap());
                seen += 1;
            }
        }
        child.kill().unwrap(); // SIGKILL on Unix
                               // points whose commit line was already written are committed too
        for line in lines.map_while(Result::ok) {
            if let Some(t) = line.strip_prefix("committed ") {
                committed.push(t.parse().unwrap());
            }
        }
        let _ = child.wait();
        let store = TrendStore::open(&db).unwrap();
        assert_eq!(store.integrity_check().unwrap(), "ok", "round {round}");
        let stored: Vec<f64> = store.points("ch0").unwrap().iter().map(|p| p.t_s).collect();
        for t in &committed {
            assert!(
                stored.contains(t),
                "round {round}: committed point {t} s lost"
            );
        }
        // resumed without a hole or a repeat: the points are 0, 10, 20 ...
        for (k, t) in stored.iter().enumerate() {
            assert_eq!(*t, k as f64 * 10.0, "round {round}");
        }
    }
    assert!(committed.len() >= 25 * 3);
}

#[test]
fn growth_per_channel_year_with_downsampling() {
    let tmp = TempDir::new("trend-growth");
    let db = tmp.0.join("trend.db");
    let mut store = TrendStore::open(&db).unwrap();
    let mut e = TrendEngine::new(settings()).unwrap();
    // 2000 points at one point per 10 s (5.6 h; every commit is fsynced)
    let n = 2000;
    for k in 0..n {
        let p = e.push(k as f64 * 10.0, &indicators(k)).unwrap();
        store.append("bearing_1", &p, e.state()).unwrap();
    }
    drop(store);
    let size = |p: &std::path::Path| {
        let wal = p.with_extension("db-wal");
        std::fs::metadata(p).map_or(0, |m| m.len()) + std::fs::metadata(wal).map_or(0, |m| m.len())
    };
    let mut store = TrendStore::open(&db).unwrap();
    store.checkpoint().unwrap();
    let raw_bytes = size(&db) as f64;
    let per_point = raw_bytes / n as f64;
    // the first 1200 points (12 000 s) into 10-minute means: 20 of them
    let removed = store.downsample("bearing_1", 12_000.0, 600.0).unwrap();
    assert_eq!(removed, 1200);
    let points = store.points("bearing_1").unwrap();
    assert_eq!(points.len(), 800 + 20);
    assert!(points[..20].iter().all(|p| p.level == 1));
    assert_eq!(points[20].t_s, 12_000.0);
    assert_eq!(store.integrity_check().unwrap(), "ok");
    let year_points = 365.25 * 8640.0;
    let raw_year_mb = per_point * year_points / 1e6;
    // 30 days raw, the rest in 10-minute means
    let kept_year_mb = per_point * (30.0 * 8640.0 + 365.25 * 144.0) / 1e6;
    eprintln!(
        "trend store: {per_point:.0} bytes a point; a channel-year at one point per 10 s: \
         {raw_year_mb:.0} MB raw, {kept_year_mb:.0} MB with 30 days raw and 10-minute means"
    );
    assert!(kept_year_mb < 500.0);
}
