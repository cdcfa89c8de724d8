#!/usr/bin/env python3
"""Synthesises a beat-tracking development set: songs in many styles with exact beat grids.

    pip install numpy
    python3 tools/devset/grooves.py OUT_DIR [--count-per-style N] [--seed-base S] [--styles a,b]
    python3 tools/devset/grooves.py OUT_DIR                      # 141 songs, about 3.5 hours

Writes `X.wav` (mono, 16-bit, mostly 44.1 kHz, some 48 kHz and 22.05 kHz, peak -1 dBFS) and
`X.beats` (one beat per line: seconds TAB beat-in-bar, 1 = downbeat) for every song, and
`manifest.tsv` (a header, then name, style, bpm, seconds, electronic_44 yes/no, split, meter,
sample rate). Song `STYLE_SEED` is made from its style and seed alone (seeds S .. S+N-1; the
electronic 4/4 dance styles get round(1.5 N) seeds, so they are about 35 % of the set): adding
seeds or styles never changes a song already made. split = held where seed % 4 == 3, tune
otherwise. Default N = 7, S = 1: 141 songs, 36 of them held. --styles renders only those
styles and updates their rows of an existing manifest. numpy plus the standard library; about
4 s of rendering per song on one core (9 minutes for the default set).

Why: the beat tracker was tuned on General-MIDI renders and lands on the off-beat in
electronic dance music, where the off-beat bass, the open hi-hat and the side-chain pump put
more energy between the beats than on them. Real recordings have no exact truth; these songs
do: the beat is the quarter-note grid every note was placed on (the dotted quarter in 6/8), at
one constant tempo, listed from the first sound to the last sounding onset (the final hit).
Notes are placed on the grid with swing and a humanising jitter (a normal deviate clipped at
2.5 sd; sd 0-1.5 ms in the electronic styles, 2-6 ms in the played ones, 3-7 ms orchestral); a
laid-back snare and rim (boom-bap, reggae: up to 12 ms late) is the only part placed off the
grid on purpose. Beat 1 of the first bar is left out when the song starts after it (a pushed
chord, an off-beat hat). The timbres are synthesised
(oscillators with envelopes, FFT filters, noise drums, a feedback delay and a convolution
reverb) with every parameter drawn per song, so that no constant can be tuned to one sound:
kick pitch, sweep and decay, bass waveform, octave and cutoff, hat brightness and length,
mix gains, swing, form, key, tempo within the style's range, sample rate.

The styles, each with its groove (`STYLES`):
  house (120-128): four-on-the-floor kick, clap on 2 and 4, open hat on every off-beat,
    off-beat or rolling bass, side-chained pad (pumping), chord stabs.
  techno (125-140): kick every beat, rumble bass, 16th hats, syncopated percussion, acid line.
  trance (130-140): kick every beat, bass on the three 16ths after the kick or on the
    off-beats (loud and sharp: the hard case), supersaw pad, arpeggio, long breakdown with no
    kick, a snare-roll build-up and a drop.
  disco (110-124): four-on-the-floor, octave bass with the high note on the off-beat, open hats
    on the off-beats, strings, guitar scratches.
  garage (130-135): 2-step: swung 16ths, kick on 1 and the "and" of 2, snares on 2 and 4.
  dubstep (138-142, half-time: snare on beat 3 of the 140 grid), dnb (160-176, two-step
    kick/snare syncopation, fast hats, reese bass), breakbeat / big beat (100-130).
  boombap (85-98, swung 16ths, laid-back snare), trap (130-150, half-time: clap on beat 3,
    1/32 and triplet hat rolls, 808 bass with slides).
  reggae (70-90, one-drop: kick and rim on beat 3 only, off-beat guitar skank, bass resting
    on 1), reggaeton (90-100, dembow).
  pop_rock (90-150: kick on 1 and 3 and syncopated extras, snare on 2 and 4, strummed 8th
    power chords, bass on the kicks, fills, crashes), punk (170-200, two-beat).
  swing_jazz (110-200: ride "ding ding-a ding" in triplet swing, hi-hat on 2 and 4, walking
    bass, comping on the swung off-beats, a horn head).
  orchestral (60-120, 4/4 or 3/4, no drums: string and brass chords changing on downbeats and
    some beats, timpani, pizzicato, a syncopated melody; slow attacks).
  chiptune (120-180: pulse, triangle and noise channels, frame-rate arpeggios, noise drums).
  waltz (3/4 at 90-180 oom-pah-pah, or 6/8 with the dotted quarter at 50-100 as the beat).
The hard cases are common on purpose: off-beat bass or open hats louder than the kick, leads
and chords pushed an 8th or 16th ahead of the beat, intros of pads or off-beat percussion
only, side-chain pumping (also through breakdowns), drum fills, breakdowns, drop-outs before
the drop, frame-rate arpeggios, feedback delays on dotted 8ths. electronic_44 is yes for
house, techno, trance, disco and garage only; dubstep, dnb, breakbeat and trap are electronic
but not four-on-the-floor. The WAVs are large (about 1.1 GB): keep OUT_DIR out of git.
"""
import argparse
import os
import sys
import time
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wavfile import write_mono16  # noqa: E402

TAU = 2 * np.pi
# name, electronic 4/4 dance style (manifest's electronic_44; gets 1.5 N songs)
STYLES = [
    ('house', True), ('techno', True), ('trance', True), ('disco', True), ('garage', True),
    ('dubstep', False), ('dnb', False), ('breakbeat', False), ('trap', False),
    ('boombap', False), ('reggae', False), ('reggaeton', False), ('pop_rock', False),
    ('punk', False), ('swing_jazz', False), ('orchestral', False), ('chiptune', False),
    ('waltz', False),
]
SCALES = {
    'minor': [0, 2, 3, 5, 7, 8, 10], 'dorian': [0, 2, 3, 5, 7, 9, 10], 'phrygian': [0, 1, 3, 5, 7, 8, 10],
    'major': [0, 2, 4, 5, 7, 9, 11], 'mixolydian': [0, 2, 4, 5, 7, 9, 10], 'harmonic': [0, 2, 3, 5, 7, 8, 11],
}
PROGS = {
    'minor': [[0, 5, 2, 6], [0, 6, 5, 6], [0, 3, 4, 0], [0, 5, 3, 4], [0, 0, 5, 6], [0, 2, 6, 5], [0, 3, 5, 4],
              [0, 6, 5, 4], [0, 0, 3, 3]],
    'major': [[0, 4, 5, 3], [0, 5, 3, 4], [0, 3, 4, 4], [0, 3, 0, 4], [5, 3, 0, 4], [0, 1, 3, 4], [0, 3, 5, 4],
              [0, 2, 3, 4]],
}
VEL = {'X': 1.0, 'x': 0.72, 'o': 0.5, 'g': 0.28}


# ----------------------------------------------------------------------------- DSP helpers

def hz(midi):
    return 440.0 * 2.0 ** ((midi - 69) / 12.0)


def norm(x):
    peak = np.abs(x).max() if len(x) else 0.0
    return x / peak if peak > 0 else x


def fade_in(n, k):
    e = np.ones(n)
    k = max(1, min(n, k))
    e[:k] = np.arange(k) / k
    return e


def response(f, kind, fc, q):
    """Frequency response of an analog (causal) filter prototype at frequencies f."""
    s = 1j * f / fc
    if kind == 'lp1':
        return 1 / (1 + s)
    if kind == 'hp1':
        return s / (1 + s)
    den = s * s + s / q + 1
    if kind == 'lp':
        return 1 / den
    if kind == 'hp':
        return s * s / den
    return (s / q) / den  # bp, unit gain at fc


def _fftlen(n):
    """The smallest 5-smooth length (2^a 3^b 5^c) at least n: fast for numpy's FFT."""
    n = max(2, int(n))
    best = 1 << int(np.ceil(np.log2(n)))
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            m = p35
            while m < n:
                m *= 2
            best = min(best, m)
            p35 *= 3
        p5 *= 5
    return best


def box(x, k):
    """Moving average over k samples (a cheap low-pass with its first null at sr / k)."""
    k = max(1, int(k))
    if k == 1:
        return x
    c = np.cumsum(np.concatenate([np.zeros(k), x]))
    return (c[k:] - c[:-k]) / k


def filt(x, sr, kind, fc, q=0.707, order=1):
    """Static filter by FFT with the analog prototype's (causal) response; zero-padded."""
    n = len(x)
    fc = float(np.clip(fc, 5.0, 0.45 * sr))
    N = _fftlen(n + 4096)
    X = np.fft.rfft(x, N)
    X *= response(np.fft.rfftfreq(N, 1 / sr), kind, fc, q) ** order
    return np.fft.irfft(X, N)[:n]


def sweep(x, sr, kind, lo, hi, env, q=0.707, order=1):
    """A filter whose cutoff moves from lo (env 0) to hi (env 1): a crossfade of the two."""
    n = len(x)
    N = _fftlen(n + 4096)
    X = np.fft.rfft(x, N)
    f = np.fft.rfftfreq(N, 1 / sr)
    lo, hi = (float(np.clip(v, 5.0, 0.45 * sr)) for v in (lo, hi))
    a = np.fft.irfft(X * response(f, kind, lo, q) ** order, N)[:n]
    b = np.fft.irfft(X * response(f, kind, hi, q) ** order, N)[:n]
    return a + (b - a) * env


_TABLES = {}


