//! The bearing defect model (see docs/MODEL.md): a Lagrangian model of a deep-groove
//! ball bearing with an extended defect on the inner race.
//!
//! **Bodies and states.** Outer race fixed. Inner race (with the rotor, mass m_r) moves
//! in the bearing plane: x, y [m], y along the radial load W. In the [`ModelKind::Full`]
//! model (the article's, 2 + Nb DOF) each ball has a radial DOF z_j [m, outward]; the
//! state is `[x, y, z_1..z_Nb, x', y', z_1'..z_Nb']`. The [`ModelKind::Reduced`] model
//! (2 DOF, massless balls, inner and outer contact in series) has `[x, y, x', y']`.
//! An optional housing (pedestal + resonator, 6 states) is appended; it is driven
//! one way by the force on the outer race and gives the "sensor" acceleration.
//!
//! **Contacts.** Hertz, Q = K [delta]+^1.5, only in compression ([`contact`]:
//! Harris / Hamrock-Brewe). Diametral clearance Pd: per-ball gap c = Pd / 2, c/2 at each
//! contact of the full model, c at the series contact of the reduced one.
//!
//! **Kinematics.** Cage at omega_c = omega_s (1 - gamma) / 2, ball j at
//! theta_j = theta_c + 2 pi (j - 1) / Nb; the defect turns with the inner race, so a
//! ball meets it at BPFI and the load zone modulates that once per revolution (lines
//! k BPFI +- m f_r). Shaft and cage angles are phase accumulators, so a [`Simulation`]
//! may change speed (and load, defect) between blocks.
//!
//! **Defect** ([`defect`]): Nw waves of amplitude Ra over a span shorter than the ball
//! spacing; profile `sine` (the article's) or `depression` (sin^2). On the inner race
//! (the article's) or, ours, on ball 1 ([`DefectSite::Ball`]): the same arc length on the
//! ball, placed by its spin angle (rolling on the inner race), so it deepens the inner
//! contact and then the outer one, each once per spin turn (2 x BSF), while the cage
//! carries it through the load zone (FTF). The reduced model's series contact takes
//! either depth.
//!
//! **Integration** ([`integrate`]): fixed-step RK4, or adaptive Dormand-Prince 5(4) or
//! RK4(3) (`rk43`) with per-component tolerances and dense output; the contact modes are
//! at ~0.4-3 kHz and the ball modes at 20-60 kHz, so steps are ~1e-6..1e-5 s (the article's 1e-3 s
//! diverges). Runs start from the static equilibrium of the healthy bearing
//! (Newton) and discard `output.transient_s`.
//!
//! **Outputs** ([`Response`], [`Signals`]): inner race acceleration x, y; housing sensor
//! acceleration (with seeded noise) when a housing is configured; total and largest
//! inner contact load; integrator work. [`expected_lines()`] reads k BPFI +- m f_r from it
//! and [`defect_amplitude_curve`] gives 1 x BPFI amplitude against Ra.
//!
//! **Units** SI everywhere (m, N, s, Hz, kg). **Defaults** in `params/model.yaml`
//! (compiled in): 900 r/min, W = 50 N, m_r = 1 kg, c_r = 400 N s/m, c_b = 20 N s/m,
//! m_u e = 1e-5 kg m, clearance from the catalog, Nw = 3 over half the ball spacing,
//! per model (`integrator_defaults`): full model rk43 rtol 3e-6 / atol 3e-11 m, reduced
//! model DOPRI5 rtol 1e-6 / atol 1e-11 m (velocities x 2 pi x 3 kHz rotor, 60 kHz balls),
//! step cap 2e-4 s; output 20 kHz for 1 s after a 0.05 s transient (10 rotor decay
//! times, 2 m_r / c_r = 5 ms). The rotor mass,
//! damping, imbalance, Nw, span and housing are ours, not the article's.

pub mod contact;
pub mod defect;
pub mod dynamics;
mod error;
pub mod expected_lines;
pub mod integrate;
pub mod params;
pub mod simulate;
pub mod slip_jitter;

pub use contact::{hertz_stiffness, ContactStiffness};
pub use defect::{Defect, DefectExtent, DefectProfile, DefectSite, DefectSpec};
pub use dynamics::static_eq_deflection as static_deflection_m;
pub use dynamics::{ContactTotals, HousingParams, Observation};
pub use error::{IntegrateError, ModelError};
pub use expected_lines::{
    defect_amplitude_curve, defect_amplitude_curve_with, expected_line_frequencies, expected_lines,
    ExpectedLine,
};
pub use params::{
    IntegratorConfig, ModelConfig, ModelKind, NoiseParams, OperatingPoint, StepControl,
};
pub use simulate::{simulate, simulate_with_progress, Response, Signals, Simulation};
pub use slip_jitter::CageSlipJitter;
