"""Fits the learned beat activation of the default tracker (`plugin/analysis/auto/activation.rs`)
on development sets' exact beat grids, and writes its weights.

    cargo run --release --example activation_data -- SETS/<set> DUMPS/<set> > DUMPS/<set>.groups
    python3 tools/activation/train.py DUMPS SETS --out weights        # weights.npz
    python3 tools/activation/write_rust.py weights.npz plugin/analysis/auto/activation_weights.rs

DUMPS/<set>/<song>.f32 are the log band spectrograms the tracker computes (the band count,
then the values frame by frame, little-endian f32), DUMPS/<set>.groups each song's
manifest groups (`split=held` songs are left out of the fit), SETS/<set>/<song>.beats its
true beats. Sets without a manifest hold out every third song by name.

The network: the 46 bands' log magnitudes and their rises over two frames, a convolution
over 3 frames to 16 channels, then 8 residual layers of 3-tap convolutions dilated 1, 2, ...,
128 frames (a context of 2.5 s either side), ELU, and a 1x1 output (the logit of a beat).
Fitted with binary cross-entropy against targets of 1 at the true beats and 0.5 a frame
either side (positive weight 4), on 12-s crops played up to 1.25 times faster or slower,
moved up to a band up or down and scaled by 0.7-1.3 (the recording level), AdamW (learning
rate 2e-3, 5e-4 from epoch 21, weight decay 0.01), 30 epochs. Needs numpy and torch.
"""
import argparse, os, sys, time
import numpy as np
import torch, torch.nn as nn, torch.nn.functional as F

FPS = 100.0
BANDS = 46

def load_set(dumps, sets, name):
    songs = []
    groups = {}
    gp = os.path.join(dumps, name + '.groups')
    for line in open(gp):
        w = line.rstrip('\n').split('\t')
        groups[w[0]] = w[1] if len(w) > 1 else ''
    names = sorted(groups)
    for i, song in enumerate(names):
        a = np.fromfile(os.path.join(dumps, name, song + '.f32'), dtype='<f4')
        b = int(a[0]); x = a[1:].reshape(-1, b)
        # at lower sample rates the top bands are missing: they read silence
        x = np.pad(x, ((0, 0), (0, BANDS - b)))
        beats = np.array([float(l.split()[0]) for l in open(os.path.join(sets, name, song + '.beats'))
                          if l.strip() and not l.startswith('#')])
        g = groups[song]
        if 'split=' in g:
            held = 'split=held' in g
        else:
            held = (i % 3 == 0)   # every third song by name, as the sets without a manifest
        songs.append(dict(set=name, name=song, x=x, beats=beats, held=held, groups=g))
    return songs

def target(n, beats):
    y = np.zeros(n, np.float32)
    f = np.round(beats * FPS).astype(int)
    f = f[(f >= 0) & (f < n)]
    for d, v in ((-1, 0.5), (1, 0.5)):
        g = f + d; g = g[(g >= 0) & (g < n)]
        y[g] = np.maximum(y[g], v)
    y[f] = 1.0
    return y

def augmented(s, crop, rng, stretch, shift):
    """A random crop of `crop` frames of song `s`, played faster or slower by up to
    `stretch` (the frames resampled, the beats moved with them) and moved up or down by up
    to `shift` bands (a transposition)."""
    rate = np.exp(rng.uniform(-np.log(stretch), np.log(stretch))) if stretch > 1 else 1.0
    n = len(s['x'])
    span = crop * rate
    st = rng.uniform(0, max(0.0, n - span))
    pos = st + np.arange(crop) * rate
    i = np.clip(pos.astype(int), 0, n - 1); j = np.clip(i + 1, 0, n - 1); f = (pos - i)[:, None]
    x = (s['x'][i] * (1 - f) + s['x'][j] * f).astype(np.float32)
    x[pos >= n] = 0
    b = (s['beats'] * FPS - st) / rate
    y = target(crop, b / FPS)
    k = int(rng.integers(-shift, shift + 1)) if shift else 0
    if k > 0:
        x = np.concatenate([np.zeros((crop, k), np.float32), x[:, :-k]], 1)
    elif k < 0:
        x = np.concatenate([x[:, -k:], np.zeros((crop, -k), np.float32)], 1)
    return x, y

