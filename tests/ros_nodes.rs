//! The nodes over real DDS: bearing_sim -> bearing_monitor -> bearing_watch, each test in
//! its own ROS_DOMAIN_ID. Must run inside launch-scripts/netns-run.sh (the nodes refuse
//! to open a DDS participant on the real network); test-all.sh does that.
//!
//!     launch-scripts/netns-run.sh cargo test --test dds ros_nodes:: -- --test-threads=2

mod common;

use std::time::Duration;

use common::ros_procs::{require_netns, spawn, watch, Line, Node, MONITOR, PLAY, SIM};

fn start_pair(
    domain: u16,
    sim_params: &[&str],
    monitor_params: &[&str],
    sim_duration_s: f64,
) -> (Node, Node) {
    let ns = ["-r", "__ns:=/test"];
    let mut monitor_args = vec!["--ros-args", "--params-file", "params/monitor.yaml"];
    monitor_args.extend(ns);
    for p in monitor_params {
        monitor_args.extend(["-p", p]);
    }
    let monitor = spawn(MONITOR, domain, &monitor_args);
    let duration = sim_duration_s.to_string();
    let mut sim_args = vec![
        "--duration-s",
        &duration,
        "--ros-args",
        "--params-file",
        "params/sim.yaml",
    ];
    sim_args.extend(ns);
    for p in sim_params {
        sim_args.extend(["-p", p]);
    }
    let sim = spawn(SIM, domain, &sim_args);
    (sim, monitor)
}

fn severities(lines: &[Line]) -> Vec<&Line> {
    lines.iter().filter(|l| l.kind == "severity").collect()
}

fn diagnostics(lines: &[Line]) -> Vec<&Line> {
    lines.iter().filter(|l| l.kind == "diagnostics").collect()
}

/// Seconds (from the watcher's start) within which a defect must be reported: 1 s window
/// + discovery + slack for a loaded 2-core machine.
const DETECT_WITHIN_S: f64 = 12.0;

fn inner_race_is_reported(domain: u16, rpm: &str, window_s: &str) {
    require_netns();
    let (_sim, _monitor) = start_pair(
        domain,
        &[&format!("rpm:={rpm}"), "defect_um:=5.0"],
        &[&format!("window_s:={window_s}")],
        60.0,
    );
    let lines = watch(domain, 20.0);
    let sev = severities(&lines);
    assert!(sev.len() >= 5, "too few fault reports: {lines:?}");
    let first = sev
        .iter()
        .find(|l| l.field("fault") == Some("inner_race"))
        .unwrap_or_else(|| panic!("no inner_race report at {rpm} r/min: {sev:?}"));
    assert!(
        first.t_s < DETECT_WITHIN_S,
        "inner race first reported after {} s",
        first.t_s
    );
    let inner = sev
        .iter()
        .filter(|l| l.field("fault") == Some("inner_race"))
        .count();
    let other: Vec<_> = sev
        .iter()
        .filter(|l| !matches!(l.field("fault"), Some("inner_race") | Some("none")))
        .collect();
    // At 1797 r/min nearly every hop says inner race; at 900 r/min (2 s window) with main's
    // diagnosis as of f289b8d about 40 % do and the rest say `none` (reported to the
    // diagnosis owner). Required here: a steady share, and never another family.
    assert!(
        4 * inner >= sev.len(),
        "inner race in only {inner} of {} reports",
        sev.len()
    );
    assert!(other.is_empty(), "another family reported: {other:?}");
    let rpm_seen = sev.last().and_then(|l| l.number("rpm")).unwrap();
    assert!((rpm_seen - rpm.parse::<f64>().unwrap()).abs() < 1.0);
    let bad = diagnostics(&lines).iter().any(|l| {
        matches!(l.field("level"), Some("WARN") | Some("ERROR"))
            && l.field("fault") == Some("inner_race")
    });
    assert!(bad, "/diagnostics never went to WARN/ERROR: {lines:?}");
}

#[test]
fn inner_race_at_900_rpm() {
    // At 900 r/min a 1 s window does not resolve the inner-race family (checked with
    // `bearing diagnose` on the simulated signal: 1 s -> none, 2 s -> inner_race), so the
    // monitor runs with a 2 s window, as a user would configure a slow shaft.
    inner_race_is_reported(61, "900.0", "2.0");
}

#[test]
fn inner_race_at_1797_rpm() {
    inner_race_is_reported(62, "1797.0", "1.0");
}

