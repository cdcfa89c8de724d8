//! The running tempo: a leaky autocorrelation of the onset strength (each lag forgets with
//! the same time constant, so it always describes the last few seconds), scored by the comb
//! of the offline tempogram (the beat period, its multiples up to a bar and its half) and
//! weighted by the same log-Gaussian perceptual prior. The period follows its own peak as
//! the tempo drifts and jumps to another peak only when that one is clearly better.

/// Weights of the autocorrelation at 1, 2, 3 and 4 beat periods, as in `auto::tempo`.
const COMB_WEIGHTS: [f64; 4] = [1.0, 0.5, 0.25, 0.5];
/// Weight of the autocorrelation at half the period (the beat's subdivision).
const HALF_WEIGHT: f64 = 0.5;
/// The tempo estimate of the stream so far.
pub(super) struct TempoTracker {
    /// The last `history.len() / 2` onset values, twice, so the newest window is contiguous.
    history: Vec<f32>,
    pos: usize,
    /// Leaky autocorrelation at lags `0..acf.len()`.
    acf: Vec<f32>,
    decay: f32,
    /// Candidate periods: whole lags `shortest..shortest + prior.len()` frames, and their prior weights.
    shortest: usize,
    prior: Vec<f64>,
    scores: Vec<f64>,
    /// A candidate must beat the current period's peak by this factor to replace it.
    hysteresis: f64,
    current: Option<usize>,
    period: Option<f64>,
}

/// What [`TempoTracker::new`] needs.
pub(super) struct TempoSetup {
    /// Onset frames per second.
    pub frame_rate: f64,
    /// Tempo range, BPM.
    pub min_bpm: f64,
    /// Fastest tempo, BPM.
    pub max_bpm: f64,
    /// Centre of the prior, BPM, and its standard deviation in octaves.
    pub prior_bpm: f64,
    /// Standard deviation of the prior, octaves.
    pub prior_octaves: f64,
    /// Time constant of the autocorrelation's memory, seconds.
    pub memory_seconds: f64,
    /// See [`TempoTracker::hysteresis`].
    pub hysteresis: f64,
}

impl TempoTracker {
    pub fn new(setup: &TempoSetup) -> Self {
        let fps = setup.frame_rate;
        let shortest = ((60.0 * fps / setup.max_bpm).floor() as usize).max(2);
        let longest = ((60.0 * fps / setup.min_bpm).ceil() as usize).max(shortest + 2);
        let prior: Vec<f64> = (shortest..=longest)
            .map(|lag| {
                let octaves = (60.0 * fps / lag as f64 / setup.prior_bpm).log2() / setup.prior_octaves;
                (-0.5 * octaves * octaves).exp()
            })
            .collect();
        let lags = COMB_WEIGHTS.len() * longest + 1;
        Self {
            history: vec![0.0; 2 * lags],
            pos: 0,
            acf: vec![0.0; lags],
            decay: (-1.0 / (setup.memory_seconds * fps).max(1.0)).exp() as f32,
            scores: vec![0.0; prior.len()],
            shortest,
            prior,
            hysteresis: setup.hysteresis,
            current: None,
            period: None,
        }
    }

    /// Adds the next onset value to the autocorrelation.
    pub fn push(&mut self, onset: f32) {
        let lags = self.acf.len();
        self.history[self.pos] = onset;
        self.history[self.pos + lags] = onset;
        self.pos = (self.pos + 1) % lags;
        // The newest `lags` values, oldest first: lag `l` pairs the newest with `recent[lags - 1 - l]`.
        let recent = &self.history[self.pos..self.pos + lags];
        let decay = self.decay;
        for (a, &past) in self.acf.iter_mut().zip(recent.iter().rev()) {
            *a = decay * *a + onset * past;
        }
        if self.acf[0] < 1e-20 {
            // A long silence: nothing left to remember (and no denormals).
            self.acf.fill(0.0);
        }
    }

