//! Bearing geometry, the bearing catalog and the kinematic fault frequencies.
//!
//! Pure data and arithmetic: no I/O (the built-in catalog is compiled in).

mod catalog;
mod geometry;
mod kinematics;

pub use catalog::{Catalog, CatalogError};
pub use geometry::{Bearing, BearingError, Material};
pub use kinematics::{fault_frequencies, FaultFrequencies, FaultOrders};
