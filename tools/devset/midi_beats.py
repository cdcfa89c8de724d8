#!/usr/bin/env python3
"""Exact beat times of a standard MIDI file, from its tempo map and time signatures.

    python3 midi_beats.py song.mid            > song.beats   # one beat per line: seconds TAB beat-in-bar
    python3 midi_beats.py --info song.mid ...                  # tempo/meter/grid summary per file
    python3 midi_beats.py --snare song.mid ...                 # where the snare falls against the beat

Standard library only. The beat is the quarter note, except in compound meters
(6/8, 9/8, 12/8 and their /16 forms) where it is the dotted note that groups three
subdivisions, which is what a listener taps. Beats are listed from the bar line at or
before the first note to the end of the last note, so the truth never asks for beats
in silence.

Where the notes avoid the tempo map's 16th-note grid, sitting a fixed number of ticks off
it, the beats move with them onto the notes' own grid (`grid_offset`).

A tempo map is only a beat truth when the notes follow it: `has_grid` checks that the
note onsets cluster at some position within the 16th note. Files converted from Doom's
MUS format with a fixed tick clock (140 ticks/s written as 89 ticks per quarter at
95 BPM) have a tempo map with no relation to the music, and fail the check.
"""
import struct
import sys


def read_vlq(data, pos):
    value = 0
    while True:
        byte = data[pos]
        pos += 1
        value = (value << 7) | (byte & 0x7F)
        if byte < 0x80:
            return value, pos


def parse(path):
    """Returns (ticks_per_quarter, tempo events, time signatures, note-on ticks, last note-off tick,
    snare hits as (tick, velocity))."""
    data = open(path, 'rb').read()
    if data[:4] != b'MThd':
        raise SystemExit(f'{path}: not a standard MIDI file')
    hlen, = struct.unpack_from('>I', data, 4)
    fmt, ntracks, division = struct.unpack_from('>HHH', data, 8)
    if division & 0x8000:
        raise SystemExit(f'{path}: SMPTE time division is not supported')
    tempos, sigs = [], []
    onsets, last_off, snares = [], 0, []
    pos = 8 + hlen
    for _ in range(ntracks):
        if data[pos:pos + 4] != b'MTrk':
            break
        tlen, = struct.unpack_from('>I', data, pos + 4)
        end = pos + 8 + tlen
        p, tick, status = pos + 8, 0, 0
        while p < end:
            delta, p = read_vlq(data, p)
            tick += delta
            b = data[p]
            if b == 0xFF:
                kind, length = data[p + 1], 0
                length, q = read_vlq(data, p + 2)
                body = data[q:q + length]
                if kind == 0x51 and length == 3:
                    tempos.append((tick, (body[0] << 16) | (body[1] << 8) | body[2]))
                elif kind == 0x58 and length >= 2:
                    sigs.append((tick, body[0], 2 ** body[1]))
                p = q + length
                if kind == 0x2F:
                    break
                continue
            if b in (0xF0, 0xF7):
                length, q = read_vlq(data, p + 1)
                p = q + length
                continue
            if b & 0x80:
                status = b
                p += 1
            kind = status & 0xF0
            size = 1 if kind in (0xC0, 0xD0) else 2
            a, v = data[p], (data[p + 1] if size == 2 else 0)
            p += size
            if kind == 0x90 and v > 0:
                onsets.append(tick)
                if status & 0x0F == 9 and a in SNARE_NOTES:
                    snares.append((tick, v))
            if kind == 0x80 or (kind == 0x90 and v == 0):
                last_off = max(last_off, tick)
        pos = end
    # Stable sort by tick: events at the same tick keep file order, the last one wins
    # (what a sequencer playing the tracks in order does).
    tempos.sort(key=lambda e: e[0])
    sigs.sort(key=lambda e: e[0])
    return division, tempos, sigs, onsets, last_off, snares


class TempoMap:
    def __init__(self, division, tempos):
        self.division = division
        # (tick, seconds at tick, microseconds per quarter from tick on)
        self.points = [(0, 0.0, 500000)]
        for tick, uspq in tempos:
            t0, s0, u0 = self.points[-1]
            s = s0 + (tick - t0) * u0 / 1e6 / division
            if tick == t0:
                self.points[-1] = (tick, s0, uspq)
            else:
                self.points.append((tick, s, uspq))

    def seconds(self, tick):
        t0, s0, u0 = self.points[0]
        for point in self.points:
            if point[0] <= tick:
                t0, s0, u0 = point
            else:
                break
        return s0 + (tick - t0) * u0 / 1e6 / self.division


def meter_at(sigs, tick):
    num, den, since = 4, 4, 0
    for t, n, d in sigs:
        if t <= tick:
            num, den, since = n, d, t
    return num, den, since


def beat_unit(division, num, den):
    """(ticks per beat, beats per bar) of a time signature."""
    sub = division * 4 // den  # ticks per notated unit
    if den >= 8 and num % 3 == 0 and num > 3:
        return sub * 3, num // 3
    return sub, num


