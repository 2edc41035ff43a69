//! The live monitor's trend store over real DDS: bearing_sim -> bearing_monitor with
//! `trend_db`, the monitor killed with SIGKILL many times while it writes (a point every
//! hop, 4 a second) and restarted. After every kill the file passes
//! `PRAGMA integrity_check`, every point stored before the kill is still there, and the
//! stored engine state is the one after the last stored point; at the end, the whole
//! stored history run through a fresh engine gives every stored point's stage, health
//! index and RUL and the stored state exactly: each restart resumed its baseline, its
//! stage latch and its degradation model (a restart that started afresh would relearn
//! its baseline and differ). The sim is healthy for the first half (the baseline is
//! learned), then has a large inner-race defect (the stage rises, and kills land while
//! it is raised). Last, /diagnostics of the running monitor carries the trend keys.
//! Must run inside launch-scripts/netns-run.sh:
//!
//!     launch-scripts/netns-run.sh cargo test --test dds ros_trend_restart:: -- --nocapture
//!
//! (BEARING_TEST_TREND_DB_OUT=FILE keeps the store.)

mod common;

use std::time::{Duration, Instant};

use bearing_monitor::io::trend_store::{StoredPoint, TrendStore};
use bearing_monitor::monitor::MonitorSettings;
use bearing_monitor::trend::{AlarmStage, EngineState, TrendEngine};
use common::ros_procs::{require_netns, spawn, watch, Node, MONITOR, SIM};
use common::TempDir;

const DOMAIN: u16 = 71;
const CHANNEL: &str = "/test/de_accel";
const INTERVAL_S: f64 = 0.25;
/// Kills while the sim is healthy, then with the defect.
const KILLS_HEALTHY: usize = 8;
const KILLS_DEFECT: usize = 8;

fn monitor(db: &str) -> Node {
    let db = format!("trend_db:={db}");
    let interval = format!("trend_interval_s:={INTERVAL_S}");
    let hop = format!("hop_s:={INTERVAL_S}");
    let mut args = vec!["--ros-args", "--params-file", "params/monitor.yaml"];
    args.extend(["-r", "__ns:=/test"]);
    for p in [
        db.as_str(),
        interval.as_str(),
        hop.as_str(),
        "use_model:=false",
        "publish_spectrum:=false",
        "long_block_s:=0.0",
    ] {
        args.extend(["-p", p]);
    }
    spawn(MONITOR, DOMAIN, &args)
}

fn sim(defect_um: f64) -> Node {
    let defect = format!("defect_um:={defect_um}");
    spawn(
        SIM,
        DOMAIN,
        &[
            "--duration-s",
            "900",
            "--ros-args",
            "--params-file",
            "params/sim.yaml",
            "-r",
            "__ns:=/test",
            "-p",
            &defect,
        ],
    )
}

/// What the store holds now: its integrity check, the channel's points and state.
fn snapshot(db: &std::path::Path) -> (String, Vec<StoredPoint>, Option<EngineState>) {
    if !db.exists() {
        return ("ok".into(), Vec::new(), None);
    }
    let store = TrendStore::open(db).expect("the store opens");
    (
        store.integrity_check().unwrap(),
        store.points(CHANNEL).unwrap(),
        store.load(CHANNEL).unwrap(),
    )
}

/// A small LCG (no rand crate): the kill times.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, n: u64) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) % n
    }
}

