"""Writes the beat activation network's weights (train.py's .npz) as Rust source.

    python3 write_rust.py weights.npz plugin/analysis/auto/activation_weights.rs
"""
import sys
import numpy as np

def rows(a):
    # the shortest text that reads back as the same f32
    return '[' + ', '.join(str(np.float32(v)) for v in a) + ']'

def taps(wt):
    # (out, in, 3) -> [k][in][out]
    return '[' + ', '.join('[' + ', '.join(rows(wt[:, i, k]) for i in range(wt.shape[1])) + ']'
                           for k in range(wt.shape[2])) + ']'

def main():
    z = np.load(sys.argv[1])
    dil = [int(d) for d in z['dilations']]
    ch = z['inp.weight'].shape[0]
    bands = z['inp.weight'].shape[1] // 2
    out = ['//! The beat activation network\'s weights, fitted by `tools/activation/train.py` on the',
           '//! development sets\' exact beat grids and written by `tools/activation/write_rust.py`.',
           '',
           f'pub(crate) const CHANNELS: usize = {ch};',
           f'pub(crate) const BANDS: usize = {bands};',
           f'pub(crate) const DILATIONS: [usize; {len(dil)}] = {dil};',
           '#[rustfmt::skip]', f'pub(crate) static INPUT_WEIGHTS: [[[f32; {ch}]; {2*bands}]; 3] = {taps(z["inp.weight"])};',
           '#[rustfmt::skip]', f'pub(crate) static INPUT_BIAS: [f32; {ch}] = {rows(z["inp.bias"])};',
           '#[rustfmt::skip]', f'pub(crate) static LAYER_WEIGHTS: [[[[f32; {ch}]; {ch}]; 3]; {len(dil)}] = [' +
           ', '.join(taps(z[f'layers.{l}.weight']) for l in range(len(dil))) + '];',
           '#[rustfmt::skip]', f'pub(crate) static LAYER_BIAS: [[f32; {ch}]; {len(dil)}] = [' +
           ', '.join(rows(z[f'layers.{l}.bias']) for l in range(len(dil))) + '];',
           '#[rustfmt::skip]', f'pub(crate) static OUTPUT_WEIGHTS: [f32; {ch}] = {rows(z["out.weight"][0, :, 0])};',
           f'pub(crate) const OUTPUT_BIAS: f32 = {str(np.float32(z["out.bias"][0]))};', '']
    open(sys.argv[2], 'w').write('\n'.join(out))

if __name__ == '__main__':
    main()
