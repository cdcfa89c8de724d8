//! The K-weighting of ITU-R BS.1770 (a high-shelf "head" filter and a high-pass),
//! designed for any sample rate from the analog parameters as libebur128 does.

use std::f64::consts::PI;

/// The two biquads of the K-weighting at one sample rate.
pub struct KWeighting {
    rate: f64,
    /// (b0, b1, b2, a1, a2) of the shelf and of the high-pass.
    stages: [[f64; 5]; 2],
}

impl KWeighting {
    pub fn new(rate: f64) -> Self {
        let (f0, gain_db, q) = (1681.974450955533, 3.999843853973347, 0.7071752369554196);
        let k = (PI * f0 / rate).tan();
        let vh = 10f64.powf(gain_db / 20.0);
        let vb = vh.powf(0.4996667741545416);
        let a0 = 1.0 + k / q + k * k;
        let shelf = [
            (vh + vb * k / q + k * k) / a0,
            2.0 * (k * k - vh) / a0,
            (vh - vb * k / q + k * k) / a0,
            2.0 * (k * k - 1.0) / a0,
            (1.0 - k / q + k * k) / a0,
        ];
        let (f0, q) = (38.13547087602444, 0.5003270373238773);
        let k = (PI * f0 / rate).tan();
        let a0 = 1.0 + k / q + k * k;
        let high_pass = [1.0, -2.0, 1.0, 2.0 * (k * k - 1.0) / a0, (1.0 - k / q + k * k) / a0];
        Self { rate, stages: [shelf, high_pass] }
    }

    /// |H(f)|², the power gain at `hz`.
    pub fn power_gain(&self, hz: f64) -> f64 {
        let w = 2.0 * PI * hz / self.rate;
        let (c1, s1, c2, s2) = (w.cos(), -w.sin(), (2.0 * w).cos(), -(2.0 * w).sin());
        self.stages
            .iter()
            .map(|[b0, b1, b2, a1, a2]| {
                let num = (b0 + b1 * c1 + b2 * c2).powi(2) + (b1 * s1 + b2 * s2).powi(2);
                let den = (1.0 + a1 * c1 + a2 * c2).powi(2) + (a1 * s1 + a2 * s2).powi(2);
                num / den
            })
            .product()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn response_matches_bs1770() {
        let kw = KWeighting::new(48_000.0);
        let db = |f: f64| 10.0 * kw.power_gain(f).log10();
        // BS.1770: about +0.7 dB at 1 kHz (the -0.691 offset cancels it), +4 dB shelf
        // above a few kHz, strong cut in the deep bass.
        assert!((db(997.0) - 0.69).abs() < 0.05, "{}", db(997.0));
        assert!((db(10_000.0) - 4.0).abs() < 0.3, "{}", db(10_000.0));
        assert!(db(20.0) < -5.0);
        // Any sample rate gives the same analog response at audio frequencies.
        let other = KWeighting::new(22_050.0);
        assert!((10.0 * other.power_gain(997.0).log10() - db(997.0)).abs() < 0.05);
    }
}
