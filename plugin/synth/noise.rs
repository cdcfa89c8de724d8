//! A tiny seeded white-noise source (xorshift64*), so synthesised test music is
//! identical on every machine without a random-number crate.

/// Deterministic uniform noise.
#[derive(Clone, Debug)]
pub struct Noise(u64);

impl Noise {
    /// A source seeded with `seed`: the same seed gives the same values on every machine.
    pub fn new(seed: u64) -> Self {
        // xorshift must not start at 0; mixing the seed keeps nearby seeds unrelated.
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Next value, uniform in -1..1.
    pub fn next_f32(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40;
        bits as f32 / (1u64 << 23) as f32 - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::Noise;

    #[test]
    fn uniform_zero_mean_and_seeded() {
        let mut a = Noise::new(7);
        let values: Vec<f32> = (0..100_000).map(|_| a.next_f32()).collect();
        assert!(values.iter().all(|v| (-1.0..1.0).contains(v)));
        let mean = values.iter().sum::<f32>() / values.len() as f32;
        assert!(mean.abs() < 0.01);
        let mut b = Noise::new(7);
        assert!(values.iter().take(10).all(|&v| v == b.next_f32()));
        assert_ne!(Noise::new(8).next_f32(), values[0]);
    }
}
