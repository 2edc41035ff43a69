//! `bearing_play`: ROS 2 node that plays a rosbag2 MCAP bag onto the graph with its
//! original timing and /clock (see `bearing_monitor::ros::player`); pair it with
//! `bearing_monitor --ros-args -p use_sim_time:=true`.
//!
//!     launch-scripts/netns-run.sh target/debug/bearing_play BAG_DIR [--rate 1.0]

use std::path::PathBuf;

use bearing_monitor::ros::node::run_executable;
use bearing_monitor::ros::player::{self, PlayOptions};
use clap::Parser;

#[derive(Parser, Debug)]
#[command(
    name = "bearing_play",
    about = "Play a rosbag2 MCAP bag onto the ROS 2 graph with /clock; ROS arguments after --ros-args"
)]
struct Cli {
    /// Bag folder (or one .mcap file).
    bag: PathBuf,
    /// Speed factor (2: twice as fast).
    #[arg(long, default_value_t = 1.0)]
    rate: f64,
    /// /clock messages per second between messages.
    #[arg(long, default_value_t = 100.0)]
    clock_hz: f64,
    /// Seconds to wait for subscribers before the first message.
    #[arg(long, default_value_t = 1.5)]
    start_delay_s: f64,
}

fn main() -> std::process::ExitCode {
    run_executable::<Cli>("bearing_play", |ros, domain, cli| {
        let options = PlayOptions {
            rate: cli.rate,
            clock_hz: cli.clock_hz,
            start_delay_s: cli.start_delay_s,
        };
        player::run(ros, domain, &cli.bag, &options)
    })
}
