//! Counter-based randomness for the simulator's sensors: a draw is a hash of (seed, index), so
//! the same reading reads the same whatever else was drawn before it (a camera pixel, a servo
//! reading at a time step), and adding a noise source never shifts another one's sequence.

/// A hash of (seed, index) to 64 bits (splitmix64's finaliser).
#[inline]
pub(crate) fn mix(seed: u64, index: u64) -> u64 {
    let mut z = seed ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform draw in [0, 1) from (seed, index).
#[inline]
pub(crate) fn uniform(seed: u64, index: u64) -> f64 {
    (mix(seed, index) >> 11) as f64 / (1u64 << 53) as f64
}

/// A standard normal draw from (seed, index): Box-Muller on two hashed uniforms.
pub(crate) fn standard_normal(seed: u64, index: u64) -> f64 {
    let u1 = uniform(seed, 2 * index).max(1e-12);
    let u2 = uniform(seed, 2 * index + 1);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
