//! The running tempo: a leaky autocorrelation of the onset strength (each lag forgets with
//! the same time constant, so it always describes the last few seconds), scored by the comb
//! of the offline tempogram (the beat period, its multiples up to a bar and its half) and
//! weighted by the same log-Gaussian perceptual prior. The period follows its own peak as
//! the tempo drifts and jumps to another peak only when that one is clearly better.

/// Weights of the autocorrelation at 1, 2, 3 and 4 beat periods, as in `auto::tempo`.
const COMB_WEIGHTS: [f64; 4] = [1.0, 0.5, 0.25, 0.5];
/// Weight of the autocorrelation at half the period (the beat's subdivision).
const HALF_WEIGHT: f64 = 0.5;
/// The metrical levels the level check weighs against the comb's period.
const LEVELS: [f64; 3] = [1.0, 2.0 / 3.0, 1.5];
/// The change detector's autocorrelation memory, seconds. With 1 s (and a 0.2-s hold) a
/// step from 100 to 130 BPM is followed after 4 beats and one from 140 to 110 after 4, against
/// 7 and 7 with 2 s and 0.8 s; 0.8 s switched to a wrong tempo on the 100 → 130 step
/// (docs/analysis.md).
const SHORT_MEMORY_SECONDS: f64 = 1.0;
/// The short memory's best period must differ from the current one by more than this share…
const CHANGE_SHARE: f64 = 0.04;
/// … (and not be within it of a metrical relative: those are the level check's and the salience's) …
const RELATIVES: [f64; 4] = [0.5, 2.0 / 3.0, 1.5, 2.0];
/// … its score must be this many times the short score at the current period's peak …
const CHANGE_MARGIN: f64 = 1.5;
/// … and it must hold (within a frame) for this many seconds of updates (0.3 s: 5 beats to
/// follow the 100 → 130 step).
const CHANGE_SECONDS: f64 = 0.2;

