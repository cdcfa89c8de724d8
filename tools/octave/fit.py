#!/usr/bin/env python3
"""Fits the tempo octave model of the default tracker and writes its weights.

    cargo run --release --example octave_features -- DIR... > octave.tsv
    python3 tools/octave/fit.py octave.tsv [--write plugin/analysis/auto/octave_weights.rs]

The model decides whether a song's tracked beats are its beat or every other beat of it:
a beat is added halfway between each two where the weighted sum of their octave features is
positive (`plugin/analysis/auto/octave.rs`). Each song gives the features of its true beats
(label `beat`) and of every other true beat, from the first or the second, the one the
tracker's phase check keeps (`every_other`), so a logistic regression (the last feature is a constant: its weight is the
intercept) fits the weights. It is fitted on the songs not marked `split=held` of the sets not in NEVER_FITTED, each set
weighing the same, and each song within it, the two labels of a song alike, with an L2
penalty, on the rows where the model is asked (ASKED). Prints, per set and split, how many songs' true beats are kept and how many of
their halved beats are doubled, the held-out songs apart; with --cv, the same for models
fitted without each set on that set, for several penalties; with --write the Rust source of
the weights.

Standard library and numpy only; the logistic fit and the weighting are the phase model's
(`tools/phase/fit.py`).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'phase'))
from fit import arguments, fit, read, song_weights  # noqa: E402

PENALTY = 0.01
# The model is only asked where doubling stays within the tracker's range (40..240 BPM):
# rows whose `tempo` feature (log2 of BPM / 120) is outside this range are left out.
ASKED = (-np.log2(3.0), 0.0)


def signed(meta, x):
    """Rows whose label is `beat` negated: the fit takes every row's label as positive."""
    sign = np.array([1.0 if m[3] == 'every_other' else -1.0 for m in meta])
    return x * sign[:, None]


def weights(meta, rows):
    """song_weights, the two labels weighing the same in all."""
    w = song_weights(meta, rows)
    beat = np.array([meta[i][3] == 'beat' for i in rows])
    return np.where(beat, w / w[beat].sum(), w / w[~beat].sum())


# Sets never fitted on: Freedoom's held-out songs, OpenMSX (build.py folder names) and the
# choreography medleys.
NEVER_FITTED = {'fd_held', 'openmsx', 'medleys'}


def held(m):
    return 'split=held' in m[2] or m[0] in NEVER_FITTED


def report(meta, x, w, label, rows=None):
    rows = range(len(meta)) if rows is None else rows
    groups = {}
    for i in rows:
        s, _, gs, kind = meta[i]
        split = 'split=held' if held(meta[i]) else 'split=tune'
        right = (x[i] @ w > 0) == (kind == 'every_other')
        groups.setdefault((s, split, kind), []).append(right)
    print(f'{label}:')
    for (s, split, kind), ok in sorted(groups.items()):
        print(f'  {s:<10} {split:<11} {kind:<12} {sum(ok):>4}/{len(ok):<4} right')


def cross_validate(meta, x):
    sets = sorted({m[0] for m in meta if not held(m)})
    for penalty in [0.01, 0.03, 0.1, 0.3, 1.0]:
        right = total = 0
        for s in sets:
            train = [i for i, m in enumerate(meta) if not held(m) and m[0] != s]
            test = [i for i, m in enumerate(meta) if not held(m) and m[0] == s]
            w = fit(signed(meta, x)[train], weights(meta, train), np.zeros(x.shape[1]), penalty)
            right += sum((x[i] @ w > 0) == (meta[i][3] == 'every_other') for i in test)
            total += len(test)
        print(f'penalty {penalty:>5}: {right}/{total} rows right, each set left out ({len(sets)} sets)')


def main():
    path, cv, out = arguments(__doc__)
    names, meta, x = read(path)
    tempo = x[:, names.index('tempo')]
    keep = (tempo >= ASKED[0]) & (tempo <= ASKED[1])
    meta, x = [m for m, k in zip(meta, keep) if k], x[keep]
    if cv:
        cross_validate(meta, x)
    train = [i for i, m in enumerate(meta) if not held(m)]
    w = fit(signed(meta, x)[train], weights(meta, train), np.zeros(x.shape[1]), PENALTY)
    report(meta, x, w, 'fitted model')
    print('weights: ' + ', '.join(f'{n} {v:+.3f}' for n, v in zip(names, w)))
    if out:
        values = ', '.join(f'{v:.4f}' for v in w)
        with open(out, 'w') as f:
            f.write('//! The tempo octave model\'s weights, one per feature of `octave::features`,\n'
                    '//! fitted by `tools/octave/fit.py` on the development sets (docs/analysis.md).\n\n'
                    'use super::octave::FEATURES;\n\n'
                    '/// Weights of the doubling decision: a beat is added halfway between each two where\n'
                    '/// the weighted sum of the features is positive.\n'
                    '#[rustfmt::skip]\n'
                    f'pub const WEIGHTS: [f64; FEATURES] = [{values}];\n')
        print(f'wrote {out}')


if __name__ == '__main__':
    main()
