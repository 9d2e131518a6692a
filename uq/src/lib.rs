//! Uncertainty quantification for srths campaigns (docs/model.md section 8 and docs/paper-comparison.md): input
//! distributions and Latin Hypercube designs, sparse polynomial chaos by least-angle regression,
//! universal Kriging, Sobol' indices, kernel densities and the `srths surrogate` command.
//! Nothing here is specific to one campaign: the inputs and QoIs are arguments (the paper's
//! campaign is a test fixture in [`synthetic`]).

#![deny(missing_docs)]

pub mod basis;
pub mod command;
mod dense;
mod fastmath;
pub mod input;
pub mod kde;
pub mod kriging;
mod kriging_likelihood;
mod kriging_mean;
pub mod lars;
pub mod lhs;
pub mod pce;
pub mod plots;
pub mod results;
pub mod sobol_mc;
mod special;
pub mod synthetic;
pub mod testfns;
pub mod validation;

pub use command::{SurrogateArgs, SurrogateReport, compare_reports, surrogate_command};
pub use input::{Distribution, Inputs, Marginal};
pub use lhs::latin_hypercube;
pub use results::QoiSpec;
