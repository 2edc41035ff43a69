//! Scoreboards computed once per test binary and read by several tests (the same
//! computation, the same figures: only not repeated). `bearing evaluate`'s diagnosis of
//! the dev set at the file's speed is what tests/diagnosis_evaluation.rs checks and what
//! tests/monitor_verdict.rs plays through the monitor beside (`evaluate_monitor` computes
//! it first): one run of it serves both.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use bearing_monitor::cli::evaluate::evaluate;
use bearing_monitor::evaluation::Scoreboard;

/// `evaluate(manifest, None, cores, 1.0)`: the diagnosis scoreboard of the dev set at the
/// file's speed, computed by the first test that asks (the others wait for it). Panics
/// with the error as the tests did; every call must name the same manifest.
pub fn diagnosis_at_file_speed(manifest: &Path) -> &'static Scoreboard {
    static BOARD: OnceLock<(PathBuf, Scoreboard)> = OnceLock::new();
    let (of, board) = BOARD.get_or_init(|| {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let board = evaluate(manifest, None, threads, 1.0).unwrap_or_else(|e| panic!("{e:#}"));
        (manifest.to_path_buf(), board)
    });
    assert_eq!(of, manifest, "the shared scoreboard is of another manifest");
    board
}
