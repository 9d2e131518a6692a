//! Uncertainty quantification for srths campaigns (MODEL.md sections 6 and 7).
