//! The beat phase: a causal cumulative score (the forward half of Ellis's dynamic programming,
//! in the multiplicative form of Stark, Davies & Plumbley's real-time BTrack): each frame's
//! score is its onset strength plus the best score one beat period back, weighted by a
//! log-Gaussian of how far that interval is from the current period. The score peaks on the
//! frames that end the strongest chain of beat-spaced onsets; extrapolating it past the
//! newest frame (no onsets yet) predicts where the next beat falls.

/// Frames of score kept: a power of two above twice the longest period plus a prediction span.
const RING: usize = 1024;

/// The running cumulative score.
pub(super) struct CumulativeScore {
    /// Score of frame `k` at `k % RING`.
    score: Vec<f32>,
    /// Frames pushed so far.
    frames: u64,
    /// Share of the previous beats' score in a frame's score.
    memory: f32,
    /// Width of the interval weighting (BTrack's tightness: larger is stricter).
    tightness: f64,
    /// The period the weights are for, and the weights of intervals `shortest..`.
    period: f64,
    shortest: usize,
    weights: Vec<f32>,
    future: Vec<f32>,
}

impl CumulativeScore {
    pub fn new(memory: f32, tightness: f64) -> Self {
        Self {
            score: vec![0.0; RING],
            frames: 0,
            memory,
            tightness,
            period: 0.0,
            shortest: 1,
            weights: Vec::new(),
            future: Vec::new(),
        }
    }

    /// Forgets every score (the music stopped): the next chain starts afresh.
    pub fn clear(&mut self) {
        self.score.fill(0.0);
    }

    /// Uses `period` (frames) for the intervals from now on.
    pub fn set_period(&mut self, period: f64) {
        if (period - self.period).abs() < 1e-9 {
            return;
        }
        self.period = period;
        self.shortest = ((0.5 * period).round() as usize).max(1);
        let longest = ((2.0 * period).round() as usize).clamp(self.shortest, RING / 4);
        self.weights = (self.shortest..=longest)
            .map(|v| {
                let x = self.tightness * (v as f64 / period).ln();
                (-0.5 * x * x).exp() as f32
            })
            .collect();
    }

    /// Frames pushed so far: the next frame's index.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Adds the frame with onset strength `onset`.
    pub fn push(&mut self, onset: f32) {
        let n = self.frames;
        let best = self.best_predecessor(n, |k| self.score[(k % RING as u64) as usize]);
        self.score[(n % RING as u64) as usize] = (1.0 - self.memory) * onset + self.memory * best;
        self.frames += 1;
    }

    /// The largest weighted score among the frames one interval before `frame`, `value(k)`
    /// giving frame `k`'s score.
    fn best_predecessor(&self, frame: u64, value: impl Fn(u64) -> f32) -> f32 {
        let mut best = 0f32;
        for (v, w) in (self.shortest..).zip(&self.weights) {
            let Some(k) = frame.checked_sub(v as u64) else { break };
            best = best.max(w * value(k));
        }
        best
    }

    /// The frame in `from..=to` (all after the newest) where the extrapolated score times a
    /// Gaussian around `expected` (standard deviation `width` frames; flat when `None`) is
    /// largest. `None` when the range is empty or nothing scores.
    pub fn predict(&mut self, from: u64, to: u64, expected: Option<f64>, width: f64) -> Option<u64> {
        let newest = self.frames.checked_sub(1)?;
        let from = from.max(newest + 1);
        if to < from || to - newest > (RING / 2) as u64 {
            return None;
        }
        let mut future = std::mem::take(&mut self.future);
        future.clear();
        let mut best = None;
        let mut best_value = 0f32;
        for m in newest + 1..=to {
            let value = self.best_predecessor(m, |k| {
                if k > newest { future[(k - newest - 1) as usize] } else { self.score[(k % RING as u64) as usize] }
            });
            future.push(value);
            if m < from {
                continue;
            }
            let prior = expected.map_or(1.0, |e| (-0.5 * ((m as f64 - e) / width).powi(2)).exp() as f32);
            if value * prior > best_value {
                best_value = value * prior;
                best = Some(m);
            }
        }
        self.future = future;
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn predicts_the_next_pulse_of_a_train() {
        let mut score = CumulativeScore::new(0.9, 5.0);
        score.set_period(50.0);
        // Pulses at frames 10, 60, …, 460; the newest frame is 479.
        for k in 0..480u64 {
            score.push(if k % 50 == 10 { 1.0 } else { 0.0 });
        }
        assert_eq!(score.predict(480, 560, None, 10.0), Some(510));
        // An expectation 5 frames early pulls the prediction by at most 2 frames.
        let pulled = score.predict(480, 560, Some(505.0), 12.0).unwrap();
        assert!((508..=510).contains(&pulled), "{pulled}");
    }

    #[test]
    fn a_longer_period_than_the_pulses_still_lands_near_them() {
        // The weights tolerate a period 10 % off: the chain still follows the pulses.
        let mut score = CumulativeScore::new(0.9, 5.0);
        score.set_period(55.0);
        for k in 0..480u64 {
            score.push(if k % 50 == 10 { 1.0 } else { 0.0 });
        }
        let next = score.predict(480, 560, Some(515.0), 12.0).unwrap();
        assert!((510..=516).contains(&next), "{next}");
    }
}
