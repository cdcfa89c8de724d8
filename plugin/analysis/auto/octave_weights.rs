//! The tempo octave model's weights, one per feature of `octave::features`,
//! fitted by `tools/octave/fit.py` on the development sets (docs/analysis.md).

use super::octave::FEATURES;

/// Weights of the doubling decision: a beat is added halfway between each two where
/// the weighted sum of the features is positive.
#[rustfmt::skip]
pub const WEIGHTS: [f64; FEATURES] = [1.3864, -0.2977, -1.0662, -0.0925, -0.8558, 0.1308, -0.2479, 0.0023, 1.4649, -0.8861, -0.8037, -0.4481, -4.0681, -0.5610];
