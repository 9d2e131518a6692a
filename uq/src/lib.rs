//! Uncertainty quantification for srths campaigns (MODEL.md sections 6 and 7): input
//! distributions and Latin Hypercube designs, sparse polynomial chaos by least-angle regression,
//! universal Kriging, Sobol' indices, kernel densities and the `srths surrogate` command.

pub mod input;
pub mod lhs;

pub use input::{CAMPAIGN_INPUTS, CampaignInput, Distribution, Inputs, Marginal, campaign_inputs};
pub use lhs::latin_hypercube;
