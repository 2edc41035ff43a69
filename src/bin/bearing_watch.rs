//! `bearing_watch`: prints what a bearing_monitor publishes (fault_severity, /diagnostics),
//! one line per update, and a summary after `--duration-s`.
//!
//!     launch-scripts/netns-run.sh target/release/bearing_watch --duration-s 20 --ros-args -r __ns:=/line1

use bearing_monitor::ros::node::run_executable;
use bearing_monitor::ros::watch;
use clap::Parser;

#[derive(Parser, Debug)]
#[command(
    name = "bearing_watch",
    about = "Live view of a bearing_monitor's outputs"
)]
struct Cli {
    /// Watch this long, then print the summary [s].
    #[arg(long, default_value_t = 25.0)]
    duration_s: f64,
}

fn main() -> std::process::ExitCode {
    run_executable::<Cli>("bearing_watch", |ros, domain, cli| {
        watch::run(ros, domain, cli.duration_s)
    })
}