#[test]
fn healthy_bearing_is_ok() {
    require_netns();
    let (_sim, _monitor) = start_pair(63, &["defect_um:=0.0"], &[], 60.0);
    let lines = watch(63, 16.0);
    let sev = severities(&lines);
    assert!(sev.len() >= 5, "too few fault reports: {lines:?}");
    let faulty = sev
        .iter()
        .filter(|l| l.field("fault") != Some("none"))
        .count();
    assert!(
        faulty * 5 <= sev.len(),
        "{faulty} of {} healthy reports name a fault",
        sev.len()
    );
    let diag = diagnostics(&lines);
    let last = diag.last().expect("no /diagnostics");
    assert_eq!(last.field("level"), Some("OK"), "{diag:?}");
}

#[test]
fn speed_step_moves_the_expected_bpfi() {
    require_netns();
    let (_sim, _monitor) = start_pair(
        64,
        &[
            "rpm:=900.0",
            "rpm_end:=1800.0",
            "profile:=steps",
            "profile_period_s:=8.0",
            "defect_um:=5.0",
        ],
        &[],
        60.0,
    );
    let lines = watch(64, 16.0);
    let bpfi: Vec<f64> = diagnostics(&lines)
        .iter()
        .filter_map(|l| l.number("expected_bpfi_hz"))
        .filter(|&b| b > 0.0)
        .collect();
    // SKF-6205: BPFI = 5.4152 x shaft rate
    let (low, high) = (5.4152 * 15.0, 5.4152 * 30.0);
    assert!(
        bpfi.iter().any(|b| (b - low).abs() < 0.5),
        "never at 900 r/min: {bpfi:?}"
    );
    assert!(
        bpfi.iter().any(|b| (b - high).abs() < 0.5),
        "never at 1800 r/min: {bpfi:?}"
    );
    let i_low = bpfi.iter().position(|b| (b - low).abs() < 0.5).unwrap();
    let i_high = bpfi.iter().position(|b| (b - high).abs() < 0.5).unwrap();
    assert!(
        i_low < i_high,
        "the step goes from 900 to 1800 r/min: {bpfi:?}"
    );
}

#[test]
fn stopped_simulator_turns_the_status_stale() {
    require_netns();
    // the simulator stops by itself after 6 s of signal
    let (_sim, _monitor) = start_pair(65, &["defect_um:=0.0"], &[], 6.0);
    std::thread::sleep(Duration::from_millis(500));
    let lines = watch(65, 14.0);
    let diag = diagnostics(&lines);
    let running = diag.iter().position(|l| l.field("level") != Some("STALE"));
    let stale_after = diag.iter().rposition(|l| l.field("level") == Some("STALE"));
    assert!(running.is_some(), "never running: {diag:?}");
    assert!(stale_after > running, "never STALE after running: {diag:?}");
    assert_eq!(
        diag.last().and_then(|l| l.field("level")),
        Some("STALE"),
        "{diag:?}"
    );
}

/// Bag time of the graph-replay test: far from the wall clock, so a stamp tells which
/// clock made it.
const BAG_START_S: f64 = 1_000_000.0;

