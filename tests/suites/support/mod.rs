//! What the suite's test files share across files (one copy in the binary, unlike
//! tests/common/, which each file compiles as a module of its own), and the check that no
//! test file is left out of the suites.

pub mod boards;
mod suite_guard;
