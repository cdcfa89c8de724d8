//! The playback speed of a sound whose player does not say it, measured from how fast its
//! published position moves against real time.

/// Real time over which the position's progress is measured: long enough that a position
/// published once per audio callback (about 10 ms) gives the speed within about 1 %.
const WINDOW: f64 = 1.0;
/// Measured speeds this close to 1 are taken as 1 (the callback steps, not a speed change).
const NORMAL_SPEED_TOLERANCE: f64 = 0.015;
/// The fastest speed believed; anything faster is a seek.
const FASTEST: f64 = 8.0;

/// Measures a playing sound's speed from its positions (a pure helper of the song clock).
#[derive(Clone, Debug)]
pub struct RateMeter {
    anchor: Option<(f64, f64)>,
    rate: f64,
}

impl Default for RateMeter {
    fn default() -> Self {
        Self { anchor: None, rate: 1.0 }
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
            self.anchor = None;
            return self.rate;
        }
        let Some((start_raw, start_now)) = self.anchor else {
            self.anchor = Some((raw, now));
            return self.rate;
        };
        let elapsed = now - start_now;
        if elapsed < WINDOW {
            return self.rate;
        }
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
