//! "The Bevy Reel": the project's own tune, composed in code. A 4/4 reel in
//! D major for drum kit, bass, fiddle-like lead and pad, with a loud and a soft
//! passage, a crescendo and a tempo change, so it exercises beat tracking,
//! bar phase and dynamics. Its beat times are exact by construction.

use crate::analysis::ListedBeat;
use crate::audio::Audio;

use super::Mix;

/// One passage of the tune.
#[derive(Clone, Copy, Debug)]
struct Section {
    bars: u32,
    bpm: f64,
    /// Gain at the section's first and last bar (a ramp is a crescendo).
    gain: (f32, f32),
    texture: Texture,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Texture {
    /// Drums alone: the count-in.
    Drums,
    /// Full band, eighth-note melody.
    Full,
    /// Soft: light drums, pad, melody in quarter notes.
    Soft,
}

/// The form: count-in, A (loud), B (soft), A again with a crescendo, then A at a
/// faster tempo (the tempo change), then a final downbeat.
const FORM: [Section; 5] = [
    Section { bars: 2, bpm: 118.0, gain: (0.8, 0.8), texture: Texture::Drums },
    Section { bars: 8, bpm: 118.0, gain: (1.0, 1.0), texture: Texture::Full },
    Section { bars: 8, bpm: 118.0, gain: (0.22, 0.22), texture: Texture::Soft },
    Section { bars: 8, bpm: 118.0, gain: (0.4, 1.0), texture: Texture::Full },
    Section { bars: 8, bpm: 124.0, gain: (1.0, 1.0), texture: Texture::Full },
];

/// Silence before the first beat, seconds.
const LEAD_IN: f64 = 0.5;
/// Ring-out after the final downbeat, seconds.
const TAIL: f64 = 2.0;
const BEATS_PER_BAR: u32 = 4;

/// Chord roots of the 8-bar phrase as scale degrees of D major (D G D A | D G A D).
const PHRASE: [usize; 8] = [0, 3, 0, 4, 0, 3, 4, 0];
/// Eighth-note melody shapes, in scale steps above the bar's chord root.
const FIGURES: [[i32; 8]; 4] =
    [[0, 2, 4, 2, 0, 2, 4, 7], [7, 6, 4, 2, 4, 2, 0, 2], [4, 5, 4, 2, 0, 1, 2, 4], [2, 4, 7, 9, 7, 4, 2, 0]];
/// D major scale as MIDI note offsets from D.
const SCALE: [i32; 7] = [0, 2, 4, 5, 7, 9, 11];
/// MIDI number of D4.
const TONIC: i32 = 62;

/// The song and its exact beats.
pub struct Composition {
    /// The rendered tune, mono, normalised to a peak of 0.89.
    pub audio: Audio,
    /// Every beat as [`reel_beats`] lists it: time in seconds and number in its bar.
    pub beats: Vec<ListedBeat>,
    /// The sections of its form, in order.
    pub sections: Vec<KnownSection>,
}

/// A section of a composed song's form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnownSection {
    /// Its first downbeat, seconds.
    pub start: f64,
    /// Sections with the same label play the same material (`A`, `B`, …; the reel's count-in is `I`).
    pub label: char,
}

/// Every beat of the reel: time in seconds and number in its bar, ending with the final downbeat.
pub fn reel_beats() -> Vec<ListedBeat> {
    let mut beats = Vec::new();
    let mut time = LEAD_IN;
    for section in FORM {
        let period = 60.0 / section.bpm;
        for _ in 0..section.bars * BEATS_PER_BAR {
            beats.push(ListedBeat { time, in_bar: Some((beats.len() as u32 % BEATS_PER_BAR) as u8 + 1) });
            time += period;
        }
    }
    beats.push(ListedBeat { time, in_bar: Some(1) });
    beats
}

/// Renders the reel at `sample_rate` Hz, mono.
pub fn render_reel(sample_rate: u32) -> Composition {
    let beats = reel_beats();
    let end = beats.last().map_or(0.0, |b| b.time) + TAIL;
    let mut mix = Mix::new(end, sample_rate, 0x5EE1);
    let mut bar_in_song = 0usize;
    for section in FORM {
        let period = 60.0 / section.bpm;
        for bar in 0..section.bars {
            let ramp = if section.bars > 1 { bar as f32 / (section.bars - 1) as f32 } else { 0.0 };
            let gain = section.gain.0 + (section.gain.1 - section.gain.0) * ramp;
            let start = beats[bar_in_song * BEATS_PER_BAR as usize].time;
            play_bar(&mut mix, section.texture, bar as usize, start, period, gain);
            bar_in_song += 1;
        }
    }
    // The final downbeat: the whole band on the tonic, ringing out.
    let last = beats.last().map_or(0.0, |b| b.time);
    mix.kick(last, 1.0);
    mix.bass(last, TAIL, note_freq(TONIC - 24), 0.9);
    mix.pad(last, TAIL, &chord(0), 0.5);
    mix.lead(last, TAIL * 0.8, note_freq(TONIC + 12), 0.6);
    normalise(&mut mix.samples, 0.89);
    let mut bar = 0;
    let sections = FORM
        .iter()
        .zip(['I', 'A', 'B', 'A', 'A'])
        .map(|(section, label)| {
            let start = beats[bar * BEATS_PER_BAR as usize].time;
            bar += section.bars as usize;
            KnownSection { start, label }
        })
        .collect();
    Composition { audio: Audio::new(mix.samples, sample_rate), beats, sections }
}

