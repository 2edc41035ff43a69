//! The integration tests that open DDS participants (tests/ros_*.rs), in one test binary:
//! test-all.sh runs it inside a loopback-only network namespace (launch-scripts/
//! netns-run.sh), beside the other DDS checks. Each file keeps its own ROS_DOMAIN_IDs.
//! How to add a test file: tests/README.md.

// Each file declares `mod common;` (some `mod par;` too) as it did when it was a test
// binary of its own: those helpers are compiled once per file here, on purpose.
#![allow(clippy::duplicate_mod)]

#[path = "../ros_faults.rs"]
mod ros_faults;
#[path = "../ros_fleet.rs"]
mod ros_fleet;
#[path = "../ros_nodes.rs"]
mod ros_nodes;
#[path = "../ros_trend_restart.rs"]
mod ros_trend_restart;
