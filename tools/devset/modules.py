#!/usr/bin/env python3
"""Renders the tracker modules of Debian game packages, with their exact beat grid, for the devset.

    apt-get install openmpt123 libopenmpt0  # and the packages in PACKAGES; numpy from pip
    python3 tools/devset/modules.py [--out DIR] [--check DIR] [--clicks N|NAME,...] [FILE|FOLDER ...]

Every module (.mod .xm .s3m .it .stm ..., whatever libopenmpt reads, gzipped too) in the installed
packages of PACKAGES, or in the files and folders given, and every sub-song of it, is rendered
once (no repeat, at most MAX_SECONDS) with libopenmpt through ctypes at 44.1 kHz mono in
CHUNK-frame reads; after each read libopenmpt is asked for its order and row. A row is taken to
start in the middle of the first chunk after which it is reported: its true start lies in that
chunk, so the error is at most CHUNK/2 = 8 samples (0.18 ms). These row times follow every speed,
tempo, tempo slide, pattern delay, loop and break as played.

Beats: one every R rows, counted within each pattern from its row 0 (patterns start on a bar
line by convention; a pattern entered in its middle by a break still counts from its row 0). R
is the IT/MPTM rows-per-beat highlight (header 0x1E, where the header says it is embedded and it
is sane: a divisor of the usual pattern length, giving 60-200 BPM); else the R of
{2,3,4,6,8,12,16} dividing the usual pattern length whose tempo is closest to 120 BPM on a log
scale (a row lasting the median of two-row spans, halved), itself halved (to 2 rows at least,
210 BPM at most) where an instrument named snare / clap / sd is struck 16 times or more, at least
75 % of them half-way between those beats and at most 10 % on them (a backbeat on 2 and 4: the
rule took two beats for one). Beats per bar: rows per measure / R from the highlight, else 4
when a pattern holds a multiple of 4 beats, 3 when a multiple of 3, else 4; beat 1 is each
pattern's row 0. Beats before the first sound (-50 dBFS) less one beat, and after the last, are
dropped.

Writes into OUT (default dev2/modules in the system's temporary folder), X = package_filestem (+ _sN for sub-song N > 0):
`X.wav` (mono 16-bit 44.1 kHz, peak -1 dBFS, cut 0.5 s after the last sample above -70 dBFS),
`X.beats` (`seconds<TAB>beat-in-bar`), `manifest.tsv` (name, package, format, seconds, median
bpm, R, rows_per_pattern, four_on_floor, split), `checks.tsv` (how each R was chosen and how
the truth checks out) and `skipped.tsv` (what was not used, and why).

Skipped: files libopenmpt does not read, copies of a module (or of a rendering) already taken,
songs under MIN_SECONDS, and songs whose row clock is irregular: more than MAX_JUMPS of their
beats over 8 % off the median of the 9 beats around them, or MAX_WILD beats over 50 % off
(tempo jumping about, speed-1 bursts, fermata rows at speed 31+; a tempo change between steady
stretches costs a beat or two, and swing by alternating speeds keeps every R-row beat equal),
or patterns broken off mid-beat at more than MAX_BROKEN of the beats.

four_on_floor: yes where an instrument named kick / bd / bass drum (the sample's name, for
formats without instruments; both names where there are as many samples as instruments, taken
as instrument k playing sample k) is struck on at least 80 % of the beat rows of the bars it
plays in, no where less, unknown where no instrument has such a name. split: `held` for the
packages in HELD (whole packages, see held_packages), `tune` for the rest.

Checks, in checks.tsv: the share of strikes by kick/snare-named instruments (and by one-pitch,
drum-like ones) on beat rows against half-beat rows, and the row phase most of them fall on
(should be 0); from the audio, the lag (-60..60 ms, 2.5 ms steps) at which the beats meet the
most spectral flux (should be about 0), that flux over the mean, and the flux below 300 Hz on
beats over half-beats. With --clicks, `X.click.wav` in DIR (default dev2/check in the system's temporary folder): the song
with a click on each beat (higher on beat 1), for the first N songs or the ones named.

Never used, kept aside for judging the project: fb-music-high / frozen-bubble-data,
hedgewars-data, supertux-data, extremetuxracer-data, lincity-ng-data, xmoto-data and anything
from LMMS (EXCLUDED: refused even when given by path). Standard library, ctypes and numpy. The
WAVs are large (5 MB a minute, over 2 GB in all): keep OUT out of git.
"""
import ctypes
import gzip
import hashlib
import math
import os
import re
import subprocess
import tempfile
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wavfile import write_mono16  # noqa: E402

