//! The playback speed of a sound whose player does not say it, measured from how fast its
//! published position moves against real time.

/// Real time over which the position's progress is measured: long enough that a position
/// published once per audio callback (about 10 ms) gives the speed within about 1 %.
const WINDOW: f64 = 1.0;
/// The first window after a start, a seek or a pause is shorter (within about 4 %), so a
/// sound that plays at another speed is followed closely soon after it starts.
const FIRST_WINDOW: f64 = 0.25;
/// Measured speeds this close to 1 are taken as 1 (the callback steps, not a speed change).
const NORMAL_SPEED_TOLERANCE: f64 = 0.015;
/// The fastest speed believed; anything faster is a seek.
const FASTEST: f64 = 8.0;

/// Measures a playing sound's speed from its positions (a pure helper of the song clock).
#[derive(Clone, Debug)]
pub struct RateMeter {
    /// Where the window started: a moment the position changed (positions are published in
    /// steps, so the moments they change are the ones that say where the sound really is).
    anchor: Option<(f64, f64)>,
    /// The position last read, to see it change.
    last_raw: Option<f64>,
    rate: f64,
    /// Whether the current window is the first since the sound (re)started.
    first: bool,
}

impl Default for RateMeter {
    fn default() -> Self {
        Self { anchor: None, last_raw: None, rate: 1.0, first: true }
    }
}

impl RateMeter {
    /// The speed measured so far (1 until a window has passed).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Takes the position `raw` published at real time `now` and returns the speed. A paused
    /// sound restarts the window; so does a position that went backwards or leapt.
    pub fn update(&mut self, raw: f64, now: f64, playing: bool) -> f64 {
        if !playing || !raw.is_finite() {
            self.restart();
            return self.rate;
        }
        let changed = self.last_raw.is_some_and(|last| last != raw);
        self.last_raw = Some(raw);
        let Some((start_raw, start_now)) = self.anchor else {
            if changed {
                self.anchor = Some((raw, now));
            }
            return self.rate;
        };
        let elapsed = now - start_now;
        if !changed || elapsed < if self.first { FIRST_WINDOW } else { WINDOW } {
            return self.rate;
        }
        self.first = false;
        let measured = (raw - start_raw) / elapsed;
        if measured > 0.0 && measured <= FASTEST {
            self.rate = if (measured - 1.0).abs() < NORMAL_SPEED_TOLERANCE { 1.0 } else { measured };
        }
        self.anchor = Some((raw, now));
        self.rate
    }

    /// Forgets the window (after a seek: the positions before and after it are not progress).
    pub fn restart(&mut self) {
        self.anchor = None;
        self.last_raw = None;
        self.first = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Positions published every 10.7 ms of audio, read at 60 frames a second.
    fn measure(speed: f64, seconds: f64) -> f64 {
        let mut meter = RateMeter::default();
        let mut now = 0.0;
        while now < seconds {
            let audio = now * speed;
            let raw = (audio / 0.0107).floor() * 0.0107;
            meter.update(raw, now, true);
            now += 1.0 / 60.0;
        }
        meter.rate()
    }

    #[test]
    fn normal_speed_reads_exactly_one() {
        assert_eq!(measure(1.0, 5.0), 1.0);
    }

    #[test]
    fn other_speeds_are_measured_within_two_percent() {
        for speed in [0.5, 0.8, 1.25, 2.0] {
            let rate = measure(speed, 3.0);
            assert!((rate - speed).abs() < 0.02 * speed, "{speed}: {rate}");
        }
    }

    #[test]
    fn a_sound_that_starts_late_is_measured_from_its_first_step() {
        let mut meter = RateMeter::default();
        let mut now = 0.0;
        for _ in 0..3 {
            meter.update(0.0, now, true);
            now += 1.0 / 60.0;
        }
        while now < 0.6 {
            meter.update((now - 0.05) * 1.25, now, true);
            now += 1.0 / 60.0;
        }
        assert!((meter.rate() - 1.25).abs() < 1e-9, "{}", meter.rate());
    }

    #[test]
    fn a_pause_or_a_backward_jump_measures_nothing() {
        let mut meter = RateMeter::default();
        meter.update(10.0, 0.0, true);
        meter.update(2.0, 1.5, true);
        assert_eq!(meter.rate(), 1.0);
        meter.update(2.0, 2.0, false);
        meter.update(2.0, 4.0, true);
        meter.update(3.0, 5.0, true);
        assert_eq!(meter.rate(), 1.0);
    }
}
