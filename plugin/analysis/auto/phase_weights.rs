//! The beat phase model's weights, one per feature of `phase::half_beat_features`.

use super::phase::FEATURES;

/// Weights of the half-beat decision: beats move by half a period where the weighted
/// sum of the features is negative.
pub const WEIGHTS: [f64; FEATURES] =
    [0.5, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
