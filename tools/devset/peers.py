#!/usr/bin/env python3
"""Rebuilds the real-recording beat-tracking set: produced game music, beats from two peer trackers.

    apt-get install ffmpeg wesnoth-1.16-music warzone2100-music megaglest-data freedroidrpg-data \\
        openclonk-data flare-game supertuxkart-data widelands-data naev-data colobot-common-sounds \\
        hyperrogue-music singularity-music starfighter-data marsshooter-data
    pip install essentia mir_eval cython mido scipy wheel setuptools
    git clone --recursive CPJKU/madmom (its git repository; models submodule CPJKU/madmom_models)
    pip install --no-build-isolation ./madmom     # tested: madmom 27f032e, models 7e3dc1b
    python3 tools/devset/peers.py [--per-package N] [--list] [OUT_DIR]     # default: dev2 in the temporary folder

Takes the music (OGG/Opus) shipped in the Debian game packages of PACKAGES, keeps the files of
30 s to 6 min (less exact copies of a file met before, in any package, and SKIP_FILES: other
versions of a song taken), picks up to --per-package (default 7) of each package evenly spaced
in path order, decodes each with ffmpeg to mono 44.1 kHz 16-bit `X.wav` (X = package_file,
see song_name) and runs two strong peer trackers on it:
  madmom   RNNBeatProcessor + DBNBeatTrackingProcessor(fps=100)   -> X.madmom.beats
  essentia RhythmExtractor2013(method='multifeature')             -> X.essentia.beats
Agreement rule: the F-measure between the two (mir_eval.beat.f_measure: +-70 ms, beats before 5 s
ignored, madmom as reference) is >= AGREE_F. Agreeing songs go to OUT_DIR/real/ as X.wav +
X.beats (= madmom's beats, the reference grid) + the two peer files; the others go to
OUT_DIR/real_disagree/ with only X.wav and the peer files (no X.beats, so eval_beats skips them:
there the peers' grid is not trusted). OUT_DIR/manifest.tsv lists every song: name, package,
seconds, peer_F, agree, madmom_bpm (60 / median inter-beat interval), style (a guess from the
package and file name, never listened to), split. The split holds out whole packages: those in
HELD_PACKAGES (chosen by song count only, before any project score was looked at, to hold about a
third of the agreeing songs) are `held`, every other package is `tune`. Peer outputs already in
OUT_DIR are reused, so a rerun only scores what is missing. --list prints the chosen files only.

Excluded, never to be used here (kept aside to judge the project): hedgewars-data, supertux-data,
extremetuxracer-data, lincity-ng-data, xmoto-data, frozen-bubble-data / fb-music-high and LMMS
demo projects. Packages whose music is MIDI or tracker modules are left to other scripts.
madmom: PyPI's 0.16.1 does not run on Python 3.11; install it from its git repository (the
models live in the madmom_models submodule, which must be checked out). Slow: madmom takes about
a quarter of the song's length on one core; the whole set takes about an hour on two cores.
"""
import hashlib
import json
import os
import subprocess
import tempfile
import sys
import wave

import numpy as np

AGREE_F = 0.80
MIN_SECONDS = 30.0
MAX_SECONDS = 360.0
PER_PACKAGE = 7
EXTENSIONS = ('.ogg', '.opus', '.flac', '.mp3')

# package -> (substring a music file's path must contain, default style guess)
PACKAGES = {
    'wesnoth-1.16-music': ('/data/core/music/', 'orchestral'),
    'warzone2100-music': ('/music/', 'electronic/orchestral'),
    'megaglest-data': ('/music/', 'orchestral'),
    'freedroidrpg-data': ('/sound/music/', 'electronic'),
    'openclonk-data': ('/Music.ocg/', 'various'),
    'flare-game': ('/music/', 'orchestral'),
    'supertuxkart-data': ('/data/music/', 'pop/rock/electronic'),
    'widelands-data': ('/data/music/', 'orchestral/folk'),
    'naev-data': ('/snd/music/', 'electronic/orchestral'),
    'colobot-common-sounds': ('/music/', 'electronic'),
    'hyperrogue-music': ('/music/', 'ambient/electronic'),
    'singularity-music': ('/music/', 'electronic/ambient'),
    'starfighter-data': ('/music/', 'electronic/rock'),
    'marsshooter-data': ('/music/', 'rock/electronic'),
}
EXCLUDED = {'hedgewars-data', 'supertux-data', 'extremetuxracer-data', 'lincity-ng-data',
            'xmoto-data', 'frozen-bubble-data', 'fb-music-high', 'lmms', 'lmms-common'}
