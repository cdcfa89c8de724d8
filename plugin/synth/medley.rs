//! A medley: a long procedural song that never repeats, for measuring speed on music like a
//! user's rather than on a loop. Sections of 8 or 16 bars, each with its own tempo, key,
//! loudness and band; every bar's drums, bass line and melody drawn afresh from a seed.

use crate::analysis::ListedBeat;
use crate::audio::Audio;

use super::reel::{normalise, note_freq};
use super::{Composition, Mix, Noise};

const BEATS_PER_BAR: u32 = 4;
/// Silence before the first beat, seconds.
const LEAD_IN: f64 = 0.4;
/// The major pentatonic scale, semitones above the key's tonic.
const PENTATONIC: [i32; 5] = [0, 2, 4, 7, 9];

/// Renders about `seconds` of the medley of `seed` at `sample_rate` Hz, mono, with its exact
/// beats (the song ends on the downbeat after the last whole section that fits).
pub fn render_medley(seed: u64, seconds: f64, sample_rate: u32) -> Composition {
    let mut dice = Noise::new(seed);
    let mut roll = move |low: f32, high: f32| low + (high - low) * 0.5 * (dice.next_f32() + 1.0);
    let mut mix = Mix::new(seconds + 2.0, sample_rate, seed ^ 0xD1CE);
    let mut beats: Vec<ListedBeat> = Vec::new();
    let mut time = LEAD_IN;
    loop {
        let bars = if roll(0.0, 1.0) < 0.5 { 8 } else { 16 };
        let period = 60.0 / f64::from(roll(85.0, 150.0));
        if time + f64::from(bars * BEATS_PER_BAR) * period > seconds {
            break;
        }
        let tonic = 55 + roll(0.0, 12.0) as i32;
        let gain = roll(0.3, 1.0);
        let (bass, melody, backbeat) = (roll(0.0, 1.0) < 0.8, roll(0.0, 1.0) < 0.7, roll(0.0, 1.0) < 0.75);
        for _ in 0..bars {
            let beat = |k: f64| time + k * period;
            mix.kick(beat(0.0), gain);
            mix.kick(beat(if roll(0.0, 1.0) < 0.3 { 2.5 } else { 2.0 }), gain * 0.8);
            if backbeat {
                mix.snare(beat(1.0), gain * 0.5);
                mix.snare(beat(3.0), gain * 0.5);
            }
            for eighth in 0..8 {
                mix.hat(beat(f64::from(eighth) * 0.5), gain * if eighth % 2 == 0 { 0.3 } else { 0.18 });
            }
            let root = tonic - 24 + PENTATONIC[roll(0.0, 5.0) as usize % 5];
            if bass {
                for k in 0..4 {
                    let offset = if k % 2 == 0 { 0 } else { 7 };
                    mix.bass(beat(f64::from(k)), period * 0.85, note_freq(root + offset), gain * 0.6);
                }
            }
            if melody {
                for eighth in 0..8 {
                    if roll(0.0, 1.0) < 0.25 {
                        continue; // a rest
                    }
                    let step = PENTATONIC[roll(0.0, 5.0) as usize % 5] + 12 * (roll(0.0, 2.0) as i32);
                    let note = note_freq(tonic + step);
                    mix.lead(beat(f64::from(eighth) * 0.5), period * 0.45, note, gain * 0.7);
                }
            }
            for k in 0..BEATS_PER_BAR {
                beats.push(ListedBeat { time: beat(f64::from(k)), in_bar: Some(k as u8 + 1) });
            }
            time += f64::from(BEATS_PER_BAR) * period;
        }
    }
    beats.push(ListedBeat { time, in_bar: Some(1) });
    mix.kick(time, 1.0);
    let end = ((time + 1.5) * f64::from(sample_rate)) as usize;
    mix.samples.truncate(end.min(mix.samples.len()));
    normalise(&mut mix.samples, 0.89);
    Composition { audio: Audio::new(mix.samples, sample_rate), beats }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_medley_is_long_varied_and_the_same_for_the_same_seed() {
        let a = render_medley(7, 120.0, 8_000);
        assert_eq!(a.audio, render_medley(7, 120.0, 8_000).audio);
        assert_ne!(a.audio, render_medley(8, 120.0, 8_000).audio);
        let last = a.beats.last().unwrap().time;
        assert!((60.0..=120.0).contains(&last), "{last} s");
        // Several tempos: the beat periods of its sections differ.
        let mut periods: Vec<i64> = a.beats.windows(2).map(|w| ((w[1].time - w[0].time) * 1e4) as i64).collect();
        periods.dedup();
        assert!(periods.len() >= 3, "{periods:?}");
        assert!(a.beats.iter().step_by(4).all(|b| b.in_bar == Some(1)));
    }
}
