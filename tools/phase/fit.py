#!/usr/bin/env python3
"""Fits the beat phase model of the default tracker and writes its weights.

    cargo run --release --example phase_features -- DIR... > features.tsv
    python3 tools/phase/fit.py features.tsv [--write plugin/analysis/auto/phase_weights.rs]

The model decides whether a song's tracked beats are the beat or the off-beat: beats move by
half a period where the weighted sum of their phase features is negative
(`plugin/analysis/auto/phase.rs`). Every feature changes sign when the beats move by half a
beat, so the true beats of the development sets are the positive examples and their
negations the negative ones, and a logistic regression without intercept fits the weights.
It is fitted on the `window` rows (64 true beats each) of the songs not marked
`split=held`, each set weighing the same, and each song within it, with an L2 penalty pulling
the weights towards the hand-made rule they replace (full band and bright flux ½ each, low
band 1, the rest 0), so a feature the data says little about keeps the old rule's weight.
Prints each set's and split's per-song accuracy on the `song` rows (all true beats), the
held-out rows apart; with --cv, the accuracy of models fitted without each group (a set's
songs that share the name's first word: a package, a style) on that group, for several
penalties; with --write the Rust source of the weights.

Standard library and numpy only.
"""
import sys

import numpy as np

PRIOR = {'full': 0.5, 'bright': 0.5, 'low': 1.0}
# Strength of the pull towards PRIOR, in sets' worth of evidence.
PENALTY = 0.05


def read(path):
    with open(path) as f:
        header = f.readline().rstrip('\n').split('\t')
        rows = [line.rstrip('\n').split('\t') for line in f if line.strip()]
    names = header[4:]
    meta = [(r[0], r[1], r[2].split(',') if r[2] else [], r[3]) for r in rows]
    x = np.array([[float(v) for v in r[4:]] for r in rows])
    return names, meta, x


def fit(x, weight, prior, penalty):
    """Weights minimising the weighted logistic loss of w·x (all labels positive) plus
    penalty/2 · |w − prior|², by Newton's method."""
    w = prior.copy()
    for _ in range(50):
        margin = x @ w
        p = 1.0 / (1.0 + np.exp(np.clip(margin, -30, 30)))  # probability of the wrong phase
        grad = -(x * (weight * p)[:, None]).sum(0) + penalty * (w - prior)
        hess = (x * (weight * p * (1 - p))[:, None]).T @ x + penalty * np.eye(len(w))
        step = np.linalg.solve(hess, grad)
        w -= step
        if np.abs(step).max() < 1e-9:
            break
    return w


def report(names, meta, x, w, label):
    songs = [i for i, m in enumerate(meta) if m[3] == 'song']
    groups = {}
    for i in songs:
        s, song, gs, _ = meta[i]
        split = next((g for g in gs if g.startswith('split=')), 'split=tune')
        groups.setdefault((s, split), []).append(x[i] @ w > 0)
    print(f'{label}:')
    for (s, split), ok in sorted(groups.items()):
        print(f'  {s:<16} {split:<12} {sum(ok):>4}/{len(ok):<4} on the beat')
    total = [x[i] @ w > 0 for i in songs]
    print(f'  all songs: {sum(total)}/{len(total)}')


def group_of(m):
    return m[0] + '/' + m[1].split('_')[0]


def cross_validate(names, meta, x, prior):
    """Leave-one-group-out per-song accuracy of the fitted model, for several penalties."""
    train = [i for i, m in enumerate(meta) if m[3] == 'window' and 'split=held' not in m[2]]
    songs = [i for i, m in enumerate(meta) if m[3] == 'song' and 'split=held' not in m[2]]
    groups = sorted({group_of(meta[i]) for i in songs})
    for penalty in [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5]:
        right = 0
        for g in groups:
            rows = [i for i in train if group_of(meta[i]) != g]
            w = fit(x[rows], song_weights(meta, rows), prior, penalty)
            right += sum(x[i] @ w > 0 for i in songs if group_of(meta[i]) == g)
        print(f'penalty {penalty:>5}: {right}/{len(songs)} songs on the beat, each group left out ({len(groups)} groups)')


def song_weights(meta, rows):
    """Every set weighs the same, and within it every song: a large set from one source
    (one synthesiser, one game's composer) must not decide for the others."""
    windows, songs = {}, {}
    for i in rows:
        windows[meta[i][:2]] = windows.get(meta[i][:2], 0) + 1
    for song in windows:
        songs[song[0]] = songs.get(song[0], 0) + 1
    return np.array([1.0 / windows[meta[i][:2]] / songs[meta[i][0]] for i in rows])


def arguments(usage):
    """The command line: the features table, whether --cv was given, and --write's file."""
    args = sys.argv[1:]
    cv = '--cv' in args
    if cv:
        args.remove('--cv')
    out = None
    if '--write' in args:
        k = args.index('--write')
        out = args[k + 1]
        del args[k:k + 2]
    if len(args) != 1:
        raise SystemExit(usage)
    return args[0], cv, out


def main():
    path, cv, out = arguments(__doc__)
    names, meta, x = read(path)
    prior = np.array([PRIOR.get(n, 0.0) for n in names])
    if cv:
        cross_validate(names, meta, x, prior)
    train = [i for i, m in enumerate(meta) if m[3] == 'window' and 'split=held' not in m[2]]
    w = fit(x[train], song_weights(meta, train), prior, PENALTY)
    report(names, meta, x, prior, 'hand-made rule')
    report(names, meta, x, w, 'fitted model')
    print('weights: ' + ', '.join(f'{n} {v:+.3f}' for n, v in zip(names, w)))
    if out:
        values = ', '.join(f'{v:.4f}' for v in w)
        with open(out, 'w') as f:
            f.write('//! The beat phase model\'s weights, one per feature of `phase::half_beat_features`,\n'
                    '//! fitted by `tools/phase/fit.py` on the development sets (docs/analysis.md).\n\n'
                    'use super::phase::FEATURES;\n\n'
                    '/// Weights of the half-beat decision: beats move by half a period where the weighted\n'
                    '/// sum of the features is negative.\n'
                    '#[rustfmt::skip]\n'
                    f'pub const WEIGHTS: [f64; FEATURES] = [{values}];\n')
        print(f'wrote {out}')


if __name__ == '__main__':
    main()
