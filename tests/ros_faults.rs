//! The monitor over real DDS under faults: spoiled messages (named in /diagnostics while
//! reports continue), the simulator and the monitor killed and restarted, a burst at 10x
//! real time, and a reliable subscriber that never reads. Each test in its own
//! ROS_DOMAIN_ID; must run inside launch-scripts/netns-run.sh (test-all.sh does).
//!
//!     launch-scripts/netns-run.sh cargo test --test dds ros_faults:: -- --test-threads=2

mod common;

use std::time::{Duration, Instant};

use common::ros_procs::{require_netns, spawn, watch, Line, Node, MONITOR, SIM};

const LOADGEN: &str = env!("CARGO_BIN_EXE_bearing_loadgen");
const NS: [&str; 2] = ["-r", "__ns:=/test"];

fn monitor(domain: u16, params: &[&str]) -> Node {
    let mut args = vec!["--ros-args", "--params-file", "params/monitor.yaml"];
    args.extend(NS);
    for p in ["use_model:=false"].iter().chain(params) {
        args.extend(["-p", p]);
    }
    spawn(MONITOR, domain, &args)
}

fn loadgen(domain: u16, args: &[&str]) -> Node {
    let mut all = args.to_vec();
    all.push("--ros-args");
    all.extend(NS);
    spawn(LOADGEN, domain, &all)
}

fn severities(lines: &[Line]) -> Vec<&Line> {
    lines.iter().filter(|l| l.kind == "severity").collect()
}

fn diagnostics(lines: &[Line]) -> Vec<&Line> {
    lines.iter().filter(|l| l.kind == "diagnostics").collect()
}

/// Watches in the background while the test kills and starts nodes.
fn watch_in_background(domain: u16, duration_s: f64) -> std::thread::JoinHandle<Vec<Line>> {
    std::thread::spawn(move || watch(domain, duration_s))
}

/// Peak resident memory of a process [MB] (VmHWM).
fn peak_rss_mb(node: &Node) -> f64 {
    let status = std::fs::read_to_string(format!("/proc/{}/status", node.0.id()))
        .expect("the process is alive");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.split_whitespace().next()?.parse::<f64>().ok())
        .expect("VmHWM in /proc/PID/status")
        / 1024.0
}

fn alive(node: &mut Node) -> bool {
    matches!(node.0.try_wait(), Ok(None))
}

/// Every `every`-th message spoiled by `spoil`: /diagnostics names `label` and reports go on.
fn spoiled_messages_are_named(domain: u16, spoil: &str, every: &str, label: &str) {
    require_netns();
    let mut mon = monitor(domain, &[]);
    let _gen = loadgen(
        domain,
        &[
            "--duration-s",
            "60",
            "--spoil",
            spoil,
            "--spoil-every",
            every,
        ],
    );
    let lines = watch(domain, 16.0);
    assert!(alive(&mut mon), "the monitor died");
    let sev = severities(&lines);
    assert!(sev.len() >= 4, "reports stopped ({spoil}): {lines:?}");
    let named = diagnostics(&lines).into_iter().find(|l| {
        l.quoted("msg").is_some_and(|m| m.contains(label))
            && matches!(l.field("level"), Some("WARN") | Some("ERROR"))
    });
    assert!(
        named.is_some(),
        "/diagnostics never named `{label}`: {lines:?}"
    );
}

#[test]
fn nan_batches_over_dds() {
    spoiled_messages_are_named(81, "nan", "25", "NaN or infinite samples");
}

#[test]
fn unknown_unit_over_dds() {
    spoiled_messages_are_named(82, "unit", "25", "unknown unit");
}

#[test]
fn negative_speeds_over_dds() {
    spoiled_messages_are_named(83, "speed-negative", "5", "negative shaft speed");
}

#[test]
fn oversized_batches_over_dds() {
    spoiled_messages_are_named(84, "oversize", "25", "batch larger than max_batch_samples");
}

#[test]
fn simulator_killed_and_restarted() {
    require_netns();
    let _mon = monitor(85, &[]);
    let sim_args = [
        "--ros-args",
        "--params-file",
        "params/sim.yaml",
        "-r",
        "__ns:=/test",
    ];
    let mut sim = spawn(SIM, 85, &sim_args);
    let started = Instant::now();
    let watcher = watch_in_background(85, 34.0);
    std::thread::sleep(Duration::from_secs(12));
    let killed_s = started.elapsed().as_secs_f64();
    sim.0.kill().expect("kill bearing_sim");
    let _ = sim.0.wait();
    std::thread::sleep(Duration::from_secs(6));
    let restarted_s = started.elapsed().as_secs_f64();
    let _sim = spawn(SIM, 85, &sim_args);
    let lines = watcher.join().expect("watcher");
    let sev = severities(&lines);
    assert!(
        sev.iter().any(|l| l.t_s < killed_s),
        "no reports before the kill: {lines:?}"
    );
    let stale = diagnostics(&lines).into_iter().any(|l| {
        l.t_s > killed_s + 2.5 && l.t_s < restarted_s && l.field("level") == Some("STALE")
    });
    assert!(stale, "never STALE while the simulator was down: {lines:?}");
    let after = sev.iter().filter(|l| l.t_s > restarted_s + 1.0).count();
    assert!(after >= 4, "{after} reports after the restart: {lines:?}");
}

