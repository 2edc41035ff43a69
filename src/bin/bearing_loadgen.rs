//! `bearing_loadgen`: load and fault generator for the monitor: synthetic vibration on
//! many channels and a shaft speed, paced at a multiple of real time, optionally spoiling
//! every n-th message (see `bearing_monitor::ros::loadgen`). Used by
//! launch-scripts/soak-monitor.sh and tests/ros_faults.rs.
//!
//!     launch-scripts/netns-run.sh target/release/bearing_loadgen --channels 16 --duration-s 60 --ros-args -r __ns:=/test

use bearing_monitor::ros::loadgen::{self, LoadSpec};
use bearing_monitor::ros::node::run_executable;
use clap::Parser;

#[derive(Parser, Debug)]
#[command(
    name = "bearing_loadgen",
    about = "Synthetic vibration load and spoiled messages for testing bearing_monitor; ROS arguments after --ros-args"
)]
struct Cli {
    #[command(flatten)]
    spec: LoadSpec,
}

fn main() -> std::process::ExitCode {
    run_executable::<Cli>("bearing_loadgen", |ros, domain, cli| {
        loadgen::run(ros, domain, &cli.spec)
    })
}
