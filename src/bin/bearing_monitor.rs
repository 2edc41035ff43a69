//! `bearing_monitor`: the ROS 2 condition-monitoring node (see `bearing_monitor::ros::monitor_node`).
//!
//!     launch-scripts/netns-run.sh target/release/bearing_monitor --ros-args --params-file params/monitor.yaml

use anyhow::Context as _;
use bearing_monitor::ros::args::parse_ros_args;
use bearing_monitor::ros::monitor_node;
use bearing_monitor::ros::node::domain_id_from;

fn main() -> std::process::ExitCode {
    let result = parse_ros_args(std::env::args().skip(1))
        .context("bad ROS arguments")
        .and_then(|parsed| {
            if let Some(extra) = parsed.program.first() {
                anyhow::bail!("unexpected argument `{extra}` (parameters go after --ros-args: -p name:=value)");
            }
            let domain = domain_id_from(std::env::var("ROS_DOMAIN_ID").ok().as_deref())?;
            monitor_node::run(&parsed.ros, domain)
        });
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