/// The tempo estimate of the stream so far.
pub(super) struct TempoTracker {
    /// The last `history.len() / 2` onset values, twice, so the newest window is contiguous.
    history: Vec<f32>,
    pos: usize,
    /// Leaky autocorrelation at lags `0..acf.len()`.
    acf: Vec<f32>,
    decay: f32,
    /// The change detector: the same autocorrelation with a short memory, its scores, the
    /// candidate it has preferred to the current period and since when (the frame count).
    short_acf: Vec<f32>,
    short_decay: f32,
    short_scores: Vec<f64>,
    pending: Option<(usize, usize)>,
    /// Onset frames pushed so far.
    pushed: usize,
    /// Frames a change must hold for.
    hold: usize,
    /// Whether the last update switched the period to the change detector's.
    changed: bool,
    /// Candidate periods: whole lags `shortest..shortest + prior.len()` frames, and their prior weights.
    shortest: usize,
    prior: Vec<f64>,
    scores: Vec<f64>,
    /// The song's tempo salience so far: the sum of every update's scores, each normalised to 1.
    salience: Vec<f64>,
    /// Weight of the salience in the empirical prior: `1 - floor + floor * salience` … see `update`.
    salience_floor: f64,
    /// See [`TempoSetup::taper_frames`].
    taper: f64,
    /// A candidate must beat the current period's peak by this factor to replace it.
    hysteresis: f64,
    current: Option<usize>,
    /// The level (a ratio of the comb's period) the level check chose.
    level: f64,
    /// An alternative level needs this many times the current level's beat-grid onset rate.
    level_margin: f64,
    period: Option<f64>,
    /// While the beats are doubled ([`double`](Self::double)): the period they were doubled
    /// from, followed as it drifts.
    doubled_from: Option<f64>,
    /// See [`TempoSetup::level_frames`].
    level_frames: usize,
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
    /// The least weight the empirical prior gives a tempo the song has not shown yet.
    pub salience_floor: f64,
    /// Lag (frames) at which a windowed autocorrelation's taper would reach 0.
    pub taper_frames: f64,
    /// Frames of onset history kept (at least `level_frames`).
    pub history_frames: usize,
    /// Frames of onset history the level check folds.
    pub level_frames: usize,
    /// See [`TempoTracker::level_margin`].
    pub level_margin: f64,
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
            history: vec![0.0; 2 * lags.max(setup.level_frames).max(setup.history_frames)],
            pos: 0,
            acf: vec![0.0; lags],
            decay: (-1.0 / (setup.memory_seconds * fps).max(1.0)).exp() as f32,
            short_acf: vec![0.0; lags],
            short_decay: (-1.0 / (SHORT_MEMORY_SECONDS * fps).max(1.0)).exp() as f32,
            short_scores: vec![0.0; prior.len()],
            pending: None,
            pushed: 0,
            hold: (CHANGE_SECONDS * fps).round() as usize,
            changed: false,
            scores: vec![0.0; prior.len()],
            salience: vec![0.0; prior.len()],
            salience_floor: setup.salience_floor,
            taper: setup.taper_frames.max(1.0),
            shortest,
            prior,
            hysteresis: setup.hysteresis,
            current: None,
            level: 1.0,
            level_margin: setup.level_margin,
            period: None,
            doubled_from: None,
            level_frames: setup.level_frames,
        }
    }

    /// Adds the next onset value to the autocorrelation.
    pub fn push(&mut self, onset: f32) {
        let lags = self.acf.len();
        let kept = self.history.len() / 2;
        self.history[self.pos] = onset;
        self.history[self.pos + kept] = onset;
        self.pos = (self.pos + 1) % kept;
        self.pushed += 1;
        // The newest `lags` values, oldest first: lag `l` pairs the newest with `recent[lags - 1 - l]`.
        let recent = &self.history[self.pos + kept - lags..self.pos + kept];
        let decay = self.decay;
        let short = self.short_decay;
        for ((a, s), &past) in self.acf.iter_mut().zip(self.short_acf.iter_mut()).zip(recent.iter().rev()) {
            *a = decay * *a + onset * past;
            *s = short * *s + onset * past;
        }
        if self.acf[0] < 1e-20 {
            // A long silence: nothing left to remember (and no denormals).
            self.acf.fill(0.0);
        }
        if self.short_acf[0] < 1e-20 {
            self.short_acf.fill(0.0);
        }
    }

    /// Re-estimates the period from the autocorrelation; the current period, frames.
    pub fn update(&mut self) -> Option<f64> {
        self.changed = false;
        if self.acf[0] <= 0.0 {
            return self.period;
        }
        comb_scores(&self.acf, self.taper, self.shortest, &self.prior, &mut self.scores);
        comb_scores(&self.short_acf, self.taper, self.shortest, &self.prior, &mut self.short_scores);
        // The empirical prior: tempi the song has dwelt on so far weigh more, so a section whose
        // dotted or half-time pulse is locally as periodic as the beat does not take over.
        let top = self.scores.iter().copied().fold(0.0, f64::max);
        if top > 0.0 {
            self.salience.iter_mut().zip(&self.scores).for_each(|(s, v)| *s += v / top);
        }
        let most = self.salience.iter().copied().fold(0.0, f64::max);
        if most > 0.0 {
            let floor = self.salience_floor;
            self.scores.iter_mut().zip(&self.salience).for_each(|(v, s)| *v *= floor + (1.0 - floor) * s / most);
        }
        let best = argmax(&self.scores);
        let chosen = match self.current {
            None => best,
            Some(current) => match self.detect_change(current) {
                Some(new) => {
                    // The long memory restarts from the short one: the old tempo is gone.
                    self.acf.copy_from_slice(&self.short_acf);
                    self.changed = true;
                    new
                }
                None => {
                    let peak = climb(&self.scores, current);
                    if self.scores[best] > self.hysteresis * self.scores[peak] { best } else { peak }
                }
            },
        };
        self.current = Some(chosen);
        let base = self.refined(chosen);
        let level = self.level;
        let period = base * self.check_level(base);
        // Another level: the old beats say nothing about where the new ones fall.
        self.changed |= self.level != level;
        // The doubling holds while the period it was made on does; a new tempo or level asks
        // again.
        let was = self.doubled_from;
        self.doubled_from =
            self.doubled_from.filter(|&from| !self.changed && (period / from - 1.0).abs() <= CHANGE_SHARE);
        // The period leaves the doubled one for another level: a change for the beats too.
        self.changed |= was.is_some() && self.doubled_from.is_none();
        self.period = Some(match self.doubled_from.as_mut() {
            Some(from) => {
                *from = period;
                period / 2.0
            }
            None => period,
        });
        self.period
    }

    /// The change detector: the short memory's best candidate, once it has differed from the
    /// current period (by more than [`CHANGE_SHARE`], and not as a metrical relative), scored
    /// [`CHANGE_MARGIN`] times the short score at the current period's peak and held within a
    /// frame for [`CHANGE_SECONDS`].
    fn detect_change(&mut self, current: usize) -> Option<usize> {
        let best = argmax(&self.short_scores);
        let own = climb(&self.short_scores, current);
        let ratio = (self.shortest + best) as f64 / (self.shortest + current) as f64;
        let differs = (ratio - 1.0).abs() > CHANGE_SHARE
            && RELATIVES.iter().all(|r| (ratio / r - 1.0).abs() > CHANGE_SHARE)
            && self.short_scores[best] > CHANGE_MARGIN * self.short_scores[own];
        if !differs {
            self.pending = None;
            return None;
        }
        let since = match self.pending {
            Some((candidate, since)) if candidate.abs_diff(best) <= 1 => since,
            _ => self.pushed,
        };
        self.pending = Some((best, since));
        if self.pushed - since < self.hold {
            return None;
        }
        self.pending = None;
        Some(best)
    }

    /// Halves the period: the beats followed so far are every other beat (the tempo octave
    /// model's verdict, `auto::octave`).
    pub fn double(&mut self) {
        if let Some(period) = self.period.filter(|_| self.doubled_from.is_none()) {
            self.doubled_from = Some(period);
            self.period = Some(period / 2.0);
        }
    }

    /// Whether the period is half the one the comb and the level check follow.
    pub fn doubled(&self) -> bool {
        self.doubled_from.is_some()
    }

    /// Whether the last update switched the period to the change detector's.
    pub fn changed(&self) -> bool {
        self.changed
    }

    /// The duple/triple level check of the offline tracker, made causal: of the comb's period
    /// and 2/3 and 3/2 of it, the one whose beat grid lands on the most onset strength per
    /// second in the recent history wins; the level in use gives way only to one with
    /// `level_margin` times its rate (octaves are left to the comb and the prior: the faster
    /// grid always lands on more in total).
    fn check_level(&mut self, base: f64) -> f64 {
        let recent = self.recent();
        let recent = &recent[recent.len().saturating_sub(self.level_frames.max(3))..];
        let (shortest, longest) = (self.shortest as f64, (self.shortest + self.prior.len() - 1) as f64);
        let rate = |ratio: f64| {
            let period = base * ratio;
            if !(shortest..=longest).contains(&period) {
                return 0.0;
            }
            grid_rate(recent, period)
        };
        let current = if LEVELS.contains(&self.level) { self.level } else { 1.0 };
        let mut best = (current, rate(current));
        for level in LEVELS {
            let r = rate(level);
            if level != current && r > self.level_margin * best.1.max(rate(current)) {
                best = (level, r);
            }
        }
        self.level = best.0;
        self.level
    }

    /// The onset values kept, oldest first (the newest last).
    pub fn recent(&self) -> &[f32] {
        let kept = self.history.len() / 2;
        &self.history[self.pos..self.pos + kept]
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

/// The onset strength per frame that the best-placed grid of `period` frames lands on in
/// `recent` (oldest first): the mean over its beats of the strongest value within a frame of
/// each, over the period.
fn grid_rate(recent: &[f32], period: f64) -> f64 {
    let newest = recent.len() - 1;
    let beats = ((recent.len() - 2) as f64 / period).floor() as usize;
    if beats == 0 {
        return 0.0;
    }
    let near = |x: f64| {
        let i = (newest as f64 - x).round() as usize;
        recent[i.saturating_sub(1)..=(i + 1).min(newest)].iter().copied().fold(0f32, f32::max)
    };
    let best = (0..period.ceil() as usize)
        .map(|phase| (0..beats).map(|k| f64::from(near(phase as f64 + k as f64 * period))).sum::<f64>())
        .fold(0.0, f64::max);
    best / beats as f64 / period
}

/// The comb score of every candidate period (lags from `shortest`) in `acf`, times `prior`.
fn comb_scores(acf: &[f32], taper: f64, shortest: usize, prior: &[f64], scores: &mut [f64]) {
    let energy = f64::from(acf[0]);
    if energy <= 0.0 {
        scores.fill(0.0);
        return;
    }
    // As in a windowed autocorrelation, a lag counts less the fewer products it sums.
    let acf = |lag: usize| f64::from(acf[lag]) / energy * (1.0 - lag as f64 / taper).max(0.0);
    for (k, (score, &prior)) in scores.iter_mut().zip(prior).enumerate() {
        let lag = shortest + k;
        let comb: f64 = COMB_WEIGHTS.iter().enumerate().map(|(m, w)| w * acf((m + 1) * lag)).sum();
        // The half period at a fractional lag for odd periods.
        let half = 0.5 * (acf(lag / 2) + acf(lag.div_ceil(2)));
        *score = (comb + HALF_WEIGHT * half) * prior;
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
            salience_floor: 0.3,
            taper_frames: 1200.0,
            history_frames: 800,
            level_frames: 800,
            level_margin: 1.1,
        }
    }

    fn feed(tempo: &mut TempoTracker, period: usize, frames: usize) -> f64 {
        for k in 0..frames {
            tempo.push(if k % period == 0 { 1.0 } else { 0.0 });
        }
        tempo.update().unwrap()
    }

    /// Feeds `frames` frames of a pulse every `period`, updating every 10 frames as the
    /// tracker does; whether any update was a change.
    fn feed_watching_changes(tempo: &mut TempoTracker, period: usize, frames: usize) -> bool {
        let mut changed = false;
        for k in 0..frames {
            tempo.push(if k % period == 0 { 1.0 } else { 0.0 });
            if k % 10 == 0 {
                tempo.update();
                changed |= tempo.changed();
            }
        }
        changed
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
    fn a_doubled_period_holds_until_the_tempo_changes() {
        let mut tempo = TempoTracker::new(&setup());
        feed(&mut tempo, 50, 800);
        tempo.double();
        assert!(tempo.doubled());
        assert!((tempo.period().unwrap() - 25.0).abs() < 0.3);
        // Asked again, nothing more happens; the same pulse keeps the doubling.
        tempo.double();
        let p = feed(&mut tempo, 50, 400);
        assert!((p - 25.0).abs() < 0.3 && tempo.doubled() && !tempo.changed(), "{p}");
        // Another tempo ends it, and that is a change for the beats.
        let changed = feed_watching_changes(&mut tempo, 40, 800);
        let p = tempo.update().unwrap();
        assert!((p - 40.0).abs() < 0.6 && !tempo.doubled() && changed, "{p} {}", tempo.doubled());
    }

    #[test]
    fn a_new_level_is_a_change_for_the_beats() {
        let mut tempo = TempoTracker::new(&setup());
        feed(&mut tempo, 50, 800);
        // Three beats to two of the old: a metrical relative, which the change detector leaves
        // to the comb and the level check.
        let changed = feed_watching_changes(&mut tempo, 75, 1600);
        let p = tempo.update().unwrap();
        assert!((p - 75.0).abs() < 1.0 && changed, "{p} {changed}");
    }

    #[test]
    fn climbing_reaches_the_nearest_peak() {
        let v = [0.0, 1.0, 2.0, 1.0, 0.5, 3.0, 0.0];
        assert_eq!(climb(&v, 3), 2);
        assert_eq!(climb(&v, 4), 5);
        assert_eq!(climb(&v, 0), 2);
    }
}