RATE = 44100
CHUNK = 16
MAX_SECONDS = 300.0
MIN_SECONDS = 30.0
MAX_JUMPS = 0.04
MAX_WILD = 4
MAX_BROKEN = 0.10
CANDIDATE_R = (2, 3, 4, 6, 8, 12, 16)
OUT = os.path.join(tempfile.gettempdir(), 'dev2', 'modules')
CHECK = os.path.join(tempfile.gettempdir(), 'dev2', 'check')

PACKAGES = [
    'ironseed-data', 'pingus-data', 'tecnoballz-data', 'pekka-kana-2-data', 'heroes-sound-tracks',
    'gl-117-data', 'freedroid-data', 'biniax2-data', 'flobopuyo', 'rafkill-data', 'bomberclone-data',
    'pachi-data', 'madbomber-data', 'circuslinux-data', 'gemdropx', 'vodovod', 'tuxtype-data',
    'tuxmath-data', 'ri-li-data', 'penguin-command', 'njam-data', 'armagetronad', 'solarwolf',
    'dodgindiamond2', 'bugsquish', 'vectoroids', 'tomatoes-data', 'redeclipse-data', 'pathogen',
    'open-invaders-data', 'monsterz-data', 'gweled', 'gltron', 'cuyo-data', 'criticalmass-data',
    'ceferino-data', 'ballz-data', 'black-box', 'clanlib-doc', 'sludge-doc',
]
# Whole packages held out, by the rule of held_packages (SHA-1 order, a third of the songs: 64 of
# 189), fixed here so that the split does not move when songs come or go.
HELD = ['bomberclone-data', 'ceferino-data', 'dodgindiamond2', 'flobopuyo', 'freedroid-data', 'gemdropx',
        'gl-117-data', 'gweled', 'heroes-sound-tracks', 'madbomber-data', 'monsterz-data', 'open-invaders-data',
        'pachi-data', 'tomatoes-data', 'vectoroids', 'vodovod']
EXCLUDED = re.compile(r'fb-music|frozen-bubble|hedgewars|supertux|extremetuxracer|lincity|xmoto|lmms',
                      re.I)

KICK = re.compile(r'kick|bass\s*-?\s*drum|bassdr|bdrum|(?<![a-z])bd(?![a-z])', re.I)
# Kick and snare like drums, the ones that mark beats (hi-hats and cymbals often play off-beats).
SNARE = re.compile(r'snare|clap|(?<![a-z])(sd|sn)(?![a-z])', re.I)
DRUM = re.compile(r'kick|drum|bassdr|bdrum|snare|clap|(?<![a-z])(bd|sd|sn)(?![a-z])', re.I)


# ---------------------------------------------------------------- libopenmpt through ctypes

