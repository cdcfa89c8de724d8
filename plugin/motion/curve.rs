//! The thesis's motion curves (eq. 4.1–4.3) as functions of normalised time
//! `u` = (t − start) / (end − start), clamped to `0..=1`.

use std::f32::consts::{FRAC_PI_2, PI};

use serde::{Deserialize, Serialize};

/// Eq. 4.1: ease-in-ease-out, `(sin(uπ − π/2) + 1) / 2`: 0 → 1 with zero slope at both ends.
pub fn ease(u: f32) -> f32 {
    // Outside the curve there is nothing to evaluate (held controls cost no trigonometry).
    if u <= 0.0 || u.is_nan() {
        return 0.0;
    }
    if u >= 1.0 {
        return 1.0;
    }
    (sin_within_half_pi(u * PI - FRAC_PI_2) + 1.0) / 2.0
}

/// Eq. 4.3 with `c = π / total`: half a sine period, 0 → 1 → 0 (a lift and a set-down).
pub fn sine_arc(u: f32) -> f32 {
    if u <= 0.0 || u >= 1.0 || u.is_nan() {
        return 0.0;
    }
    cos_within_half_pi(u * PI - FRAC_PI_2)
}

/// Eq. 4.3 with `c = π / (2·total)` (the thesis's Cross): a quarter period, 0 → 1, fast
/// start and a soft arrival.
pub fn sine_rise(u: f32) -> f32 {
    if u <= 0.0 || u.is_nan() {
        return 0.0;
    }
    if u >= 1.0 {
        return 1.0;
    }
    sin_within_half_pi(u * FRAC_PI_2)
}

/// The Jump curve (eq. 4.3 from π to 4π, thesis fig. 4.4, 4.6) split into thirds: a small
/// knee dip to prepare, the flight, a small dip on landing. Returns `(body, feet)` offsets
/// for an apex `height` and a knee `dip`: the body follows the whole curve, the feet only
/// the flight third (they never go below where they stand).
pub fn jump(u: f32, height: f32, dip: f32) -> (f32, f32) {
    let u = u.clamp(0.0, 1.0);
    let third = (u * 3.0).min(2.999_999);
    let section = third.floor();
    let s = (third - section) * PI;
    let wave = cos_within_half_pi(s - FRAC_PI_2);
    if section == 1.0 { (height * wave, height * wave) } else { (-dip * wave, 0.0) }
}

/// Where a Celtic hop takes off, as a fraction of its slot: a knee dip before, the flight after.
pub const HOP_TAKE_OFF: f32 = 0.5;

/// A Celtic hop: a knee dip to prepare, then the flight, landing at the end of the slot (the
/// beat or half-beat: the foot strike is the accent the music asks for), where the next move's
/// own dip absorbs it. The thesis's curve ([`jump`]) lands two thirds into the slot, a sixth of
/// a beat before the grid. Returns `(body, feet)` offsets like [`jump`].
pub fn hop(u: f32, height: f32, dip: f32) -> (f32, f32) {
    let u = u.clamp(0.0, 1.0);
    if u < HOP_TAKE_OFF {
        let s = u / HOP_TAKE_OFF * PI;
        (-dip * cos_within_half_pi(s - FRAC_PI_2), 0.0)
    } else {
        let s = (u - HOP_TAKE_OFF) / (1.0 - HOP_TAKE_OFF) * PI;
        let wave = cos_within_half_pi(s - FRAC_PI_2);
        (height * wave, height * wave)
    }
}

/// `sin x` for `|x| ≤ π/2`: its Taylor series to x¹¹ (within 10⁻⁷ there). The curves
/// only need sines of that range, and a polynomial costs a fraction of a library call
/// with its range reduction; sampling evaluates several per dancer per frame.
fn sin_within_half_pi(x: f32) -> f32 {
    let z = x * x;
    x * (1.0
        + z * (-1.0 / 6.0
            + z * (1.0 / 120.0 + z * (-1.0 / 5_040.0 + z * (1.0 / 362_880.0 + z * (-1.0 / 39_916_800.0))))))
}

/// `cos x` for `|x| ≤ π/2`: its Taylor series to x¹².
fn cos_within_half_pi(x: f32) -> f32 {
    let z = x * x;
    1.0 + z
        * (-0.5
            + z * (1.0 / 24.0
                + z * (-1.0 / 720.0 + z * (1.0 / 40_320.0 + z * (-1.0 / 3_628_800.0 + z * (1.0 / 479_001_600.0))))))
}

/// How a motion's progress runs from 0 to 1 over its (optionally windowed) time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// [`ease`] (eq. 4.1–4.2).
    Ease,
    /// [`sine_rise`] (eq. 4.3, quarter period).
    SineRise,
}

