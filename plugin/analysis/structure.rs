//! Music structure: bars grouped into phrases, phrases into sections with labels that mark
//! repeats (A, B, A, and A′ for a much louder or softer A), and an energy value per bar.
//! Choreography reads it to give a phrase a figure, a repeated section its figures again, and
//! loud bars big moves.
//!
//! Method (after Foote, "Automatic audio segmentation using a measure of audio novelty",
//! ICME 2000): a feature vector per bar (chroma for harmony, band energies for timbre,
//! loudness and onset density), a bar-by-bar self-similarity matrix of those vectors, and a
//! novelty curve from a checkerboard kernel slid along its diagonal. Novelty peaks become
//! section boundaries, each section is cut into phrases from its first bar, and sections whose
//! bars resemble an earlier section's get its label.

use std::collections::BTreeSet;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::BeatMap;
use super::eval::ranks;
use crate::audio::Audio;

/// Bars to a phrase: the unit a figure of the dance fills.
pub const PHRASE_BARS: u32 = 4;
/// The fewest bars a section spans, but for a lead-in shorter than a phrase: a phrase and a
/// half. Sections of the medleys of known form are as short as 13 s, which the tracker may
/// count as 5.5 bars (at 95 BPM); with 8 bars the analysed boundaries scored F 0.84 at ±3 s
/// on those 24 songs, with 6 bars 0.88.
const MIN_SECTION_BARS: u32 = 6;
/// Half the checkerboard kernel's width, in bars.
const KERNEL_BARS: usize = 8;
/// Sections at least this similar (mean cosine of their bars' features) share a label.
const SAME_LABEL: f32 = 0.5;
/// ... unless their mean energies (0..1, ranked over the song) are this far apart: then the
/// later one is a variation (`A′`). The dance follows the energy, and a chorus that comes back
/// much louder danced with the quiet first chorus's figures dances against the music: with no
/// such limit, 2 of 88 songs' generated dances had a bar speed–loudness ρ under 0.6 (0.56, 0.58).
const SAME_ENERGY: f32 = 0.2;
/// The spectrum frames features are computed from: samples per frame after halving the rate.
const FRAME: usize = 2048;
/// Log-spaced energy bands of the timbre features, Hz.
const BAND_EDGES: [f32; 9] = [40.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0, 6400.0, 11000.0];
/// The pitch range the chroma folds, Hz.
const CHROMA_RANGE: (f32, f32) = (110.0, 3520.0);

/// The structure of a song, bar by bar.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Structure {
    /// Every bar of the beat map, in order.
    pub bars: Vec<BarInfo>,
    /// Groups of [`PHRASE_BARS`] bars counted from each section's first bar (the last of a
    /// section one bar longer, or two or three bars, where the section's length asks), covering
    /// every bar.
    pub phrases: Vec<Phrase>,
    /// Sections, each a run of whole phrases, covering every bar.
    pub sections: Vec<Section>,
}

/// One bar.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BarInfo {
    /// Its start in the song, seconds (its downbeat, or the song's first beat for a pick-up bar).
    pub start: f64,
    /// How much is going on, 0 (the song's calmest bar) to 1 (its most intense): loudness and
    /// onset density, ranked over the song.
    pub energy: f32,
    /// Mean loudness over the bar, dB relative to full scale.
    pub loudness_db: f32,
}

/// A run of bars a figure of the dance fills.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Phrase {
    /// Its first bar (0 = the song's first bar).
    pub first_bar: u32,
    /// How many bars it spans ([`PHRASE_BARS`]; 2, 3 or 5 at the end of a section whose length
    /// is not a multiple of it).
    pub bars: u32,
}

/// A part of the song (verse, chorus …) made of whole phrases.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Section {
    /// Its first bar.
    pub first_bar: u32,
    /// How many bars it spans.
    pub bars: u32,
    /// `A`, `B`, …: sections with the same label sound alike (a chorus and its repeats); `A′`,
    /// `A′′`: an `A` that comes back much louder or softer.
    pub label: String,
}

impl Structure {
    /// The section that bar `bar` belongs to.
    pub fn section_of(&self, bar: u32) -> Option<&Section> {
        self.sections.iter().find(|s| (s.first_bar..s.first_bar + s.bars).contains(&bar))
    }

