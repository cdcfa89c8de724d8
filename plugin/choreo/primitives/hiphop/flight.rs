//! The minor primitive Throw: an object's ballistic flight straight up from the hand and
//! back (thesis eq. 4.4–4.7), time-scaled so it fills its interval, spinning 1–2 turns.

use serde::{Deserialize, Serialize};

/// Gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// One flight of a thrown object: it leaves the hand at `start` and is caught at `end`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Flight {
    /// When the object leaves the hand, song seconds.
    pub start: f64,
    /// When it is caught again, song seconds.
    pub end: f64,
    /// Apex above the release point, metres.
    pub height: f32,
    /// Whole turns the object makes on the way (1..=2).
    pub spins: f32,
}

impl Flight {
    /// Eq. 4.4 with θ = 90°: the launch speed reaching `height` under real gravity.
    pub fn natural_speed(&self) -> f64 {
        (2.0 * f64::from(self.height) * GRAVITY).sqrt()
    }

    /// Eq. 4.5–4.6: the natural flight time over the time available.
    pub fn ratio(&self) -> f64 {
        let interval = self.end - self.start;
        if interval > 0.0 { 2.0 * self.natural_speed() / GRAVITY / interval } else { 0.0 }
    }

    /// Eq. 4.6: `v_y = sqrt(2 · height · ratio² · g)`.
    pub fn launch_speed(&self) -> f64 {
        (2.0 * f64::from(self.height) * self.ratio().powi(2) * GRAVITY).sqrt()
    }

    /// Eq. 4.7: the height above the release point `t` seconds into the song (0 outside).
    pub fn height_at(&self, t: f64) -> f32 {
        if !(self.start..=self.end).contains(&t) {
            return 0.0;
        }
        let dt = t - self.start;
        let g = self.ratio().powi(2) * GRAVITY;
        (self.launch_speed() * dt - g * dt * dt / 2.0).max(0.0) as f32
    }

    /// Progress 0..=1 through the flight.
    pub fn progress(&self, t: f64) -> f32 {
        crate::motion::track::unit_time(t, self.start, self.end)
    }

    /// The spin angle so far, radians.
    pub fn spin_at(&self, t: f64) -> f32 {
        std::f32::consts::TAU * self.spins * self.progress(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flight_fills_its_interval_and_peaks_at_its_height() {
        let f = Flight { start: 2.0, end: 2.3, height: 0.5, spins: 1.5 };
        assert_eq!(f.height_at(2.0), 0.0);
        assert!(f.height_at(2.3).abs() < 1e-6);
        assert!((f.height_at(2.15) - 0.5).abs() < 1e-6);
        let peak = (0..=300).map(|k| f.height_at(2.0 + k as f64 * 0.001)).fold(0.0, f32::max);
        assert!((peak - 0.5).abs() < 1e-5);
        // Eq. 4.6 is the natural speed times the ratio: gravity scaled by ratio².
        assert!((f.launch_speed() - f.natural_speed() * f.ratio()).abs() < 1e-9);
        assert!((f.spin_at(2.3) - 3.0 * std::f32::consts::PI).abs() < 1e-5);
        let empty = Flight { end: 2.0, ..f };
        assert_eq!(empty.height_at(2.0), 0.0);
    }
}
