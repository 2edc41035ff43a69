//! `bearing_watch`: prints what a bearing_monitor publishes (fault_severity, /diagnostics),
//! one line per update, and a summary after `--duration-s`.
//!
//!     launch-scripts/netns-run.sh target/release/bearing_watch --duration-s 20 --ros-args -r __ns:=/line1

use anyhow::Context as _;
use bearing_monitor::ros::args::parse_ros_args;
use bearing_monitor::ros::node::domain_id_from;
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
    let result = parse_ros_args(std::env::args().skip(1))
        .context("bad ROS arguments")
        .and_then(|parsed| {
            let cli = Cli::try_parse_from(
                std::iter::once("bearing_watch".to_string()).chain(parsed.program.clone()),
            )?;
            let domain = domain_id_from(std::env::var("ROS_DOMAIN_ID").ok().as_deref())?;
            watch::run(&parsed.ros, domain, cli.duration_s)
        });
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
