//! bearing_monitor: physics-based condition monitoring of rolling-element bearings.
//!
//! The functional core (no ROS, no async, no I/O): [`bearing`] (geometry, catalog,
//! kinematics), [`model`] (the Lagrangian defect model and its integrators), [`dsp`]
//! (spectra, envelope, kurtogram), [`diagnosis`] (fault families, severity), [`monitor`]
//! (the condition monitor's logic: channels, hops, alarms, its settings) and [`trend`].
//! The imperative shells are [`io`] (recording readers) and the binaries.
//! See ARCHITECTURE.md for the codemap and the data flow.

pub mod bearing;
pub mod cli;
pub mod diagnosis;
pub mod dsp;
pub mod evaluation;
pub mod io;
pub mod model;
pub mod monitor;
pub mod ros;
pub mod trend;