    /// Re-estimates the period from the autocorrelation; the current period, frames.
    pub fn update(&mut self) -> Option<f64> {
        let energy = f64::from(self.acf[0]);
        if energy <= 0.0 {
            return self.period;
        }
        let acf = |lag: usize| f64::from(self.acf[lag]) / energy;
        for (k, (score, &prior)) in self.scores.iter_mut().zip(&self.prior).enumerate() {
            let lag = self.shortest + k;
            let comb: f64 = COMB_WEIGHTS.iter().enumerate().map(|(m, w)| w * acf((m + 1) * lag)).sum();
            // The half period at a fractional lag for odd periods.
            let half = 0.5 * (acf(lag / 2) + acf(lag.div_ceil(2)));
            *score = (comb + HALF_WEIGHT * half) * prior;
        }
        let best = argmax(&self.scores);
        let chosen = match self.current {
            None => best,
            Some(current) => {
                let peak = climb(&self.scores, current);
                if self.scores[best] > self.hysteresis * self.scores[peak] { best } else { peak }
            }
        };
        self.current = Some(chosen);
        self.period = Some(self.refined(chosen));
        self.period
    }

    /// The current beat period, frames, once one was estimated.
    pub fn period(&self) -> Option<f64> {
        self.period
    }

    /// The period of candidate `i`, frames, refined by a parabola through its neighbours' scores.
    fn refined(&self, i: usize) -> f64 {
        let lag = (self.shortest + i) as f64;
        if i == 0 || i + 1 >= self.scores.len() {
            return lag;
        }
        let (a, b, c) = (self.scores[i - 1], self.scores[i], self.scores[i + 1]);
        let denom = a - 2.0 * b + c;
        lag + if denom.abs() < 1e-12 { 0.0 } else { (0.5 * (a - c) / denom).clamp(-0.5, 0.5) }
    }
}

fn argmax(values: &[f64]) -> usize {
    (0..values.len()).max_by(|&a, &b| values[a].total_cmp(&values[b])).unwrap_or(0)
}

/// The local maximum reached from `start` by climbing uphill.
fn climb(values: &[f64], start: usize) -> usize {
    let mut i = start;
    loop {
        let left = i.checked_sub(1).filter(|&l| values[l] > values[i]);
        let right = Some(i + 1).filter(|&r| r < values.len() && values[r] > values[i]);
        i = match (left, right) {
            (Some(l), Some(r)) => {
                if values[l] > values[r] {
                    l
                } else {
                    r
                }
            }
            (Some(l), None) => l,
            (None, Some(r)) => r,
            (None, None) => return i,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> TempoSetup {
        TempoSetup {
            frame_rate: 100.0,
            min_bpm: 60.0,
            max_bpm: 200.0,
            prior_bpm: 120.0,
            prior_octaves: 1.0,
            memory_seconds: 3.0,
            hysteresis: 1.1,
        }
    }

    fn feed(tempo: &mut TempoTracker, period: usize, frames: usize) -> f64 {
        for k in 0..frames {
            tempo.push(if k % period == 0 { 1.0 } else { 0.0 });
        }
        tempo.update().unwrap()
    }

    #[test]
    fn finds_a_pulse_and_follows_a_change() {
        let mut tempo = TempoTracker::new(&setup());
        assert_eq!(tempo.update(), None);
        let p = feed(&mut tempo, 50, 800);
        assert!((p - 50.0).abs() < 0.6, "{p}");
        let p = feed(&mut tempo, 40, 800);
        assert!((p - 40.0).abs() < 0.6, "{p}");
    }

    #[test]
    fn climbing_reaches_the_nearest_peak() {
        let v = [0.0, 1.0, 2.0, 1.0, 0.5, 3.0, 0.0];
        assert_eq!(climb(&v, 3), 2);
        assert_eq!(climb(&v, 4), 5);
        assert_eq!(climb(&v, 0), 2);
    }
}
