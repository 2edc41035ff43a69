//! Every integration test that opens no DDS participant, in one test binary (one link of
//! the crate and its dependencies instead of one per file; the tests of all files share
//! the harness's threads). Each `tests/NAME.rs` is a module here, by its path, unchanged
//! (`mod common;` inside it still means tests/common/). The DDS tests are in
//! tests/suites/dds.rs. How to add a test file: tests/README.md.
//!
//! Run one file's tests: `cargo test --test integration NAME::` (e.g. `io_mat5::`).

// Each file declares `mod common;` (some `mod par;` too) as it did when it was a test
// binary of its own: those helpers are compiled once per file here, on purpose.
#![allow(clippy::duplicate_mod)]

#[path = "../bags.rs"]
mod bags;
#[path = "../cli_first_hour.rs"]
mod cli_first_hour;
#[path = "../diagnosis_evaluation.rs"]
mod diagnosis_evaluation;
#[path = "../diagnosis_recordings.rs"]
mod diagnosis_recordings;
#[path = "../diagnosis_simulated.rs"]
mod diagnosis_simulated;
#[path = "../diagnosis_synthetic.rs"]
mod diagnosis_synthetic;
#[path = "../diagnosis_valid_inputs.rs"]
mod diagnosis_valid_inputs;
#[path = "../fuzz_inputs.rs"]
mod fuzz_inputs;
#[path = "../io_femto.rs"]
mod io_femto;
#[path = "../io_mat5.rs"]
mod io_mat5;
#[path = "../io_mat5_malformed.rs"]
mod io_mat5_malformed;
#[path = "../io_recordings.rs"]
mod io_recordings;
#[path = "../io_wav_csv.rs"]
mod io_wav_csv;
#[path = "../model_convergence.rs"]
mod model_convergence;
#[path = "../model_errors.rs"]
mod model_errors;
#[path = "../model_reference.rs"]
mod model_reference;
#[path = "../monitor_bad_inputs.rs"]
mod monitor_bad_inputs;
#[path = "../monitor_long_block.rs"]
mod monitor_long_block;
#[path = "../monitor_speed.rs"]
mod monitor_speed;
#[path = "../monitor_speed_recordings.rs"]
mod monitor_speed_recordings;
#[path = "../monitor_verdict.rs"]
mod monitor_verdict;
#[path = "../monitor_verdict_simulated.rs"]
mod monitor_verdict_simulated;
#[path = "../order_tracking_simulated.rs"]
mod order_tracking_simulated;
#[path = "../speed_estimate_recordings.rs"]
mod speed_estimate_recordings;
#[path = "../speed_estimate_simulated.rs"]
mod speed_estimate_simulated;
#[path = "../trend_cli.rs"]
mod trend_cli;
#[path = "../trend_femto.rs"]
mod trend_femto;
#[path = "../trend_store.rs"]
mod trend_store;

mod support;
