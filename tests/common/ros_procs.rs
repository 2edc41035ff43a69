//! Running the node executables in tests: spawn (killed on drop), and bearing_watch's
//! output parsed into lines. The tests that use it open DDS participants: they must run
//! inside launch-scripts/netns-run.sh.

use std::process::{Child, Command, Stdio};

/// The executables under test.
pub const SIM: &str = env!("CARGO_BIN_EXE_bearing_sim");
pub const MONITOR: &str = env!("CARGO_BIN_EXE_bearing_monitor");
pub const WATCH: &str = env!("CARGO_BIN_EXE_bearing_watch");
pub const PLAY: &str = env!("CARGO_BIN_EXE_bearing_play");

/// Killed when dropped (a failing assertion never leaves nodes behind).
pub struct Node(pub Child);

impl Drop for Node {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

pub fn require_netns() {
    assert_eq!(
        std::env::var("BEARING_IN_NETNS").as_deref(),
        Ok("1"),
        "these tests open DDS participants: run them through launch-scripts/netns-run.sh"
    );
}

pub fn spawn(exe: &str, domain: u16, args: &[&str]) -> Node {
    let child = Command::new(exe)
        .args(args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env("ROS_DISTRO", "jazzy")
        // the monitor's default trend store ($ROS_HOME/...) in the target's temp dir
        .env(
            "ROS_HOME",
            concat!(env!("CARGO_TARGET_TMPDIR"), "/ros_home"),
        )
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {exe}: {e}"));
    Node(child)
}

/// One line of bearing_watch's output, parsed into its `key=value` fields.
#[derive(Debug, Clone)]
pub struct Line {
    /// Seconds since the watcher started.
    pub t_s: f64,
    /// `severity`, `diagnostics`, `latency`, ...
    pub kind: String,
    /// The rest of the line.
    pub text: String,
}

impl Line {
    /// The value of `key=value` (up to the next space).
    pub fn field(&self, key: &str) -> Option<&str> {
        let start = self.text.find(&format!(" {key}="))? + key.len() + 2;
        self.text[start..].split_whitespace().next()
    }
    /// The value of `key="..."` (a quoted value with spaces, e.g. `msg`).
    pub fn quoted(&self, key: &str) -> Option<&str> {
        let start = self.text.find(&format!(" {key}=\""))? + key.len() + 3;
        self.text[start..].split('"').next()
    }

    /// The value of `key` as a number.
    pub fn number(&self, key: &str) -> Option<f64> {
        self.field(key)?.parse().ok()
    }
}

/// Runs bearing_watch (in /test) for `duration_s` and parses its lines.
pub fn watch(domain: u16, duration_s: f64) -> Vec<Line> {
    watch_in("/test", domain, duration_s)
}

/// Runs bearing_watch in namespace `ns` for `duration_s` and parses its lines.
pub fn watch_in(ns: &str, domain: u16, duration_s: f64) -> Vec<Line> {
    let out = Command::new(WATCH)
        .args([
            "--duration-s",
            &duration_s.to_string(),
            "--ros-args",
            "-r",
            &format!("__ns:={ns}"),
        ])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env("ROS_DISTRO", "jazzy")
        .stderr(Stdio::null())
        .output()
        .expect("bearing_watch runs");
    assert!(
        out.status.success(),
        "bearing_watch failed: {:?}",
        out.status
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| {
            let rest = l.strip_prefix('[')?;
            let (t, rest) = rest.split_once("s] ")?;
            let kind = rest.split_whitespace().next()?.to_string();
            Some(Line {
                t_s: t.trim().parse().ok()?,
                kind,
                text: format!(" {rest}"),
            })
        })
        .collect()
}
