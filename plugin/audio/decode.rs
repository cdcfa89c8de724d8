//! Song decoding: WAV through hound (every integer and float sample format),
//! OGG Vorbis, FLAC and MP3 through kira's pure-Rust symphonia decoders.
//!
//! One decode gives both things the plugin needs: the stereo `StaticSoundData`
//! kira plays and the mono buffer analysis reads.

use std::io::Cursor;
use std::sync::Arc;

use kira::Frame;
use kira::sound::static_sound::{StaticSoundData, StaticSoundSettings};

use super::Audio;

/// The most channels a song may have (7.1 surround is 8; anything far beyond is a broken header).
const MAX_CHANNELS: u16 = 64;
/// Sample rates outside this range are broken headers, not audio.
const SAMPLE_RATES: std::ops::RangeInclusive<u32> = 1_000..=768_000;

/// A decoded song.
#[derive(Clone)]
pub struct DecodedSong {
    /// Mono mix for analysis.
    pub audio: Audio,
    /// What kira plays.
    pub sound: StaticSoundData,
}

/// Why a song could not be decoded. The message names the file.
#[derive(Debug, thiserror::Error)]
#[error("cannot decode song '{file}': {reason}")]
pub struct DecodeError {
    /// The file name given to [`decode_song`].
    pub file: String,
    /// What is wrong with the file, in words (for example "the file is empty").
    pub reason: String,
}

/// Decodes the bytes of a song file. `file` names it in errors and picks the
/// decoder by extension when the bytes do not say (`.wav` → hound, anything
/// else → symphonia's probe).
pub fn decode_song(bytes: &[u8], file: &str) -> Result<DecodedSong, DecodeError> {
    let fail = |reason: String| DecodeError { file: file.to_owned(), reason };
    if bytes.is_empty() {
        return Err(fail("the file is empty".into()));
    }
    let looks_like_wav = bytes.starts_with(b"RIFF") || bytes.starts_with(b"RIFX") || bytes.starts_with(b"RF64");
    let named_wav = file.rsplit('.').next().is_some_and(|ext| ext.eq_ignore_ascii_case("wav"));
    if looks_like_wav || named_wav {
        decode_wav(bytes).map_err(fail)
    } else {
        // symphonia should return errors, but a decoder bug must not take the game down.
        std::panic::catch_unwind(|| decode_compressed(bytes))
            .unwrap_or_else(|_| Err("the decoder failed on malformed data".into()))
            .map_err(fail)
    }
}

fn decode_wav(bytes: &[u8]) -> Result<DecodedSong, String> {
    if !bytes.starts_with(b"RIFF") {
        return Err("not a RIFF/WAVE file (wrong magic bytes)".into());
    }
    let reader = hound::WavReader::new(Cursor::new(bytes)).map_err(|e| format!("invalid WAV header: {e}"))?;
    let spec = reader.spec();
    if spec.channels == 0 || spec.channels > MAX_CHANNELS {
        return Err(format!("unsupported channel count {} (1..={MAX_CHANNELS})", spec.channels));
    }
    if !SAMPLE_RATES.contains(&spec.sample_rate) {
        return Err(format!("unsupported sample rate {} Hz", spec.sample_rate));
    }
    check_sample_format(spec)?;
    let expected = reader.len() as usize;
    let channels = usize::from(spec.channels);
    let packed =
        block_align(bytes).is_some_and(|align| usize::from(align) * 8 == channels * usize::from(spec.bits_per_sample));
    let (audio, frames) = if packed {
        // The usual file: samples stored in as many bytes as they have bits. Read straight from
        // the data chunk, into what kira plays and the mono mix, with no buffer in between.
        let data = &bytes[reader.into_inner().position() as usize..];
        let width = usize::from(spec.bits_per_sample / 8);
        let present = (data.len() / width).min(expected);
        if present < expected {
            return Err(format!("truncated data: {present} of {expected} samples present"));
        }
        let sample = |index: usize| read_sample(&data[index * width..(index + 1) * width], spec);
        from_samples(expected / channels, channels, spec.sample_rate, sample)
    } else {
        // Samples in wider containers (WAVE_FORMAT_EXTENSIBLE): hound knows the layout.
        let interleaved = read_samples(reader, spec)?;
        if interleaved.len() < expected {
            return Err(format!("truncated data: {} of {} samples present", interleaved.len(), expected));
        }
        from_samples(expected / channels, channels, spec.sample_rate, |index| interleaved[index])
    };
    if frames.is_empty() {
        return Err("the file holds no samples".into());
    }
    let sound =
        StaticSoundData { sample_rate: spec.sample_rate, frames, settings: StaticSoundSettings::new(), slice: None };
    Ok(DecodedSong { audio, sound })
}