assert not EXCLUDED & set(PACKAGES)
# Other versions of a song already taken (Warzone 2100's 'enhanced' remasters of track3 and menu).
SKIP_FILES = {'warzone2100-music': {'track3_enhanced.opus', 'menu_enhanced.opus'}}
# Whole packages held out: 16 of the 45 agreeing songs (supertuxkart 6, starfighter 4,
# hyperrogue 3, megaglest 3, wesnoth 0), fixed before any project score was looked at.
HELD_PACKAGES = ['supertuxkart-data', 'wesnoth-1.16-music', 'hyperrogue-music', 'starfighter-data',
                 'megaglest-data']
assert set(HELD_PACKAGES) <= set(PACKAGES)

# File-name words that override the package's style guess.
STYLE_WORDS = [
    (('ambient', 'ambience', 'ambi', 'calm', 'peace', 'dream', 'nebula', 'space', 'ocean'), 'ambient'),
    (('battle', 'combat', 'fight', 'war', 'boss', 'threat', 'epic'), 'orchestral/battle'),
    (('rock', 'metal', 'guitar'), 'rock'),
    (('techno', 'dance', 'cyber', 'electro', 'synth', 'disco'), 'electronic'),
    (('waltz', 'folk', 'tavern', 'celtic'), 'folk'),
    (('jazz', 'swing', 'funk'), 'jazz/funk'),
]


def song_name(package, path):
    stem = os.path.splitext(os.path.basename(path))[0]
    safe = ''.join(c if c.isalnum() or c in '-_' else '_' for c in stem)
    return f'{package}_{safe}'


def style_guess(package, path):
    stem = os.path.basename(path).lower()
    for words, style in STYLE_WORDS:
        if any(w in stem for w in words):
            return style
    return PACKAGES[package][1]


def duration(path):
    out = subprocess.run(['ffprobe', '-v', 'error', '-show_entries', 'format=duration', '-of', 'json', path],
                         capture_output=True, text=True)
    try:
        return float(json.loads(out.stdout)['format']['duration'])
    except (KeyError, ValueError):
        return 0.0


def package_files(package, seen):
    """The package's music files of MIN_SECONDS..MAX_SECONDS in path order, less exact copies of a
    file already in seen (the digests of every file met so far, in any package)."""
    listed = subprocess.run(['dpkg', '-L', package], capture_output=True, text=True)
    if listed.returncode != 0:
        raise SystemExit(f'{package} is not installed: apt-get install {package}')
    marker = PACKAGES[package][0]
    files = []
    for path in sorted(listed.stdout.split('\n')):
        if os.path.basename(path) in SKIP_FILES.get(package, ()):
            continue
        if marker in path and path.lower().endswith(EXTENSIONS) and os.path.isfile(path):
            digest = hashlib.sha1(open(path, 'rb').read()).hexdigest()
            if digest in seen:
                continue
            seen.add(digest)
            if MIN_SECONDS <= duration(path) <= MAX_SECONDS:
                files.append(path)
    return files


def choose(files, count):
    """Up to count files, evenly spaced through the list."""
    if len(files) <= count:
        return list(files)
    return [files[int((k + 0.5) * len(files) / count)] for k in range(count)]


def decode(src, wav):
    subprocess.run(['ffmpeg', '-v', 'error', '-y', '-i', src, '-vn', '-ac', '1', '-ar', '44100',
                    '-sample_fmt', 's16', '-f', 'wav', wav + '.part'], check=True)
    os.replace(wav + '.part', wav)


def read_beats(path):
    return np.array([float(x) for x in open(path).read().split()])


def write_beats(path, beats):
    with open(path + '.part', 'w') as f:
        f.writelines(f'{t:.3f}\n' for t in beats)
    os.replace(path + '.part', path)


_PEERS = {}


def madmom_beats(wav):
    if 'madmom' not in _PEERS:
        from madmom.features.beats import DBNBeatTrackingProcessor, RNNBeatProcessor
        _PEERS['madmom'] = (RNNBeatProcessor(), DBNBeatTrackingProcessor(fps=100))
    rnn, dbn = _PEERS['madmom']
    return dbn(rnn(wav))