class Openmpt:
    """The few libopenmpt calls used, typed."""

    def __init__(self):
        lib = ctypes.CDLL('libopenmpt.so.0')
        p, i32, c = ctypes.c_void_p, ctypes.c_int32, ctypes.c_char_p

        def f(name, res, *args):
            fn = getattr(lib, 'openmpt_' + name)
            fn.restype, fn.argtypes = res, list(args)
            return fn
        self.create = f('module_create_from_memory2', p, c, ctypes.c_size_t, p, p, p, p,
                        ctypes.POINTER(ctypes.c_int), ctypes.POINTER(c), p)
        self.destroy = f('module_destroy', None, p)
        self.free_string = f('free_string', None, p)
        self.read = f('module_read_float_mono', ctypes.c_size_t, p, i32, ctypes.c_size_t, p)
        self.set_repeat_count = f('module_set_repeat_count', ctypes.c_int, p, i32)
        self.select_subsong = f('module_select_subsong', ctypes.c_int, p, i32)
        self.ctl_set_text = f('module_ctl_set_text', ctypes.c_int, p, c, c)
        self.duration = f('module_get_duration_seconds', ctypes.c_double, p)
        self._metadata = f('module_get_metadata', p, p, c)
        self._instrument_name = f('module_get_instrument_name', p, p, i32)
        self._sample_name = f('module_get_sample_name', p, p, i32)
        self.cell = f('module_get_pattern_row_channel_command', ctypes.c_uint8, p, i32, i32, i32, ctypes.c_int)
        self.pattern_rows = f('module_get_pattern_num_rows', i32, p, i32)
        for name in ('current_order', 'current_pattern', 'current_row', 'current_speed', 'current_tempo',
                     'num_subsongs', 'num_channels', 'num_instruments', 'num_samples', 'num_patterns'):
            setattr(self, name, f('module_get_' + name, i32, p))
        ext = f('get_supported_extensions', p)()
        self.extensions = set(self._string(ext).split(';'))

    def _string(self, ptr):
        if not ptr:
            return ''
        text = ctypes.string_at(ptr).decode('latin-1')
        self.free_string(ptr)
        return text

    def load(self, data):
        error, message = ctypes.c_int(0), ctypes.c_char_p()
        mod = self.create(data, len(data), None, None, None, None, ctypes.byref(error), ctypes.byref(message), None)
        return mod or None

    def metadata(self, mod, key):
        return self._string(self._metadata(mod, key.encode()))

    def names(self, mod):
        """(names, kind): the name of each number the instrument column of a cell holds, and
        'sample' (formats without instruments), 'instrument', or 'instrument+sample' where
        there are as many samples as instruments: then instrument k is taken to play sample k
        (how an XM or IT with one sample an instrument is laid out) and its name is both."""
        samples = [self._string(self._sample_name(mod, k)) for k in range(self.num_samples(mod))]
        n = self.num_instruments(mod)
        if n == 0:
            return samples, 'sample'
        names = [self._string(self._instrument_name(mod, k)) for k in range(n)]
        if len(samples) == n:
            return [f'{a} / {b}' for a, b in zip(names, samples)], 'instrument+sample'
        return names, 'instrument'


def render(mpt, mod, subsong):
    """(mono float32 audio, rows): one play of the sub-song, capped at MAX_SECONDS.
    rows: (start sample, order, pattern, row, speed, tempo) of each row as it is played."""
    mpt.select_subsong(mod, subsong)
    mpt.set_repeat_count(mod, 0)
    mpt.ctl_set_text(mod, b'play.at_end', b'stop')
    cap = int(MAX_SECONDS * RATE)
    audio = np.zeros(cap + CHUNK, dtype=np.float32)
    base = audio.ctypes.data
    read, order, row = mpt.read, mpt.current_order, mpt.current_row
    pos, last, rows = 0, None, []
    while pos < cap:
        n = read(mod, RATE, CHUNK, base + 4 * pos)
        if n == 0:
            break
        key = (order(mod), row(mod))
        if key != last:
            # The row began inside this chunk: take its middle (error <= CHUNK/2 samples).
            start = 0 if not rows else pos + CHUNK // 2
            rows.append((start, key[0], mpt.current_pattern(mod), key[1], mpt.current_speed(mod),
                         mpt.current_tempo(mod)))
            last = key
        pos += n
        if n < CHUNK:
            break
    # At the song end libopenmpt reports the start position again: drop rows of the last chunks.
    rows = [r for r in rows if r[0] < pos - 2 * CHUNK]
    return audio[:pos].copy(), rows


# ---------------------------------------------------------------- truth

def it_highlight(data):
    """(rows per beat, rows per measure) embedded in an IT/MPTM header, or None."""
    if len(data) < 0x30 or data[:4] != b'IMPM':
        return None
    minor, major = data[0x1E], data[0x1F]
    special = data[0x2E] | data[0x2F] << 8
    if not special & 4 or not minor or not major:
        return None
    return minor, major


def usual_length(mpt, mod, rows):
    """The pattern length most rows are played in."""
    counts = {}
    for r in rows:
        n = mpt.pattern_rows(mod, r[2])
        counts[n] = counts.get(n, 0) + 1
    return max(counts, key=lambda n: (counts[n], n))


def row_seconds(rows):
    """Typical duration of a row, in seconds: the median span of two consecutive rows, halved
    (two rows, so that swing by alternating speeds counts both; a median, so that a fermata row
    at speed 255 or a burst at speed 1 does not)."""
    starts = np.array([r[0] for r in rows], dtype=float)
    return float(np.median(starts[2:] - starts[:-2])) / 2 / RATE


