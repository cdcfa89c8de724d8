//! The tempo octave model's weights, one per feature of `octave::features`,
//! fitted by `tools/octave/fit.py` on the development sets (docs/analysis.md).

use super::octave::FEATURES;

/// Weights of the doubling decision: a beat is added halfway between each two where
/// the weighted sum of the features is positive.
#[rustfmt::skip]
pub const WEIGHTS: [f64; FEATURES] = [0.9595, -0.3304, -1.1208, -0.4086, -0.8310, 0.2011, -0.2484, -0.2160, 1.1254, -0.8071, -0.4505, -0.7713, -4.3632, -0.7101];