def essentia_beats(wav):
    import essentia.standard as es
    audio = es.MonoLoader(filename=wav, sampleRate=44100)()
    _, beats, _, _, _ = es.RhythmExtractor2013(method='multifeature')(audio)
    return np.array(beats)


def peer_f(reference, estimate):
    import mir_eval
    return mir_eval.beat.f_measure(mir_eval.beat.trim_beats(reference), mir_eval.beat.trim_beats(estimate))


def bpm(beats):
    return 60.0 / float(np.median(np.diff(beats))) if len(beats) > 1 else 0.0


def find_existing(out_dir, name, suffix):
    for sub in ('real', 'real_disagree'):
        path = os.path.join(out_dir, sub, name + suffix)
        if os.path.exists(path):
            return path
    return None


def process(out_dir, package, src):
    """Decodes one song, runs (or reuses) both peers, files it by agreement; its manifest row."""
    name = song_name(package, src)
    agree_dir, disagree_dir = os.path.join(out_dir, 'real'), os.path.join(out_dir, 'real_disagree')
    mm, es = find_existing(out_dir, name, '.madmom.beats'), find_existing(out_dir, name, '.essentia.beats')
    wav = find_existing(out_dir, name, '.wav')
    if wav is None:
        wav = os.path.join(disagree_dir, name + '.wav')
        decode(src, wav)
    if mm is None:
        mm = wav[:-4] + '.madmom.beats'
        write_beats(mm, madmom_beats(wav))
    if es is None:
        es = wav[:-4] + '.essentia.beats'
        write_beats(es, essentia_beats(wav))
    madmom, essentia = read_beats(mm), read_beats(es)
    f = peer_f(madmom, essentia)
    agree = f >= AGREE_F
    target = agree_dir if agree else disagree_dir
    for suffix in ('.wav', '.madmom.beats', '.essentia.beats', '.beats'):
        for sub in (agree_dir, disagree_dir):
            path = os.path.join(sub, name + suffix)
            if sub != target and os.path.exists(path):
                if suffix == '.beats' or os.path.exists(os.path.join(target, name + suffix)):
                    os.remove(path)
                else:
                    os.replace(path, os.path.join(target, name + suffix))
    if agree:
        write_beats(os.path.join(agree_dir, name + '.beats'), madmom)
    with wave.open(os.path.join(target, name + '.wav')) as w:
        seconds = w.getnframes() / w.getframerate()
    split = 'held' if package in HELD_PACKAGES else 'tune'
    return [name, package, f'{seconds:.1f}', f'{f:.3f}', 'yes' if agree else 'no', f'{bpm(madmom):.1f}',
            style_guess(package, src), split]


def main(argv):
    per_package, list_only, args = PER_PACKAGE, False, []
    it = iter(argv)
    for a in it:
        if a == '--per-package':
            per_package = int(next(it))
        elif a == '--list':
            list_only = True
        else:
            args.append(a)
    out_dir = args[0] if args else os.path.join(tempfile.gettempdir(), 'dev2')
    seen = set()
    lists = [[(p, f) for f in choose(package_files(p, seen), per_package)] for p in PACKAGES]
    # Round robin over the packages, so that a run cut short still covers every package.
    chosen = [row[k] for k in range(per_package) for row in lists if k < len(row)]
    if list_only:
        for p, f in chosen:
            print(p, f, sep='\t')
        return
    for sub in ('real', 'real_disagree'):
        os.makedirs(os.path.join(out_dir, sub), exist_ok=True)
    header = ['name', 'package', 'seconds', 'peer_F', 'agree', 'madmom_bpm', 'style', 'split']
    rows = []
    for k, (package, src) in enumerate(chosen):
        row = process(out_dir, package, src)
        rows.append(row)
        print(f'[{k + 1}/{len(chosen)}]', *row, sep='\t', flush=True)
        with open(os.path.join(out_dir, 'manifest.tsv'), 'w') as f:
            f.writelines('\t'.join(r) + '\n' for r in [header] + rows)
    agree = [r for r in rows if r[4] == 'yes']
    held = [r for r in agree if r[7] == 'held']
    print(f'{len(rows)} songs, {len(agree)} agree ({len(agree) - len(held)} tune, {len(held)} held)')


if __name__ == '__main__':
    main(sys.argv[1:])