/// A progress curve 0 → 1 that moves only inside `window` (a sub-range of the move's
/// normalised time), holding 0 before it and 1 after it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// The curve progress follows inside the window.
    pub shape: Shape,
    /// `(start, end)` in the move's normalised time 0..=1; progress is 0 before `start` and 1 after `end`.
    pub window: (f32, f32),
}

impl Progress {
    /// Ease over the whole move.
    pub const EASE: Self = Self { shape: Shape::Ease, window: (0.0, 1.0) };
    /// Quarter sine over the whole move.
    pub const SINE_RISE: Self = Self { shape: Shape::SineRise, window: (0.0, 1.0) };

    /// Ease inside `start..end` of the move's normalised time.
    pub const fn ease_within(start: f32, end: f32) -> Self {
        Self { shape: Shape::Ease, window: (start, end) }
    }

    /// Progress at normalised time `u`.
    pub fn at(&self, u: f32) -> f32 {
        let (a, b) = self.window;
        let v = if b > a {
            (u - a) / (b - a)
        } else if u >= b {
            1.0
        } else {
            0.0
        };
        match self.shape {
            Shape::Ease => ease(v),
            Shape::SineRise => sine_rise(v),
        }
    }
}

/// Eq. 4.2 for scalars: `from + p·(to − from)`.
pub fn mix(from: f32, to: f32, p: f32) -> f32 {
    from + p * (to - from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ease_matches_eq_4_1() {
        assert_eq!(ease(0.0), 0.0);
        assert!((ease(1.0) - 1.0).abs() < 1e-6);
        assert!((ease(0.5) - 0.5).abs() < 1e-6);
        assert!((ease(0.25) - (1.0 - (PI / 4.0).cos()) / 2.0).abs() < 1e-6);
        assert_eq!(ease(-3.0), 0.0);
        assert!((ease(7.0) - 1.0).abs() < 1e-6);
        let mut prev = 0.0;
        for k in 1..=100 {
            let v = ease(k as f32 / 100.0);
            assert!(v >= prev);
            prev = v;
        }
    }

    #[test]
    fn sine_curves_match_eq_4_3() {
        assert_eq!(sine_arc(0.0), 0.0);
        assert!((sine_arc(0.5) - 1.0).abs() < 1e-6);
        assert_eq!(sine_arc(1.0), 0.0);
        assert_eq!((ease(f32::NAN), sine_arc(f32::NAN), sine_rise(f32::NAN)), (0.0, 0.0, 0.0));
        assert!((sine_rise(1.0) - 1.0).abs() < 1e-6);
        assert!((sine_rise(1.0 / 3.0) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn the_polynomials_are_the_library_s_sine_and_cosine() {
        for k in -1000..=1000 {
            let x = k as f32 * FRAC_PI_2 / 1000.0;
            assert!((sin_within_half_pi(x) - x.sin()).abs() < 2e-7, "{x}");
            assert!((cos_within_half_pi(x) - x.cos()).abs() < 2e-7, "{x}");
        }
    }

    #[test]
    fn jump_dips_flies_and_dips() {
        let (body, feet) = jump(1.0 / 6.0, 0.2, 0.05);
        assert!((body + 0.05).abs() < 1e-6 && feet == 0.0);
        let (body, feet) = jump(0.5, 0.2, 0.05);
        assert!((body - 0.2).abs() < 1e-6 && (feet - 0.2).abs() < 1e-6);
        let (body, feet) = jump(5.0 / 6.0, 0.2, 0.05);
        assert!((body + 0.05).abs() < 1e-5 && feet == 0.0);
        for k in 0..=300 {
            let (_, feet) = jump(k as f32 / 300.0, 0.2, 0.05);
            assert!(feet >= 0.0);
        }
        assert!(jump(0.0, 0.2, 0.05).0.abs() < 1e-6 && jump(1.0, 0.2, 0.05).0.abs() < 1e-4);
    }

    #[test]
    fn windowed_progress_holds_outside_its_window() {
        let p = Progress::ease_within(1.0 / 3.0, 2.0 / 3.0);
        assert_eq!(p.at(0.2), 0.0);
        assert!((p.at(0.5) - 0.5).abs() < 1e-5);
        assert!((p.at(0.9) - 1.0).abs() < 1e-6);
        let step = Progress::ease_within(0.5, 0.5);
        assert_eq!(step.at(0.4), 0.0);
        assert_eq!(step.at(0.5), 1.0);
        assert!((mix(2.0, 4.0, 0.25) - 2.5).abs() < 1e-6);
    }
}
