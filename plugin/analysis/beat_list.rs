//! The plain-text beat list: one beat per line, time in seconds, optionally a
//! tab and the beat's number in its bar (1 = downbeat). This is the format
//! madmom and mir_eval read and write (`.beats` files).

/// One line of a beat list.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ListedBeat {
    /// When the beat falls, seconds from the start of the song.
    pub time: f64,
    /// Position in the bar, 1 = downbeat, when the file gives it.
    pub in_bar: Option<u8>,
}

/// Writes beats as text, one per line.
pub fn format_beat_list(beats: impl IntoIterator<Item = ListedBeat>) -> String {
    let mut out = String::new();
    for beat in beats {
        match beat.in_bar {
            Some(n) => out.push_str(&format!("{:.6}\t{n}\n", beat.time)),
            None => out.push_str(&format!("{:.6}\n", beat.time)),
        }
    }
    out
}

/// Reads a beat list. Blank lines and lines starting with `#` are skipped;
/// columns may be separated by tabs or spaces. The error names the line.
pub fn parse_beat_list(text: &str) -> Result<Vec<ListedBeat>, String> {
    let mut beats = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut columns = line.split_whitespace();
        let bad = |what: &str| format!("line {}: {what}: '{line}'", number + 1);
        let time: f64 = columns.next().and_then(|c| c.parse().ok()).ok_or_else(|| bad("expected a time in seconds"))?;
        if !time.is_finite() {
            return Err(bad("time is not a finite number"));
        }
        let in_bar = match columns.next() {
            None => None,
            Some(c) => Some(
                c.parse::<f64>()
                    .ok()
                    .filter(|v| *v >= 1.0 && *v < 256.0)
                    .ok_or_else(|| bad("expected a beat number in the bar (1 = downbeat)"))? as u8,
            ),
        };
        beats.push(ListedBeat { time, in_bar });
    }
    Ok(beats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let beats = vec![ListedBeat { time: 0.5, in_bar: Some(1) }, ListedBeat { time: 1.0, in_bar: Some(2) }];
        let text = format_beat_list(beats.clone());
        assert_eq!(text, "0.500000\t1\n1.000000\t2\n");
        assert_eq!(parse_beat_list(&text).unwrap(), beats);
        let plain = parse_beat_list("# comment\n0.25\n\n 1.5  3.0\n").unwrap();
        assert_eq!(plain, vec![ListedBeat { time: 0.25, in_bar: None }, ListedBeat { time: 1.5, in_bar: Some(3) }]);
        assert!(parse_beat_list("0.5\nabc\n").unwrap_err().starts_with("line 2"));
        assert!(parse_beat_list("0.5\t0\n").is_err());
        assert!(parse_beat_list("NaN\n").is_err());
    }
}