#[test]
fn graph_replay_with_clock_runs_the_monitor_on_bag_time() {
    require_netns();
    let dir = std::env::temp_dir().join(format!("bearing-play-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let args = bearing_monitor::cli::bag::WriteArgs {
        recording: None,
        sim: true,
        out: dir.clone(),
        bearing: "SKF-6205".into(),
        channel: None,
        rpm: Some(1797.0),
        fs: None,
        batch: 2560,
        frame_id: None,
        speed_rate_hz: 10.0,
        start_s: Some(BAG_START_S),
        duration_s: 8.0,
        defect_um: 5.0,
        load_n: 50.0,
        seed: 5,
        repeat: 1,
    };
    bearing_monitor::cli::bag::write(&args).expect("simulated bag");
    let _monitor = spawn(
        MONITOR,
        66,
        &[
            "--ros-args",
            "--params-file",
            "params/monitor.yaml",
            "-r",
            "__ns:=/test",
            "-p",
            "use_sim_time:=true",
        ],
    );
    let bag = dir.display().to_string();
    let _play = spawn(
        PLAY,
        66,
        &[
            &bag,
            "--start-delay-s",
            "3",
            "--ros-args",
            "-r",
            "/vibration:=/test/vibration",
            "-r",
            "/shaft_speed:=/test/shaft_speed",
        ],
    );
    let lines = watch(66, 16.0);
    // the offline replay of the same bag: what the monitor must say, hop for hop
    let settings = bearing_monitor::cli::replay::settings_of(
        Some(&std::path::PathBuf::from("params/monitor.yaml")),
        &[],
    )
    .expect("params/monitor.yaml");
    let bag = bearing_monitor::ros::bag::Bag::open(&dir).expect("bag");
    let mut offline = Vec::new();
    bearing_monitor::ros::replay::replay(
        &bag,
        &settings,
        &Default::default(),
        "bearing_monitor",
        |_, out| {
            if let bearing_monitor::ros::replay::ReplayOutput::Severity(m) = out {
                offline.push((format!("{:.3}", m.header.stamp.to_seconds()), m.fault));
            }
            Ok(())
        },
    )
    .expect("offline replay");
    let _ = std::fs::remove_dir_all(&dir);
    let sev = severities(&lines);
    assert!(
        sev.len() >= 5,
        "too few fault reports from the played bag: {lines:?}"
    );
    // reports are stamped with the end of their window: bag time
    for l in &sev {
        let t = l.number("stamp").expect("stamp field");
        assert!(
            (BAG_START_S..BAG_START_S + 8.5).contains(&t),
            "report stamp {t} not in bag time: {l:?}"
        );
    }
    // the same hops as offline (best effort may lose a batch: most, not all) with the same
    // fault family at each
    let matched: Vec<_> = sev
        .iter()
        .filter_map(|l| {
            let stamp = l.field("stamp")?;
            let want = offline.iter().find(|(s, _)| s == stamp)?;
            Some((
                stamp.to_string(),
                l.field("fault")?.to_string(),
                want.1.clone(),
            ))
        })
        .collect();
    assert!(
        10 * matched.len() >= 8 * offline.len(),
        "graph hops {matched:?} vs offline {offline:?}"
    );
    let differ: Vec<_> = matched
        .iter()
        .filter(|(_, live, want)| live != want)
        .collect();
    assert!(
        differ.len() <= 1,
        "graph and offline replay disagree: {differ:?}"
    );
    assert!(
        offline.iter().any(|(_, f)| f == "inner_race"),
        "{offline:?}"
    );
    // /diagnostics in sim time: 0 before the first /clock, then within the bag's span
    let diag = diagnostics(&lines);
    let in_bag = diag
        .iter()
        .filter_map(|l| l.number("stamp"))
        .filter(|t| (BAG_START_S..BAG_START_S + 9.0).contains(t))
        .count();
    assert!(in_bag >= 3, "too few /diagnostics in bag time: {diag:?}");
    assert!(
        diag.iter()
            .filter_map(|l| l.number("stamp"))
            .all(|t| t == 0.0 || (BAG_START_S..BAG_START_S + 9.0).contains(&t)),
        "a /diagnostics stamp neither 0 nor bag time: {diag:?}"
    );
}

#[test]
fn monitor_json_stdout_holds_only_json_lines() {
    require_netns();
    let out_path = std::env::temp_dir().join(format!("monitor-json-{}.out", std::process::id()));
    let stdout = std::fs::File::create(&out_path).expect("output file");
    let monitor = std::process::Command::new(MONITOR)
        .args([
            "--json",
            "--ros-args",
            "--params-file",
            "params/monitor.yaml",
            "-r",
            "__ns:=/test",
        ])
        .env("ROS_DOMAIN_ID", "67")
        .env("ROS_DISTRO", "jazzy")
        // the default trend store ($ROS_HOME/...) in the target's temp dir
        .env(
            "ROS_HOME",
            concat!(env!("CARGO_TARGET_TMPDIR"), "/ros_home"),
        )
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(stdout)
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("bearing_monitor starts");
    let _monitor = Node(monitor);
    let _sim = spawn(
        SIM,
        67,
        &[
            "--duration-s",
            "30",
            "--ros-args",
            "--params-file",
            "params/sim.yaml",
            "-r",
            "__ns:=/test",
        ],
    );
    let lines = watch(67, 8.0);
    assert!(!severities(&lines).is_empty(), "no reports: {lines:?}");
    drop(_monitor);
    let text = std::fs::read_to_string(&out_path).expect("monitor output");
    let _ = std::fs::remove_file(&out_path);
    assert!(text.lines().count() >= 2, "{text}");
    for line in text.lines() {
        assert!(
            serde_json::from_str::<serde_json::Value>(line).is_ok(),
            "not a JSON line on --json stdout: {line:?}"
        );
    }
}
