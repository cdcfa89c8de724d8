#!/usr/bin/env python3
"""Sequencer songs for the development set: one song per accompaniment style of MMA.

    apt-get install mma fluidsynth fluid-soundfont-gm timgm6mb-soundfont musescore-general-soundfont
    python3 tools/devset/mma_songs.py OUT_DIR

MMA (Musical MIDI Accompaniment, Debian's `mma`) ships some 285 style files written for
keyboard-style accompaniment: swing, big band, bossa, salsa, tango, waltzes, marches, polka,
country, rock, funk, disco, house, techno, drum and bass, hip-hop, reggae, trance and more.
For each style file this writes a song in MMA's language (a random key and chord progression,
the style's intro groove where it has one, its main groove, a variation, the main groove
again, its ending), compiles it with `mma` to MIDI and renders it through build.py with one of
three General MIDI soundfonts (FluidR3, TimGM6mb, MuseScore General; chosen by the song's name)
so that the timbres vary too. The beats are exact: MMA's tempo map and bar lines (its
humanised timing moves notes a few ticks around them), read by midi_beats.py. The song sets
the MIDI time signature to the style's beats per bar in quarter notes: MMA's beat is always
the quarter note, and its 6/8 styles, which play triplets over it, label their bars 6/8,
which would make the truth a dotted quarter.
Style files whose grooves mix bar lengths (most 6/8 and 5/4 ones) are skipped.

Writes `X.wav`, `X.beats` and `X.mid` (X = library_style) and `manifest.tsv` (name, library,
style, bpm, seconds, split, truth_lag_ms) into OUT_DIR; truth_lag_ms checks the beats against
the audio (modules.py's `audio_check`: the lag in -60..+60 ms at which the beats meet the most
spectral flux, about 0 where the truth holds). Held out (`split` = held): the styles whose
`library/name` has a SHA-1 divisible by 3, a rule fixed before any song was scored. The random
choices are seeded by the style's name, and MMA's by a number drawn from them, so a rebuild
writes the same songs.
"""
import hashlib
import os
import random
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import build  # noqa: E402
from modules import RATE, audio_check  # noqa: E402
from wavfile import read_mono  # noqa: E402

LIBRARY = '/usr/share/mma/lib'
# Six of MMA's seven style libraries (`alexis`, four files, was left out when the set was made).
LIBRARIES = ['stdlib', 'casio', 'yamaha', 'zoom', 'pflib', 'kara']
SOUNDFONTS = ['/usr/share/sounds/sf2/FluidR3_GM.sf2', '/usr/share/sounds/sf2/TimGM6mb.sf2',
              '/usr/share/sounds/sf3/MuseScore_General.sf3']
KEYS = ['C', 'Db', 'D', 'Eb', 'E', 'F', 'F#', 'G', 'Ab', 'A', 'Bb', 'B']
# Progressions by scale degree (semitones above the key, chord quality), a chord a bar.
PROGRESSIONS = [
    [(0, ''), (9, 'm'), (5, ''), (7, '7')],
    [(0, ''), (5, ''), (7, ''), (0, '')],
    [(2, 'm7'), (7, '7'), (0, 'maj7'), (9, 'm7')],
    [(0, 'm'), (8, ''), (3, ''), (10, '')],
    [(0, '7'), (0, '7'), (5, '7'), (0, '7'), (7, '7'), (5, '7'), (0, '7'), (7, '7')],
    [(0, ''), (7, ''), (9, 'm'), (5, '')],
    [(0, 'm7'), (5, '7'), (10, 'maj7'), (3, 'maj7'), (8, 'maj7'), (2, 'm7b5'), (7, '7'), (0, 'm7')],
]
DEFGROOVE = re.compile(r'^\s*DefGroove\s+(\S+)', re.I | re.M)
TIME = re.compile(r'^\s*Time\s+(\d+)', re.I | re.M)


def styles():
    """(library/name, path) of every style file."""
    for lib in LIBRARIES:
        folder = os.path.join(LIBRARY, lib)
        for file in sorted(os.listdir(folder)):
            if file.endswith('.mma'):
                yield f'{lib}/{file[:-4]}', os.path.join(folder, file)


def held(name):
    return int(hashlib.sha1(name.encode()).hexdigest(), 16) % 3 == 0


