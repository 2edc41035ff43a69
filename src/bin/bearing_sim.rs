//! `bearing_sim`: ROS 2 node that publishes simulated vibration and shaft speed from the
//! bearing model, paced in real time (see `bearing_monitor::ros::sim_node`).
//!
//!     launch-scripts/netns-run.sh target/release/bearing_sim --ros-args --params-file params/sim.yaml -p defect_um:=5.0

use bearing_monitor::ros::node::run_executable;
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
    run_executable::<Cli>("bearing_sim", |ros, domain, cli| {
        sim_node::run(ros, domain, cli.duration_s)
    })
}