    /// Each section's start, seconds.
    pub fn section_starts(&self) -> Vec<f64> {
        self.sections.iter().filter_map(|s| self.bars.get(s.first_bar as usize).map(|b| b.start)).collect()
    }

    /// The mean energy of `section`'s bars.
    pub fn section_energy(&self, section: &Section) -> f32 {
        mean_energy(section, &self.bars)
    }
}

/// The structure of `audio` on the bars of `map`.
pub fn analyze_structure(audio: &Audio, map: &BeatMap) -> Structure {
    let bar_count = map.bar_count() as usize;
    if bar_count == 0 || audio.samples.is_empty() {
        return Structure::default();
    }
    let starts: Vec<f64> = (0..=bar_count as u32).map(|bar| map.seconds_at(map.bar_start(bar))).collect();
    let frames = spectrum_frames(audio);
    let features = bar_features(&frames, &starts);
    let energy = bar_energy(&features);
    let bars: Vec<BarInfo> = (0..bar_count)
        .map(|b| BarInfo { start: starts[b], energy: energy[b], loudness_db: features[b].loudness_db })
        .collect();
    let vectors: Vec<Vec<f32>> = normalised_vectors(&features);
    let similarity = self_similarity(&vectors);
    let novelty = checkerboard_novelty(&similarity, KERNEL_BARS);
    let sections = labelled_sections(&boundaries(&novelty), &similarity, &bars);
    let phrases = sections.iter().flat_map(section_phrases).collect();
    Structure { bars, phrases, sections }
}

/// The features of one spectrum frame.
struct FrameFeatures {
    /// Start time, seconds.
    time: f64,
    /// Power folded onto the 12 pitch classes.
    chroma: [f32; 12],
    /// Log power in each band of [`BAND_EDGES`].
    bands: [f32; 8],
    /// Mean power of the frame's samples.
    power: f32,
}

/// Frames of [`FRAME`] samples (the audio's rate halved first), without overlap.
fn spectrum_frames(audio: &Audio) -> Vec<FrameFeatures> {
    let rate = audio.sample_rate as f32 / 2.0;
    let halved: Vec<f32> = audio.samples.chunks(2).map(|p| p.iter().sum::<f32>() / p.len() as f32).collect();
    let fft = FftPlanner::<f32>::new().plan_fft_forward(FRAME);
    let mut buffer = vec![Complex::default(); FRAME];
    let window: Vec<f32> =
        (0..FRAME).map(|n| 0.5 - 0.5 * (std::f32::consts::TAU * n as f32 / FRAME as f32).cos()).collect();
    let bin_hz = rate / FRAME as f32;
    let band_of = |k: usize| BAND_EDGES.windows(2).position(|e| (e[0]..e[1]).contains(&(k as f32 * bin_hz)));
    let class_of = |k: usize| {
        let f = k as f32 * bin_hz;
        (CHROMA_RANGE.0..CHROMA_RANGE.1)
            .contains(&f)
            .then(|| ((12.0 * (f / 440.0).log2()).round() as i32).rem_euclid(12) as usize)
    };
    let bins: Vec<(Option<usize>, Option<usize>)> = (0..FRAME / 2).map(|k| (band_of(k), class_of(k))).collect();
    halved
        .chunks_exact(FRAME)
        .enumerate()
        .map(|(index, chunk)| {
            for ((slot, &s), &w) in buffer.iter_mut().zip(chunk).zip(&window) {
                *slot = Complex::new(s * w, 0.0);
            }
            fft.process(&mut buffer);
            let (mut chroma, mut bands) = ([0f32; 12], [0f32; 8]);
            for (z, &(band, class)) in buffer.iter().zip(&bins) {
                let p = z.norm_sqr();
                if let Some(b) = band {
                    bands[b] += p;
                }
                if let Some(c) = class {
                    chroma[c] += p;
                }
            }
            let power = chunk.iter().map(|s| s * s).sum::<f32>() / FRAME as f32;
            FrameFeatures {
                time: (index * FRAME) as f64 / f64::from(rate),
                chroma,
                bands: bands.map(|p| (p + 1e-9).ln()),
                power,
            }
        })
        .collect()
}

/// One bar's features.
struct BarFeatures {
    /// Mean chroma, scaled to a unit sum.
    chroma: [f32; 12],
    /// Mean log band power.
    bands: [f32; 8],
    /// Mean loudness, dB.
    loudness_db: f32,
    /// Mean rise of the log band powers from frame to frame: how many notes start.
    onsets: f32,
}

