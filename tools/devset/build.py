#!/usr/bin/env python3
"""Rebuilds the beat-tracking development set: real multi-instrument music with exact beats.

    apt-get install freedoom fluidsynth fluid-soundfont-gm
    python3 tools/devset/build.py OUT_DIR [WAD ...]
    python3 tools/devset/build.py --held-out OUT_DIR [WAD ...]
    python3 tools/devset/build.py [--held-out] [--soundfont FILE.sf2] OUT_DIR [WAD ...]
    python3 tools/devset/build.py [--soundfont FILE.sf2] OUT_DIR FILE.mid|FOLDER ...

Extracts the MIDI music of Freedoom's WAD files (default: the two Debian ones), renders the
songs listed in SONGS (with --held-out: every other song, see held_out) with fluidsynth at
44.1 kHz (FluidR3 GM soundfont, its default reverb and chorus), trims the trailing silence
fluidsynth adds, and writes `X.wav` + `X.beats` (exact beat times from the MIDI tempo map,
see midi_beats.py) into OUT_DIR. --soundfont renders the same songs with other instruments
(e.g. Debian's timgm6mb-soundfont), to see how much the scores depend on the timbres. Songs
whose notes do not follow their tempo map, or that are too short to score, are skipped with
the reason. Given MIDI files or folders of them instead of WADs (e.g. Debian's
planetblupi-music-midi and openttd-openmsx, music no constant was chosen on), it renders
every one of them. Standard library plus the fluidsynth program only. The WAVs are large: keep
OUT_DIR out of git.
"""
import os
import struct
import subprocess
import sys
import wave
from array import array

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import midi_beats  # noqa: E402

SOUNDFONT = '/usr/share/sounds/sf2/FluidR3_GM.sf2'
# Songs shorter than this are skipped: too short to score once the first 5 s are ignored.
MIN_SECONDS = 30.0
DEFAULT_WADS = ['/usr/share/games/doom/freedoom1.wad', '/usr/share/games/doom/freedoom2.wad']

# Chosen for variety: slow and fast, 3/4, 6/8 and 7/4 meters, and tempo changes
# (a step: E3M9; repeated ritardandos: MESSAG, READ_M; one ritardando: E2M1, E2M9).
SONGS = [
    'freedoom1_D_E1M1', 'freedoom1_D_E1M2', 'freedoom1_D_E1M3', 'freedoom1_D_E1M6', 'freedoom1_D_E1M8',
    'freedoom1_D_E2M1', 'freedoom1_D_E2M7', 'freedoom1_D_E2M8', 'freedoom1_D_E2M9', 'freedoom1_D_E3M5',
    'freedoom1_D_E3M9', 'freedoom1_D_INTER', 'freedoom2_D_AMPIE', 'freedoom2_D_BETWEE', 'freedoom2_D_COUNT2',
    'freedoom2_D_DDTBL2', 'freedoom2_D_DOOM2', 'freedoom2_D_EVIL', 'freedoom2_D_IN_CIT', 'freedoom2_D_MESSAG',
    'freedoom2_D_READ_M', 'freedoom2_D_RUNNI2', 'freedoom2_D_SHAWN3', 'freedoom2_D_STLKS2', 'freedoom2_D_STLKS3',
    'freedoom2_D_THEDA2',
]


def wad_songs(path):
    """(name, MIDI bytes) of every D_* music lump stored as MIDI (MUS lumps are skipped)."""
    data = open(path, 'rb').read()
    magic, count, offset = struct.unpack_from('<4sii', data, 0)
    if magic not in (b'IWAD', b'PWAD'):
        raise SystemExit(f'{path}: not a WAD file')
    stem = os.path.splitext(os.path.basename(path))[0]
    for k in range(count):
        pos, size, name = struct.unpack_from('<ii8s', data, offset + 16 * k)
        name = name.rstrip(b'\0').decode('ascii', 'replace')
        blob = data[pos:pos + size]
        if name.startswith('D_') and blob[:4] == b'MThd':
            yield f'{stem}_{name}', blob


def midi_files(paths):
    """(name, MIDI bytes) of each .mid file given or inside a folder given, named by its stem."""
    for path in paths:
        files = sorted(os.path.join(path, f) for f in os.listdir(path)) if os.path.isdir(path) else [path]
        for file in files:
            if file.lower().endswith(('.mid', '.midi')):
                yield os.path.splitext(os.path.basename(file))[0], open(file, 'rb').read()


def held_out(midis):
    """The songs the analysis was never tuned on: every song not in SONGS, less exact
    copies of a song already taken. The rule was fixed before these songs were scored."""
    taken = {midis[name] for name in SONGS if name in midis}
    names = []
    for name in sorted(midis):
        if name not in SONGS and midis[name] not in taken:
            taken.add(midis[name])
            names.append(name)
    return names


def unusable(mid, beats):
    """Why a MIDI file with these `beats` gives no beat truth to score against, or None."""
    if not midi_beats.has_grid(mid):
        return 'its notes do not follow its tempo map'
    if not beats or beats[-1][0] < MIN_SECONDS:
        return f'shorter than {MIN_SECONDS:.0f} s'
    return None


def trim_trailing_silence(path, threshold=1e-4):
    """Cuts the file after its last sample above `threshold` of full scale (plus 0.5 s)."""
    with wave.open(path, 'rb') as w:
        params = w.getparams()
        frames = w.readframes(params.nframes)
    assert params.sampwidth == 2, 'fluidsynth writes 16-bit PCM'
    samples = array('h', frames)
    limit = int(threshold * 32768)
    last = len(samples) - 1
    while last > 0 and abs(samples[last]) <= limit:
        last -= 1
    keep = min(len(samples), (last // params.nchannels + 1 + params.framerate // 2) * params.nchannels)
    with wave.open(path, 'wb') as w:
        w.setparams(params)
        w.writeframes(samples[:keep].tobytes())


def main(args):
    soundfont, held, rest = SOUNDFONT, False, []
    args = list(args)
    while args:
        arg = args.pop(0)
        if arg == '--held-out':
            held = True
        elif arg == '--soundfont' and args:
            soundfont = args.pop(0)
        else:
            rest.append(arg)
    if not rest:
        raise SystemExit(__doc__)
    if not os.path.isfile(soundfont):
        raise SystemExit(f'{soundfont}: no such soundfont')
    out, inputs = rest[0], rest[1:] or DEFAULT_WADS
    os.makedirs(out, exist_ok=True)
    if all(path.lower().endswith('.wad') for path in inputs):
        midis = dict(song for wad in inputs for song in wad_songs(wad))
        names = held_out(midis) if held else SONGS
    else:
        midis = dict(midi_files(inputs))
        names = sorted(midis)
    for name in names:
        if name not in midis:
            print(f'{name}: not in the WADs, skipped')
            continue
        mid, wav = os.path.join(out, name + '.mid'), os.path.join(out, name + '.wav')
        with open(mid, 'wb') as f:
            f.write(midis[name])
        beats = midi_beats.beats(mid)[0]
        reason = unusable(mid, beats)
        if reason:
            os.remove(mid)
            print(f'{name}: {reason}, skipped')
            continue
        subprocess.run(['fluidsynth', '-ni', '-q', '-r', '44100', '-F', wav, soundfont, mid],
                       check=True, stdout=subprocess.DEVNULL)
        trim_trailing_silence(wav)
        with open(os.path.join(out, name + '.beats'), 'w') as f:
            for seconds, in_bar in beats:
                f.write(f'{seconds:.6f}\t{in_bar}\n')
        print(midi_beats.info(mid))


if __name__ == '__main__':
    main(sys.argv[1:])