/// The mono mix and the stereo frames of `length` frames of `channels` channels, sample
/// `index` of the interleaved stream being `sample(index)`.
fn from_samples(
    length: usize,
    channels: usize,
    sample_rate: u32,
    sample: impl Fn(usize) -> f32,
) -> (Audio, Arc<[Frame]>) {
    let frame = |i: usize| match channels {
        1 => Frame { left: sample(i), right: sample(i) },
        2 => Frame { left: sample(2 * i), right: sample(2 * i + 1) },
        // Surround layouts differ between files; a centred mix is the safe stereo image.
        _ => {
            let mono = (0..channels).map(|c| sample(i * channels + c)).sum::<f32>() / channels as f32;
            Frame { left: mono, right: mono }
        }
    };
    // Collected from ranges, so each buffer is allocated once at its final size.
    let frames: Arc<[Frame]> = (0..length).map(frame).collect();
    let samples = frames.iter().map(|f| 0.5 * (f.left + f.right)).collect();
    (Audio::new(samples, sample_rate), frames)
}

/// The sample sizes the decoder reads.
fn check_sample_format(spec: hound::WavSpec) -> Result<(), String> {
    match spec.sample_format {
        hound::SampleFormat::Float if spec.bits_per_sample != 32 => {
            Err(format!("unsupported float sample size {} bits", spec.bits_per_sample))
        }
        hound::SampleFormat::Int if !(8..=32).contains(&spec.bits_per_sample) => {
            Err(format!("unsupported integer sample size {} bits", spec.bits_per_sample))
        }
        _ => Ok(()),
    }
}

/// One little-endian sample as `f32` in -1..=1 (8-bit WAV samples are unsigned).
fn read_sample(bytes: &[u8], spec: hound::WavSpec) -> f32 {
    match (spec.sample_format, bytes.len()) {
        (hound::SampleFormat::Float, _) => {
            let s = f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
            if s.is_finite() { s } else { 0.0 }
        }
        (_, 1) => (f32::from(bytes[0]) - 128.0) / 128.0,
        (_, 2) => f32::from(i16::from_le_bytes([bytes[0], bytes[1]])) / 32768.0,
        (_, 3) => (i32::from_le_bytes([0, bytes[0], bytes[1], bytes[2]]) >> 8) as f32 / 8_388_608.0,
        _ => (f64::from(i32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])) / 2_147_483_648.0) as f32,
    }
}

/// The `fmt ` chunk's block alignment (bytes per frame), walking the RIFF chunks.
fn block_align(bytes: &[u8]) -> Option<u16> {
    let mut at = 12;
    while at + 8 <= bytes.len() {
        let size = u32::from_le_bytes(bytes[at + 4..at + 8].try_into().ok()?) as usize;
        if &bytes[at..at + 4] == b"fmt " {
            return bytes.get(at + 20..at + 22).map(|b| u16::from_le_bytes([b[0], b[1]]));
        }
        at = at.checked_add(8 + size + size % 2)?;
    }
    None
}