/// One bar of the given texture starting at `start`.
fn play_bar(mix: &mut Mix, texture: Texture, bar: usize, start: f64, period: f64, gain: f32) {
    let root = PHRASE[bar % PHRASE.len()];
    let beat = |k: f64| start + k * period;
    // Drums: kick on 1 and 3 (1 accented), snare on 2 and 4, hats on the eighths.
    let drum_gain = if texture == Texture::Soft { 0.6 } else { 1.0 };
    mix.kick(beat(0.0), gain * drum_gain);
    mix.kick(beat(2.0), gain * drum_gain * 0.75);
    if texture != Texture::Soft {
        mix.snare(beat(1.0), gain * 0.55);
        mix.snare(beat(3.0), gain * 0.55);
        if bar % 4 == 3 {
            mix.snare(beat(3.5), gain * 0.3);
        }
    }
    for eighth in 0..8 {
        let accent = if eighth % 2 == 0 { 0.35 } else { 0.2 };
        mix.hat(beat(eighth as f64 * 0.5), gain * accent * drum_gain);
    }
    if texture == Texture::Drums {
        return;
    }
    // Bass: root on 1 and 3, fifth on 2 and 4 (the reel's "boom-chick").
    let bass_root = TONIC - 24 + SCALE[root];
    for (k, offset) in [0, 7, 0, 7].into_iter().enumerate() {
        mix.bass(beat(k as f64), period * 0.9, note_freq(bass_root + offset), gain * 0.7);
    }
    match texture {
        Texture::Full => {
            let figure = FIGURES[(bar / 2 + bar % 2) % FIGURES.len()];
            for (k, step) in figure.into_iter().enumerate() {
                let accent = if k == 0 {
                    1.0
                } else if k % 2 == 0 {
                    0.8
                } else {
                    0.65
                };
                let note = scale_note(root as i32 + step);
                mix.lead(beat(k as f64 * 0.5), period * 0.48, note_freq(note), gain * accent);
            }
        }
        Texture::Soft => {
            mix.pad(beat(0.0), period * 4.0, &chord(root), gain * 0.9);
            let figure = FIGURES[bar % FIGURES.len()];
            for k in 0..4 {
                let note = scale_note(root as i32 + figure[k * 2]);
                mix.lead(beat(k as f64), period * 0.95, note_freq(note), gain * 0.8);
            }
        }
        Texture::Drums => {}
    }
}

/// MIDI note of scale degree `degree` (0 = D4), across octaves.
fn scale_note(degree: i32) -> i32 {
    let octave = degree.div_euclid(SCALE.len() as i32);
    TONIC + 12 * octave + SCALE[degree.rem_euclid(SCALE.len() as i32) as usize]
}

/// The triad on scale degree `root`, an octave below the melody.
fn chord(root: usize) -> [f32; 3] {
    let degree = root as i32;
    [0, 2, 4].map(|third| note_freq(scale_note(degree + third) - 12))
}

/// The frequency of MIDI note `midi`, Hz (A4 = 69 = 440 Hz).
pub(super) fn note_freq(midi: i32) -> f32 {
    440.0 * 2f32.powf((midi - 69) as f32 / 12.0)
}

/// Scales `samples` so the loudest is `peak`.
pub(super) fn normalise(samples: &mut [f32], peak: f32) {
    let max = samples.iter().fold(0.0f32, |m, s| m.max(s.abs()));
    if max > 0.0 {
        let scale = peak / max;
        samples.iter_mut().for_each(|s| *s *= scale);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beats_follow_the_form_and_the_tempo_change() {
        let beats = reel_beats();
        assert_eq!(beats.len(), 34 * 4 + 1);
        assert_eq!(beats[0].time, LEAD_IN);
        assert!(beats.iter().step_by(4).all(|b| b.in_bar == Some(1)));
        let slow = beats[1].time - beats[0].time;
        let fast = beats[beats.len() - 1].time - beats[beats.len() - 2].time;
        assert!((60.0 / slow - 118.0).abs() < 1e-9 && (60.0 / fast - 124.0).abs() < 1e-9);
        let length = beats.last().unwrap().time + TAIL;
        assert!((60.0..=90.0).contains(&length), "{length} s");
    }

    #[test]
    fn render_is_deterministic_with_loud_and_soft_passages() {
        let a = render_reel(8_000);
        let b = render_reel(8_000);
        assert_eq!(a.audio, b.audio);
        let rms = |from: f64, to: f64| {
            let r = f64::from(a.audio.sample_rate);
            let s = &a.audio.samples[(from * r) as usize..(to * r) as usize];
            (s.iter().map(|x| x * x).sum::<f32>() / s.len() as f32).sqrt()
        };
        let loud = rms(a.beats[8].time, a.beats[40].time);
        let soft = rms(a.beats[40].time, a.beats[72].time);
        assert!(loud > 3.0 * soft, "loud {loud} soft {soft}");
        assert!(a.audio.samples.iter().all(|s| s.abs() <= 0.9));
    }
}
