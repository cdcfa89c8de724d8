//! Music structure: bars grouped into phrases, phrases into sections with labels that mark
//! repeats (A, B, A …), and an energy value per bar. Choreography reads it to give a phrase a
//! figure, a repeated section its figures again, and loud bars big moves.
//!
//! Method (after Foote, "Automatic audio segmentation using a measure of audio novelty",
//! ICME 2000): a feature vector per bar (chroma for harmony, band energies for timbre,
//! loudness and onset density), a bar-by-bar self-similarity matrix of those vectors, and a
//! novelty curve from a checkerboard kernel slid along its diagonal. Novelty peaks become
//! section boundaries, snapped to phrase starts; sections whose bars resemble an earlier
//! section's get its label.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::BeatMap;
use super::eval::ranks;
use crate::audio::Audio;

/// Bars to a phrase: the unit a figure of the dance fills.
pub const PHRASE_BARS: u32 = 4;
/// The fewest phrases a section spans.
const MIN_SECTION_PHRASES: usize = 2;
/// Half the checkerboard kernel's width, in bars.
const KERNEL_BARS: usize = 8;
/// Sections at least this similar (mean cosine of their bars' features) share a label.
const SAME_LABEL: f32 = 0.5;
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
    /// Groups of [`PHRASE_BARS`] bars (after a shorter first one where the song's phrases begin a
    /// bar or more in), covering every bar.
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
    /// How many bars it spans ([`PHRASE_BARS`], fewer for a lead-in or at the song's end).
    pub bars: u32,
}

/// A part of the song (verse, chorus …) made of whole phrases.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Section {
    /// Its first bar.
    pub first_bar: u32,
    /// How many bars it spans.
    pub bars: u32,
    /// `A`, `B`, …: sections with the same label sound alike (a chorus and its repeats).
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
    let phrases = phrases(bar_count as u32, phrase_offset(&novelty));
    let boundaries = phrase_boundaries(&novelty, &phrases);
    let sections = labelled_sections(&boundaries, bar_count as u32, &similarity);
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

/// Phrases of [`PHRASE_BARS`] bars from bar `offset`, after a shorter first phrase of the
/// `offset` bars before it (a count-in, a pick-up).
fn phrases(bar_count: u32, offset: u32) -> Vec<Phrase> {
    let lead = (offset > 0).then_some(Phrase { first_bar: 0, bars: offset.min(bar_count) });
    let rest = (offset..bar_count)
        .step_by(PHRASE_BARS as usize)
        .map(|first_bar| Phrase { first_bar, bars: PHRASE_BARS.min(bar_count - first_bar) });
    lead.into_iter().chain(rest).collect()
}

/// Where the phrase grid starts, 0 to [`PHRASE_BARS`] − 1 bars in: the offset whose phrase
/// starts carry the most novelty (music changes at phrase starts).
fn phrase_offset(novelty: &[f32]) -> u32 {
    let phrase = PHRASE_BARS as usize;
    let at = |offset: usize| {
        novelty.iter().enumerate().filter(|&(bar, _)| bar > 0 && bar % phrase == offset).map(|(_, v)| v).sum::<f32>()
    };
    (0..phrase).max_by(|&a, &b| at(a).total_cmp(&at(b)).then(b.cmp(&a))).unwrap_or(0) as u32
}

/// Section boundaries: phrase starts where the novelty peaks, at least
/// [`MIN_SECTION_PHRASES`] phrases apart; the first phrase always starts one.
fn phrase_boundaries(novelty: &[f32], phrases: &[Phrase]) -> Vec<u32> {
    if phrases.is_empty() {
        return Vec::new();
    }
    // Each phrase start scored by the novelty peak within a bar of it.
    let score = |p: &Phrase| {
        let at = p.first_bar as usize;
        (at.saturating_sub(1)..=(at + 1).min(novelty.len().saturating_sub(1)))
            .filter_map(|b| novelty.get(b))
            .fold(f32::MIN, |m, &v| m.max(v))
    };
    let scores: Vec<f32> = phrases.iter().map(score).collect();
    let inner = &scores[1.min(scores.len())..];
    let mean = inner.iter().sum::<f32>() / inner.len().max(1) as f32;
    // Above the mean: the phrase starts where the music changes more than it usually does.
    let threshold = mean;
    // Strongest first, keeping those far enough from the ones already kept.
    let mut candidates: Vec<usize> = (1..phrases.len()).filter(|&p| scores[p] > threshold).collect();
    candidates.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let mut kept = vec![0usize];
    // A lead-in shorter than a phrase (a count-in, a pick-up) may be a section of its own.
    let lead_in = (2..PHRASE_BARS).contains(&phrases[0].bars);
    for p in candidates {
        let far =
            kept.iter().all(|&k| k.abs_diff(p) >= MIN_SECTION_PHRASES || (lead_in && k.min(p) == 0 && k.max(p) == 1));
        let room_at_end = phrases.len() - p >= MIN_SECTION_PHRASES;
        if far && room_at_end {
            kept.push(p);
        }
    }
    kept.sort_unstable();
    kept.iter().map(|&p| phrases[p].first_bar).collect()
}

/// Sections between the boundaries, each labelled like the earliest section it resembles.
fn labelled_sections(boundaries: &[u32], bar_count: u32, similarity: &[Vec<f32>]) -> Vec<Section> {
    let mut sections: Vec<Section> = boundaries
        .iter()
        .enumerate()
        .map(|(k, &first_bar)| {
            let end = boundaries.get(k + 1).copied().unwrap_or(bar_count);
            Section { first_bar, bars: end - first_bar, label: String::new() }
        })
        .collect();
    let mut next_label = 0u8;
    for k in 0..sections.len() {
        let best = (0..k)
            .map(|j| (j, block_similarity(&sections[j], &sections[k], similarity)))
            .filter(|&(_, s)| s >= SAME_LABEL)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        sections[k].label = match best {
            Some((j, _)) => sections[j].label.clone(),
            None => {
                let label = char::from(b'A' + next_label % 26).to_string();
                next_label += 1;
                label
            }
        };
    }
    sections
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
        // Measured: F3 0.85 and labels 0.82 on these four (docs/choreography.md has the wider set).
        assert!(f3s.iter().all(|s| s.0 >= 0.6), "{f3s:?}");
        assert!(mean >= 0.75 && mean_labels >= 0.75, "{f3s:?}");
    }
}
