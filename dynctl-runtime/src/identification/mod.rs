//! Identification of the base inertial parameters and the joint friction from data
//! (feature `identification`, which implies `std`).
//!
//! The workflow (Swevers et al.; Gautier & Khalil), each step usable alone:
//! 1. an excitation: a [`FourierTrajectory`] within [`ExcitationLimits`], scored by the
//!    condition number of the stacked base regressor ([`excitation_condition`]) and
//!    improved by [`optimise_excitation`];
//! 2. run it and log `(t, q, q̇, τ)` — [`Samples`], from a simulation or from a robot's own
//!    logs in the [CSV format](csv) ([`read_samples`]);
//! 3. [`identify`]: optionally the zero-phase [`Butterworth`] low-pass of `q`, `q̇`; `q̈` by
//!    the zero-phase [`SavitzkyGolay`] differentiator when it was not measured; optionally
//!    the parallel filtering and decimation of the regressor and `τ` (Gautier); then
//!    weighted least squares on `[Y_b  Y_f]` by QR with per-parameter standard deviations
//!    ([`Identified`]). Logs may jitter by a tenth of a step; a gap is an error
//!    ([`Samples::sampling_step`]);
//! 4. validate on another run ([`Identified::relative_error`]), and, if the estimates are
//!    to drive a simulation or a controller that needs a physical model, find the closest
//!    physically consistent standard parameters ([`physically_consistent`]).

mod consistent;
pub mod csv;
mod excitation;
mod filter;
mod least_squares;
mod linear;

pub use consistent::{physically_consistent, ConsistencyOptions, Consistent};
pub use csv::{parse_samples, read_samples, samples_to_csv};
pub use excitation::{
    excitation_condition, optimise_excitation, stacked_base_regressor, ExcitationLimits,
    FourierTrajectory,
};
pub use filter::{Butterworth, SavitzkyGolay};
pub use least_squares::{identify, IdentificationOptions, Identified, Samples};
