//! Song time: the pure estimator that turns kira's audio position into a
//! smooth, monotonic clock.

mod estimator;

pub use estimator::ClockEstimator;
