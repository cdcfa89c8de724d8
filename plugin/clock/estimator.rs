//! Smooth song time from a stale, steppy audio position.
//!
//! kira publishes a sound's position once per audio callback, so the game
//! thread sees a value that is up to one callback old and that moves in
//! callback-sized jumps. Animation needs a clock that moves every frame and
//! never runs backwards. The estimator keeps an anchor — the raw position and
//! the moment it was first seen — extrapolates from it with real time ×
//! playback rate, and eases the shown time towards that target, snapping when
//! the error is too large to hide (a seek, a stall, a resume).

/// How long a requested seek may take to reach the audio thread, seconds.
const SEEK_GRACE: f64 = 0.25;

/// A step this far (seconds) from where playing on at the real time's pace would have put
/// the clock is a jump (the audio position leapt), not playing through.
const JUMP: f64 = 0.1;

/// Pure song-time estimator; feed it one observation per frame.
#[derive(Clone, Debug)]
pub struct ClockEstimator {
    /// Raw position and the real time at which it was first observed.
    anchor: Option<(f64, f64)>,
    last_raw: f64,
    /// Real time of the previous update.
    last_now: f64,
    estimate: f64,
    /// After a requested seek: ignore raw positions far from the new one, or still the
    /// one reported before the seek, until this real time, since the audio thread has not
    /// seen the seek yet.
    seek_pending_until: Option<f64>,
    /// The raw position reported when the seek was requested.
    raw_at_seek: f64,
    /// A seek was requested since the last update.
    seek_requested: bool,
    /// The last update jumped rather than played through.
    jumped: bool,
    /// Errors above this many seconds snap instead of easing.
    pub snap_threshold: f64,
    /// Fraction of the remaining error removed each frame.
    pub smoothing: f64,
}

impl Default for ClockEstimator {
    fn default() -> Self {
        Self {
            anchor: None,
            last_raw: 0.0,
            last_now: 0.0,
            estimate: 0.0,
            seek_pending_until: None,
            raw_at_seek: 0.0,
            seek_requested: false,
            jumped: false,
            snap_threshold: 0.05,
            smoothing: 0.2,
        }
    }
}

impl ClockEstimator {
    /// The current estimate of the song position in seconds.
    pub fn estimate(&self) -> f64 {
        self.estimate
    }

    /// Whether the last [`update`](Self::update) jumped (a seek was requested, or the audio
    /// position leapt) rather than played on at the pace of real time. A slow frame is not a
    /// jump: the song played through it, and what it passed happened.
    pub fn jumped(&self) -> bool {
        self.jumped
    }

    /// Takes this frame's raw position (seconds) at real time `now` (seconds, any
    /// origin, non-decreasing) and returns the new estimate. `playing` is false
    /// while the sound is paused or stopped: the clock then holds the raw position.
    pub fn update(&mut self, raw: f64, now: f64, rate: f64, playing: bool) -> f64 {
        let (before, before_now, first) = (self.estimate, self.last_now, self.anchor.is_none());
        let estimate = self.follow(raw, now, rate, playing);
        let played_on = before + (now - before_now).max(0.0) * if playing { rate } else { 0.0 };
        let leapt = !first && (estimate - played_on).abs() > JUMP;
        self.jumped = std::mem::take(&mut self.seek_requested) || leapt;
        estimate
    }

    fn follow(&mut self, raw: f64, now: f64, rate: f64, playing: bool) -> f64 {
        let raw = if raw.is_finite() { raw } else { self.last_raw };
        if self.anchor.is_none() {
            // The first reading: the sound starts here, whenever that is in real time.
            self.hold(raw, now);
            self.last_raw = raw;
            return raw;
        }
        if let Some(deadline) = self.seek_pending_until {
            let speed = if playing { rate } else { 0.0 };
            let expected = self.anchor.map_or(raw, |(pos, at)| pos + (now - at) * speed);
            // A seek shorter than the snap threshold (a few frames back to the start) is told
            // from the audio's own position only by that position not having moved yet.
            let stale = raw == self.raw_at_seek;
            if now < deadline && (stale || (raw - expected).abs() > self.snap_threshold) {
                // The audio thread has not applied the seek yet: keep to the requested position.
                self.last_raw = raw;
                if !playing {
                    // Paused at the requested position: the real time passing plays nothing.
                    self.hold(self.estimate, now);
                    return self.estimate;
                }
                return self.advance(expected, now, rate);
            }
            self.seek_pending_until = None;
        }
        if !playing {
            self.hold(raw, now);
            self.last_raw = raw;
            return self.estimate;
        }
        let Some((anchor_pos, anchor_at)) = self.anchor.filter(|_| raw == self.last_raw) else {
            // A new callback's position (or the first observation): re-anchor.
            self.anchor = Some((raw, now));
            self.last_raw = raw;
            return self.advance(raw, now, rate);
        };
        self.advance(anchor_pos + (now - anchor_at) * rate, now, rate)
    }

    /// Jumps straight to `position` (after a seek the game asked for): the
    /// stale raw value still reported until the next callback is ignored.
    pub fn snap(&mut self, position: f64, now: f64) {
        self.raw_at_seek = self.last_raw;
        self.hold(position, now);
        self.seek_requested = true;
        self.seek_pending_until = Some(now + SEEK_GRACE);
    }

    fn hold(&mut self, position: f64, now: f64) {
        self.anchor = Some((position, now));
        self.estimate = position;
        self.last_now = now;
    }

