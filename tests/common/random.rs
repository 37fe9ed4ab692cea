//! A small deterministic generator for test inputs.

/// Uniform in [−1, 1), from a 64-bit LCG.
pub struct Random(pub u64);

impl Random {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// Uniform in [0, 1).
    pub fn unit_interval(&mut self) -> f64 {
        (self.next() + 1.0) / 2.0
    }

    pub fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }

    /// A uniformly distributed unit vector.
    pub fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [self.next(), self.next(), self.next()];
            let r2: f64 = v.iter().map(|c| c * c).sum();
            if r2 > 0.01 && r2 < 1.0 {
                return v.map(|c| c / r2.sqrt());
            }
        }
    }
}