#[test]
fn a_monitor_killed_mid_write_resumes_its_baseline_stage_and_history() {
    require_netns();
    let tmp = TempDir::new("ros-trend-restart");
    let db = tmp.0.join("nested/trends.sqlite");
    let db_arg = db.to_string_lossy().to_string();
    let seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    println!("seed {seed}");
    let mut rng = Lcg(seed);
    let mut stored: Vec<StoredPoint> = Vec::new();
    let mut stage_before_kill = Vec::new();
    let mut baseline_resumed = 0;
    let mut sim_node = Some(sim(0.0));
    for kill in 0..KILLS_HEALTHY + KILLS_DEFECT {
        if kill == KILLS_HEALTHY {
            drop(sim_node.take());
            sim_node = Some(sim(200.0));
        }
        let before = stored.len();
        let had_baseline = snapshot(&db).2.is_some_and(|s| s.baseline.is_some());
        let m = monitor(&db_arg);
        // kill after 2..12 new points have been committed, 0..250 ms into the next
        let want = before + 2 + rng.next(11) as usize;
        let started = Instant::now();
        loop {
            let (_, points, _) = snapshot(&db);
            if points.len() >= want {
                break;
            }
            assert!(
                started.elapsed() < Duration::from_secs(90),
                "kill {kill}: only {} of {want} points stored after 90 s",
                points.len()
            );
            std::thread::sleep(Duration::from_millis(40));
        }
        std::thread::sleep(Duration::from_millis(rng.next(250)));
        drop(m); // SIGKILL (Child::kill), then reaped
        let (integrity, points, state) = snapshot(&db);
        assert_eq!(integrity, "ok", "kill {kill}: integrity");
        assert!(points.len() >= want, "kill {kill}: {} points", points.len());
        // nothing stored before is lost or changed
        assert_eq!(
            &points[..before],
            &stored[..],
            "kill {kill}: stored points changed"
        );
        let state = state.expect("a stored state");
        assert_eq!(state.last_t_s, points.last().map(|p| p.t_s), "kill {kill}");
        // the first point after a restart continues the life: a later age, and (once
        // learned) already judged against the resumed baseline
        if before > 0 {
            assert!(points[before].t_s > stored[before - 1].t_s, "kill {kill}");
            if had_baseline {
                assert!(points[before].health_index.is_some(), "kill {kill}");
                baseline_resumed += 1;
            }
        }
        println!(
            "kill {kill}: {} points (+{}), age {:.2} s, stage {:?}, baseline {}",
            points.len(),
            points.len() - before,
            points.last().map_or(0.0, |p| p.t_s),
            state.stage,
            state.baseline.as_ref().map_or(0, |b| b.points)
        );
        stage_before_kill.push(state.stage);
        stored = points;
    }

    // the whole history through a fresh engine: every stored point and the state exactly
    let settings = MonitorSettings {
        trend_interval_s: INTERVAL_S,
        ..MonitorSettings::default()
    }
    .trend();
    let mut engine = TrendEngine::new(settings).unwrap();
    for (k, p) in stored.iter().enumerate() {
        let q = engine.push(p.t_s, &p.indicators()).unwrap();
        let finite = |v: Option<f64>| v.filter(|x| x.is_finite());
        assert_eq!(q.alarm, p.alarm, "point {k}");
        assert_eq!(finite(q.health_index), p.health_index, "point {k}");
        assert_eq!(finite(q.rul.rul_s), p.rul_s, "point {k}");
        assert_eq!(finite(q.rul.high_s), p.rul_high_s, "point {k}");
    }
    assert_eq!(Some(engine.state()), snapshot(&db).2.as_ref());
    assert!(
        baseline_resumed >= 4,
        "only {baseline_resumed} restarts with a baseline"
    );
    let raised = stage_before_kill
        .iter()
        .filter(|s| **s > AlarmStage::Ok)
        .count();
    assert!(
        raised >= 3,
        "the defect raised no stage at >= 3 kills: {stage_before_kill:?}"
    );

    // the running monitor's /diagnostics: the trend keys, the resumed state
    let _m = monitor(&db_arg);
    let lines = watch(DOMAIN, 8.0);
    let status: Vec<_> = lines.iter().filter(|l| l.kind == "trend_status").collect();
    let last = status
        .last()
        .expect("a trend_status line from /diagnostics");
    println!("{}", last.text);
    assert_eq!(last.field("trend_resumed"), Some("true"));
    assert_ne!(last.field("trend_stage"), Some("ok"));
    assert!(last.number("trend_points_stored").unwrap_or(0.0) >= 1.0);
    assert_eq!(last.field("trend_points_not_stored"), Some("0"));
    let trends: Vec<_> = lines.iter().filter(|l| l.kind == "trend").collect();
    assert!(!trends.is_empty(), "no ConditionTrend received");
    println!("{}", trends[trends.len() - 1].text);
    drop(sim_node);
    // BEARING_TEST_TREND_DB_OUT=FILE keeps the store (for `bearing trend --db FILE --plot`)
    if let Ok(keep) = std::env::var("BEARING_TEST_TREND_DB_OUT") {
        drop(_m);
        std::fs::copy(&db, &keep).expect("copy the store");
    }
}