class Net(nn.Module):
    def __init__(self, bands, channels, dilations):
        super().__init__()
        self.inp = nn.Conv1d(2 * bands, channels, 3)
        self.layers = nn.ModuleList(nn.Conv1d(channels, channels, 3, dilation=d) for d in dilations)
        self.dilations = dilations
        self.out = nn.Conv1d(channels, 1, 1)

    def pad(self, x, d):
        return F.pad(x, (d, d))

    def forward(self, x):  # x: (batch, bands, frames) log magnitudes
        diff = F.relu(x - F.pad(x, (2, 0), mode='replicate')[..., :-2])
        h = torch.cat([x, diff], 1)
        h = F.elu(self.inp(self.pad(h, 1)))
        for conv, d in zip(self.layers, self.dilations):
            h = h + F.elu(conv(self.pad(h, d)))
        return self.out(h)[:, 0]

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('dumps'); ap.add_argument('sets')
    # The set folders the shipped weights were fitted on: the grooves, the tracker modules,
    # the sequencer songs and the Freedoom development set, as `tools/devset` builds them.
    ap.add_argument('--train', default='g141,mods,mmaS,devset', help='set folders under SETS, comma-separated')
    ap.add_argument('--out', required=True)
    ap.add_argument('--channels', type=int, default=16)
    ap.add_argument('--layers', type=int, default=8)
    ap.add_argument('--epochs', type=int, default=30)
    ap.add_argument('--seconds', type=float, default=12.0)
    ap.add_argument('--batch', type=int, default=16)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--stretch', type=float, default=1.25)
    ap.add_argument('--shift', type=int, default=1)
    ap.add_argument('--decay', type=float, default=1e-2)
    a = ap.parse_args()
    torch.manual_seed(a.seed); rng = np.random.default_rng(a.seed)
    torch.set_num_threads(2)
    songs = [s for name in a.train.split(',') for s in load_set(a.dumps, a.sets, name)]
    train = [s for s in songs if not s['held']]
    held = [s for s in songs if s['held']]
    bands = train[0]['x'].shape[1]
    for s in songs:
        s['y'] = target(len(s['x']), s['beats'])
    net = Net(bands, a.channels, [2 ** k for k in range(a.layers)])
    opt = torch.optim.AdamW(net.parameters(), lr=2e-3, weight_decay=a.decay)
    crop = int(a.seconds * FPS)
    # songs weighed equally: each epoch draws as many crops as frames/crop from random songs
    total = sum(len(s['x']) for s in train)
    steps = max(1, total // (crop * a.batch))
    print(f'{len(train)} training songs, {len(held)} held, {bands} bands, {steps} steps/epoch', file=sys.stderr)
    pos_weight = torch.tensor(4.0)
    for epoch in range(a.epochs):
        t0 = time.time(); net.train(); tot = 0
        if epoch == int(a.epochs * 0.7):
            for g in opt.param_groups: g['lr'] = 5e-4
        for _ in range(steps):
            xs, ys = [], []
            for _ in range(a.batch):
                s = train[rng.integers(len(train))]
                x, y = augmented(s, crop, rng, a.stretch, a.shift)
                # level augmentation: the log magnitudes shift with the recording level
                x = x * np.float32(rng.uniform(0.7, 1.3))
                xs.append(x.T); ys.append(y)
            x = torch.from_numpy(np.stack(xs)); y = torch.from_numpy(np.stack(ys))
            logit = net(x)
            loss = F.binary_cross_entropy_with_logits(logit, y, pos_weight=pos_weight)
            opt.zero_grad(); loss.backward(); opt.step(); tot += loss.item()
        net.eval()
        with torch.no_grad():
            hl = np.mean([F.binary_cross_entropy_with_logits(net(torch.from_numpy(s['x'].T[None].copy())),
                          torch.from_numpy(s['y'][None]), pos_weight=pos_weight).item() for s in held[::4]])
        print(f'epoch {epoch} train {tot/steps:.4f} held {hl:.4f} {time.time()-t0:.0f}s', file=sys.stderr, flush=True)
        torch.save(net.state_dict(), a.out + '.pt')
    w = {k: v.detach().numpy() for k, v in net.state_dict().items()}
    np.savez(a.out, dilations=np.array(net.dilations), **w)

if __name__ == '__main__':
    main()