def beats(path):
    division, tempos, sigs, onsets, last, _ = parse(path)
    first = min(onsets, default=0)
    tmap = TempoMap(division, tempos)
    out = []
    # Walk bar by bar from tick 0 so that beat-in-bar follows the time signatures.
    tick, bar_tick = 0, 0
    while bar_tick <= last:
        num, den, _ = meter_at(sigs, bar_tick)
        step, per_bar = beat_unit(division, num, den)
        for k in range(per_bar):
            tick = bar_tick + k * step
            if tick > last:
                break
            out.append((tick, k + 1))
        bar_tick += step * per_bar
    first_bar = max([t for t, k in out if k == 1 and t <= first] or [0])
    shift = grid_offset(division, onsets)
    return [(tmap.seconds(t + shift), k) for t, k in out if t >= first_bar], tmap, sigs, first, last


def grid_offset(division, onsets):
    """Ticks by which the notes' grid sits off the tempo map's, or 0 where the notes use the
    map's grid. Some files put their notes a fixed number of ticks late (Planet Blupi's
    music004-009, most of them by a tenth of a beat, 45-65 ms): almost none of their onsets
    is on the map's 16th notes, and a truth on the map would be that much before the music.
    There the beats move by the median of each onset's signed distance to its nearest 16th.
    Where the map's grid holds at least the uniform share (a tenth) of the onsets, it stays
    the truth: the sequenced songs measured hold 0.27-1.00 of their onsets there (several of
    Freedoom's put the rest a few ticks late)."""
    sixteenth = division / 4
    offsets = sorted(tick - round(tick / sixteenth) * sixteenth for tick in onsets)
    on_grid = sum(abs(offset) <= sixteenth / 20 for offset in offsets)
    if on_grid >= len(offsets) / 10:
        return 0
    return offsets[len(offsets) // 2]


# General MIDI drum channel (10, counted from 1) notes of the snare: acoustic and electric.
SNARE_NOTES = (38, 40)

# On a grid, the most common tenth of the 16th note holds at least twice the share of
# onsets that uniform positions would give it. Measured on Freedoom: 0.34 and more for
# the sequenced songs, 0.10-0.11 for the converted ones.
GRID_SHARE = 0.2


def grid_share(division, onsets):
    """The share of `onsets` (ticks) in the most common tenth of the 16th note."""
    counts = [0] * 10
    for tick in onsets:
        counts[int(tick * 40 / division) % 10] += 1
    return max(counts) / max(1, len(onsets))


def has_grid(path):
    division, _, _, onsets, _, _ = parse(path)
    return grid_share(division, onsets) >= GRID_SHARE


def info(path):
    division, tempos, sigs, onsets, last, _ = parse(path)
    tmap = TempoMap(division, tempos)
    bpms = sorted({round(60e6 / u, 2) for _, u in tempos}) or [120.0]
    meters = sorted({f'{n}/{d}' for _, n, d in sigs}) or ['4/4']
    dur = tmap.seconds(last)
    first = tmap.seconds(min(onsets, default=0))
    return (f'{path}\t{dur:7.1f}s\ttempos={len(tempos)} {bpms[:6]}\tmeters={meters}\tfirst={first:.2f}s'
            f'\tgrid={grid_share(division, onsets):.2f}'
            f'\toffset={grid_offset(division, onsets) / division:+.3f} beat')


def snare(path):
    """Where the snare falls against the notated quarter notes, counted in groups of four:
    the share of its velocity on beats 2 and 4 (a backbeat at the notated level), on beat 3
    (a backbeat at the half-note level) and on the eighths between the beats (a backbeat at
    the eighth-note level). Hits more than a quarter of a 16th off the notes' grid are left
    out."""
    division, _, _, onsets, _, hits = parse(path)
    shift = grid_offset(division, onsets)
    share = {'2&4': 0, '3': 0, 'ands': 0}
    total = 0
    for tick, velocity in hits:
        sixteenths = (tick - shift) * 4 / division
        if abs(sixteenths - round(sixteenths)) > 0.25:
            continue
        position = round(sixteenths) % 16
        total += velocity
        if position in (4, 12):
            share['2&4'] += velocity
        elif position == 8:
            share['3'] += velocity
        elif position % 4 == 2:
            share['ands'] += velocity
    if total == 0:
        return f'{path}\tno snare'
    return f'{path}\t' + '\t'.join(f'{k}={v / total:.2f}' for k, v in share.items())


def main(args):
    if args and args[0] in ('--info', '--snare'):
        report = info if args[0] == '--info' else snare
        for path in args[1:]:
            print(report(path))
        return
    if len(args) != 1:
        raise SystemExit(__doc__)
    for seconds, k in beats(args[0])[0]:
        print(f'{seconds:.6f}\t{k}')


if __name__ == '__main__':
    main(sys.argv[1:])
