//! A medley: a long procedural song for measuring speed and structure on music like a user's
//! rather than on a loop. Sections of 8 or 16 bars, each with its own tempo, key, loudness and
//! band, every bar's drums, bass line and melody drawn from the section's own seed; some
//! sections come back later (the same material again), as a chorus does, so the song has a
//! known form (A B A C B …) to check structure analysis against.

use crate::analysis::ListedBeat;
use crate::audio::Audio;

use super::reel::{normalise, note_freq};
use super::{Composition, KnownSection, Mix, Noise};

const BEATS_PER_BAR: u32 = 4;
/// Silence before the first beat, seconds.
const LEAD_IN: f64 = 0.4;
/// The major pentatonic scale, semitones above the key's tonic.
const PENTATONIC: [i32; 5] = [0, 2, 4, 7, 9];
/// How likely a section (after the first two) repeats an earlier one.
const REPEAT: f32 = 0.45;

/// What makes a section sound like itself.
#[derive(Clone, Copy, Debug)]
struct Material {
    label: char,
    bars: u32,
    period: f64,
    tonic: i32,
    gain: f32,
    bass: bool,
    melody: bool,
    backbeat: bool,
    /// Seeds the bars' drums, bass line and melody: the same seed, the same bars.
    seed: u64,
}

/// Uniform in `low..high` from `dice`.
fn roll(dice: &mut Noise, low: f32, high: f32) -> f32 {
    low + (high - low) * 0.5 * (dice.next_f32() + 1.0)
}

/// Renders about `seconds` of the medley of `seed` at `sample_rate` Hz, mono, with its exact
/// beats and sections (the song ends on the downbeat after the last whole section that fits).
pub fn render_medley(seed: u64, seconds: f64, sample_rate: u32) -> Composition {
    let mut dice = Noise::new(seed);
    let mut mix = Mix::new(seconds + 2.0, sample_rate, seed ^ 0xD1CE);
    let mut beats: Vec<ListedBeat> = Vec::new();
    let mut sections: Vec<KnownSection> = Vec::new();
    let mut materials: Vec<Material> = Vec::new();
    let mut time = LEAD_IN;
    loop {
        let material = if materials.len() >= 2 && roll(&mut dice, 0.0, 1.0) < REPEAT {
            // A section that comes back, but not the one just played.
            let earlier = &materials[..materials.len() - 1];
            earlier[roll(&mut dice, 0.0, earlier.len() as f32) as usize % earlier.len()]
        } else {
            let label = char::from(b'A' + (materials.iter().map(|m| m.label).max().map_or(0, |l| l as u8 - b'A' + 1)));
            Material {
                label,
                bars: if roll(&mut dice, 0.0, 1.0) < 0.5 { 8 } else { 16 },
                period: 60.0 / f64::from(roll(&mut dice, 85.0, 150.0)),
                tonic: 55 + roll(&mut dice, 0.0, 12.0) as i32,
                gain: roll(&mut dice, 0.3, 1.0),
                bass: roll(&mut dice, 0.0, 1.0) < 0.8,
                melody: roll(&mut dice, 0.0, 1.0) < 0.7,
                backbeat: roll(&mut dice, 0.0, 1.0) < 0.75,
                seed: u64::from(dice.next_f32().to_bits()) ^ seed.rotate_left(17),
            }
        };
        if time + f64::from(material.bars * BEATS_PER_BAR) * material.period > seconds {
            break;
        }
        sections.push(KnownSection { start: time, label: material.label });
        materials.push(material);
        let mut bar_dice = Noise::new(material.seed);
        for _ in 0..material.bars {
            play_bar(&mut mix, &material, &mut bar_dice, time);
            for k in 0..BEATS_PER_BAR {
                beats.push(ListedBeat { time: time + f64::from(k) * material.period, in_bar: Some(k as u8 + 1) });
            }
            time += f64::from(BEATS_PER_BAR) * material.period;
        }
    }
    beats.push(ListedBeat { time, in_bar: Some(1) });
    mix.kick(time, 1.0);
    let end = ((time + 1.5) * f64::from(sample_rate)) as usize;
    mix.samples.truncate(end.min(mix.samples.len()));
    normalise(&mut mix.samples, 0.89);
    Composition { audio: Audio::new(mix.samples, sample_rate), beats, sections }
}

/// One bar of a section's material starting at `start`.
fn play_bar(mix: &mut Mix, m: &Material, dice: &mut Noise, start: f64) {
    let beat = |k: f64| start + k * m.period;
    let gain = m.gain;
    mix.kick(beat(0.0), gain);
    mix.kick(beat(if roll(dice, 0.0, 1.0) < 0.3 { 2.5 } else { 2.0 }), gain * 0.8);
    if m.backbeat {
        mix.snare(beat(1.0), gain * 0.5);
        mix.snare(beat(3.0), gain * 0.5);
    }
    for eighth in 0..8 {
        mix.hat(beat(f64::from(eighth) * 0.5), gain * if eighth % 2 == 0 { 0.3 } else { 0.18 });
    }
    let root = m.tonic - 24 + PENTATONIC[roll(dice, 0.0, 5.0) as usize % 5];
    if m.bass {
        for k in 0..4 {
            let offset = if k % 2 == 0 { 0 } else { 7 };
            mix.bass(beat(f64::from(k)), m.period * 0.85, note_freq(root + offset), gain * 0.6);
        }
    }
    if m.melody {
        for eighth in 0..8 {
            if roll(dice, 0.0, 1.0) < 0.25 {
                continue; // a rest
            }
            let step = PENTATONIC[roll(dice, 0.0, 5.0) as usize % 5] + 12 * (roll(dice, 0.0, 2.0) as i32);
            mix.lead(beat(f64::from(eighth) * 0.5), m.period * 0.45, note_freq(m.tonic + step), gain * 0.7);
        }
    }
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
        // Its form: sections on bar lines, labels in order of first appearance, some repeated.
        assert!(a.sections.len() >= 4, "{:?}", a.sections);
        assert!(a.sections.iter().all(|s| a.beats.iter().step_by(4).any(|b| (b.time - s.start).abs() < 1e-9)));
        let labels: Vec<char> = a.sections.iter().map(|s| s.label).collect();
        let distinct = labels.iter().collect::<std::collections::BTreeSet<_>>().len();
        assert!(distinct < labels.len(), "a section comes back: {labels:?}");
    }
}
