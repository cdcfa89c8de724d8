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
    let expected = reader.len() as usize;
    let interleaved = read_samples(reader, spec)?;
    if interleaved.len() < expected {
        return Err(format!("truncated data: {} of {} samples present", interleaved.len(), expected));
    }
    if interleaved.is_empty() {
        return Err("the file holds no samples".into());
    }
    let channels = usize::from(spec.channels);
    let audio = Audio::from_interleaved(&interleaved, channels, spec.sample_rate);
    let frames: Arc<[Frame]> = match channels {
        1 => audio.samples.iter().map(|&s| Frame { left: s, right: s }).collect(),
        2 => interleaved.chunks_exact(2).map(|f| Frame { left: f[0], right: f[1] }).collect(),
        // Surround layouts differ between files; a centred mix is the safe stereo image.
        _ => audio.samples.iter().map(|&s| Frame { left: s, right: s }).collect(),
    };
    let sound =
        StaticSoundData { sample_rate: spec.sample_rate, frames, settings: StaticSoundSettings::new(), slice: None };
    Ok(DecodedSong { audio, sound })
}

/// Reads every sample as `f32` in -1..=1, stopping at the first unreadable one
/// (the caller compares the count with the header to report truncation).
fn read_samples(mut reader: hound::WavReader<Cursor<&[u8]>>, spec: hound::WavSpec) -> Result<Vec<f32>, String> {
    let mut out = Vec::with_capacity(reader.len() as usize);
    match spec.sample_format {
        hound::SampleFormat::Float => {
            if spec.bits_per_sample != 32 {
                return Err(format!("unsupported float sample size {} bits", spec.bits_per_sample));
            }
            out.extend(reader.samples::<f32>().map_while(Result::ok).map(|s| if s.is_finite() { s } else { 0.0 }));
        }
        hound::SampleFormat::Int => {
            if !(8..=32).contains(&spec.bits_per_sample) {
                return Err(format!("unsupported integer sample size {} bits", spec.bits_per_sample));
            }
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