def song_text(name, path, text, rng):
    """(the MMA song for a style, its tempo), or None where the style defines no usable groove."""
    grooves = DEFGROOVE.findall(text)
    times = [int(t) for t in TIME.findall(text)]
    if not grooves or not times or any(t != times[0] for t in times) or times[0] not in (2, 3, 4):
        return None  # no groove, or grooves of different bar lengths: no single grid to state
    per_bar = times[0]
    plain = [g for g in grooves if not re.search(r'intro|end|fill|break|sus$', g, re.I)] or grooves
    intro = [g for g in grooves if re.search(r'intro', g, re.I)]
    ending = [g for g in grooves if re.search(r'end', g, re.I)]
    main = plain[0]
    variation = rng.choice(plain[1:]) if len(plain) > 1 else main
    lowered = name.lower()
    low, high = (60, 100) if re.search('slow|ballad|lullaby|ambient', lowered) else \
        (150, 200) if 'fast' in lowered else (80, 170)
    tempo = round(low * (high / low) ** rng.random())
    key = rng.randrange(12)
    progression = rng.choice(PROGRESSIONS)
    bar = [0]

    def bars(n):
        lines = []
        for _ in range(n):
            degree, quality = progression[bar[0] % len(progression)]
            lines.append(KEYS[(key + degree) % 12] + quality)
            bar[0] += 1
        return '\n'.join(lines)

    # Slow songs get fewer bars, so that every song lasts about a minute or two.
    section = 16 if tempo >= 90 else 8
    # MMA humanises timing and velocity with Python's random numbers: a fixed seed makes the
    # rebuild byte for byte the same.
    parts = [f'RndSeed {rng.randrange(1 << 30)}', f'Use {path}', f'Tempo {tempo}']
    plan = ([(intro[0], 4)] if intro else []) + [(main, section), (variation, section), (main, 8)] + \
        ([(ending[0], 2)] if ending else [])
    for groove, n in plan:
        parts += [f'Groove {groove}', f'TimeSig {per_bar} 4', bars(n)]
    return '\n'.join(parts) + '\n', tempo


def main(args):
    if len(args) != 1:
        raise SystemExit(__doc__)
    out = args[0]
    os.makedirs(out, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        by_font = {font: os.path.join(work, str(k)) for k, font in enumerate(SOUNDFONTS)}
        for folder in by_font.values():
            os.makedirs(folder)
        for name, path in styles():
            made = song_text(name, path, open(path, encoding='latin-1').read(), random.Random(name))
            if made is None:
                print(f'{name}: no single-meter groove, skipped')
                continue
            song, tempo = made
            stem = name.replace('/', '_')
            font = SOUNDFONTS[int(hashlib.sha1(stem.encode()).hexdigest(), 16) % len(SOUNDFONTS)]
            with open(os.path.join(work, stem + '.mma'), 'w') as f:
                f.write(song)
            mid = os.path.join(by_font[font], stem + '.mid')
            # Compiled from within the work folder: MMA writes the input's name into the MIDI.
            done = subprocess.run(['mma', '-f', mid, stem + '.mma'], cwd=work, capture_output=True, text=True)
            if done.returncode != 0 or not os.path.isfile(mid):
                print(f'{name}: mma failed: {done.stdout.strip()[-200:]}')
                continue
            rows.append((stem, *name.split('/'), tempo, 'held' if held(name) else 'tune'))
        for font, folder in by_font.items():
            if os.listdir(folder):
                build.main(['--soundfont', font, out, folder])
    write_manifest(out, rows)


def write_manifest(out, rows):
    """The manifest of the songs that were rendered (build.py skips songs it cannot score)."""
    with open(os.path.join(out, 'manifest.tsv'), 'w') as f:
        f.write('name\tlibrary\tstyle\tbpm\tseconds\tsplit\ttruth_lag_ms\n')
        for stem, library, style, tempo, split in rows:
            beats = os.path.join(out, stem + '.beats')
            if not os.path.isfile(beats):
                continue
            times = [(float(line.split()[0]), 0) for line in open(beats) if line.strip()]
            audio, rate = read_mono(os.path.join(out, stem + '.wav'))
            assert rate == RATE, f'{stem}: {rate} Hz'
            lag = audio_check(audio, times)[0]
            f.write(f'{stem}\t{library}\t{style}\t{tempo}\t{times[-1][0]:.2f}\t{split}\t{lag:+.1f}\n')


if __name__ == '__main__':
    main(sys.argv[1:])
