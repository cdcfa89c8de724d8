#!/usr/bin/env python3
"""Where a tracker's beats go wrong: every true beat classified, over the whole set and by its
time in the song.

    python3 tools/devset/losses.py ESTIMATES_DIR TRUTH_DIR [TRUTH_DIR ...]

ESTIMATES_DIR holds `X.beats` files (a beat time per line, as `live_beats --beats` writes
them) for the songs `X.wav` + `X.beats` of the truth folders; songs without an estimate are
left out. E.g. for the live tracker on the grooves:

    for w in GROOVES/*.wav; do
        cargo run --release --example live_beats -- "$w" --beats "EST/$(basename "$w" .wav).beats"
    done

Each true beat after 5 s (the scoring's rule) is taken with the estimated beat nearest to it:
within 70 ms it is a hit (the F-measure's window). Otherwise the estimated beats' local
interval against the true one names the class: about the same (0.85-1.15) and more than 0.35
of a period away is the off-beat, nearer is another phase (mostly a quarter); about twice
(1.7-2.3) is half tempo, about half (0.4-0.6) double tempo; anything else another level
(2/3, 3/2, 4/3 ...). Standard library only.
"""
import bisect
import os
import sys
from collections import Counter

# Seconds into the song at which each time bucket starts (the last runs to the end).
BUCKETS = [5.0, 15.0, 30.0, 60.0, 120.0]
CLASSES = ['hit', 'off-beat', 'other phase', 'half tempo', 'double tempo', 'other level']
HIT_SECONDS = 0.07


def load(path):
    with open(path) as f:
        return [float(line.split()[0]) for line in f if line.strip() and not line.startswith('#')]


def classify(estimate, truth, i):
    """The class of true beat `i` (it has a neighbour on each side) against the estimate."""
    beat = truth[i]
    period = (truth[i + 1] - truth[i - 1]) / 2.0
    j = bisect.bisect_left(estimate, beat)
    k = min((k for k in (j - 1, j) if 0 <= k < len(estimate)), key=lambda k: abs(estimate[k] - beat))
    if abs(estimate[k] - beat) <= HIT_SECONDS:
        return 'hit'
    before, after = max(k - 1, 0), min(k + 1, len(estimate) - 1)
    ratio = (estimate[after] - estimate[before]) / max(after - before, 1) / period
    phase = (estimate[k] - beat) / period
    phase -= round(phase)
    if 0.85 < ratio < 1.15:
        return 'off-beat' if abs(phase) > 0.35 else 'other phase'
    if 1.7 < ratio < 2.3:
        return 'half tempo'
    if 0.4 < ratio < 0.6:
        return 'double tempo'
    return 'other level'


def main(args):
    if len(args) < 2:
        sys.exit(__doc__)
    estimates, folders = args[0], args[1:]
    counts = [Counter() for _ in BUCKETS]
    songs = 0
    for folder in folders:
        for name in sorted(os.listdir(folder)):
            if not name.endswith('.beats') or not os.path.exists(os.path.join(folder, name[:-6] + '.wav')):
                continue
            path = os.path.join(estimates, name)
            if not os.path.exists(path):
                continue
            estimate, truth = load(path), load(os.path.join(folder, name))
            if len(estimate) < 2:
                continue
            songs += 1
            for i in range(1, len(truth) - 1):
                if truth[i] >= BUCKETS[0]:
                    bucket = bisect.bisect_right(BUCKETS, truth[i]) - 1
                    counts[bucket][classify(estimate, truth, i)] += 1
    total = sum(counts, Counter())
    if not total:
        sys.exit('no song with an estimate')
    print(f'{songs} songs, {sum(total.values())} true beats after {BUCKETS[0]:g} s')
    print(f"{'seconds':<10}{'beats':>7}" + ''.join(f'{c:>14}' for c in CLASSES))
    ends = [f'{a:g}-{b:g}' for a, b in zip(BUCKETS, BUCKETS[1:])] + [f'{BUCKETS[-1]:g}-end']
    for label, count in list(zip(ends, counts)) + [('all', total)]:
        n = sum(count.values())
        if n:
            print(f'{label:<10}{n:>7}' + ''.join(f'{100.0 * count[c] / n:>13.1f}%' for c in CLASSES))


if __name__ == '__main__':
    main(sys.argv[1:])