fn bar_features(frames: &[FrameFeatures], starts: &[f64]) -> Vec<BarFeatures> {
    starts
        .windows(2)
        .map(|bar| {
            let first = frames.partition_point(|f| f.time < bar[0]);
            let last = frames.partition_point(|f| f.time < bar[1]).max(first + 1).min(frames.len());
            let inside = &frames[first.min(frames.len().saturating_sub(1))..last.max(1)];
            let n = inside.len().max(1) as f32;
            let mut chroma = [0f32; 12];
            let mut bands = [0f32; 8];
            let mut power = 0f32;
            for f in inside {
                chroma.iter_mut().zip(&f.chroma).for_each(|(c, v)| *c += v);
                bands.iter_mut().zip(&f.bands).for_each(|(b, v)| *b += v / n);
                power += f.power / n;
            }
            let total: f32 = chroma.iter().sum::<f32>().max(1e-12);
            chroma.iter_mut().for_each(|c| *c /= total);
            let onsets = inside
                .windows(2)
                .map(|w| w[1].bands.iter().zip(&w[0].bands).map(|(a, b)| (a - b).max(0.0)).sum::<f32>())
                .sum::<f32>()
                / n;
            BarFeatures { chroma, bands, loudness_db: 10.0 * (power + 1e-12).log10(), onsets }
        })
        .collect()
}

/// The loudness rank's share of a bar's energy; the onset-density rank has the rest. Dancers
/// should grow with the loudness: over 88 songs, 0.8 instead of 0.6 raised the Spearman ρ
/// between the generated Celtic dances' bar speeds and the bars' loudness from 0.76 to 0.85
/// (hip-hop 0.78 → 0.87); the onsets still tell a busy bar from a sustained one.
const LOUDNESS_SHARE: f32 = 0.8;

/// Each bar's energy: a weighted mean of its loudness rank and its onset-density rank, 0..=1.
fn bar_energy(features: &[BarFeatures]) -> Vec<f32> {
    let loudness = ranks(&features.iter().map(|f| f.loudness_db).collect::<Vec<_>>());
    let onsets = ranks(&features.iter().map(|f| f.onsets).collect::<Vec<_>>());
    loudness.iter().zip(&onsets).map(|(l, o)| LOUDNESS_SHARE * l + (1.0 - LOUDNESS_SHARE) * o).collect()
}

/// The features of each bar as one vector, every dimension z-scored over the song so harmony,
/// timbre and loudness weigh alike, then scaled to unit length.
fn normalised_vectors(features: &[BarFeatures]) -> Vec<Vec<f32>> {
    let raw: Vec<Vec<f32>> = features
        .iter()
        .map(|f| {
            let mut v: Vec<f32> = f.chroma.to_vec();
            v.extend_from_slice(&f.bands);
            v.push(f.loudness_db);
            v.push(f.onsets);
            v
        })
        .collect();
    let dims = raw.first().map_or(0, Vec::len);
    let n = raw.len().max(1) as f32;
    let mut vectors = raw.clone();
    for d in 0..dims {
        let mean = raw.iter().map(|v| v[d]).sum::<f32>() / n;
        let spread = (raw.iter().map(|v| (v[d] - mean).powi(2)).sum::<f32>() / n).sqrt().max(1e-6);
        for v in &mut vectors {
            v[d] = (v[d] - mean) / spread;
        }
    }
    for v in &mut vectors {
        let length = v.iter().map(|x| x * x).sum::<f32>().sqrt().max(1e-6);
        v.iter_mut().for_each(|x| *x /= length);
    }
    vectors
}

/// Cosine similarity of every pair of bars.
fn self_similarity(vectors: &[Vec<f32>]) -> Vec<Vec<f32>> {
    vectors.iter().map(|a| vectors.iter().map(|b| a.iter().zip(b).map(|(x, y)| x * y).sum()).collect()).collect()
}