#[test]
fn monitor_killed_and_restarted_comes_back_with_its_parameters() {
    require_netns();
    let params = ["bearing:=SKF-6203", "hop_s:=0.25"];
    let mut mon = monitor(86, &params);
    let _gen = loadgen(86, &["--duration-s", "120"]);
    let started = Instant::now();
    let watcher = watch_in_background(86, 32.0);
    std::thread::sleep(Duration::from_secs(10));
    mon.0.kill().expect("kill bearing_monitor");
    let _ = mon.0.wait();
    std::thread::sleep(Duration::from_secs(3));
    let restarted_s = started.elapsed().as_secs_f64();
    let _mon = monitor(86, &params);
    let lines = watcher.join().expect("watcher");
    let after: Vec<_> = severities(&lines)
        .into_iter()
        .filter(|l| l.t_s > restarted_s)
        .collect();
    // hop_s = 0.25: about 4 reports a second once the window is full again
    assert!(
        after.len() >= 12,
        "{} reports after the restart: {lines:?}",
        after.len()
    );
    // The bearing parameter shows in the reports' BPFI: the SKF-6203's, not the default
    // SKF-6205's (the status names carry namespace and channel, not the bearing).
    let b6203 = bearing_monitor::bearing::Catalog::builtin()
        .get("SKF-6203")
        .expect("catalog")
        .clone();
    let named = after.iter().all(|l| {
        let rpm: f64 = l
            .field("rpm")
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN);
        let bpfi: f64 = l
            .field("bpfi_hz")
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN);
        let want = bearing_monitor::bearing::fault_frequencies(&b6203, rpm / 60.0).bpfi_hz;
        (bpfi - want).abs() < 0.02
    });
    assert!(
        named,
        "the restarted monitor lost its bearing parameter: {lines:?}"
    );
}

#[test]
fn a_burst_at_ten_times_real_time_is_shed_not_queued() {
    require_netns();
    let mut mon = monitor(87, &[]);
    // 8 channels, 100 s of signal in about 10 s: 80x the work of one real-time channel
    let _gen = loadgen(
        87,
        &["--channels", "8", "--duration-s", "100", "--speedup", "10"],
    );
    let lines = watch(87, 16.0);
    assert!(alive(&mut mon), "the monitor died in the burst");
    let reports = severities(&lines).len();
    // 8 x 199 hops in 100 s of signal; what the monitor cannot analyse in time is shed
    // (overwritten in the keep-last input history, then seen as gaps), never queued
    let hops = 8 * 199;
    assert!(
        reports >= 20,
        "only {reports} reports in the burst: {lines:?}"
    );
    assert!(reports <= hops, "more reports than hops: {reports}");
    let shed = diagnostics(&lines)
        .iter()
        .filter_map(|l| l.quoted("msg"))
        .any(|m| m.contains("gap in the stream"));
    let rss = peak_rss_mb(&mon);
    assert!(rss < 400.0, "peak RSS {rss:.0} MB in the burst");
    eprintln!("burst: {reports} of {hops} hops reported, gaps named: {shed}, peak RSS {rss:.0} MB");
}

#[test]
fn a_reliable_subscriber_that_never_reads_does_not_stall_the_monitor() {
    use bearing_monitor::ros::messages::{FaultSeverity, RosMessage};
    use ros2_client::{Context, ContextOptions, NodeName, NodeOptions};
    require_netns();
    let context = Context::with_options(ContextOptions::new().domain_id(88)).expect("context");
    let mut node = context
        .new_node(
            NodeName::new("/test", "slow_reader").expect("name"),
            NodeOptions::new(),
        )
        .expect("node");
    let topic = node
        .create_topic(
            &ros2_client::Name::new("/test", "fault_severity").expect("topic name"),
            FaultSeverity::type_name(),
            &bearing_monitor::ros::qos::reliable(1),
        )
        .expect("topic");
    // subscribed, reliable, depth 1, and never read
    let _slow = node
        .create_subscription::<FaultSeverity>(&topic, None)
        .expect("subscription");
    let mut mon = monitor(88, &[]);
    let _gen = loadgen(88, &["--duration-s", "60"]);
    let lines = watch(88, 18.0);
    assert!(alive(&mut mon), "the monitor died");
    let sev = severities(&lines);
    // 1 s window, hop 0.5 s: ~2 reports a second once discovery is done
    assert!(
        sev.len() >= 12,
        "the other reader got {} reports: {lines:?}",
        sev.len()
    );
    let rss = peak_rss_mb(&mon);
    assert!(rss < 400.0, "peak RSS {rss:.0} MB");
}

#[test]
fn invalid_parameters_at_start_are_a_clear_error_and_exit_1() {
    require_netns();
    for (param, named) in [
        ("max_batch_samples:=0", "max_batch_samples"),
        ("input_queue_depth:=0", "input_queue_depth"),
        ("bearing:=NOPE-0000", "NOPE-0000"),
        ("hop_s:=-1.0", "hop_s"),
    ] {
        let out = std::process::Command::new(MONITOR)
            .args([
                "--ros-args",
                "--params-file",
                "params/monitor.yaml",
                "-p",
                param,
            ])
            .env("ROS_DOMAIN_ID", "89")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("bearing_monitor runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{param}: {stderr}");
        assert!(
            stderr
                .lines()
                .any(|l| l.starts_with("error:") && l.contains(named)),
            "{param}: no clear error naming {named}: {stderr}"
        );
    }
}
