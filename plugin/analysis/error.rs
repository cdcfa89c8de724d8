//! Why an analysis could not produce a beat map.

/// An analysis failure. Bad input gives one of these, never a panic.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The audio has no samples.
    #[error("the audio holds no samples")]
    Empty,
    /// The sample rate is zero or too low to analyse.
    #[error("unsupported sample rate {0} Hz")]
    InvalidSampleRate(u32),
    /// The audio is shorter than the algorithm needs.
    #[error("the audio is {seconds:.3} s long; analysis needs at least {minimum:.1} s")]
    TooShort {
        /// The audio's length, seconds.
        seconds: f64,
        /// The least length the algorithm needs, seconds.
        minimum: f64,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not a finite number")]
    NonFinite {
        /// Index of the first such sample in the mono sample buffer.
        index: usize,
    },
    /// The audio is silent (or too quiet to hold any beat).
    #[error("the audio is silent: no beats to find")]
    Silent,
    /// The audio has sound but no rhythmic onsets to build beats from (a steady tone).
    #[error("no rhythmic onsets found: the audio has no beats to track")]
    NoBeats,
    /// A parameter of the algorithm is outside its valid range.
    #[error("invalid analysis parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's field name (`max_bpm`).
        name: &'static str,
        /// What is wrong with its value (`must be above min_bpm`).
        reason: String,
    },
}