def _table(wave_, k, pw):
    key = (wave_, k, round(pw, 3))
    if key not in _TABLES:
        ph = np.arange(4096) * TAU / 4096
        y = np.zeros(4096)
        for h in range(1, k + 1):
            if wave_ == 'saw':
                y += np.sin(h * ph) / h
            elif wave_ == 'square' and h % 2:
                y += np.sin(h * ph) / h
            elif wave_ == 'tri' and h % 2:
                y += (-1) ** ((h - 1) // 2) * np.sin(h * ph) / (h * h)
            elif wave_ == 'pulse':
                y += np.sin(np.pi * h * pw) * np.cos(h * ph) / h
        y -= y.mean()
        _TABLES[key] = norm(y)
    return _TABLES[key]


def osc(wave_, freq, n, sr, phase=0.0, pw=0.5):
    """Band-limited oscillator (table lookup); freq a number or an array of n values."""
    if np.isscalar(freq):
        ph = phase + freq * np.arange(n) / sr
        fmax = freq
    else:
        ph = phase + np.cumsum(freq) / sr
        fmax = float(freq.max())
    if wave_ == 'sine':
        return np.sin(TAU * ph)
    if wave_ == 'nestri':  # 4-bit stepped triangle, as on the NES
        tri = 1 - 4 * np.abs((ph % 1.0) - 0.5)
        return np.round(tri * 7.5) / 7.5
    k = int(max(1, min(80, 0.45 * sr / max(fmax, 1.0))))
    tbl = _table(wave_, k, pw)
    return tbl[((ph % 1.0) * 4096).astype(np.int64) & 4095]


def adsr(n, sr, dur, a, d, s, r):
    t = np.arange(n) / sr
    a = max(a, 0.0008)
    e = np.where(t < a, t / a, s + (1 - s) * np.exp(-(t - a) / max(d, 1e-3)))
    after = t > dur
    e[after] *= np.exp(-(t[after] - dur) / max(r / 4, 1e-3))
    k = min(n, int(0.002 * sr))
    e[n - k:] *= np.linspace(1, 0, k)
    return e


def fb_delay(x, d, g):
    """Wet output of a feedback delay: echoes every d samples, each g times the last."""
    n = len(x)
    w = np.zeros(n)
    if d <= 0 or d >= n:
        return w
    w[d:2 * d] = x[:min(d, n - d)]
    for s in range(2 * d, n, d):
        e = min(n, s + d)
        w[s:e] = x[s - d:e - d] + g * w[s - d:e - d]
    return w


def convolve(x, ir):
    N = _fftlen(len(x) + len(ir))
    return np.fft.irfft(np.fft.rfft(x, N) * np.fft.rfft(ir, N), N)[:len(x)]


# ----------------------------------------------------------------------------- drum voices

def v_kick(sr, rng, p):
    dec = p['decay']
    n = int(sr * (dec * 7 + 0.03))
    t = np.arange(n) / sr
    f = p['f1'] + (p['f0'] - p['f1']) * np.exp(-t / p['ptau'])
    x = np.sin(TAU * np.cumsum(f) / sr) * np.exp(-t / dec)
    if p['click'] > 0:
        m = int(0.008 * sr)
        c = filt(rng.standard_normal(m), sr, 'hp', p['click_fc']) * np.exp(-t[:m] / 0.0015)
        x[:m] += p['click'] * norm(c)
    x *= fade_in(n, int(0.0004 * sr))
    if p['drive'] > 1:
        x = np.tanh(p['drive'] * x) / np.tanh(p['drive'])
    return norm(x)


def v_snare(sr, rng, p):
    n = int(sr * (p['ndec'] * 6 + 0.02))
    t = np.arange(n) / sr
    f = p['f'] * (1 + 0.6 * np.exp(-t / 0.008))
    tone = np.sin(TAU * np.cumsum(f) / sr) * np.exp(-t / p['tdec'])
    nz = filt(rng.standard_normal(n), sr, p['nkind'], p['fc'], p['q']) * np.exp(-t / p['ndec'])
    x = p['tone'] * norm(tone) + (1 - p['tone']) * norm(nz)
    x *= fade_in(n, int(0.0005 * sr))
    if p['drive'] > 1:
        x = np.tanh(p['drive'] * x)
    return norm(x)


def v_clap(sr, rng, p):
    gap, k = p['gap'], p['bursts']
    n = int(sr * (p['tail'] * 6 + gap * k + 0.02))
    t = np.arange(n) / sr
    env = np.zeros(n)
    for i in range(k):
        s = i * gap
        dt = t - s
        on = dt >= 0
        dec = p['tail'] if i == k - 1 else 0.0035
        env[on] += np.exp(-dt[on] / dec) * (0.8 + 0.2 * i / k)
    nz = filt(rng.standard_normal(n), sr, 'bp', p['fc'], p['q'])
    x = norm(nz) * env * fade_in(n, int(0.0004 * sr))
    return norm(x)


METAL = [1.0, 1.342, 1.2312, 1.6532, 1.9523, 2.1523]


def v_hat(sr, rng, p):
    n = int(sr * (p['dec'] * 6 + 0.01))
    t = np.arange(n) / sr
    x = rng.standard_normal(n)
    if p['metal'] > 0:
        m = sum(np.sign(np.sin(TAU * p['base'] * r * t + rng.random() * TAU)) for r in METAL) / 3
        x = (1 - p['metal']) * x + p['metal'] * m
    x = filt(x, sr, 'hp', min(p['fc'], 0.4 * sr), p['q'], order=2)
    env = np.exp(-t / p['dec']) * fade_in(n, int(p.get('att', 0.0004) * sr))
    return norm(x * env)


def v_ride(sr, rng, p):
    n = int(sr * p['dec'] * 5)
    t = np.arange(n) / sr
    m = sum(np.sin(TAU * p['base'] * r * t + rng.random() * TAU) for r in (1, 1.47, 2.09, 2.56, 3.13, 3.87, 4.41))
    x = filt(0.6 * m + p['noise'] * rng.standard_normal(n), sr, 'hp', min(p['fc'], 0.4 * sr), 0.8, 2)
    bell = np.sin(TAU * p['base'] * 2.2 * t) * np.exp(-t / 0.25) * p['bell']
    x = norm(x) * np.exp(-t / p['dec']) + bell
    return norm(x * fade_in(n, int(0.0005 * sr)))


def v_tom(sr, rng, p):
    n = int(sr * p['dec'] * 6)
    t = np.arange(n) / sr
    f = p['f'] * (1 + p['bend'] * np.exp(-t / 0.03))
    x = np.sin(TAU * np.cumsum(f) / sr) * np.exp(-t / p['dec'])
    nz = filt(rng.standard_normal(n), sr, 'bp', p['f'] * 6, 1.0) * np.exp(-t / 0.01)
    return norm((x + p.get('noise', 0.2) * norm(nz)) * fade_in(n, int(0.0005 * sr)))


def v_rim(sr, rng, p):
    n = int(sr * (p['dec'] * 6 + 0.005))
    t = np.arange(n) / sr
    x = np.sin(TAU * p['f'] * t) * np.exp(-t / p['dec'])
    x += p['noise'] * filt(rng.standard_normal(n), sr, 'hp', 3000) * np.exp(-t / 0.004)
    return norm(x * fade_in(n, int(0.0003 * sr)))


def v_cowbell(sr, rng, p):
    n = int(sr * p['dec'] * 6)
    t = np.arange(n) / sr
    x = osc('square', p['f'], n, sr) + osc('square', p['f'] * 1.48, n, sr)
    x = filt(x, sr, 'bp', p['f'] * 2, 1.5) * np.exp(-t / p['dec'])
    return norm(x * fade_in(n, int(0.0004 * sr)))


def v_shaker(sr, rng, p):
    n = int(sr * (p['dec'] * 6 + p['att']))
    t = np.arange(n) / sr
    x = filt(rng.standard_normal(n), sr, 'hp', min(p['fc'], 0.4 * sr), 0.7, 2)
    env = np.where(t < p['att'], t / p['att'], np.exp(-(t - p['att']) / p['dec']))
    return norm(x * env)


def v_crash(sr, rng, p):
    n = int(sr * p['dec'] * 4)
    t = np.arange(n) / sr
    m = sum(np.sign(np.sin(TAU * p['base'] * r * t + rng.random() * TAU)) for r in METAL) / 3
    x = filt(rng.standard_normal(n) + 0.5 * m, sr, 'hp', min(p['fc'], 0.4 * sr), 0.7, 2)
    return norm(x * np.exp(-t / p['dec']) * fade_in(n, int(0.001 * sr)))


def v_timpani(sr, rng, p):
    n = int(sr * p['dec'] * 5)
    t = np.arange(n) / sr
    f = p['f'] * (1 + 0.04 * np.exp(-t / 0.05))
    ph = TAU * np.cumsum(f) / sr
    x = sum(a * np.sin(r * ph) * np.exp(-t / (p['dec'] / r)) for r, a in ((1, 1), (1.5, .5), (1.99, .35), (2.44, .2)))
    x += 0.3 * filt(rng.standard_normal(n), sr, 'lp', 800) * np.exp(-t / 0.02)
    return norm(x * fade_in(n, int(0.002 * sr)))


def v_conga(sr, rng, p):
    n = int(sr * p['dec'] * 6)
    t = np.arange(n) / sr
    f = p['f'] * (1 + 0.25 * np.exp(-t / 0.01))
    x = np.sin(TAU * np.cumsum(f) / sr) * np.exp(-t / p['dec'])
    x += 0.2 * filt(rng.standard_normal(n), sr, 'hp', 2000) * np.exp(-t / 0.003)
    return norm(x * fade_in(n, int(0.0004 * sr)))


def v_chipnoise(sr, rng, p):
    n = int(sr * p['dec'] * 5)
    t = np.arange(n) / sr
    hold = max(1, int(sr / p['rate']))
    vals = np.sign(rng.standard_normal(n // hold + 2))
    x = np.repeat(vals, hold)[:n]
    env = np.round(np.exp(-t / p['dec']) * 15) / 15
    return norm(x * env)


def v_chipkick(sr, rng, p):
    n = int(sr * p['dec'] * 5)
    t = np.arange(n) / sr
    f = 50 + p['f0'] * np.exp(-t / p['ptau'])
    x = osc('nestri' if p['tri'] else 'square', f, n, sr) * np.round(np.exp(-t / p['dec']) * 15) / 15
    return norm(x)


DRUMS = {'kick': v_kick, 'snare': v_snare, 'clap': v_clap, 'hat': v_hat, 'ride': v_ride, 'tom': v_tom,
         'rim': v_rim, 'cowbell': v_cowbell, 'shaker': v_shaker, 'crash': v_crash, 'timpani': v_timpani,
         'conga': v_conga, 'chipnoise': v_chipnoise, 'chipkick': v_chipkick}


def kick_patch(r, lo=(100, 220), f1=(38, 62), decay=(0.06, 0.32)):
    return dict(f0=r.uniform(*lo), f1=r.uniform(*f1), ptau=r.uniform(0.008, 0.05), decay=r.uniform(*decay),
                click=r.choice([0.0, 0.15, 0.3, 0.6]), click_fc=r.uniform(1500, 7000),
                drive=float(r.choice([1, 1, 1.5, 2.5, 4])))


def snare_patch(r, dec=(0.06, 0.25)):
    return dict(f=r.uniform(150, 280), tdec=r.uniform(0.02, 0.1), ndec=r.uniform(*dec), nkind=r.choice(['bp', 'hp']),
                fc=r.uniform(1200, 6000), q=r.uniform(0.5, 1.5), tone=r.uniform(0.15, 0.6),
                drive=float(r.choice([1, 1, 2, 3])))


def clap_patch(r):
    return dict(gap=r.uniform(0.006, 0.013), bursts=int(r.integers(2, 5)), tail=r.uniform(0.06, 0.25),
                fc=r.uniform(800, 2500), q=r.uniform(0.6, 2.0))


def hat_patch(r, dec=(0.015, 0.07)):
    return dict(dec=r.uniform(*dec), fc=r.uniform(4500, 11000), metal=r.choice([0.0, 0.3, 0.7]),
                base=r.uniform(280, 520), q=r.uniform(0.5, 1.2))


def ride_patch(r):
    return dict(dec=r.uniform(0.5, 1.6), base=r.uniform(350, 600), fc=r.uniform(2500, 6000),
                noise=r.uniform(0.2, 0.8), bell=r.uniform(0.1, 0.6))


def crash_patch(r):
    return dict(dec=r.uniform(0.9, 2.5), base=r.uniform(300, 500), fc=r.uniform(2500, 6000))


# ----------------------------------------------------------------------------- tonal voices

def render_note(sr, rng, p, midi, dur, glide=0.0):
    """One note of patch p: oscillators, pitch glide/vibrato, filter (with envelope or LFO), ADSR."""
    f0 = hz(midi)
    n = int((dur + p['env'][3]) * sr) + 64
    t = np.arange(n) / sr
    mult = None
    if glide or p.get('glide'):
        semis, gt = (glide, p.get('glide_t', 0.06)) if glide else p['glide']
        mult = 2.0 ** (semis * np.exp(-t / gt) / 12)
    if p.get('vib'):
        depth, rate, delay = p['vib']
        v = 2.0 ** (depth / 1200 * np.sin(TAU * rate * t) * np.clip((t - delay) / 0.3, 0, 1))
        mult = v if mult is None else mult * v
    x = np.zeros(n)
    for wave_, ratio, cents, level, dec, pw in p['osc']:
        f = f0 * ratio * 2 ** (cents / 1200)
        y = osc(wave_, f if mult is None else f * mult, n, sr, rng.random(), pw)
        if dec:
            y *= np.exp(-t / dec)
        x += level * y
    if p.get('noise'):
        x += p['noise'] * rng.standard_normal(n) * np.exp(-t / 0.015)
    if p.get('lp'):
        lo, hi, fdec, q = p['lp']
        lo = max(lo, f0 * 1.2)
        hi = max(hi, lo) if fdec > 0 or p.get('lfo') else lo
        if p.get('lfo'):  # wobble: the cutoff follows a sine synced to the beat
            rate = p['lfo']
            env = 0.5 - 0.5 * np.cos(TAU * rate * t)
            x = sweep(x, sr, 'lp', lo, hi, env, q, 2)
        elif fdec > 0 and hi > lo * 1.05:
            x = sweep(x, sr, 'lp', lo, hi, np.exp(-t / fdec), q, 2)
        else:
            x = filt(x, sr, 'lp', lo, q, 2)
    if p.get('hp'):
        x = filt(x, sr, 'hp', p['hp'])
    a, d, s, r = p['env']
    x *= adsr(n, sr, dur, a, d, s, r)
    if p.get('drive'):
        x = np.tanh(p['drive'] * norm(x))
    return norm(x)


def O(wave_='saw', ratio=1.0, cents=0.0, level=1.0, dec=0.0, pw=0.5):
    return (wave_, ratio, cents, level, dec, pw)


def synth_patch(r, kind):
    """A randomised patch of one kind of instrument."""
    U = r.uniform
    if kind == 'bass':  # generic electronic bass: sharp or round
        w = r.choice(['saw', 'square', 'pulse', 'sine', 'tri', 'saw'])
        osc_ = [O(w, pw=U(0.2, 0.5))]
        if r.random() < 0.5:
            osc_.append(O('sine', 0.5 if r.random() < 0.3 else 1.0, level=U(0.3, 1.0)))
        return dict(osc=osc_, lp=(U(150, 700), U(500, 4000), U(0.03, 0.25), U(0.6, 2.5)),
                    env=(U(0.001, 0.006), U(0.05, 0.3), U(0.0, 0.8), U(0.02, 0.1)), drive=r.choice([0, 0, 1.5, 3]))
    if kind == 'sub':
        return dict(osc=[O('sine'), O('tri', 2.0, level=U(0, 0.3))], env=(U(0.002, 0.01), 0.3, U(0.6, 1), U(0.03, 0.1)),
                    drive=r.choice([0, 1.2, 2]))
    if kind == 'acid':
        return dict(osc=[O(r.choice(['saw', 'square']))], lp=(U(200, 500), U(1500, 5000), U(0.05, 0.2), U(3, 8)),
                    env=(0.002, 0.2, 0.6, 0.03), drive=U(1.5, 4))
    if kind == 'reese':
        c = U(8, 25)
        return dict(osc=[O('saw', cents=-c), O('saw', cents=c), O('sine', 0.5, level=0.6)],
                    lp=(U(300, 900), U(600, 2000), 0.5, U(0.7, 2)), env=(U(0.005, 0.05), 0.5, 0.9, 0.1),
                    drive=r.choice([0, 2]))
    if kind == 'wobble':
        return dict(osc=[O('saw', cents=-U(5, 15)), O('square', cents=U(5, 15)), O('sine', 0.5, level=0.8)],
                    lp=(U(120, 300), U(1500, 4000), 1, U(2, 6)), env=(0.004, 0.5, 0.9, 0.05), drive=U(2, 5))
    if kind == '808':
        return dict(osc=[O('sine'), O('tri', 2.0, level=U(0, 0.2))], env=(0.002, U(0.3, 1.2), 0.0, 0.05),
                    glide_t=U(0.04, 0.12), drive=U(1.2, 4))
    if kind == 'upright':  # plucked double bass
        return dict(osc=[O('tri'), O('saw', level=U(0.1, 0.4), dec=0.08), O('sine', 2, level=0.3, dec=0.15)],
                    lp=(U(300, 700), U(900, 2000), 0.05, 0.8), env=(0.004, U(0.2, 0.6), U(0.05, 0.3), 0.08), noise=0.08)
    if kind == 'ebass':  # electric bass, picked
        return dict(osc=[O(r.choice(['saw', 'square', 'tri'])), O('sine', level=0.7)],
                    lp=(U(250, 600), U(800, 2500), U(0.04, 0.2), U(0.7, 1.5)),
                    env=(0.003, U(0.15, 0.5), U(0.2, 0.7), 0.05), drive=r.choice([0, 1.5]))
    if kind == 'pad':  # supersaw-like
        k = int(r.integers(3, 7))
        sp = U(8, 30)
        osc_ = [O('saw', cents=sp * (i / (k - 1) * 2 - 1)) for i in range(k)]
        return dict(osc=osc_, lp=(U(700, 4000), 0, 0, U(0.5, 1.2)),
                    env=(U(0.05, 1.2), 1.0, 1.0, U(0.3, 1.5)), hp=150)
    if kind == 'strings':
        k = int(r.integers(3, 6))
        osc_ = [O('saw', cents=U(-12, 12)) for _ in range(k)]
        return dict(osc=osc_, lp=(U(1500, 4500), 0, 0, 0.7), env=(U(0.06, 0.5), 1.0, 1.0, U(0.2, 0.8)),
                    vib=(U(5, 15), U(4.5, 6), 0.2), hp=120)
    if kind == 'brass':
        return dict(osc=[O('saw'), O('saw', cents=U(3, 9))], lp=(U(500, 1000), U(2000, 5000), U(0.08, 0.3), 0.9),
                    env=(U(0.02, 0.07), 0.3, 0.8, 0.12), vib=(U(0, 10), 5.5, 0.3))
    if kind == 'stab':
        w = r.choice(['saw', 'square', 'pulse'])
        return dict(osc=[O(w, pw=U(0.2, 0.5)), O(w, cents=U(5, 20), pw=U(0.2, 0.5))],
                    lp=(U(400, 1200), U(2000, 7000), U(0.03, 0.15), U(0.7, 3)),
                    env=(0.002, U(0.08, 0.3), U(0.0, 0.4), U(0.05, 0.2)))
    if kind == 'organ':
        return dict(osc=[O('sine', 1), O('sine', 2, level=U(0.3, 0.8)), O('sine', 3, level=U(0, 0.5)),
                         O('sine', 4, level=U(0, 0.4)), O('sine', 0.5, level=U(0, 0.6))],
                    env=(0.003, 0.2, U(0.5, 1), 0.04), noise=U(0, 0.05))
    if kind == 'epiano':
        return dict(osc=[O('sine', 1, dec=U(0.6, 1.5)), O('sine', 2, level=U(0.2, 0.5), dec=0.4),
                         O('sine', 3.0, level=U(0.1, 0.3), dec=0.12), O('sine', 7.1, level=U(0, 0.15), dec=0.02)],
                    env=(0.002, 2.0, 0.6, U(0.1, 0.3)))
    if kind == 'piano':
        return dict(osc=[O('tri', 1, dec=U(0.8, 2)), O('saw', 1, level=U(0.2, 0.5), dec=0.15),
                         O('sine', 2, cents=2, level=0.3, dec=0.5)],
                    lp=(U(800, 2000), U(3000, 7000), 0.08, 0.7), env=(0.001, 2.0, 0.7, 0.15), noise=0.05,
                    strum=U(0.0, 0.006))
    if kind == 'guitar':  # distorted power chord / palm mute
        return dict(osc=[O('saw'), O('saw', cents=U(4, 12), level=0.7)],
                    lp=(U(600, 1500), U(2500, 6000), U(0.03, 0.12), 0.8),
                    env=(0.002, U(0.1, 0.5), U(0.3, 0.8), 0.05), drive=U(3, 12), noise=0.1, strum=U(0.002, 0.012))
    if kind == 'skank':  # clean off-beat chord chop
        return dict(osc=[O(r.choice(['saw', 'square', 'pulse']), pw=0.3), O('tri', 2, level=0.4)],
                    lp=(U(1500, 3000), U(3000, 7000), 0.02, 1.0), env=(0.001, U(0.04, 0.12), 0.0, 0.04),
                    hp=U(300, 700), noise=0.1, strum=U(0.0, 0.01))
    if kind == 'lead':
        w = r.choice(['saw', 'square', 'pulse', 'tri'])
        osc_ = [O(w, pw=U(0.1, 0.5))]
        if r.random() < 0.5:
            osc_.append(O(w, cents=U(5, 20), pw=U(0.1, 0.5)))
        return dict(osc=osc_, lp=(U(800, 2500), U(2500, 8000), U(0.05, 0.4), U(0.6, 3)),
                    env=(U(0.002, 0.04), U(0.1, 0.5), U(0.3, 0.9), U(0.05, 0.3)),
                    vib=(U(0, 25), U(4, 6.5), 0.25), glide=(U(-1, 0), 0.03) if r.random() < 0.3 else None)
    if kind == 'pluck':
        w = r.choice(['saw', 'square', 'pulse'])
        return dict(osc=[O(w, pw=U(0.15, 0.5)), O(w, cents=U(6, 18))],
                    lp=(U(300, 900), U(2500, 9000), U(0.03, 0.15), U(0.7, 3)),
                    env=(0.001, U(0.08, 0.25), U(0.0, 0.2), U(0.05, 0.2)))
    if kind == 'bell':
        return dict(osc=[O('sine', 1, dec=U(0.3, 1)), O('sine', 2.76, level=U(0.2, 0.5), dec=0.2),
                         O('sine', 5.4, level=U(0.1, 0.3), dec=0.07)], env=(0.001, 1, 0.5, 0.3))
    if kind == 'flute':
        return dict(osc=[O('sine'), O('tri', 2, level=U(0.05, 0.2))], env=(U(0.03, 0.1), 0.3, 0.85, 0.1),
                    vib=(U(8, 20), U(4.5, 5.5), 0.2), noise=U(0, 0.03))
    if kind == 'pizz':
        return dict(osc=[O('saw'), O('saw', cents=8)], lp=(U(500, 900), U(2000, 4000), 0.05, 0.7),
                    env=(0.002, U(0.08, 0.2), 0.0, 0.1))
    if kind == 'accordion':
        return dict(osc=[O('pulse', pw=0.3), O('pulse', cents=U(8, 20), pw=0.4), O('saw', 2, level=0.3)],
                    lp=(U(1500, 3500), 0, 0, 0.7), env=(U(0.01, 0.04), 0.2, 0.9, 0.06))
    if kind == 'chip':
        return dict(osc=[O('pulse', pw=float(r.choice([0.125, 0.25, 0.5])))], env=(0.001, U(0.05, 0.3), U(0.3, 0.9), 0.01),
                    vib=(U(0, 30), U(5, 7), 0.2))
    if kind == 'chiptri':
        return dict(osc=[O('nestri')], env=(0.001, 1, 1, 0.005))
    raise ValueError(kind)


# ----------------------------------------------------------------------------- the song

class Section:
    def __init__(self, name, bars, parts, grow=False):
        self.name, self.bars, self.parts, self.grow = name, bars, set(parts), grow
        self.start = 0


class Song:
    """A song on one constant-tempo grid: the buses being mixed and the events placed."""

    def __init__(self, style, seed):
        self.style, self.seed = style, seed
        self.rng = r = np.random.default_rng([seed, zlib.crc32(style.encode())])
        self.sr = int(r.choice([44100, 48000, 22050], p=[0.8, 0.13, 0.07]))
        self.first, self.last = np.inf, -np.inf
        self.drums, self.insts = {}, {}
        self.pump, self.pump_times = None, []
        self.swing, self.swing_unit = 0.5, 0.25
        self.jitter = 0.001
        self.late = {}  # part -> seconds placed after the grid on purpose
        self.rev = dict(t60=r.uniform(0.4, 2.5), damp=r.uniform(2000, 8000), pre=r.uniform(0.005, 0.03),
                        level=r.uniform(0.2, 0.8))
        self.dly = dict(beats=float(r.choice([0.75, 0.5, 0.75, 1.0, 0.375])), fb=r.uniform(0.25, 0.55),
                        lp=r.uniform(1500, 5000), level=r.uniform(0.3, 0.8))
        self.prog, self.chord_beats = [0], 4.0
        self.root, self.scale = int(r.integers(0, 12)), SCALES['minor']

    # --- grid
    def setup(self, bpm, bpb=4, sub=4, meter='4/4'):
        self.bpm, self.bpb, self.sub, self.meter = float(bpm), bpb, sub, meter
        self.spb = 60.0 / self.bpm
        self.bar_s = self.spb * bpb
        self.t0 = self.rng.uniform(0.05, 1.2) + self.spb  # room for pickups
        self.t0_lead = self.t0  # the song's first downbeat

    def key(self, mode):
        self.mode = mode
        self.scale = SCALES[mode]
        fam = 'major' if mode in ('major', 'mixolydian') else 'minor'
        self.prog = list(PROGS[fam][int(self.rng.integers(len(PROGS[fam])))])

    def swung(self, pos):
        if self.swing == 0.5:
            return pos
        pair = 2 * self.swing_unit
        base = np.floor(pos / pair + 1e-9) * pair
        q = (pos - base) / pair
        q = np.where(q < 0.5, q * self.swing / 0.5, self.swing + (q - 0.5) * (1 - self.swing) / 0.5)
        return base + q * pair

    def time(self, bar, pos, swing=True):
        p = float(self.swung(pos)) if swing else pos
        return self.t0 + (bar * self.bpb + p) * self.spb

    # --- form
    def form(self, secs, lo=62.0, hi=112.0):
        """Fits the sections' bar counts (growing or shrinking the `grow` ones) to 60-120 s."""
        r = self.rng
        target = r.uniform(lo, hi)
        unit = 4 if self.bar_s < 2.6 else 2
        grow = [s for s in secs if s.grow] or secs
        total = lambda: sum(s.bars for s in secs) * self.bar_s  # noqa: E731
        for _ in range(200):
            if total() > target + unit * self.bar_s / 2:
                s = max(grow, key=lambda s: s.bars)
                if s.bars <= unit:
                    big = [x for x in secs if x.bars > unit]
                    if not big:
                        break
                    s = max(big, key=lambda s: s.bars)
                s.bars -= unit
            elif total() < target - unit * self.bar_s / 2:
                grow[int(r.integers(len(grow)))].bars += unit
            else:
                break
        # hard limits: the file (lead-in, bars, the final hit and up to 4 s of ring) stays in 60-120 s
        while self.t0 + total() + 0.5 < 60:
            grow[int(r.integers(len(grow)))].bars += unit
        while self.t0 + total() + 5.5 > 120:
            max(secs, key=lambda s: s.bars).bars -= unit
        secs = [s for s in secs if s.bars > 0]
        b = 0
        for s in secs:
            s.start = b
            b += s.bars
        self.sections, self.n_bars = secs, b
        self.n = int((self.t0 + (b + 1) * self.bar_s + 5.0) * self.sr)
        self.bus = {k: np.zeros(self.n, np.float32) for k in ('dry', 'sc', 'rev', 'dly')}
        return secs

    def bars(self):
        for s in self.sections:
            for i in range(s.bars):
                yield s.start + i, s, i

    # --- instruments
    def drum(self, name, voice, patch, db=0.0, rev=0.0, dly=0.0, bus='dry', variants=3):
        vs = [DRUMS[voice](self.sr, self.rng, patch) for _ in range(variants)]
        self.drums[name] = dict(v=vs, g=10 ** (db / 20), rev=rev, dly=dly, bus=bus)

    def inst(self, name, patch, db=0.0, rev=0.0, dly=0.0, bus='dry'):
        self.insts[name] = dict(p=patch, g=10 ** (db / 20), rev=rev, dly=dly, bus=bus, cache={})

    # --- placing sounds
    def put(self, bus, t, sig, gain, rev=0.0, dly=0.0, jitter=True):
        if jitter and self.jitter > 0:
            t += float(np.clip(self.rng.normal(0, self.jitter), -2.5 * self.jitter, 2.5 * self.jitter))
        i = int(round(t * self.sr))
        if i < 0 or i >= self.n or gain <= 0:
            return
        j = min(self.n, i + len(sig))
        seg = sig[:j - i] * gain
        self.bus[bus][i:j] += seg
        if rev:
            self.bus['rev'][i:j] += seg * rev
        if dly:
            self.bus['dly'][i:j] += seg * dly
        self.first, self.last = min(self.first, t), max(self.last, t)

    def hit(self, name, bar, pos, vel=1.0, swing=True):
        d = self.drums.get(name)
        if d is None:
            return
        t = self.time(bar, pos, swing) + self.late.get(name, 0.0)
        v = d['v'][int(self.rng.integers(len(d['v'])))]
        vel *= 1 + self.rng.normal(0, self.vel_sd) if self.vel_sd else 1
        self.put(d['bus'], t, v, d['g'] * max(0.05, vel), d['rev'], d['dly'])
        if name == 'kick' and self.pump:
            self.pump_times.append(t)

    def note(self, name, bar, pos, beats, midis, vel=1.0, glide=0.0, swing=True):
        """A note or chord (midis a number or a list) lasting `beats` beats."""
        d = self.insts[name]
        midis = tuple(sorted(midis)) if isinstance(midis, (list, tuple)) else (midis,)
        dur = max(0.03, beats * self.spb)
        key = (midis, round(dur, 3), round(glide, 2))
        sig = d['cache'].get(key)
        if sig is None:
            notes = [render_note(self.sr, self.rng, d['p'], m, dur, glide) for m in midis]
            lag = int(d['p'].get('strum', 0.0) * self.sr)  # a strum: low string first, on the grid
            size = max(len(x) for x in notes) + lag * len(notes)
            sig = np.zeros(size)
            for k, x in enumerate(notes):
                sig[k * lag:k * lag + len(x)] += x
            sig = norm(sig)
            d['cache'][key] = sig
        t = self.time(bar, pos, swing) + self.late.get(name, 0.0)
        vel *= 1 + self.rng.normal(0, self.vel_sd) if self.vel_sd else 1
        self.put(d['bus'], t, sig, d['g'] * max(0.05, vel), d['rev'], d['dly'])

    def pat(self, name, bar, pattern, vel=1.0, swing=True):
        """Plays a drum pattern string (X x o g = velocities, . = rest) spread over one bar per
        `|`-separated chunk; chunk bar % chunks is played."""
        chunks = pattern.split('|')
        p = chunks[bar % len(chunks)]
        spb_ = len(p) / self.bpb
        sw = swing and spb_ in (2, 4)
        for i, ch in enumerate(p):
            if ch in VEL:
                self.hit(name, bar, i / spb_, VEL[ch] * vel, sw)

    # --- harmony
    def deg(self, d, base):
        """MIDI note of scale degree d (0 = the key's root) in the octave starting at `base` (a C)."""
        return base + self.root + self.scale[d % 7] + 12 * (d // 7)

    def chord_deg(self, bar, pos=0.0):
        k = int(np.floor((bar * self.bpb + pos) / self.chord_beats + 1e-9))
        return self.prog[k % len(self.prog)]

    def chord(self, d, low=55, n=3, extra=(), stack=False):
        """The chord on degree d, each note folded into [low, low + 12); with `stack`, the root is
        folded there and the other notes stacked above it (a power chord: extra=(4, 7), n=1)."""
        notes = []
        root = self.deg(d, 48)
        shift = 0
        while root + shift < low:
            shift += 12
        while root + shift >= low + 12:
            shift -= 12
        for k in list(range(0, 2 * n, 2)) + list(extra):
            m = self.deg(d + k, 48)
            if stack:
                m += shift
            else:
                while m < low:
                    m += 12
                while m >= low + 12:
                    m -= 12
            notes.append(m)
        return sorted(set(notes))

    def strokes(self, bar, pattern, swing):
        """The strokes of a one-bar pattern (bars separated by |, one character per step,
        . a rest, - holds the stroke before): (character, position in beats, length in steps,
        steps per beat, whether it swings)."""
        chunks = pattern.split('|')
        p = chunks[bar % len(chunks)]
        steps = len(p)
        spb_ = steps / self.bpb
        sw = swing and spb_ in (2, 4)
        i = 0
        while i < steps:
            if p[i] in '.-':
                i += 1
                continue
            j = i + 1
            while j < steps and p[j] == '-':
                j += 1
            yield p[i], i / spb_, j - i, spb_, sw
            i = j

    def line(self, name, bar, pattern, base, vel=1.0, swing=True, oct_=12):
        """Plays a bass-line pattern over one bar: R root, F fifth, T third, S seventh, O octave,
        A approach (a step below the next chord's root), lowercase softer, - holds the note."""
        for ch, pos, length, spb_, sw in self.strokes(bar, pattern, swing):
            d = self.chord_deg(bar, pos)
            up = ch.upper()
            if up == 'R':
                m = self.deg(d, base)
            elif up == 'F':
                m = self.deg(d + 4, base)
            elif up == 'T':
                m = self.deg(d + 2, base)
            elif up == 'S':
                m = self.deg(d + 6, base)
            elif up == 'O':
                m = self.deg(d, base) + oct_
            elif up == 'A':
                m = self.deg(self.chord_deg(bar + 1, 0), base) - 1
            else:
                m = self.deg(d, base)
            gate = length / spb_ * (0.92 if length > 1 else 0.8)
            self.note(name, bar, pos, gate, m, vel * (1.0 if ch.isupper() else 0.7), swing=sw)

    def comp(self, name, bar, pattern, low=55, n=3, vel=1.0, gate=0.85, swing=True, extra=(), stack=False):
        """Plays chords on a rhythm pattern (C loud, c soft, - holds)."""
        for ch, pos, length, spb_, sw in self.strokes(bar, pattern, swing):
            # a chord struck just before a chord change (a push) already has the new chord
            d = self.chord_deg(bar, pos + 0.5 / spb_ + 0.01)
            self.note(name, bar, pos, length / spb_ * gate, self.chord(d, low, n, extra, stack),
                      vel * (1.0 if ch.isupper() else 0.65), swing=sw)

    # --- mixdown
    def render(self):
        sr, r = self.sr, self.rng
        sc = self.bus['sc'].astype(np.float64)
        if self.pump and self.pump_times:
            depth, rel = self.pump
            times = np.array(sorted(self.pump_times))
            t = np.arange(self.n) / sr
            k = np.searchsorted(times, t, 'right') - 1
            dt = np.where(k >= 0, t - times[np.maximum(k, 0)], 10.0)
            g = 1 - depth * np.exp(-dt / rel) * np.clip(dt / 0.004, 0, 1)
            sc *= g
            self.bus['rev'] *= g.astype(np.float32) ** 0.5
            del t, k, dt, g
        mix = self.bus['dry'].astype(np.float64) + sc
        del sc
        dl = self.bus['dly'].astype(np.float64)
        if np.any(dl):
            wet = fb_delay(box(dl, sr / self.dly['lp']), int(round(self.dly['beats'] * self.spb * sr)), self.dly['fb'])
            mix += self.dly['level'] * wet
            self.bus['rev'] += (0.3 * wet).astype(np.float32)
            del wet
        rv = self.bus['rev'].astype(np.float64)
        if np.any(rv):
            n = int(self.rev['t60'] * sr)
            tt = np.arange(n) / sr
            ir = r.standard_normal(n) * np.exp(-6.9 * tt / self.rev['t60'])
            ir = box(ir, sr / self.rev['damp'])
            ir = np.concatenate([np.zeros(int(self.rev['pre'] * sr)), ir])
            ir /= np.sqrt(np.sum(ir ** 2))
            mix += self.rev['level'] * convolve(rv, ir)
        mix = filt(mix, sr, 'hp1', 15.0)
        mix = mix / (np.abs(mix).max() + 1e-12)
        drive = r.choice([1.0, 1.0, 1.5, 2.5])
        if drive > 1:
            mix = np.tanh(drive * mix) / np.tanh(drive)
        # trim: the last onset plus its ring, at most 4 s, faded
        end = int((self.last + 0.3) * sr)
        quiet = np.abs(mix[end:]) > 10 ** (-55 / 20)
        stop = end + (int(np.nonzero(quiet)[0][-1]) if quiet.any() else 0)
        stop = min(stop, int((self.last + 4.0) * sr), len(mix))
        mix = mix[:stop]
        k = min(len(mix), int(0.05 * sr))
        mix[-k:] *= np.linspace(1, 0, k)
        mix *= 10 ** (-1 / 20) / (np.abs(mix).max() + 1e-12)
        return mix

    def beats(self):
        """The grid's beats from the first sound (20 ms tolerance for jitter) to the last onset."""
        i0 = int(np.ceil((self.first - 0.02 - self.t0) / self.spb))
        i1 = int(np.floor((self.last + 0.001 - self.t0) / self.spb))
        return [(self.t0 + i * self.spb, i % self.bpb + 1) for i in range(i0, i1 + 1)]


# ----------------------------------------------------------------------------- shared parts

def pick(r, seq):
    return seq[int(r.integers(len(seq)))]


def db(r, lo, hi):
    return float(r.uniform(lo, hi))


def melody(s, bars, density=0.5, push=0.3, lo_deg=0, span=7, sub=4, chord_tones=True):
    """A phrase of `bars` bars: [(bar offset, pos, beats, degree)], with syncopation and pushes
    (notes moved a 16th or an 8th ahead of the beat and held across it)."""
    r = s.rng
    steps = bars * s.bpb * sub
    w = np.array([(1.0 if i % sub == 0 else 0.55 if (i % sub) * 2 == sub else 0.3) for i in range(steps)])
    on = r.random(steps) < w * density * 1.3
    on[0] = True
    idx = list(np.nonzero(on)[0])
    out = []
    for k, i in enumerate(idx):
        if i % sub == 0 and i > 0 and r.random() < push:
            j = i - (1 if r.random() < 0.5 or sub < 4 else sub // 2)
            if j not in idx and (k == 0 or j > idx[k - 1]):
                idx[k] = j
    idx = sorted(set(idx))
    d = lo_deg + int(r.integers(0, 5))
    for k, i in enumerate(idx):
        nxt = idx[k + 1] if k + 1 < len(idx) else steps
        length = max(1, nxt - i)
        if r.random() < 0.25 and length > 1:
            length = max(1, length // 2)
        d += int(r.choice([-2, -1, -1, 0, 1, 1, 2, 3, -3]))
        d = int(np.clip(d, lo_deg, lo_deg + span))
        bar_off, st = divmod(i, s.bpb * sub)
        out.append((bar_off, st / sub, length / sub, d))
    return out


def play_phrase(s, name, bar, phrase, bars, base, vel=1.0, snap=True):
    """Plays the bar of a phrase that falls on `bar`; degrees snap to the chord on strong beats."""
    off = bar % bars
    for b, pos, beats, d in phrase:
        if b != off:
            continue
        deg = d
        if snap and abs(pos - round(pos)) < 1e-6:
            c = s.chord_deg(bar, pos)
            tones = [c + 7 * o + k for o in (-1, 0, 1, 2) for k in (0, 2, 4)]
            deg = min(tones, key=lambda x: abs(x - d))
        s.note(name, bar, pos, beats * 0.9, s.deg(deg, base), vel)


def arp(s, name, bar, base, rate=4, mode='up', octaves=1, vel=1.0, gate=0.6, steps=None, swing=True):
    n = s.bpb * rate
    for i in range(n):
        if steps is not None and steps[i % len(steps)] == '.':
            continue
        pos = i / rate
        d = s.chord_deg(bar, pos)
        tones = [s.deg(d + k, base) + 12 * o for o in range(octaves) for k in (0, 2, 4)]
        if mode == 'up':
            m = tones[i % len(tones)]
        elif mode == 'down':
            m = tones[::-1][i % len(tones)]
        elif mode == 'updown':
            seq = tones + tones[-2:0:-1]
            m = seq[i % len(seq)]
        else:
            m = tones[(i * 5 + 2 * (i // len(tones))) % len(tones)]
        acc = 1.0 if i % rate == 0 else 0.8
        s.note(name, bar, pos, gate / rate, m, vel * acc, swing=swing)


def snare_roll(s, name, sec, bar, i, vel=1.0, max_rate=8):
    """A build-up roll: quarters, 8ths, 16ths, then 32nds, rising in level."""
    frac = i / max(1, sec.bars)
    rate = [1, 2, 4, max_rate][min(3, int(frac * 4))]
    for k in range(s.bpb * rate):
        f = (i + k / (s.bpb * rate)) / sec.bars
        s.hit(name, bar, k / rate, vel * (0.25 + 0.75 * f), swing=False)


def riser(s, sec, db_=-10.0):
    """A noise riser over a whole section: rising filter and level."""
    sr, r = s.sr, s.rng
    n = int(sec.bars * s.bar_s * sr)
    t = np.arange(n) / n
    x = sweep(r.standard_normal(n), sr, 'bp', 300, min(9000, 0.4 * sr), t ** 1.5, 1.2)
    x = norm(x) * t ** 2
    s.put('sc' if s.pump else 'dry', s.time(sec.start, 0, False), x, 10 ** (db_ / 20), rev=0.3, jitter=False)


def fill(s, bar, names, start=2.0, rate=4, vel=1.0):
    """A drum fill from `start` beats to the bar's end, moving through `names` (toms, snare)."""
    n = int((s.bpb - start) * rate)
    for k in range(n):
        name = names[min(len(names) - 1, k * len(names) // n)]
        s.hit(name, bar, start + k / rate, vel * (0.6 + 0.4 * k / n))


def end_hit(s, bar, drums=('kick', 'crash'), chord_inst=None, bass_inst=None, low=55, bass_base=36, beats=2):
    """The final downbeat: the last onset of the song."""
    for d in drums:
        s.hit(d, bar, 0)
    if chord_inst:
        s.note(chord_inst, bar, 0, beats, s.chord(s.prog[0], low), 1.0)
    if bass_inst:
        s.note(bass_inst, bar, 0, beats, s.deg(s.prog[0], bass_base), 1.0)


def jitter_vel(s, live):
    r = s.rng
    if live:
        s.jitter = r.uniform(0.002, 0.006)
        s.vel_sd = r.uniform(0.05, 0.12)
    else:
        s.jitter = r.uniform(0.0, 0.0015)
        s.vel_sd = r.uniform(0.0, 0.04)


# ----------------------------------------------------------------------------- electronic 4/4

def edm_intro(r):
    """The intro's parts: pads only, kick only, drums, or off-beat percussion without a kick."""
    return pick(r, [{'pad'}, {'pad', 'lead'}, {'kick', 'chat'}, {'kick', 'chat', 'ohat', 'clap'},
                    {'ohat', 'chat', 'perc'}, {'ohat', 'bass'}, {'kick', 'bass', 'chat'}])


def four_four(s, kind):
    """house, techno, trance, disco and garage: one arranger, each style its patterns and sounds."""
    r = s.rng
    rng_bpm = {'house': (120, 128), 'techno': (125, 140), 'trance': (130, 140), 'disco': (110, 124),
               'garage': (130, 135)}[kind]
    s.setup(round(r.uniform(*rng_bpm), 1 if r.random() < 0.3 else 0))
    jitter_vel(s, kind == 'disco' and r.random() < 0.5)
    s.key(pick(r, ['minor', 'minor', 'dorian', 'phrygian', 'harmonic']) if kind != 'disco'
          else pick(r, ['minor', 'dorian', 'major', 'mixolydian']))
    s.chord_beats = float(pick(r, [4, 8, 8, 16] if kind != 'garage' else [4, 8]))
    if kind == 'garage':
        s.swing, s.swing_unit = r.uniform(0.55, 0.63), 0.25
    elif kind in ('house', 'disco') and r.random() < 0.4:
        s.swing, s.swing_unit = r.uniform(0.52, 0.58), 0.25
    hard = r.random() < 0.6  # off-beat energy above the kick
    s.pump = (r.uniform(0.35, 0.9), r.uniform(0.06, 0.2) * s.spb / 0.47) if r.random() < (
        0.85 if kind in ('house', 'trance') else 0.5) else None
    ghost_pump = s.pump is not None and r.random() < 0.5

    s.drum('kick', 'kick', kick_patch(r, decay=(0.05, 0.3) if kind != 'techno' else (0.08, 0.4)), 0.0,
           rev=0.02 if kind != 'techno' else 0.15)
    if r.random() < 0.7:
        s.drum('clap', 'clap', clap_patch(r), db(r, -9, -2), rev=r.uniform(0.1, 0.4))
    else:
        s.drum('clap', 'snare', snare_patch(r), db(r, -9, -2), rev=r.uniform(0.1, 0.4))
    s.drum('snare', 'snare', snare_patch(r), db(r, -10, -4), rev=0.2)
    s.drum('ohat', 'hat', hat_patch(r, dec=(0.08, 0.35)), db(r, -6, 3) if hard else db(r, -16, -6), rev=0.05)
    s.drum('chat', 'hat', hat_patch(r), db(r, -18, -8))
    voice, patch = pick(r, [('rim', dict(f=r.uniform(1200, 2600), dec=r.uniform(0.01, 0.04), noise=0.4)),
                            ('conga', dict(f=r.uniform(180, 420), dec=r.uniform(0.08, 0.2))),
                            ('cowbell', dict(f=r.uniform(500, 800), dec=r.uniform(0.05, 0.15))),
                            ('tom', dict(f=r.uniform(90, 250), dec=r.uniform(0.1, 0.3), bend=0.4)),
                            ('shaker', dict(fc=r.uniform(5000, 9000), dec=r.uniform(0.03, 0.08), att=r.uniform(0.004, 0.015)))])
    s.drum('perc', voice, patch, db(r, -16, -6), rev=0.2, dly=0.2 if r.random() < 0.3 else 0)
    s.drum('crash', 'crash', crash_patch(r), db(r, -14, -6), rev=0.3)

    bass_kind = {'techno': pick(r, ['bass', 'sub', 'acid']), 'trance': 'bass', 'disco': pick(r, ['ebass', 'bass']),
                 'garage': pick(r, ['sub', 'bass', 'reese']), 'house': pick(r, ['bass', 'sub', 'bass', 'organ'])}[kind]
    bp = synth_patch(r, bass_kind)
    if kind == 'trance' or (hard and r.random() < 0.5):  # sharp: fast attack and decay, bright
        bp['env'] = (0.001, r.uniform(0.04, 0.12), r.uniform(0.0, 0.3), 0.02)
    s.inst('bass', bp, db(r, 0, 6) if hard else db(r, -8, -1), bus='sc' if s.pump and r.random() < 0.6 else 'dry')
    s.inst('pad', synth_patch(r, 'strings' if kind == 'disco' else 'pad'), db(r, -12, -3), rev=0.4, bus='sc' if s.pump else 'dry')
    s.inst('stab', synth_patch(r, pick(r, ['stab', 'organ', 'pluck', 'epiano'])), db(r, -10, -2), rev=0.3,
           dly=r.uniform(0, 0.5), bus='sc' if s.pump and r.random() < 0.5 else 'dry')
    s.inst('lead', synth_patch(r, pick(r, ['lead', 'pluck', 'bell'] if kind != 'disco' else ['brass', 'lead', 'strings'])),
           db(r, -10, -3), rev=0.3, dly=r.uniform(0.1, 0.6))
    s.inst('arp', synth_patch(r, 'pluck'), db(r, -14, -4), rev=0.3, dly=r.uniform(0.2, 0.6), bus='sc' if s.pump else 'dry')
    if kind == 'techno':
        s.drum('rumble', 'kick', dict(kick_patch(r, f1=(35, 50), decay=(0.3, 0.6)), click=0.0, drive=1.0), db(r, -10, -3),
               rev=0.8, bus='sc' if s.pump else 'dry', variants=1)

    # patterns
    if kind == 'garage':
        kick = pick(r, ['X.....X...X.....', 'X.....X.........', 'X.....X...x...x.', 'X.........X..x..|X.....X.........'])
        clap = pick(r, ['....X.......X...', '....X.......X..x'])
        chat = pick(r, ['x.xxx.xxx.xxx.xx', '.xx..xx..xx..xx.', 'xxxxxxxxxxxxxxxx', 'x.x.x.x.x.x.x.x.'])
        ohat = pick(r, ['..x...x...x...x.', '......x.......x.', '..o...o...o...o.'])
    else:
        kick = 'X...X...X...X...'
        clap = pick(r, ['....X.......X...'] * 3 + ['....X.......X..x', '....X...X...X...'] if kind != 'techno'
                    else ['....X.......X...', '................', '....o.......o...'])
        chat = pick(r, ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', 'X.x.X.x.X.x.X.x.', 'xoxxxoxxxoxxxoxx']
                    if kind != 'house' else ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', '.x.x.x.x.x.x.x.x', '................'])
        if kind == 'techno':
            chat = pick(r, ['xxxxxxxxxxxxxxxx', 'xoxxxoxxxoxxxoxx', 'XxoxXxoxXxoxXxox'])
        ohat = pick(r, ['..X...X...X...X.', '..X...X...X...X.', '..x...x...x...X.'])
    perc = pick(r, ['..x..x....x..x..', 'x..x..x...x..x..', '...x..x....x.x..', '.x..x..x..x..x..', '......x.......x.'])
    if kind == 'techno':
        perc = pick(r, ['..x..x..x..x..x.', 'x..x..x..x..x.x.', '...x..x....x.x..', '.x.x..x..x.x..x.'])
    bass = {'house': pick(r, ['..R...R...R...R.', '..R-..R-..R-..R-', '..R...R...R..RO.', '.RRR.RRR.RRR.RRR',
                              '..R..R..R...R.R.', 'R..R..R...R..R..']),
            'techno': pick(r, ['..R...R...R...R.', '.RRR.RRR.RRR.RRR', '.R.R.R.R.R.R.R.R', '..R-..R-..R-..R-']),
            'trance': pick(r, ['.RRR.RRR.RRR.RRR', '.RRR.RRR.RRR.RRR', '..R...R...R...R.', '..RR..RR..RR..RR']),
            'disco': pick(r, ['RO.ORO.ORO.ORO.O', 'R.O.R.O.R.O.R.O.', 'r.O.r.O.r.O.r.O.', 'R-O-R-O-R-O-F-O-']),
            'garage': pick(r, ['R-....R---R.....', 'R-.R..R-....R-..', 'R---..R-..R---..', 'R.....R.R...R...'])}[kind]
    if bass_kind == 'acid':
        bass = ''.join(r.choice(list('RRrOoF..-'), 16))
        bass = 'R' + bass[1:]
    stab = pick(r, ['..C...C...C...C.', '...C..C....C..C.', '..C..C....C..C..', 'C..C..C...C..C..', '.C.C...C.C.C...C',
                    '..C.....C.....C.', '......C-......C.'])
    if kind == 'disco':
        stab = pick(r, ['..c...c...c...c.', '.c.c.c.c.c.c.c.c', 'C-------........'])
    lead_len = int(pick(r, [2, 4]))
    phrase = melody(s, lead_len, density=r.uniform(0.3, 0.8), push=r.uniform(0.2, 0.7), lo_deg=7)
    arp_mode = pick(r, ['up', 'down', 'updown', 'rand'])
    arp_steps = pick(r, [None, None, 'xx.x', 'x.xx', 'xxx.xx.x'])
    pad_push = pick(r, [0.0, 0.0, 0.5, 0.25])

    # form
    intro = edm_intro(r)
    full = {'kick', 'clap', 'ohat', 'chat', 'bass', 'pad', 'stab', 'perc'}
    if kind == 'trance':
        full = {'kick', 'clap', 'ohat', 'chat', 'bass', 'pad', 'arp', 'lead'}
        secs = [Section('intro', 8, intro), Section('groove', 16, {'kick', 'chat', 'ohat', 'bass', 'arp', 'clap'}, True),
                Section('break', 16, {'pad', 'lead', 'arp'} | ({'ghost'} if ghost_pump else set()), True),
                Section('build', int(pick(r, [4, 8])), {'pad', 'arp', 'roll', 'riser', 'lead'} | (
                    {'kick'} if r.random() < 0.3 else set())),
                Section('drop', 16, full | {'crash1'}, True), Section('outro', 8, {'kick', 'chat', 'ohat', 'bass'})]
    else:
        groove = full - ({'stab'} if r.random() < 0.5 else set()) - ({'pad'} if r.random() < 0.3 else set())
        if kind == 'techno':
            groove |= {'rumble'}
            full |= {'rumble', 'lead'} if r.random() < 0.5 else {'rumble'}
        if kind in ('house', 'disco', 'garage') and r.random() < 0.5:
            full |= {'lead'}
        secs = [Section('intro', int(pick(r, [4, 8, 8, 16])), intro),
                Section('groove', 16, groove | {'fill'}, True),
                Section('break', int(pick(r, [4, 8, 8])), pick(r, [{'pad', 'stab'}, {'pad', 'lead'}, {'pad'}, {'pad', 'chat', 'perc'},
                                                                   {'stab', 'ohat'}]) | ({'ghost'} if ghost_pump else set())),
                Section('build', int(pick(r, [2, 4])), {'pad', 'roll', 'riser', 'chat'} | ({'kick'} if r.random() < 0.4 else set())),
                Section('drop', 16, full | {'crash1', 'fill'}, True),
                Section('outro', int(pick(r, [4, 8])), {'kick', 'chat', 'ohat'} | ({'clap'} if r.random() < 0.5 else set()))]
    s.form(secs)
    dropout = r.random() < 0.6  # silence on the build's last beat(s)
    stab_low, stab_extra = pick(r, [55, 60]), ((6,) if r.random() < 0.5 else ())
    roll_name = 'snare' if r.random() < 0.8 else 'clap'

    for bar, sec, i in s.bars():
        P = sec.parts
        last = i == sec.bars - 1
        cut = s.bpb if not (sec.name == 'build' and last and dropout) else float(pick(r, [2, 3, 3.5]))
        if 'crash1' in P and i == 0:
            s.hit('crash', bar, 0)
        if 'kick' in P:
            for k, ch in enumerate(kick.split('|')[bar % len(kick.split('|'))]):
                if ch in VEL and k / 4 < cut and not ('fill' in P and last and k >= 12 and r.random() < 0.3):
                    s.hit('kick', bar, k / 4, VEL[ch])
        elif 'ghost' in P or (s.pump and sec.name in ('break', 'build') and ghost_pump):
            s.pump_times.extend(s.time(bar, b, False) for b in range(s.bpb))
        if 'rumble' in P:
            for b in range(s.bpb):
                s.hit('rumble', bar, b + pick(r, [0.0, 0.5]) if kind == 'techno' and b % 2 else b, 0.8)
        if 'clap' in P:
            s.pat('clap', bar, clap)
        if 'chat' in P:
            s.pat('chat', bar, chat)
        if 'ohat' in P:
            s.pat('ohat', bar, ohat)
        if 'perc' in P:
            s.pat('perc', bar, perc)
        if 'bass' in P:
            s.line('bass', bar, bass, 24 if bass_kind in ('sub', 'reese') else 36)
        if 'pad' in P and (bar * s.bpb) % s.chord_beats == 0 or ('pad' in P and i == 0):
            beats = s.chord_beats - ((bar * s.bpb) % s.chord_beats)
            beats = min(beats, (sec.bars - i) * s.bpb)
            pos = -pad_push if i > 0 or sec.start > 0 else 0.0
            s.note('pad', bar, pos, beats * 0.97 + (pad_push if pos else 0), s.chord(s.chord_deg(bar), 55, 3, (6,)), 0.9,
                   swing=False)
        if 'stab' in P:
            s.comp('stab', bar, stab, low=stab_low, n=3, gate=0.7, extra=stab_extra)
        if 'lead' in P:
            play_phrase(s, 'lead', bar, phrase, lead_len, 60)
        if 'arp' in P:
            arp(s, 'arp', bar, 60, 4, arp_mode, 2, 0.9, steps=arp_steps)
        if 'roll' in P:
            snare_roll(s, roll_name, sec, bar, i)
        if 'riser' in P and i == 0:
            riser(s, sec, db(r, -16, -8))
        if 'fill' in P and last and r.random() < 0.6:
            fill(s, bar, ['snare', 'clap'] if r.random() < 0.5 else ['snare'], start=3.0, rate=4)
    end_hit(s, s.n_bars, ('kick', 'crash'), 'pad', 'bass', bass_base=36)


# ----------------------------------------------------------------------------- other styles

def drum_kit(s, kick=None, snare_dec=(0.08, 0.25), live=True):
    r = s.rng
    s.drum('kick', 'kick', kick or kick_patch(r, lo=(80, 160), decay=(0.06, 0.2)), 0.0, rev=0.05)
    s.drum('snare', 'snare', snare_patch(r, snare_dec), db(r, -6, 0), rev=r.uniform(0.1, 0.4))
    s.drum('chat', 'hat', hat_patch(r), db(r, -16, -6), rev=0.05)
    s.drum('ohat', 'hat', hat_patch(r, dec=(0.1, 0.4)), db(r, -14, -4), rev=0.1)
    s.drum('crash', 'crash', crash_patch(r), db(r, -12, -4), rev=0.3)
    s.drum('ride', 'ride', ride_patch(r), db(r, -16, -8), rev=0.2)
    f = r.uniform(90, 140)
    for k, name in enumerate(('tom1', 'tom2', 'tom3')):
        s.drum(name, 'tom', dict(f=f * (1.8 - 0.4 * k), dec=r.uniform(0.12, 0.3), bend=0.3), db(r, -6, -1), rev=0.2)
    if live:
        s.drum('ghost', 'snare', snare_patch(r, (0.04, 0.1)), db(r, -20, -14))


def generic_song(s, kind):
    """Every style other than the electronic 4/4 ones."""
    r = s.rng
    U = r.uniform
    if kind == 'dubstep':
        s.setup(round(U(138, 142)))
        jitter_vel(s, False)
        s.key(pick(r, ['minor', 'phrygian', 'harmonic']))
        s.chord_beats = 8.0
        drum_kit(s, kick_patch(r, decay=(0.08, 0.3)), live=False)
        s.drums['snare']['g'] *= 1.5
        kick = pick(r, ['X.........X.....', 'X.......X.......', 'X..........X....|X.........X..X..', 'X.....X...X.....'])
        snare = pick(r, ['........X.......', '........X.......', '........X.....x.'])
        hats = pick(r, ['x.x.x.x.x.x.x.x.', '..x...x...x...x.', 'x..x..x..x..x..x', 'x.xxx.xxx.xxx.xx'])
        s.inst('bass', synth_patch(r, 'wobble'), db(r, -4, 4))
        s.insts['bass']['p']['lfo'] = float(pick(r, [1, 2, 3, 4, 1.5])) / s.spb
        bassline = pick(r, ['R-------R---R---', 'R-----R-----R---', 'R---R---R-------', 'R-------O-------'])
        s.inst('pad', synth_patch(r, 'pad'), db(r, -14, -6), rev=0.5)
        s.inst('lead', synth_patch(r, pick(r, ['lead', 'bell', 'pluck'])), db(r, -12, -5), rev=0.4, dly=0.4)
        s.inst('sub', synth_patch(r, 'sub'), db(r, -6, 0))
        parts_full = {'kick', 'snare', 'hats', 'bass', 'sub'}
        secs = [Section('intro', 8, pick(r, [{'pad'}, {'pad', 'lead'}, {'hats', 'pad'}])),
                Section('build', 4, {'pad', 'roll', 'riser'}), Section('drop', 16, parts_full | {'crash1'}, True),
                Section('break', 8, {'pad', 'lead', 'sub'}), Section('drop2', 16, parts_full | {'crash1', 'lead'}, True),
                Section('outro', 4, {'pad', 'hats'})]
    elif kind == 'dnb':
        s.setup(round(U(160, 176)))
        jitter_vel(s, False)
        s.key(pick(r, ['minor', 'dorian']))
        s.chord_beats = 8.0
        drum_kit(s, kick_patch(r, decay=(0.05, 0.15)), snare_dec=(0.06, 0.16), live=False)
        kick = pick(r, ['X.........X.....', 'X.........X.....|X.X.......X.....', 'X.....X...X.....', 'X.........x..X..'])
        snare = pick(r, ['....X.......X...', '....X.......X...|....X..g....X.g.', '....X..g.g..X...'])
        hats = pick(r, ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', 'x.xxx.xxx.xxx.xx', '..x...x...x...x.'])
        s.inst('bass', synth_patch(r, pick(r, ['reese', 'sub', 'reese'])), db(r, -4, 3))
        bassline = pick(r, ['R-------R---F---', 'R-----R-----A---', 'R---------R-R---', 'R-------T-------'])
        s.inst('pad', synth_patch(r, 'pad'), db(r, -14, -6), rev=0.5)
        s.inst('lead', synth_patch(r, pick(r, ['pluck', 'bell', 'epiano'])), db(r, -12, -5), rev=0.4, dly=0.5)
        parts_full = {'kick', 'snare', 'hats', 'bass', 'pad'}
        secs = [Section('intro', 16, pick(r, [{'pad'}, {'pad', 'hats'}, {'pad', 'lead'}])),
                Section('build', 4, {'pad', 'roll', 'riser'}), Section('drop', 32, parts_full | {'crash1', 'fill'}, True),
                Section('break', 16, {'pad', 'lead'}), Section('drop2', 32, parts_full | {'crash1', 'lead', 'fill'}, True),
                Section('outro', 8, {'hats', 'pad'})]
    elif kind == 'breakbeat':
        s.setup(round(U(100, 130)))
        jitter_vel(s, r.random() < 0.3)
        s.key(pick(r, ['minor', 'dorian', 'mixolydian']))
        s.chord_beats = float(pick(r, [4, 8]))
        if r.random() < 0.4:
            s.swing = U(0.52, 0.6)
        drum_kit(s, kick_patch(r, decay=(0.08, 0.25)), live=True)
        big = r.random() < 0.5  # big beat: distorted breaks
        if big:
            for d in ('kick', 'snare'):
                s.drums[d]['v'] = [norm(np.tanh(4 * v)) for v in s.drums[d]['v']]
        kick = pick(r, ['X.X.......X.....', 'X.........XX....', 'X.X.......X..x..|X.X...X...X.....', 'X......X..X.....'])
        snare = pick(r, ['....X.......X...', '....X..g.g..X..g', '....X.......X.g.|....X..g....X...', '....X...g...X...'])
        hats = pick(r, ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', 'x.xxx.xxx.xxx.xx'])
        s.inst('bass', synth_patch(r, pick(r, ['acid', 'bass', 'ebass'])), db(r, -4, 3))
        bassline = ''.join(r.choice(list('RR..-rO'), 16))
        bassline = 'R' + bassline[1:]
        s.inst('pad', synth_patch(r, pick(r, ['pad', 'strings', 'organ'])), db(r, -14, -6), rev=0.4)
        s.inst('lead', synth_patch(r, pick(r, ['stab', 'lead', 'brass'])), db(r, -10, -4), rev=0.3, dly=0.3)
        parts_full = {'kick', 'snare', 'hats', 'bass', 'lead', 'ghostsn'}
        secs = [Section('intro', 4, pick(r, [{'hats', 'kick', 'snare'}, {'pad'}, {'bass'}])),
                Section('groove', 16, {'kick', 'snare', 'hats', 'bass', 'fill'}, True),
                Section('break', 8, {'pad', 'hats'}), Section('build', 4, {'roll', 'riser', 'bass'}),
                Section('drop', 16, parts_full | {'crash1', 'fill'}, True), Section('outro', 4, {'kick', 'snare', 'hats'})]
    elif kind == 'boombap':
        s.setup(round(U(85, 98)))
        jitter_vel(s, True)
        s.key(pick(r, ['minor', 'dorian', 'major']))
        s.chord_beats = float(pick(r, [4, 8]))
        s.swing, s.swing_unit = U(0.56, 0.66), 0.25
        drum_kit(s, kick_patch(r, lo=(70, 130), decay=(0.08, 0.25)), live=True)
        s.late['snare'] = U(0.0, 0.012)
        kick = pick(r, ['X.........X.....', 'X......X..X.....', 'X.x.......X..x..', 'X.........XX...x|X......X..X.....'])
        snare = pick(r, ['....X.......X...', '....X.......X..g', '....X..g....X...'])
        hats = pick(r, ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', 'x.xxx.xxx.xxx.xx', 'X.x.X.x.X.x.X.x.'])
        s.inst('bass', synth_patch(r, pick(r, ['sub', 'upright', 'ebass'])), db(r, -6, 2))
        bassline = None  # follows the kick
        s.inst('pad', synth_patch(r, pick(r, ['epiano', 'piano', 'strings', 'organ'])), db(r, -10, -3), rev=0.3)
        s.inst('lead', synth_patch(r, pick(r, ['bell', 'flute', 'brass', 'epiano'])), db(r, -12, -5), rev=0.3, dly=0.2)
        parts_full = {'kick', 'snare', 'hats', 'bass', 'comp'}
        secs = [Section('intro', 4, pick(r, [{'comp'}, {'comp', 'hats'}, {'kick', 'snare'}])),
                Section('verse', 16, parts_full | {'fill'}, True), Section('hook', 8, parts_full | {'lead'}),
                Section('verse2', 16, parts_full | {'fill'}, True), Section('hook2', 8, parts_full | {'lead'}),
                Section('outro', 4, {'comp', 'hats'})]
    elif kind == 'trap':
        s.setup(round(U(130, 150)))
        jitter_vel(s, False)
        s.key(pick(r, ['minor', 'harmonic', 'phrygian']))
        s.chord_beats = 8.0
        drum_kit(s, kick_patch(r, decay=(0.08, 0.3)), live=False)
        s.drum('clap', 'clap', clap_patch(r), db(r, -4, 2), rev=0.3)
        kick = pick(r, ['X.......X.X.....', 'X......X...X....', 'X.....X.........|X..X......X.....', 'X.........X...X.'])
        snare = '........X.......'
        hats = None  # rolls
        s.inst('bass', synth_patch(r, '808'), db(r, -2, 4))
        s.inst('pad', synth_patch(r, pick(r, ['pad', 'bell', 'strings'])), db(r, -12, -5), rev=0.5)
        s.inst('lead', synth_patch(r, pick(r, ['bell', 'pluck', 'flute'])), db(r, -10, -4), rev=0.4, dly=0.3)
        parts_full = {'kick', 'snare', 'hats', 'bass', 'lead'}
        secs = [Section('intro', 4, pick(r, [{'lead'}, {'pad', 'lead'}, {'pad'}])),
                Section('hook', 8, parts_full | {'crash1'}, True), Section('verse', 16, parts_full - {'lead'} | {'pad'}, True),
                Section('hook2', 8, parts_full | {'crash1'}, True), Section('outro', 4, {'lead', 'pad'})]
    elif kind == 'reggae':
        s.setup(round(U(70, 90)))
        jitter_vel(s, True)
        s.key(pick(r, ['major', 'minor', 'dorian']))
        s.chord_beats = float(pick(r, [4, 8]))
        if r.random() < 0.6:
            s.swing, s.swing_unit = U(0.55, 0.67), 0.25
        drum_kit(s, kick_patch(r, lo=(80, 140), decay=(0.1, 0.3)), live=True)
        s.drum('rim', 'rim', dict(f=U(1400, 2400), dec=U(0.01, 0.04), noise=0.5), db(r, -6, 0), rev=0.3)
        s.late['rim'] = s.late['snare'] = U(0.0, 0.01)
        kick = '........X.......'
        snare = '........X.......'
        hats = pick(r, ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', 'x..xx..xx..xx..x', 'x.x.x.x.x.x.x.x.'])
        s.inst('bass', synth_patch(r, pick(r, ['sub', 'ebass', 'upright'])), db(r, -2, 4))
        bassline = pick(r, ['....R-.F..R-O...', '..R-..R-F...R.T.', '....R.R.F-..R-..', '.R...R-.F..R-...'])
        s.inst('skank', synth_patch(r, 'skank'), db(r, -8, 0), rev=0.3, dly=0.2 if r.random() < 0.4 else 0)
        s.inst('organ', synth_patch(r, 'organ'), db(r, -16, -8), rev=0.2)
        s.inst('lead', synth_patch(r, pick(r, ['brass', 'flute', 'lead'])), db(r, -10, -4), rev=0.4, dly=0.3)
        parts_full = {'kick', 'rim', 'hats', 'bass', 'skank', 'organ'}
        secs = [Section('intro', 4, pick(r, [{'skank'}, {'skank', 'organ'}, {'hats', 'rim'}])),
                Section('verse', 16, parts_full | {'fill'}, True), Section('chorus', 8, parts_full | {'lead'}),
                Section('dub', 8, {'kick', 'rim', 'bass', 'hats'}), Section('chorus2', 8, parts_full | {'lead'}, True),
                Section('outro', 4, {'skank', 'bass'})]
    elif kind == 'reggaeton':
        s.setup(round(U(90, 100)))
        jitter_vel(s, False)
        s.key(pick(r, ['minor', 'dorian', 'major']))
        s.chord_beats = float(pick(r, [4, 8]))
        drum_kit(s, kick_patch(r, decay=(0.08, 0.25)), live=False)
        kick = 'X...X...X...X...'
        snare = pick(r, ['...X..X....X..X.', '...X..X....X..X.', '...X..X.X..X..X.'])
        hats = pick(r, ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', '..x...x...x...x.'])
        s.inst('bass', synth_patch(r, pick(r, ['sub', '808', 'bass'])), db(r, -4, 2))
        bassline = pick(r, ['R..R..R.R..R..R.', 'R-.R-.R-R-.R-.R-', 'R...R...R...R...'])
        s.inst('pad', synth_patch(r, pick(r, ['pluck', 'stab', 'pad'])), db(r, -10, -3), rev=0.3)
        s.inst('lead', synth_patch(r, pick(r, ['pluck', 'lead', 'bell'])), db(r, -10, -4), rev=0.3, dly=0.3)
        parts_full = {'kick', 'snare', 'hats', 'bass', 'comp'}
        secs = [Section('intro', 4, pick(r, [{'comp'}, {'comp', 'lead'}, {'snare', 'comp'}])),
                Section('verse', 16, parts_full | {'fill'}, True), Section('chorus', 8, parts_full | {'lead', 'crash1'}),
                Section('verse2', 8, parts_full, True), Section('chorus2', 8, parts_full | {'lead', 'crash1'}, True),
                Section('outro', 4, {'comp', 'hats'})]
    elif kind in ('pop_rock', 'punk'):
        s.setup(round(U(90, 150)) if kind == 'pop_rock' else round(U(170, 200)))
        jitter_vel(s, True)
        s.key(pick(r, ['major', 'major', 'minor', 'mixolydian']))
        s.chord_beats = float(pick(r, [4, 4, 8, 2])) if kind == 'pop_rock' else float(pick(r, [4, 8]))
        drum_kit(s, live=True)
        if kind == 'pop_rock':
            kick = pick(r, ['X.......X.X.....', 'X......XX.......', 'X.......X.......', 'X.....X.X.....x.', 'X.......X..x..X.'])
            snare = pick(r, ['....X.......X...', '....X.......X...', '....X.......X..g'])
            hats = pick(r, ['x.x.x.x.x.x.x.x.', 'X.x.X.x.X.x.X.x.', 'xxxxxxxxxxxxxxxx'])
            guitar = pick(r, ['C.c.C.c.C.c.C.c.', 'cccccccccccccccc', 'C-c-C-c-C-c-C-c-', 'C--c--C---c-C-c-', 'C-.cC-.cC-.cC-.c'])
        else:
            kick = pick(r, ['X.......X.......', 'X...X...X...X...'])
            snare = '....X.......X...'
            hats = pick(r, ['x...x...x...x...', 'x.x.x.x.x.x.x.x.'])
            guitar = pick(r, ['C.c.C.c.C.c.C.c.', 'C-C-C-C-C-C-C-C-'])
        s.inst('guitar', synth_patch(r, 'guitar'), db(r, -8, 0), rev=0.2)
        s.inst('bass', synth_patch(r, 'ebass'), db(r, -6, 0))
        bassline = None  # follows the kick, or 8ths
        s.inst('lead', synth_patch(r, pick(r, ['lead', 'guitar', 'brass', 'piano'])), db(r, -10, -3), rev=0.3, dly=0.2)
        s.inst('pad', synth_patch(r, pick(r, ['organ', 'strings', 'piano'])), db(r, -16, -8), rev=0.3)
        parts_full = {'kick', 'snare', 'hats', 'bass', 'guitar'}
        secs = [Section('intro', 4, pick(r, [{'guitar'}, {'guitar', 'hats'}, parts_full, {'pad'}])),
                Section('verse', 8, parts_full | {'fill'}, True), Section('chorus', 8, parts_full | {'lead', 'crash1', 'ride', 'fill'}),
                Section('verse2', 8, parts_full | {'fill'}, True), Section('chorus2', 8, parts_full | {'lead', 'crash1', 'fill'}),
                Section('bridge', 4, {'guitar', 'pad', 'bass'}), Section('chorus3', 8, parts_full | {'lead', 'crash1', 'fill'}, True)]
    elif kind == 'swing_jazz':
        s.setup(round(U(110, 200)))
        jitter_vel(s, True)
        s.key(pick(r, ['major', 'minor', 'dorian']))
        s.chord_beats = float(pick(r, [4, 4, 2]))
        s.swing, s.swing_unit = U(0.6, 0.68), 0.5
        drum_kit(s, kick_patch(r, lo=(70, 110), decay=(0.1, 0.25)), snare_dec=(0.05, 0.15), live=True)
        s.drum('pedal', 'hat', hat_patch(r, dec=(0.02, 0.05)), db(r, -12, -4))
        s.drums['ride']['g'] = 10 ** (db(r, -6, 0) / 20)
        s.inst('bass', synth_patch(r, 'upright'), db(r, -4, 2))
        s.inst('comp', synth_patch(r, pick(r, ['piano', 'epiano', 'organ'])), db(r, -10, -3), rev=0.2)
        s.inst('lead', synth_patch(r, pick(r, ['brass', 'flute', 'lead'])), db(r, -8, -2), rev=0.3)
        kick = snare = hats = bassline = None
        parts_full = {'ride', 'pedal', 'walk', 'comp', 'ghostsn'}
        secs = [Section('intro', 4, pick(r, [{'comp'}, {'ride', 'pedal'}, {'walk'}, {'comp', 'walk'}])),
                Section('head', 16, parts_full | {'lead'}, True), Section('solo', 16, parts_full | {'lead', 'fill'}, True),
                Section('head2', 16, parts_full | {'lead'}, True), Section('outro', 4, parts_full)]
    elif kind == 'orchestral':
        three = r.random() < 0.4
        s.setup(round(U(60, 120)), 3 if three else 4, 4, '3/4' if three else '4/4')
        jitter_vel(s, True)
        s.jitter = U(0.003, 0.007)
        s.key(pick(r, ['major', 'minor', 'harmonic', 'dorian']))
        s.chord_beats = float(pick(r, [s.bpb, s.bpb, s.bpb * 2, s.bpb / 2 if not three else 1]))
        s.drum('timpani', 'timpani', dict(f=hz(s.deg(0, 36)), dec=U(0.6, 1.8)), db(r, -6, 0), rev=0.5)
        s.drum('crash', 'crash', crash_patch(r), db(r, -14, -6), rev=0.6)
        s.inst('strings', synth_patch(r, 'strings'), db(r, -6, 0), rev=0.6)
        s.inst('brass', synth_patch(r, 'brass'), db(r, -8, -2), rev=0.5)
        s.inst('pizz', synth_patch(r, 'pizz'), db(r, -10, -3), rev=0.5)
        s.inst('lead', synth_patch(r, pick(r, ['flute', 'strings', 'brass'])), db(r, -6, 0), rev=0.5)
        s.inst('bass', synth_patch(r, pick(r, ['strings', 'pizz'])), db(r, -8, -2), rev=0.4)
        kick = snare = hats = bassline = None
        secs = [Section('intro', 4, pick(r, [{'strings'}, {'strings', 'bass'}, {'pizz'}])),
                Section('theme', 8, {'strings', 'bass', 'lead', 'pizz'}, True),
                Section('tutti', 8, {'strings', 'bass', 'lead', 'brass', 'timp'}, True),
                Section('quiet', 4, {'strings', 'lead'}), Section('theme2', 8, {'strings', 'bass', 'lead', 'pizz', 'timp'}, True),
                Section('coda', 4, {'strings', 'bass', 'brass', 'timp'})]
    elif kind == 'chiptune':
        s.setup(round(U(120, 180)))
        jitter_vel(s, False)
        s.jitter = 0.0
        s.key(pick(r, ['major', 'minor', 'mixolydian', 'dorian']))
        s.chord_beats = float(pick(r, [4, 8, 2]))
        if r.random() < 0.25:
            s.swing, s.swing_unit = U(0.55, 0.65), 0.25
        s.drum('kick', 'chipkick', dict(f0=U(100, 250), ptau=U(0.01, 0.03), dec=U(0.05, 0.12), tri=r.random() < 0.6), db(r, -4, 0))
        s.drum('snare', 'chipnoise', dict(rate=U(3000, 9000), dec=U(0.05, 0.15)), db(r, -6, 0))
        s.drum('chat', 'chipnoise', dict(rate=U(15000, 40000), dec=U(0.01, 0.03)), db(r, -14, -6))
        kick = pick(r, ['X.......X.......', 'X.....X.X.......', 'X...X...X...X...', 'X.......X..X....'])
        snare = pick(r, ['....X.......X...', '....X.......X.x.', '........X.......'])
        hats = pick(r, ['x.x.x.x.x.x.x.x.', 'xxxxxxxxxxxxxxxx', '..x...x...x...x.'])
        s.inst('bass', synth_patch(r, 'chiptri'), db(r, -4, 2))
        bassline = pick(r, ['R.R.O.R.R.R.O.R.', 'R-R-R-R-F-F-O-O-', 'R.O.R.O.R.O.R.O.', 'R---R---F---O---'])
        s.inst('lead', synth_patch(r, 'chip'), db(r, -6, 0), dly=0.2 if r.random() < 0.3 else 0)
        s.inst('arp', synth_patch(r, 'chip'), db(r, -12, -5))
        parts_full = {'kick', 'snare', 'hats', 'bass', 'lead', 'arp'}
        secs = [Section('intro', 4, pick(r, [{'arp'}, {'bass', 'arp'}, {'lead'}, {'hats', 'bass'}])),
                Section('A', 8, parts_full - {'arp'}, True), Section('B', 8, parts_full | {'fill'}, True),
                Section('C', 8, {'arp', 'bass', 'hats'}), Section('A2', 8, parts_full | {'fill'}, True),
                Section('outro', 4, {'arp', 'bass'})]
    elif kind == 'waltz':
        six = r.random() < 0.45
        if six:
            s.setup(round(U(50, 100)), 2, 3, '6/8')
        else:
            s.setup(round(U(90, 180)), 3, 4, '3/4')
        jitter_vel(s, True)
        s.key(pick(r, ['major', 'minor', 'harmonic']))
        s.chord_beats = float(s.bpb * pick(r, [1, 1, 2]))
        s.inst('bass', synth_patch(r, pick(r, ['upright', 'pizz', 'ebass'])), db(r, -4, 2))
        s.inst('comp', synth_patch(r, pick(r, ['accordion', 'piano', 'strings', 'pizz', 'organ'])), db(r, -8, -2), rev=0.3)
        s.inst('lead', synth_patch(r, pick(r, ['flute', 'accordion', 'strings', 'lead'])), db(r, -6, 0), rev=0.3)
        if r.random() < 0.5:
            s.drum('chat', 'hat', hat_patch(r), db(r, -20, -12))
            s.drum('kick', 'kick', kick_patch(r, lo=(80, 120), decay=(0.08, 0.2)), db(r, -10, -4))
        kick = snare = hats = bassline = None
        parts_full = {'bass', 'comp', 'lead', 'kick', 'chat'}
        secs = [Section('intro', 4, pick(r, [{'comp'}, {'bass', 'comp'}])), Section('A', 8, parts_full, True),
                Section('B', 8, parts_full, True), Section('A2', 8, parts_full, True), Section('coda', 4, {'bass', 'comp'})]
    else:
        raise ValueError(kind)

    s.form(secs)
    phrase_bars = int(pick(r, [2, 4]))
    sub = s.sub if s.sub == 3 else 4
    phrase = melody(s, phrase_bars, density=U(0.3, 0.7), push=U(0.1, 0.6) if kind != 'swing_jazz' else 0.4,
                    lo_deg=7, sub=sub if kind != 'swing_jazz' else 2)
    rolls = r.random() < 0.7
    guitar_low = pick(r, [40, 45])
    organ = pick(r, ['...c...c...c...c', '..cc..cc..cc..cc'])
    comp = pick(r, ['C-------........', 'C---------------', 'C.....C.........', '..C...C...C...C.', 'C--.C--.....C-..'])
    if kind == 'reggaeton':
        comp = pick(r, ['...C..C....C..C.', 'C--C--C-C--C--C-', '..C...C...C...C.'])
    for bar, sec, i in s.bars():
        P = sec.parts
        last = i == sec.bars - 1
        if 'crash1' in P and i == 0:
            s.hit('crash', bar, 0)
        if kind == 'swing_jazz':
            jazz_bar(s, bar, P, last)
        elif kind == 'orchestral':
            orchestral_bar(s, bar, sec, i, P)
        elif kind == 'waltz':
            waltz_bar(s, bar, P)
        else:
            if 'kick' in P and kick:
                s.pat('kick', bar, kick)
            if 'snare' in P and snare:
                s.pat('clap' if kind == 'trap' else 'snare', bar, snare)
            if 'rim' in P:
                s.pat('rim', bar, '........X.......')
            if 'ghostsn' in P or (kind == 'boombap' and 'snare' in P and r.random() < 0.3):
                s.pat('ghost', bar, pick(r, ['.......g.g......', '..g......g....g.', '...........g..g.']))
            if 'hats' in P:
                if kind == 'trap':
                    trap_hats(s, bar)
                else:
                    s.pat('ride' if 'ride' in P else 'chat', bar, hats)
                    if kind in ('pop_rock', 'breakbeat') and r.random() < 0.2:
                        s.hit('ohat', bar, s.bpb - 0.5)
            if 'bass' in P:
                if kind == 'trap':
                    trap_bass(s, bar, kick)
                elif bassline:
                    s.line('bass', bar, bassline, 36 if kind not in ('dubstep', 'reggae', 'reggaeton') else 24)
                    if 'sub' in P and 'sub' in s.insts:
                        s.note('sub', bar, 0, s.bpb * 0.95, s.deg(s.chord_deg(bar), 24), 0.8)
                else:
                    kick_bass(s, bar, kick if kind != 'punk' else 'R.R.R.R.R.R.R.R.')
            if 'sub' in P and 'bass' not in P:
                s.note('sub', bar, 0, s.bpb * 0.95, s.deg(s.chord_deg(bar), 24), 0.8)
            if 'guitar' in P:
                s.comp('guitar', bar, guitar, low=guitar_low, n=1, extra=(4, 7), gate=0.9, stack=True)
            if 'skank' in P:
                s.comp('skank', bar, '..C...C...C...C.', low=60, n=3, gate=0.6)
            if 'organ' in P:
                s.comp('organ', bar, organ, low=55, n=3, gate=0.5)
            if 'comp' in P:
                s.comp('pad', bar, comp, low=55, n=3, gate=0.9, extra=(6,))
            if 'pad' in P and (bar * s.bpb) % s.chord_beats == 0:
                s.note('pad', bar, 0, s.chord_beats * 0.97, s.chord(s.chord_deg(bar), 55, 3), 0.8, swing=False)
            if 'lead' in P:
                play_phrase(s, 'lead', bar, phrase, phrase_bars, 60)
            if 'arp' in P:
                arp(s, 'arp', bar, 60, 8 if s.bpm < 150 else 4, pick(r, ['up', 'updown']), 2, 0.8, gate=0.9)
            if kind == 'chiptune' and 'lead' in P and rolls and (bar * s.bpb) % s.chord_beats == 0:
                chip_arp_chord(s, bar)
            if 'roll' in P:
                snare_roll(s, 'snare', sec, bar, i)
            if 'riser' in P and i == 0:
                riser(s, sec, db(r, -16, -8))
            if 'fill' in P and last and r.random() < 0.7 and 'snare' in s.drums:
                if kind in ('pop_rock', 'punk', 'breakbeat', 'boombap', 'reggae'):
                    fill(s, bar, ['snare', 'tom1', 'tom2', 'tom3'], start=float(pick(r, [2, 3])), rate=4 if s.bpm < 160 else 2)
                else:
                    fill(s, bar, ['snare'], start=3.0, rate=4)
    if kind == 'orchestral':
        s.hit('timpani', s.n_bars, 0)
        s.note('strings', s.n_bars, 0, s.bpb, s.chord(s.prog[0], 55, 3), 1.0)
        s.note('bass', s.n_bars, 0, s.bpb, s.deg(s.prog[0], 36), 1.0)
    elif kind in ('waltz', 'swing_jazz'):
        name = 'comp'
        s.note(name, s.n_bars, 0, 2, s.chord(s.prog[0], 55, 3), 1.0)
        s.note('bass', s.n_bars, 0, 2, s.deg(s.prog[0], 36), 1.0)
        if 'crash' in s.drums:
            s.hit('crash', s.n_bars, 0)
    else:
        inst = 'guitar' if 'guitar' in s.insts else 'pad' if 'pad' in s.insts else 'lead'
        end_hit(s, s.n_bars, ('kick', 'crash'), inst, 'bass')


def kick_bass(s, bar, kick):
    """Bass notes on the kick's positions (pop/rock, boom-bap), each held to the next."""
    p = kick.split('|')[bar % len(kick.split('|'))]
    hits = [i for i, ch in enumerate(p) if ch not in '.-']
    for k, i in enumerate(hits):
        j = hits[k + 1] if k + 1 < len(hits) else len(p)
        pos = i / 4
        s.note('bass', bar, pos, (j - i) / 4 * 0.9, s.deg(s.chord_deg(bar, pos), 36), 1.0 if i % 4 == 0 else 0.8)


def trap_hats(s, bar):
    """8th or 16th hats with 1/32 and triplet rolls."""
    r = s.rng
    base = 2 if r.random() < 0.4 else 4
    for b in range(s.bpb):
        roll = r.random()
        if roll < 0.2:  # 1/32 roll on this beat
            for k in range(8):
                s.hit('chat', bar, b + k / 8, 0.5 + 0.5 * k / 8, swing=False)
        elif roll < 0.32:  # triplet 16ths
            for k in range(6):
                s.hit('chat', bar, b + k / 6, 0.7, swing=False)
        else:
            for k in range(base):
                s.hit('chat', bar, b + k / base, 1.0 if k == 0 else 0.7)
    if r.random() < 0.3:
        s.hit('ohat', bar, s.bpb - 0.5, 0.8)


def trap_bass(s, bar, kick):
    """808 notes on the kicks, long, some sliding in from the previous pitch."""
    r = s.rng
    p = kick.split('|')[bar % len(kick.split('|'))]
    hits = [i for i, ch in enumerate(p) if ch not in '.-']
    prev = getattr(s, '_prev808', None)
    for k, i in enumerate(hits):
        j = hits[k + 1] if k + 1 < len(hits) else len(p)
        pos = i / 4
        d = s.chord_deg(bar, pos) + (int(pick(r, [0, 0, 0, 4, 7])) if k else 0)
        m = s.deg(d, 24)
        if m < 28:
            m += 12
        glide = float(prev - m) if prev is not None and prev != m and r.random() < 0.4 else 0.0
        s.note('bass', bar, pos, (j - i) / 4 * 0.95, m, 1.0, glide=glide)
        prev = m
    s._prev808 = prev


def jazz_bar(s, bar, P, last):
    r = s.rng
    if 'ride' in P:
        s.pat('ride', bar, 'X..X.xX..X.x' if r.random() < 0.85 else 'X..X..X..X.x')
    if 'pedal' in P:
        s.pat('pedal', bar, '.x.x' if s.bpb == 4 else '.xx')
    if 'ghostsn' in P and r.random() < 0.5:
        for _ in range(int(r.integers(1, 3))):
            s.hit('ghost', bar, int(r.integers(0, 4)) + pick(r, [0.0, 2 / 3]), 0.8, swing=False)
    if 'fill' in P and last:
        for k in range(6):
            s.hit('snare', bar, 2 + k / 3, 0.6 + 0.07 * k, swing=False)
    if 'walk' in P:
        d = s.chord_deg(bar)
        nxt = s.deg(s.chord_deg(bar + 1), 36)
        tones = [s.deg(d, 36), s.deg(d + int(pick(r, [1, 2, 4])), 36), s.deg(d + int(pick(r, [2, 4, 5])), 36),
                 nxt + int(pick(r, [-1, 1, -2]))]
        for b in range(4):
            if s.chord_beats == 2 and b == 2:
                tones[2] = s.deg(s.chord_deg(bar, 2), 36)
            s.note('bass', bar, b, 0.85, tones[b], 1.0 if b % 2 == 0 else 0.85)
    if 'comp' in P:
        rhythm = pick(r, [[(0, 0.5), (1.5, 0.5)], [(1.5, 1.0), (3.5, 0.5)], [(0.5, 0.4), (2.5, 0.4)], [(3.5, 0.5)],
                          [(0, 1), (2, 1)], [(1.5, 0.5), (2.5, 0.5)]])
        for pos, beats in rhythm:
            s.note('comp', bar, pos, beats, s.chord(s.chord_deg(bar, pos + 0.51), 52, 3, (6,)), 0.8)
    if 'lead' in P:
        # a head on swung 8ths, some pushed
        for k in range(8):
            if r.random() < 0.55:
                pos = k / 2
                d = s.chord_deg(bar, pos) + int(pick(r, [0, 2, 4, 6, 7, 9]))
                s.note('lead', bar, pos, 0.45, s.deg(d, 60), 1.0 if k % 2 == 0 else 0.85)


def orchestral_bar(s, bar, sec, i, P):
    r = s.rng
    cb = s.chord_beats
    for b in range(s.bpb):
        if (bar * s.bpb + b) % cb == 0 or b == 0:
            beats = min(cb - ((bar * s.bpb + b) % cb), s.bpb - b if cb <= s.bpb else cb)
            d = s.chord_deg(bar, b)
            if 'strings' in P:
                s.note('strings', bar, b, beats * 0.98, s.chord(d, 55, 3), 0.7 + 0.3 * (i / max(1, sec.bars)))
            if 'bass' in P:
                s.note('bass', bar, b, beats * 0.95, s.deg(d, 36), 0.9)
            if 'brass' in P and (b == 0 or r.random() < 0.5):
                s.note('brass', bar, b, min(beats, 1.5) * 0.9, s.chord(d, 52, 3), 0.9)
    if 'pizz' in P:
        step = 1 if s.bpm > 90 or r.random() < 0.5 else 0.5
        for k in range(int(s.bpb / step)):
            pos = k * step
            d = s.chord_deg(bar, pos)
            s.note('pizz', bar, pos, 0.3, s.deg(d + int(pick(r, [0, 2, 4, 7])), 48), 1.0 if pos == 0 else 0.7)
    if 'timp' in P and (i % 2 == 0 or i == sec.bars - 1):
        s.hit('timpani', bar, 0, 1.0)
        if i == sec.bars - 1 and r.random() < 0.5:
            for k in range(int(s.bpb * 4) - 4, int(s.bpb * 4)):
                s.hit('timpani', bar, k / 4, 0.4 + 0.1 * (k % 4), swing=False)
    if 'lead' in P:
        if not hasattr(s, '_orch_phrase'):
            s._orch_phrase = melody(s, 2, density=r.uniform(0.25, 0.5), push=r.uniform(0.2, 0.5), lo_deg=7, sub=2)
        play_phrase(s, 'lead', bar, s._orch_phrase, 2, 60, 0.9)


def waltz_bar(s, bar, P):
    r = s.rng
    d = s.chord_deg(bar)
    if s.meter == '6/8':  # two dotted-quarter beats of three 8ths
        if 'bass' in P:
            s.note('bass', bar, 0, 0.6, s.deg(d, 36), 1.0)
            s.note('bass', bar, 1, 0.6, s.deg(d + 4, 36), 0.85)
        if 'comp' in P:
            for pos in (1 / 3, 2 / 3, 4 / 3, 5 / 3):
                s.note('comp', bar, pos, 0.25, s.chord(d, 55, 3), 0.7)
        if 'kick' in P:
            s.hit('kick', bar, 0)
            s.hit('kick', bar, 1, 0.7)
        if 'chat' in P:
            for k in range(6):
                s.hit('chat', bar, k / 3, 0.8 if k % 3 == 0 else 0.5)
    else:
        if 'bass' in P:
            s.note('bass', bar, 0, 0.9, s.deg(d, 36) if bar % 2 == 0 else s.deg(d + 4, 36), 1.0)
        if 'comp' in P:
            s.note('comp', bar, 1, 0.6, s.chord(d, 55, 3), 0.7)
            s.note('comp', bar, 2, 0.6, s.chord(d, 55, 3), 0.65)
        if 'kick' in P:
            s.hit('kick', bar, 0)
        if 'chat' in P:
            s.hit('chat', bar, 1, 0.7)
            s.hit('chat', bar, 2, 0.6)
    if 'lead' in P:
        if not hasattr(s, '_waltz_phrase'):
            s._waltz_phrase = melody(s, 4, density=r.uniform(0.3, 0.6), push=r.uniform(0.1, 0.4), lo_deg=7,
                                     sub=3 if s.meter == '6/8' else 2)
        play_phrase(s, 'lead', bar, s._waltz_phrase, 4, 60, 0.9)


def chip_arp_chord(s, bar):
    """A frame-rate arpeggio (notes change every 1-3 frames of 1/60 s) held for one chord."""
    r = s.rng
    sr = s.sr
    d = s.chord_deg(bar)
    notes = [s.deg(d + k, 60) for k in (0, 2, 4)] + ([s.deg(d, 72)] if r.random() < 0.5 else [])
    dur = s.chord_beats * s.spb * 0.95
    n = int(dur * sr)
    frame = int(sr / 60 * int(r.integers(1, 4)))
    idx = (np.arange(n) // frame) % len(notes)
    freq = np.array([hz(m) for m in notes])[idx]
    x = osc('pulse', freq, n, sr, 0.0, float(pick(r, [0.125, 0.25]))) * adsr(n, sr, dur - 0.01, 0.001, 1, 1, 0.01)
    s.put('dry', s.time(bar, 0), x, 10 ** (db(r, -16, -8) / 20))


# ----------------------------------------------------------------------------- main

def make(style, seed):
    s = Song(style, seed)
    s.vel_sd = 0.0
    if dict(STYLES)[style]:
        four_four(s, style)
    else:
        generic_song(s, style)
    audio = s.render()
    if not np.all(np.isfinite(audio)):
        raise RuntimeError(f'{style} {seed}: the mix is not finite')
    return s, audio


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('out')
    ap.add_argument('--count-per-style', type=int, default=7)
    ap.add_argument('--seed-base', type=int, default=1)
    ap.add_argument('--styles', default='', help='comma-separated subset of the styles')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    wanted = [x for x in a.styles.split(',') if x]
    header = 'name\tstyle\tbpm\tseconds\telectronic_44\tsplit\tmeter\tsample_rate'
    rows = {}
    manifest = os.path.join(a.out, 'manifest.tsv')
    if wanted and os.path.exists(manifest):  # keep the other styles' rows
        for line in open(manifest).read().splitlines()[1:]:
            if line.strip():
                rows[line.split('\t')[0]] = line
    t_all = time.time()
    for style, e44 in STYLES:
        if wanted and style not in wanted:
            continue
        count = int(round(1.5 * a.count_per_style)) if e44 else a.count_per_style
        for seed in range(a.seed_base, a.seed_base + count):
            t = time.time()
            s, audio = make(style, seed)
            name = f'{style}_{seed:03d}'
            write_mono16(os.path.join(a.out, name + '.wav'), audio, s.sr)
            with open(os.path.join(a.out, name + '.beats'), 'w') as f:
                for sec, k in s.beats():
                    f.write(f'{sec:.6f}\t{k}\n')
            seconds = len(audio) / s.sr
            split = 'held' if seed % 4 == 3 else 'tune'
            rows[name] = (f'{name}\t{style}\t{s.bpm:g}\t{seconds:.2f}\t{"yes" if e44 else "no"}\t{split}\t{s.meter}\t{s.sr}')
            print(f'{name}\t{s.bpm:g} BPM\t{s.meter}\t{seconds:.1f} s\t{s.sr} Hz\t{split}\t{time.time() - t:.1f} s render',
                  flush=True)
    with open(manifest, 'w') as f:
        f.write('\n'.join([header] + list(rows.values())) + '\n')
    print(f'{len(rows)} songs in the manifest, rendered in {time.time() - t_all:.0f} s', file=sys.stderr)


if __name__ == '__main__':
    main()
