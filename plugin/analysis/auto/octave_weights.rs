//! The tempo octave model's weights, one per feature of `octave::features`,
//! fitted by `tools/octave/fit.py` on the development sets (docs/analysis.md).

use super::octave::FEATURES;

/// Weights of the doubling decision: a beat is added halfway between each two where
/// the weighted sum of the features is positive.
#[rustfmt::skip]
pub const WEIGHTS: [f64; FEATURES] = [1.0182, -0.3256, -1.1357, -0.2910, -0.9866, 0.1991, -0.3294, -0.2033, 1.1630, -0.8026, -0.4630, -0.7886, -4.3287, -0.7223];
