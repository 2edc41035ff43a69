//! `bearing`: the offline command line. Each subcommand lives in `bearing_monitor::cli`.

use bearing_monitor::cli;
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "bearing",
    version,
    about = "Bearing defect model and vibration diagnosis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Kinematic fault frequencies (BPFI, BPFO, BSF, FTF) of a catalog bearing.
    Faults(cli::faults::FaultsArgs),
    /// Diagnose a recording: fault family, confidence, levels, severity.
    Diagnose(cli::diagnose::DiagnoseArgs),
    /// The diagnosis over every labelled record of a manifest: the scoreboard.
    Evaluate(cli::evaluate::EvaluateArgs),
    /// Run the bearing defect model; report the expected lines, plot, CSV.
    Simulate(cli::simulate::SimulateArgs),
    /// rosbag2 MCAP bags: write one from a recording or the simulator, show one.
    #[command(subcommand)]
    Bag(cli::bag::BagCommand),
    /// Run the monitor offline on a bag (deterministic); print or record its reports.
    Replay(cli::replay::ReplayArgs),
    /// Trend a run to failure: health index, alarm stages, remaining useful life.
    Trend(cli::trend::TrendArgs),
}

fn main() -> std::process::ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    let result = match Cli::parse().command {
        Command::Faults(args) => cli::faults::run(&args),
        Command::Diagnose(args) => cli::diagnose::run(&args),
        Command::Evaluate(args) => cli::evaluate::run(&args),
        Command::Simulate(args) => cli::simulate::run(&args),
        Command::Bag(command) => cli::bag::run(&command),
        Command::Replay(args) => cli::replay::run(&args),
        Command::Trend(args) => cli::trend::run(&args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // One line with the whole context chain; no backtrace for a user's mistake.
            eprintln!("error: {}", cli::error_line::error_line(&e));
            std::process::ExitCode::FAILURE
        }
    }
}