/// Foote's novelty: at each bar, how much the bars just before it resemble each other and the
/// bars from it on resemble each other, more than the two groups resemble one another (a
/// Gaussian-tapered checkerboard kernel of `half` bars a side, normalised by the weight of the
/// cells inside the song so the ends compare with the middle).
fn checkerboard_novelty(similarity: &[Vec<f32>], half: usize) -> Vec<f32> {
    let n = similarity.len() as isize;
    let half = half as isize;
    let taper = |k: isize| (-0.5 * ((k as f32 + 0.5) / (half as f32 / 2.0)).powi(2)).exp();
    (0..n)
        .map(|i| {
            let (mut score, mut weight) = (0.0, 0.0);
            for a in -half..half {
                for b in -half..half {
                    let (x, y) = (i + a, i + b);
                    if x < 0 || y < 0 || x >= n || y >= n {
                        continue;
                    }
                    // Both before or both after the bar: +; one on each side: −.
                    let sign = if (a < 0) == (b < 0) { 1.0 } else { -1.0 };
                    let w = taper(a) * taper(b);
                    score += sign * w * similarity[x as usize][y as usize];
                    weight += w;
                }
            }
            if weight > 0.0 { score / weight } else { 0.0 }
        })
        .collect()
}

/// Section boundaries: bars where the novelty peaks above its mean, strongest first, at least
/// [`MIN_SECTION_BARS`] apart; bar 0 always starts one. The peaks are taken bar by bar, not on
/// one phrase grid for the whole song: the beat tracker's bar count drifts by a bar or two
/// where a song changes (a tempo change, a fill), and a grid fixed at the start then puts
/// later boundaries two bars from where the music changes.
fn boundaries(novelty: &[f32]) -> Vec<u32> {
    let n = novelty.len();
    if n == 0 {
        return Vec::new();
    }
    let inner = &novelty[1.min(n)..];
    let mean = inner.iter().sum::<f32>() / inner.len().max(1) as f32;
    let is_peak = |b: usize| novelty[b] >= novelty[b - 1] && novelty.get(b + 1).is_none_or(|&next| novelty[b] > next);
    let mut candidates: Vec<usize> = (1..n).filter(|&b| is_peak(b) && novelty[b] > mean).collect();
    candidates.sort_by(|&a, &b| novelty[b].total_cmp(&novelty[a]));
    let min = MIN_SECTION_BARS as usize;
    // A lead-in shorter than a phrase (a count-in, a pick-up) may be a section of its own.
    let lead_in = |b: usize| (2..PHRASE_BARS as usize).contains(&b);
    let mut kept = vec![0usize];
    for b in candidates {
        let far = kept.iter().all(|&k| k.abs_diff(b) >= min || (k == 0 && lead_in(b)) || (b == 0 && lead_in(k)));
        if far && n - b >= min {
            kept.push(b);
        }
    }
    kept.sort_unstable();
    kept.iter().map(|&b| b as u32).collect()
}

/// Each section's phrases: [`PHRASE_BARS`] bars from its first bar; a bar left over joins the
/// last phrase, two or three make a short phrase of their own.
fn section_phrases(section: &Section) -> Vec<Phrase> {
    let end = section.first_bar + section.bars;
    let mut phrases: Vec<Phrase> = (section.first_bar..end)
        .step_by(PHRASE_BARS as usize)
        .map(|first_bar| Phrase { first_bar, bars: PHRASE_BARS.min(end - first_bar) })
        .collect();
    if phrases.len() > 1 && phrases.last().is_some_and(|p| p.bars == 1) {
        phrases.pop();
        if let Some(last) = phrases.last_mut() {
            last.bars += 1;
        }
    }
    phrases
}