    fn advance(&mut self, target: f64, now: f64, rate: f64) -> f64 {
        let predicted = self.estimate + (now - self.last_now).max(0.0) * rate;
        let error = target - predicted;
        self.estimate = if error.abs() > self.snap_threshold {
            target
        } else {
            // Never backwards while playing: a small overshoot waits for the music.
            (predicted + self.smoothing * error).max(self.estimate)
        };
        self.last_now = now;
        self.estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A device whose callback publishes the position every `period` seconds,
    /// observed by a game running at `frame` seconds per frame.
    fn run(period: f64, frame: f64, seconds: f64) -> (ClockEstimator, Vec<(f64, f64)>) {
        let mut clock = ClockEstimator::default();
        let mut trace = Vec::new();
        let mut now = 0.0;
        while now < seconds {
            let raw = (now / period).floor() * period;
            trace.push((now, clock.update(raw, now, 1.0, true)));
            now += frame;
        }
        (clock, trace)
    }

    #[test]
    fn monotonic_and_close_to_true_time_with_steppy_input() {
        let (_, trace) = run(0.0107, 1.0 / 60.0, 20.0);
        assert!(trace.windows(2).all(|w| w[1].1 >= w[0].1));
        // After settling, within one callback period of the true time (the raw value's staleness).
        for &(now, estimate) in trace.iter().skip(60) {
            assert!((now - estimate).abs() <= 0.0107 + 1e-9, "{now} {estimate}");
        }
    }

    #[test]
    fn exact_input_is_followed_exactly() {
        let mut clock = ClockEstimator::default();
        for k in 0..600 {
            let t = f64::from(k) / 60.0;
            assert!((clock.update(t, t, 1.0, true) - t).abs() < 1e-12);
        }
    }

    #[test]
    fn seek_snaps_pause_holds_resume_continues() {
        let mut clock = ClockEstimator::default();
        for k in 0..60 {
            let t = f64::from(k) / 60.0;
            clock.update(t, t, 1.0, true);
        }
        // The game seeks to 30 s: the clock jumps, and the stale raw value is ignored.
        clock.snap(30.0, 1.0);
        assert_eq!(clock.update(0.98, 1.0 + 1.0 / 60.0, 1.0, true), 30.0 + 1.0 / 60.0);
        // The audio catches up; a backwards raw jump far away also snaps.
        assert!((clock.update(30.03, 1.05, 1.0, true) - 30.03).abs() < 0.02);
        assert_eq!(clock.update(5.0, 1.1, 1.0, true), 5.0);
        // A seek while paused holds the new position, not the stale paused one.
        clock.snap(12.0, 1.2);
        assert_eq!(clock.update(5.0, 1.3, 1.0, false), 12.0);
        // Pause: holds whatever the real time does.
        assert_eq!(clock.update(5.2, 2.0, 1.0, false), 5.2);
        assert_eq!(clock.update(5.2, 9.0, 1.0, false), 5.2);
        // Resume: extrapolates from the held position and the last paused frame,
        // not from the moment the pause began.
        let resumed = clock.update(5.2, 9.0 + 1.0 / 60.0, 1.0, true);
        assert!((resumed - (5.2 + 1.0 / 60.0)).abs() < 1e-9);
        assert!((clock.update(5.2, 9.1, 1.0, true) - 5.3).abs() < 1e-9);
    }

    #[test]
    fn a_seek_a_few_milliseconds_back_is_not_undone_by_the_stale_position() {
        // Paused 40 ms in (under the snap threshold), then sent back to the start.
        let mut clock = ClockEstimator::default();
        clock.update(0.0, 0.0, 1.0, true);
        clock.update(0.04, 0.04, 1.0, false);
        clock.snap(0.0, 0.05);
        assert_eq!(clock.update(0.04, 0.06, 1.0, false), 0.0);
        assert!(clock.jumped());
        // The audio applies the seek and plays on from the start: so does the clock (within
        // the frame it resumed in), not from where the stale position was.
        let resumed = clock.update(0.0, 0.07, 1.0, true);
        assert!((0.0..=0.01).contains(&resumed), "{resumed}");
        let later = clock.update(0.1, 0.17, 1.0, true);
        assert!((later - 0.1).abs() < 0.01, "{later}");
    }

    #[test]
    fn a_slow_frame_plays_through_a_seek_and_a_leap_jump() {
        let mut clock = ClockEstimator::default();
        for k in 0..60 {
            let t = f64::from(k) / 60.0;
            clock.update(t, t, 1.0, true);
            assert!(!clock.jumped(), "frame {k}");
        }
        // A one-second hitch: the audio played on meanwhile.
        clock.update(2.0, 2.0, 1.0, true);
        assert!(!clock.jumped());
        // A requested seek, and an audio position that leapt on its own.
        clock.snap(30.0, 2.1);
        clock.update(2.1, 2.1 + 1.0 / 60.0, 1.0, true);
        assert!(clock.jumped());
        clock.update(30.05, 2.15, 1.0, true);
        assert!(!clock.jumped());
        clock.update(10.0, 2.2, 1.0, true);
        assert!(clock.jumped());
        // Pausing holds without a jump; a position that moves while paused jumps.
        clock.update(10.0, 3.0, 1.0, false);
        assert!(!clock.jumped());
        clock.update(20.0, 3.1, 1.0, false);
        assert!(clock.jumped());
    }

    #[test]
    fn a_sound_that_starts_late_in_real_time_starts_the_clock_where_it_is() {
        let mut clock = ClockEstimator::default();
        assert_eq!(clock.update(0.02, 0.04, 1.0, true), 0.02);
        assert!(!clock.jumped());
        assert!((clock.update(0.02, 0.05, 1.0, true) - 0.03).abs() < 1e-9);
    }

    #[test]
    fn playback_rate_scales_extrapolation() {
        let mut clock = ClockEstimator::default();
        clock.update(10.0, 0.0, 2.0, true);
        assert!((clock.update(10.0, 0.01, 2.0, true) - 10.02).abs() < 1e-9);
    }
}
