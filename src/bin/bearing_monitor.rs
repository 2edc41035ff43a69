//! `bearing_monitor`: the ROS 2 condition-monitoring node (see `bearing_monitor::ros::monitor_node`).
//!
//!     launch-scripts/netns-run.sh target/release/bearing_monitor [--json] --ros-args --params-file params/monitor.yaml

use bearing_monitor::ros::monitor_node;
use bearing_monitor::ros::node::run_executable;
use clap::Parser;

#[derive(Parser, Debug)]
#[command(
    name = "bearing_monitor",
    about = "Bearing condition monitor as a ROS 2 node; parameters after --ros-args"
)]
struct Cli {
    /// Also print each published FaultSeverity to stdout as one JSON line (serde of the
    /// message, as in msg/FaultSeverity.msg) and each DiagnosticSpectrum as a
    /// `{"spectrum_summary": ...}` line. Goes before --ros-args.
    #[arg(long)]
    json: bool,
}

fn main() -> std::process::ExitCode {
    run_executable::<Cli>("bearing_monitor", |ros, domain, cli| {
        monitor_node::run(ros, domain, cli.json)
    })
}