/// Sections between the boundaries over `bars`, each labelled like the earlier section it
/// resembles most. A section that resembles an earlier one but is much louder or softer (mean
/// energies [`SAME_ENERGY`] or more apart) is a variation: `A′` for a varied `A` (`A′′` for a
/// second variation), a label of its own that later sections can repeat.
fn labelled_sections(boundaries: &[u32], similarity: &[Vec<f32>], bars: &[BarInfo]) -> Vec<Section> {
    let bar_count = bars.len() as u32;
    let mut sections: Vec<Section> = boundaries
        .iter()
        .enumerate()
        .map(|(k, &first_bar)| {
            let end = boundaries.get(k + 1).copied().unwrap_or(bar_count);
            Section { first_bar, bars: end - first_bar, label: String::new() }
        })
        .collect();
    let energies: Vec<f32> = sections.iter().map(|s| mean_energy(s, bars)).collect();
    let mut next_letter = 0u8;
    for k in 0..sections.len() {
        let alike: Vec<(usize, f32)> = (0..k)
            .map(|j| (j, block_similarity(&sections[j], &sections[k], similarity)))
            .filter(|&(j, s)| s >= SAME_LABEL && comparable(&sections[j], &sections[k]))
            .collect();
        let most_alike = |of: &[(usize, f32)]| of.iter().max_by(|a, b| a.1.total_cmp(&b.1)).map(|&(j, _)| j);
        let same_energy: Vec<(usize, f32)> =
            alike.iter().copied().filter(|&(j, _)| (energies[j] - energies[k]).abs() < SAME_ENERGY).collect();
        sections[k].label = if let Some(j) = most_alike(&same_energy) {
            sections[j].label.clone()
        } else if let Some(j) = most_alike(&alike) {
            // One prime more than there are labels of this letter already: A, then A′, A′′.
            let letter = sections[j].label.trim_end_matches('′');
            let labels: BTreeSet<&str> =
                sections[..k].iter().map(|s| s.label.as_str()).filter(|l| l.trim_end_matches('′') == letter).collect();
            format!("{letter}{}", "′".repeat(labels.len()))
        } else {
            let letter = char::from(b'A' + next_letter % 26).to_string();
            next_letter += 1;
            letter
        };
    }
    sections
}

/// Whether two sections are long enough alike to compare: the shorter spans at least half the
/// longer, so a two-bar lead-in is not taken for the first bars of a verse.
fn comparable(a: &Section, b: &Section) -> bool {
    2 * a.bars.min(b.bars) >= a.bars.max(b.bars)
}

/// The mean energy of a section's bars.
fn mean_energy(section: &Section, bars: &[BarInfo]) -> f32 {
    let inside = bars.iter().skip(section.first_bar as usize).take(section.bars as usize);
    inside.clone().map(|b| b.energy).sum::<f32>() / inside.count().max(1) as f32
}