/// Reads every sample as `f32` in -1..=1, stopping at the first unreadable one
/// (the caller compares the count with the header to report truncation).
fn read_samples(mut reader: hound::WavReader<Cursor<&[u8]>>, spec: hound::WavSpec) -> Result<Vec<f32>, String> {
    let mut out = Vec::with_capacity(reader.len() as usize);
    match spec.sample_format {
        hound::SampleFormat::Float => {
            out.extend(reader.samples::<f32>().map_while(Result::ok).map(|s| if s.is_finite() { s } else { 0.0 }));
        }
        hound::SampleFormat::Int => {
            let scale = 1.0 / (1u64 << (spec.bits_per_sample - 1)) as f64;
            out.extend(reader.samples::<i32>().map_while(Result::ok).map(|s| (f64::from(s) * scale) as f32));
        }
    }
    Ok(out)
}

fn decode_compressed(bytes: &[u8]) -> Result<DecodedSong, String> {
    let sound = StaticSoundData::from_cursor(Cursor::new(bytes.to_vec())).map_err(|e| e.to_string())?;
    if sound.frames.is_empty() {
        return Err("the file holds no samples".into());
    }
    let samples = sound.frames.iter().map(|f| 0.5 * (f.left + f.right)).collect();
    let audio = Audio::new(samples, sound.sample_rate);
    Ok(DecodedSong { audio, sound })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wav(channels: u16, rate: u32, bits: u16, format: hound::SampleFormat, frames: usize) -> Vec<u8> {
        let spec = hound::WavSpec { channels, sample_rate: rate, bits_per_sample: bits, sample_format: format };
        let mut buf = Cursor::new(Vec::new());
        let mut w = hound::WavWriter::new(&mut buf, spec).unwrap();
        for i in 0..frames {
            for c in 0..channels {
                // A half-scale ramp per channel so each channel's value is known.
                let v = 0.5 * ((i % 100) as f64 / 100.0) * if c % 2 == 0 { 1.0 } else { -1.0 };
                match format {
                    hound::SampleFormat::Float => w.write_sample(v as f32).unwrap(),
                    hound::SampleFormat::Int => {
                        let max = ((1i64 << (bits - 1)) - 1) as f64;
                        let s = (v * max).round() as i64;
                        match bits {
                            8 => w.write_sample(s as i8).unwrap(),
                            16 => w.write_sample(s as i16).unwrap(),
                            _ => w.write_sample(s as i32).unwrap(),
                        }
                    }
                }
            }
        }
        w.finalize().unwrap();
        buf.into_inner()
    }

    #[test]
    fn every_wav_sample_format_decodes_to_the_same_signal() {
        use hound::SampleFormat::{Float, Int};
        for (bits, format) in [(8, Int), (16, Int), (24, Int), (32, Int), (32, Float)] {
            for channels in [1u16, 2, 6] {
                for rate in [8_000, 44_100, 96_000] {
                    let song = decode_song(&wav(channels, rate, bits, format, 1000), "x.wav")
                        .unwrap_or_else(|e| panic!("{bits} bit {format:?} {channels} ch: {e}"));
                    assert_eq!(song.audio.sample_rate, rate);
                    assert_eq!(song.audio.samples.len(), 1000);
                    assert_eq!(song.sound.frames.len(), 1000);
                    assert_eq!(song.sound.sample_rate, rate);
                    let tolerance = 2.0 / f32::from(1u16 << 7);
                    let first = if channels == 1 {
                        0.5 * 0.5
                    } else if channels % 2 == 0 {
                        0.0
                    } else {
                        0.5 * 0.5 / 3.0
                    };
                    assert!((song.audio.samples[50] - first).abs() < tolerance, "{bits} {format:?} {channels}");
                    if channels == 2 {
                        assert!((song.sound.frames[50].left - 0.25).abs() < tolerance);
                        assert!((song.sound.frames[50].right + 0.25).abs() < tolerance);
                    }
                }
            }
        }
    }

    #[test]
    fn samples_in_wider_containers_decode_too() {
        // 24-bit samples stored in 4 bytes (WAVE_FORMAT_EXTENSIBLE), as some recorders write them.
        let spec = hound::WavSpec {
            channels: 2,
            sample_rate: 48_000,
            bits_per_sample: 24,
            sample_format: hound::SampleFormat::Int,
        };
        let mut buf = Cursor::new(Vec::new());
        let mut w =
            hound::WavWriter::new_with_spec_ex(&mut buf, hound::WavSpecEx { spec, bytes_per_sample: 4 }).unwrap();
        for i in 0..1000 {
            w.write_sample(i * 4000).unwrap();
            w.write_sample(-i * 4000).unwrap();
        }
        w.finalize().unwrap();
        let song = decode_song(&buf.into_inner(), "wide.wav").unwrap();
        assert_eq!(song.sound.frames.len(), 1000);
        let expected = 500.0 * 4000.0 / 8_388_608.0;
        assert!((song.sound.frames[500].left - expected).abs() < 1e-6);
        assert!((song.sound.frames[500].right + expected).abs() < 1e-6);
        assert!(song.audio.samples[500].abs() < 1e-6);
    }

    #[test]
    fn compressed_formats_decode_through_symphonia() {
        // Half a second of a 440 Hz sine at half scale, encoded by sox.
        for name in ["tone.ogg", "tone.flac", "tone.mp3"] {
            let path = format!("{}/tests/fixtures/audio/{name}", env!("CARGO_MANIFEST_DIR"));
            let song = decode_song(&std::fs::read(&path).unwrap(), name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(song.audio.sample_rate, 22_050, "{name}");
            let seconds = song.audio.duration();
            assert!((0.49..0.6).contains(&seconds), "{name}: {seconds} s");
            let rms = (song.audio.samples.iter().map(|s| s * s).sum::<f32>() / song.audio.samples.len() as f32).sqrt();
            assert!((0.3..0.4).contains(&rms), "{name}: rms {rms}");
            assert_eq!(song.sound.frames.len(), song.audio.samples.len());
        }
    }

    #[test]
    fn malformed_files_give_clear_errors_naming_the_file() {
        let good = wav(2, 44_100, 16, hound::SampleFormat::Int, 4000);
        let mut absurd_channels = good.clone();
        absurd_channels[22..24].copy_from_slice(&1000u16.to_le_bytes());
        let mut zero_rate = good.clone();
        zero_rate[24..28].copy_from_slice(&0u32.to_le_bytes());
        let mut wrong_magic = good.clone();
        wrong_magic[..4].copy_from_slice(b"RIFX");
        let cases: Vec<(&str, Vec<u8>, &str)> = vec![
            ("empty", vec![], "empty"),
            ("header only", good[..44].to_vec(), "truncated"),
            ("no samples", wav(1, 44_100, 16, hound::SampleFormat::Int, 0), "no samples"),
            ("truncated data", good[..good.len() / 2].to_vec(), "truncated"),
            ("wrong magic", wrong_magic, "magic"),
            ("garbage named wav", b"this is not audio at all".to_vec(), "magic"),
            ("absurd channel count", absurd_channels, "header"),
            ("zero sample rate", zero_rate, "header"),
            ("header cut mid-way", good[..30].to_vec(), "header"),
            ("garbage with no extension", vec![0x55; 5000], ""),
            ("ogg magic then garbage", [b"OggS".as_slice(), &[7u8; 300]].concat(), ""),
        ];
        for (what, bytes, needle) in cases {
            let name = if what.contains("no extension") || what.starts_with("ogg") { "song.ogg" } else { "song.wav" };
            let err = decode_song(&bytes, name).err().unwrap_or_else(|| panic!("{what} decoded"));
            let text = err.to_string();
            assert!(text.contains(name), "{what}: {text}");
            assert!(text.contains(needle), "{what}: {text}");
        }
    }
}
