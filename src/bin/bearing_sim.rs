//! `bearing_sim`: ROS 2 node that publishes simulated vibration and shaft speed from the
//! bearing model, paced in real time (see `bearing_monitor::ros::sim_node`).
//!
//!     launch-scripts/netns-run.sh target/release/bearing_sim --ros-args --params-file params/sim.yaml -p defect_um:=5.0

use anyhow::Context as _;
use bearing_monitor::ros::args::parse_ros_args;
use bearing_monitor::ros::node::domain_id_from;
use bearing_monitor::ros::sim_node;
use clap::Parser;

#[derive(Parser, Debug)]
#[command(
    name = "bearing_sim",
    about = "Simulated bearing vibration and shaft speed as a ROS 2 node; parameters after --ros-args"
)]
struct Cli {
    /// Stop after this many simulated seconds (0: run until stopped).
    #[arg(long, default_value_t = 0.0)]
    duration_s: f64,
}

fn main() -> std::process::ExitCode {
    let result = parse_ros_args(std::env::args().skip(1))
        .context("bad ROS arguments")
        .and_then(|parsed| {
            let cli = Cli::try_parse_from(
                std::iter::once("bearing_sim".to_string()).chain(parsed.program.clone()),
            )?;
            let domain = domain_id_from(std::env::var("ROS_DOMAIN_ID").ok().as_deref())?;
            sim_node::run(&parsed.ros, domain, cli.duration_s)
        });
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