/// How alike two sections are: the mean similarity of their bars taken in step (bar k of one
/// with bar k of the other), over the shorter one.
fn block_similarity(a: &Section, b: &Section, similarity: &[Vec<f32>]) -> f32 {
    let n = a.bars.min(b.bars) as usize;
    if n == 0 {
        return 0.0;
    }
    (0..n).map(|k| similarity[a.first_bar as usize + k][b.first_bar as usize + k]).sum::<f32>() / n as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::eval::f_measure;
    use crate::analysis::{AnalysisSettings, analyze};
    use crate::synth::{Composition, render_medley, render_reel};

    /// Boundary hit rates (F at ±3 s and ±0.5 s, the song's start left out) and the share of
    /// section pairs whose same-or-different label agrees with the truth.
    fn score(song: &Composition) -> (f64, f64, f64, Structure) {
        let map = analyze(&song.audio, &AnalysisSettings::default()).unwrap();
        let structure = map.structure.clone();
        let truth: Vec<f64> = song.sections.iter().skip(1).map(|s| s.start).collect();
        let found: Vec<f64> = structure.section_starts().into_iter().skip(1).collect();
        let (f3, f05) = (f_measure(&truth, &found, 3.0), f_measure(&truth, &found, 0.5));
        // Labels, bar by bar: pairs of bars in the same truth section label vs the same found label.
        let truth_label = |t: f64| song.sections.iter().rev().find(|s| s.start <= t + 1e-6).map(|s| s.label);
        let bars = &structure.bars;
        let (mut agree, mut pairs) = (0usize, 0usize);
        for i in 0..bars.len() {
            for j in i + 1..bars.len() {
                let same_truth = truth_label(bars[i].start) == truth_label(bars[j].start);
                let found_label = |b: usize| structure.section_of(b as u32).map(|s| s.label.clone());
                agree += usize::from(same_truth == (found_label(i) == found_label(j)));
                pairs += 1;
            }
        }
        (f3, f05, agree as f64 / pairs.max(1) as f64, structure)
    }

    #[test]
    fn boundaries_fall_where_the_novelty_peaks_off_any_phrase_grid() {
        // Peaks at bars 2 (a lead-in), 11 and 14 (too close to 11, and weaker) and 19 (too near
        // the end); the rest flat.
        let mut novelty = vec![0.1f32; 24];
        for (bar, value) in [(2, 0.5), (11, 0.8), (14, 0.6), (19, 0.9)] {
            novelty[bar] = value;
        }
        assert_eq!(boundaries(&novelty), vec![0, 2, 11]);
    }

    #[test]
    fn sections_are_cut_into_phrases_from_their_first_bar() {
        let phrases = |first_bar, bars| {
            let section = Section { first_bar, bars, label: "A".into() };
            section_phrases(&section).iter().map(|p| (p.first_bar, p.bars)).collect::<Vec<_>>()
        };
        assert_eq!(phrases(3, 8), vec![(3, 4), (7, 4)]);
        assert_eq!(phrases(3, 9), vec![(3, 4), (7, 5)], "a bar left over joins the last phrase");
        assert_eq!(phrases(0, 6), vec![(0, 4), (4, 2)]);
        assert_eq!(phrases(0, 3), vec![(0, 3)]);
    }

    #[test]
    fn a_repeat_much_louder_or_softer_is_a_variation() {
        // Six sections of 8 bars after a 2-bar lead-in. Sections 1, 3, 4 and 5 sound alike, as
        // does the lead-in; section 2 is unlike them all. Energies: 3 as 1, 4 much louder, 5 as
        // loud as 4, 6 much softer than both.
        let starts = [0u32, 2, 10, 18, 26, 34, 42];
        let group = |bar: usize| if (10..18).contains(&(bar as u32)) { 1 } else { 0 };
        let similarity: Vec<Vec<f32>> =
            (0..50).map(|a| (0..50).map(|b| if group(a) == group(b) { 0.9 } else { -0.4 }).collect()).collect();
        let section_energy = [0.3f32, 0.3, 0.5, 0.35, 0.8, 0.85, 0.05];
        let bars: Vec<BarInfo> = (0..50u32)
            .map(|bar| BarInfo {
                start: f64::from(bar) * 2.0,
                energy: section_energy[starts.iter().rposition(|&s| s <= bar).unwrap()],
                loudness_db: -20.0,
            })
            .collect();
        let labels: Vec<String> = labelled_sections(&starts, &similarity, &bars).into_iter().map(|s| s.label).collect();
        // The lead-in is too short to be compared with the sections after it.
        assert_eq!(labels, ["A", "B", "C", "B", "B′", "B′", "B′′"]);
    }

    #[test]
    fn sections_of_songs_of_known_form_are_found() {
        // SEEDS=13-24 scores other medleys (with --release: the test build is slow).
        let rate = if std::env::var("SEEDS").is_ok() { 22_050 } else { 11_025 };
        let mut songs: Vec<(String, Composition)> = vec![("reel".into(), render_reel(rate))];
        let seeds: Vec<u64> = std::env::var("SEEDS").map_or(vec![1, 2, 3], |v| {
            let (a, b) = v.split_once('-').unwrap();
            (a.parse().unwrap()..=b.parse().unwrap()).collect()
        });
        for seed in seeds {
            songs.push((format!("medley {seed}"), render_medley(seed, 150.0, rate)));
        }
        let mut f3s = Vec::new();
        for (name, song) in &songs {
            let (f3, f05, labels, structure) = score(song);
            let truth: Vec<String> = song.sections.iter().map(|s| format!("{:.1}{}", s.start, s.label)).collect();
            let found: Vec<String> = structure
                .sections
                .iter()
                .map(|s| format!("{:.1}{}", structure.bars[s.first_bar as usize].start, s.label))
                .collect();
            println!("{name}: F3 {f3:.2} F0.5 {f05:.2} labels {labels:.2}\n  truth {truth:?}\n  found {found:?}");
            f3s.push((f3, f05, labels));
        }
        let n = f3s.len() as f64;
        let mean = f3s.iter().map(|s| s.0).sum::<f64>() / n;
        let mean05 = f3s.iter().map(|s| s.1).sum::<f64>() / n;
        let mean_labels = f3s.iter().map(|s| s.2).sum::<f64>() / n;
        println!("mean F3 {mean:.2} F0.5 {mean05:.2} labels {mean_labels:.2}");
        // Measured: F3 0.84 and labels 0.86 on these four (docs/choreography.md has the wider
        // set). The reel scores 0.57: its B → A boundary (37.1 s) is found at 41.2 s at every
        // sample rate, where the novelty rising over bars 18–20 peaks.
        assert!(f3s.iter().all(|s| s.0 >= 0.5), "{f3s:?}");
        assert!(mean >= 0.75 && mean_labels >= 0.75, "{f3s:?}");
    }
}
