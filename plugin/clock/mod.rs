//! Song time: the pure estimator that turns a player's published audio position into a
//! smooth, monotonic clock, and the meter that measures a player's speed when it does not
//! say it.

mod estimator;
mod rate;

pub use estimator::ClockEstimator;
pub use rate::RateMeter;