def choose_r(data, length, row_s):
    """(R, beats per bar, how chosen, the runner-up's bpm or None, its log distance margin)."""
    def bpm(r):
        return 60.0 / (r * row_s)
    hl = it_highlight(data)
    if hl and length % hl[0] == 0 and 60 <= bpm(hl[0]) <= 200:
        r, major = hl
        bpb = major // r if major % r == 0 and 2 <= major // r <= 8 else 4
        return r, bpb, f'highlight {hl[0]}/{hl[1]}', None, None
    options = [r for r in CANDIDATE_R if length % r == 0] or list(CANDIDATE_R)
    options.sort(key=lambda r: abs(math.log(bpm(r) / 120.0)))
    r = options[0]
    alt = options[1] if len(options) > 1 else None
    margin = (abs(math.log(bpm(alt) / 120)) - abs(math.log(bpm(r) / 120))) if alt else None
    n = length // r if length % r == 0 else 0
    bpb = 4 if n % 4 == 0 else 3 if n % 3 == 0 else 4
    how = 'tempo' + (f' (highlight {hl[0]}/{hl[1]} not sane)' if hl else '')
    return r, bpb, how, (bpm(alt) if alt else None), margin


def beat_rows(rows, r, bpb):
    """(index into rows, beat in bar) of every row that is a beat."""
    return [(k, (row[3] // r) % bpb + 1) for k, row in enumerate(rows) if row[3] % r == 0]


def clock_faults(rows, beats, r):
    """(share of unsteady beats: intervals over 8 % off the median of the 9 around them, as
    speed-1 bursts, fermata rows and tempo jumping about make; how many of them are wild, over
    50 % off, a fermata or a burst; share of beats not R played rows
    after the one before: patterns broken off mid-beat). A tempo change between two steady
    stretches costs a beat or two; swing by alternating speeds costs none."""
    spans, broken = [], 0
    for (a, _), (b, _) in zip(beats, beats[1:]):
        spans.append(rows[b][0] - rows[a][0])
        broken += b - a != r
    spans = np.array(spans, dtype=float)
    unsteady = wild = 0
    for k, d in enumerate(spans):
        off = abs(math.log(d / np.median(spans[max(0, k - 4):k + 5])))
        unsteady += off > math.log(1.08)
        wild += off > math.log(1.5)
    n = max(1, len(spans))
    return unsteady / n, wild, broken / n


def audible_span(audio, threshold_db=-50.0, frame=441):
    """(first, last) second where the normalised audio is above threshold_db, in 10 ms frames."""
    n = len(audio) // frame
    peaks = np.abs(audio[:n * frame]).reshape(n, frame).max(axis=1)
    loud = np.nonzero(peaks > 10 ** (threshold_db / 20))[0]
    if not len(loud):
        return None
    return loud[0] * frame / RATE, (loud[-1] + 1) * frame / RATE


# ---------------------------------------------------------------- pattern data

def triggers(mpt, mod, rows):
    """For each played row, the set of (instrument number (1-based), note) struck on it.
    A note without an instrument number uses the channel's last one, as trackers do."""
    channels = mpt.num_channels(mod)
    last = [0] * channels
    cache = {}
    out = []
    for _, _, pattern, row, _, _ in rows:
        key = (pattern, row)
        if key not in cache:
            cells = []
            for ch in range(channels):
                note = mpt.cell(mod, pattern, row, ch, 0)
                ins = mpt.cell(mod, pattern, row, ch, 1)
                if note or ins:
                    cells.append((ch, note, ins))
            cache[key] = cells
        hit = set()
        for ch, note, ins in cache[key]:
            if ins:
                last[ch] = ins
            if 1 <= note <= 120 and last[ch]:
                hit.add((last[ch], note))
        out.append(hit)
    return out


def struck(hits, which):
    """How many of the (instrument, note) strikes of one row are by instruments in `which`."""
    return sum(1 for ins, _ in hits if ins in which)


def one_pitch(hits, least=24, share=0.9):
    """Instruments struck at least `least` times, `share` of them on one note: drum-like (a
    tracker plays a drum sample at one pitch), found without the names."""
    notes = {}
    for row in hits:
        for ins, note in row:
            notes.setdefault(ins, {}).setdefault(note, 0)
            notes[ins][note] += 1
    return {ins for ins, n in notes.items()
            if sum(n.values()) >= least and max(n.values()) >= share * sum(n.values())}


def four_on_floor(rows, hits, kicks, r, bpb):
    """('yes'|'no'|'unknown', share of beat rows with a kick in the bars where the kick plays)."""
    if not kicks:
        return 'unknown', None
    bars, instance, prev = {}, 0, None
    for k, row in enumerate(rows):
        if prev is not None and (row[1] != prev[1] or row[3] <= prev[3]):
            instance += 1
        prev = row
        bar = bars.setdefault((instance, row[3] // (r * bpb)), [False, 0, 0])
        kicked = struck(hits[k], kicks) > 0
        bar[0] |= kicked
        if row[3] % r == 0:
            bar[1] += 1
            bar[2] += kicked
    playing = [b for b in bars.values() if b[0]]
    if not playing:
        return 'unknown', None
    share = sum(b[2] for b in playing) / max(1, sum(b[1] for b in playing))
    return ('yes' if share >= 0.8 else 'no'), share


def onset_phases(rows, hits, which, r):
    """Strikes of instruments in `which` (all when None) counted by row % R."""
    counts = [0] * r
    for k, row in enumerate(rows):
        counts[row[3] % r] += len(hits[k]) if which is None else struck(hits[k], which)
    return counts


def spectral_flux(audio, hop, size, top=None):
    """Half-wave rectified rise of the log magnitude spectrum (bins below `top`), a frame a hop."""
    window = np.hanning(size).astype(np.float32)
    frames = max(0, 1 + (len(audio) - size) // hop)
    flux = np.zeros(frames, dtype=np.float32)
    prev = None
    for a in range(0, frames, 4096):
        idx = np.arange(a, min(frames, a + 4096))[:, None] * hop + np.arange(size)[None, :]
        mag = np.log1p(1000 * np.abs(np.fft.rfft(audio[idx] * window, axis=1)))[:, :top]
        diff = np.diff(np.vstack([mag[:1] if prev is None else prev, mag]), axis=0)
        flux[a:a + len(mag)] = np.maximum(diff, 0).sum(axis=1)
        prev = mag[-1:]
    return flux


def audio_check(audio, beats):
    """(lag, peak, ratio) from the audio itself: the lag in -60..+60 ms (2.5 ms frames) at
    which the beat times meet the most spectral flux, which should be about 0; the flux there
    over the song's mean flux; and the flux below 300 Hz (kicks, basses, toms, rather than the
    hi-hats that often play the off-beats) on the beats over half-way between them."""
    times = np.array([t for t, _ in beats])

    def at(flux, hop, size, ts):
        k = np.round((ts - size / 2 / RATE) * RATE / hop).astype(int)
        k = k[(k >= 0) & (k < len(flux))]
        return float(flux[k].mean()) if len(k) else 0.0
    fine = spectral_flux(audio, 110, 512)
    if len(fine) < 64 or not fine.mean():
        return None, None, None
    lags = np.arange(-60, 61, 2.5)
    strength = [at(fine, 110, 512, times + lag / 1000) for lag in lags]
    best = int(np.argmax(strength))
    low = spectral_flux(audio, 220, 1024, int(300 * 1024 / RATE) + 1)
    half = at(low, 220, 1024, (times[1:] + times[:-1]) / 2)
    ratio = at(low, 220, 1024, times) / half if half else None
    return float(lags[best]), strength[best] / float(fine.mean()), ratio


# ---------------------------------------------------------------- files

def package_files(package, extensions):
    try:
        listing = subprocess.run(['dpkg', '-L', package], capture_output=True, text=True, check=True).stdout
    except subprocess.CalledProcessError:
        return []
    return sorted(p for p in listing.split('\n') if os.path.isfile(p) and is_module_name(p, extensions))


def is_module_name(path, extensions):
    name = path.lower()
    if name.endswith('.gz'):
        name = name[:-3]
    return os.path.splitext(name)[1][1:] in extensions


def sources(args, extensions):
    """(package or folder name, path) of each module file to try."""
    if not args:
        for package in PACKAGES:
            for path in package_files(package, extensions):
                yield package, path
        return
    for arg in args:
        if os.path.isdir(arg):
            for top, _, files in sorted(os.walk(arg)):
                for f in sorted(files):
                    if is_module_name(f, extensions):
                        yield owner(os.path.join(top, f)), os.path.join(top, f)
        else:
            yield owner(arg), arg


def owner(path):
    """The Debian package a file comes from, else its folder's name."""
    got = subprocess.run(['dpkg', '-S', os.path.abspath(path)], capture_output=True, text=True)
    if got.returncode == 0 and ':' in got.stdout:
        return got.stdout.split(':')[0].split(',')[0].strip()
    return os.path.basename(os.path.dirname(os.path.abspath(path)))


def write_clicks(path, audio, beats):
    mix = audio * 0.7
    t = np.arange(int(0.03 * RATE)) / RATE
    for seconds, in_bar in beats:
        click = 0.5 * np.sin(2 * np.pi * (1760 if in_bar == 1 else 880) * t) * np.exp(-t / 0.008)
        a = int(round(seconds * RATE))
        b = min(len(mix), a + len(click))
        if a < b:
            mix[a:b] += click[:b - a]
    write_mono16(path, mix / max(1.0, float(np.abs(mix).max()) / 0.95), RATE)


def safe(text):
    return re.sub(r'[^A-Za-z0-9._-]+', '_', text).strip('_')


def split_of(package):
    return 'held' if package in HELD else 'tune'


def held_packages(songs_per_package, most=0.36):
    """The rule HELD was made with: packages in the order of the SHA-1 of their names, each one
    taken that keeps the held songs at most `most` of all, until they are a third."""
    total, held, n = sum(songs_per_package.values()), [], 0
    for package in sorted(songs_per_package, key=lambda p: hashlib.sha1(p.encode()).hexdigest()):
        if n >= total / 3:
            break
        if n + songs_per_package[package] <= most * total:
            held.append(package)
            n += songs_per_package[package]
    return sorted(held)


# ---------------------------------------------------------------- main

def song(mpt, mod, data, subsong):
    """Everything about one sub-song, or a reason to skip it (str)."""
    audio, rows = render(mpt, mod, subsong)
    seconds = len(audio) / RATE
    if seconds < MIN_SECONDS:
        return f'shorter than {MIN_SECONDS:.0f} s ({seconds:.1f} s)'
    if len(rows) < 16:
        return 'fewer than 16 rows'
    peak = float(np.abs(audio).max())
    if peak <= 0:
        return 'silent'
    audio *= 10 ** (-1 / 20) / peak
    span = audible_span(audio)
    if not span:
        return 'silent'
    length = usual_length(mpt, mod, rows)
    row_s = row_seconds(rows)
    hits = triggers(mpt, mod, rows)
    names, kind = mpt.names(mod)
    kicks = {k + 1 for k, name in enumerate(names) if KICK.search(name)}
    snares = {k + 1 for k, name in enumerate(names) if SNARE.search(name)}
    drums = {k + 1 for k, name in enumerate(names) if DRUM.search(name)}
    r, bpb, how, alt_bpm, margin = choose_r(data, length, row_s)
    if (how.startswith('tempo') and snares and r % 2 == 0 and r >= 4 and length % (r // 2) == 0
            and 60.0 / (r // 2 * row_s) <= 210):
        # Backbeat: a snare struck mostly half-way between the beats says the beat is R/2 rows
        # (snare on beats 2 and 4), where the 120-BPM rule had taken 2 beats for one.
        for snare in sorted(snares):
            phases = onset_phases(rows, hits, {snare}, r)
            if sum(phases) >= 16 and phases[r // 2] >= 0.75 * sum(phases) and phases[0] <= 0.1 * sum(phases):
                alt_bpm, margin = 60.0 / (r * row_s), None
                r //= 2
                n = length // r
                bpb = 4 if n % 4 == 0 else 3 if n % 3 == 0 else 4
                how = f'backbeat ({names[snare - 1].strip()} half-way between the beats of R={2 * r})'
                break
    beats = beat_rows(rows, r, bpb)
    jumps, wild, broken = clock_faults(rows, beats, r)
    speeds = sorted({row[4] for row in rows})
    if jumps > MAX_JUMPS or wild >= MAX_WILD:
        return (f'irregular row clock: {jumps:.1%} of beats unsteady, {wild} over 50 % off'
                f' (speeds {",".join(map(str, speeds))})')
    if broken > MAX_BROKEN:
        return f'patterns broken mid-beat at {broken:.0%} of beats (R={r}, length {length})'
    times = [(rows[k][0] / RATE, in_bar) for k, in_bar in beats]
    period = r * row_s
    times = [(t, b) for t, b in times if span[0] - period <= t <= span[1]]
    if len(times) < 8:
        return 'fewer than 8 beats where it sounds'
    # Trailing silence: cut 0.5 s after the last sample above -70 dBFS.
    loud = np.nonzero(np.abs(audio) > 10 ** (-70 / 20))[0]
    audio = audio[:min(len(audio), int(loud[-1]) + RATE // 2)]
    intervals = np.diff([t for t, _ in times])
    bpm = 60.0 / float(np.median(intervals))
    pitched = one_pitch(hits)
    floor, floor_share = four_on_floor(rows, hits, kicks, r, bpb)
    phases_drum = onset_phases(rows, hits, drums, r) if drums else None
    phases_one = onset_phases(rows, hits, pitched, r) if pitched else None
    phases_all = onset_phases(rows, hits, None, r)
    lag, peak, flux_ratio = audio_check(audio, times)
    return dict(lag=lag, peak=peak, flux_ratio=flux_ratio, audio=audio, beats=times, seconds=len(audio) / RATE,
                bpm=bpm, r=r, bpb=bpb, how=how, alt_bpm=alt_bpm, margin=margin, length=length, jumps=jumps,
                wild=wild, broken=broken, speeds=speeds,
                tempos=sorted({row[5] for row in rows}), floor=floor, floor_share=floor_share,
                kick_names=[names[k - 1] for k in sorted(kicks)], kind=kind,
                phases_drum=phases_drum, phases_one=phases_one, phases_all=phases_all,
                capped=seconds >= MAX_SECONDS - 1)


def phase_text(counts, r):
    if not counts or not sum(counts):
        return '-', '-', '-'
    on = counts[0] / sum(counts)
    half = counts[r // 2] / sum(counts) if r % 2 == 0 else float('nan')
    return f'{on:.2f}', f'{half:.2f}', str(int(np.argmax(counts)))


def main(argv):
    out, check, clicks, args = OUT, CHECK, 0, []
    argv = list(argv)
    while argv:
        a = argv.pop(0)
        if a == '--out' and argv:
            out = argv.pop(0)
        elif a == '--check' and argv:
            check = argv.pop(0)
        elif a == '--clicks' and argv:
            clicks = argv.pop(0)
            clicks = int(clicks) if clicks.isdigit() else set(clicks.split(','))
        elif a in ('-h', '--help'):
            raise SystemExit(__doc__)
        else:
            args.append(a)
    os.makedirs(out, exist_ok=True)
    if clicks:
        os.makedirs(check, exist_ok=True)
    mpt = Openmpt()
    seen, taken_audio, names = {}, {}, set()
    manifest, checks, skipped = [], [], []
    for package, path in sources(args, mpt.extensions):
        if EXCLUDED.search(package) or EXCLUDED.search(path):
            skipped.append((package, path, '-', 'excluded: kept aside for judging'))
            continue
        data = open(path, 'rb').read()
        if path.lower().endswith('.gz'):
            data = gzip.decompress(data)
        digest = hashlib.sha1(data).hexdigest()
        if digest in seen:
            skipped.append((package, path, '-', f'same file as {seen[digest]}'))
            continue
        seen[digest] = path
        mod = mpt.load(data)
        if not mod:
            skipped.append((package, path, '-', 'libopenmpt cannot read it (not a module)'))
            continue
        try:
            fmt = mpt.metadata(mod, 'type')
            stem = os.path.splitext(os.path.basename(path[:-3] if path.lower().endswith('.gz') else path))[0]
            if safe(f'{package}_{stem}') in names:
                stem = os.path.basename(os.path.dirname(path)) + '_' + stem
            for subsong in range(max(1, mpt.num_subsongs(mod))):
                name = safe(f'{package}_{stem}' + (f'_s{subsong}' if subsong else ''))
                if name in names:
                    name = safe(f'{package}_{stem}_{fmt}' + (f'_s{subsong}' if subsong else ''))
                got = song(mpt, mod, data, subsong)
                if isinstance(got, str):
                    skipped.append((package, path, subsong, got))
                    print(f'{name}: {got}, skipped', flush=True)
                    continue
                pcm_digest = hashlib.sha1(np.round(got['audio'] * 32767).astype('<i2').tobytes()).hexdigest()
                if pcm_digest in taken_audio:
                    skipped.append((package, path, subsong, f'same audio as {taken_audio[pcm_digest]}'))
                    continue
                taken_audio[pcm_digest] = name
                names.add(name)
                write_mono16(os.path.join(out, name + '.wav'), got['audio'], RATE)
                with open(os.path.join(out, name + '.beats'), 'w') as f:
                    for seconds, in_bar in got['beats']:
                        f.write(f'{seconds:.6f}\t{in_bar}\n')
                if (name in clicks) if isinstance(clicks, set) else len(manifest) < clicks:
                    write_clicks(os.path.join(check, name + '.click.wav'), got['audio'], got['beats'])
                manifest.append((name, package, fmt, f"{got['seconds']:.1f}", f"{got['bpm']:.1f}", got['r'],
                                 got['length'], got['floor'], split_of(package)))
                drum_on, drum_half, drum_phase = phase_text(got['phases_drum'], got['r'])
                all_on, all_half, all_phase = phase_text(got['phases_all'], got['r'])
                one_on, one_half, one_phase = phase_text(got['phases_one'], got['r'])
                checks.append((name, path, subsong, got['how'], got['bpb'],
                               f"{got['alt_bpm']:.1f}" if got['alt_bpm'] else '-',
                               f"{got['margin']:.2f}" if got['margin'] is not None else '-',
                               f"{got['jumps']:.3f}", got['wild'], f"{got['broken']:.3f}",
                               ','.join(map(str, got['speeds'])), ','.join(map(str, got['tempos'])),
                               '|'.join(got['kick_names']) or '-',
                               f"{got['floor_share']:.2f}" if got['floor_share'] is not None else '-',
                               got['kind'],
                               drum_on, drum_half, drum_phase, one_on, one_half, one_phase, all_on, all_half, all_phase,
                               'yes' if got['capped'] else 'no',
                               f"{got['lag']:+.1f}" if got['lag'] is not None else '-',
                               f"{got['peak']:.2f}" if got['peak'] else '-',
                               f"{got['flux_ratio']:.2f}" if got['flux_ratio'] else '-'))
                print(f"{name}\t{fmt}\t{got['seconds']:.0f}s\t{got['bpm']:.1f} bpm\tR={got['r']} ({got['how']})"
                      f"\tfloor={got['floor']}", flush=True)
        finally:
            mpt.destroy(mod)
    with open(os.path.join(out, 'manifest.tsv'), 'w') as f:
        f.write('name\tpackage\tformat\tseconds\tbpm\tR\trows_per_pattern\tfour_on_floor\tsplit\n')
        for row in manifest:
            f.write('\t'.join(map(str, row)) + '\n')
    with open(os.path.join(out, 'checks.tsv'), 'w') as f:
        f.write('name\tpath\tsubsong\tR_from\tbeats_per_bar\trunner_up_bpm\tlog_margin\tunsteady_share\twild_beats'
                '\tbroken_share\tspeeds\ttempos\tkick_names\tkick_beat_share\tnames_of'
                '\tdrum_onbeat\tdrum_halfbeat\tdrum_top_phase\tonepitch_onbeat\tonepitch_halfbeat\tonepitch_top_phase\tall_onbeat\tall_halfbeat\tall_top_phase\tcapped\taudio_lag_ms\taudio_flux_peak\tlow_flux_on_over_half\n')
        for row in checks:
            f.write('\t'.join(map(str, row)) + '\n')
    with open(os.path.join(out, 'skipped.tsv'), 'w') as f:
        f.write('package\tpath\tsubsong\treason\n')
        for row in skipped:
            f.write('\t'.join(map(str, row)) + '\n')
    per = {}
    for row in manifest:
        per[row[1]] = per.get(row[1], 0) + 1
    drummed = [(float(c[15]), float(c[16])) for c in checks if c[15] != '-' and c[16] not in ('-', 'nan')]
    print(f'kick/snare-named strikes on beat rows more than half-way rows in'
          f' {sum(on > half for on, half in drummed)} of {len(drummed)} songs that name them')
    print(f'{len(manifest)} songs, {sum(float(r[3]) for r in manifest) / 60:.1f} min, {len(skipped)} skipped;'
          f' held by the sha1 rule: {held_packages(per)}')


if __name__ == '__main__':
    main(sys.argv[1:])
