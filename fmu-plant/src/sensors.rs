//! Sensor models and the deterministic noise generator.

use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::physics::{Vec3, add, mul, scale};

/// xoshiro256++ seeded through splitmix64: small, fast, and its whole
/// state is four words, so it is part of the FMU state (get/set/serialize
/// reproduce the same noise).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        Rng { s: [next(), next(), next(), next()] }
    }

    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Standard normal: `rand_distr`'s ziggurat (Doornik's ZIGNOR, 256
    /// layers), exact up to f64 rounding. The fast path, taken ~98.8 % of
    /// the time, costs one `next_u64`, a table lookup, a multiply and a
    /// compare (≈ 3–5 ns against ≈ 23 ns for Box–Muller's ln, sqrt and
    /// cos); the wedges and the tail beyond 3.65 draw more words and call
    /// exp/ln. Draws a variable number of words, so a stream depends on
    /// the sampler's algorithm: it is pinned in Cargo.toml and by the
    /// known-answer test below.
    #[inline]
    pub fn gaussian(&mut self) -> f64 {
        StandardNormal.sample(self)
    }

    /// `v + σ ⊙ n` with n standard normal; draws nothing when σ = 0, so a
    /// noise-free run is exactly the truth (and, inlined, costs a comparison).
    #[inline(always)]
    pub fn perturb(&mut self, v: Vec3, std: f64) -> Vec3 {
        if std == 0.0 {
            return v;
        }
        self.perturb_drawn(v, std)
    }

    #[inline(never)]
    fn perturb_drawn(&mut self, v: Vec3, std: f64) -> Vec3 {
        [v[0] + std * self.gaussian(), v[1] + std * self.gaussian(), v[2] + std * self.gaussian()]
    }
}

/// Lets `rand_distr` draw from our generator, so the state stays the four
/// serialized words. `next_u32` takes the upper half: xoshiro256++'s
/// low bits are its weakest. `fill_bytes` is not used by the normal
/// sampler but the trait requires it.
impl rand_core::TryRng for Rng {
    type Error = core::convert::Infallible;

    #[inline]
    fn try_next_u32(&mut self) -> Result<u32, Self::Error> {
        Ok((self.next_u64() >> 32) as u32)
    }

    #[inline]
    fn try_next_u64(&mut self) -> Result<u64, Self::Error> {
        Ok(self.next_u64())
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Self::Error> {
        rand_core::utils::fill_bytes_via_next_word(dst, || self.try_next_u64())
    }
}

/// Gyro fault inputs (paper 001 §II: Ω_h = K_h Ω + d_h, drift |d_h| = λ t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroFault {
    pub bias: Vec3,
    pub drift: Vec3,
    pub scale: Vec3,
}

impl GyroFault {
    pub const NONE: GyroFault = GyroFault { bias: [0.0; 3], drift: [0.0; 3], scale: [1.0; 3] };
}

/// `gyro = scale ⊙ ω + bias + drift · (t − t_fault)` once `t ≥ t_fault`,
/// the true rate before; noise is added by the caller.
pub fn gyro_reading(body_rate: Vec3, fault: &GyroFault, time: f64, fault_time: f64) -> Vec3 {
    if time < fault_time {
        return body_rate;
    }
    add(add(mul(fault.scale, body_rate), fault.bias), scale(fault.drift, time - fault_time))
}

/// Per-axis gyro failures scheduled by the parameters `gyro_axis_fault[k]`
/// (0 healthy, [`GyroAxisFault::DEAD`], [`GyroAxisFault::STUCK`]),
/// `gyro_stuck_value[k]` and `gyro_axis_fault_time`, active from that time
/// on. They take precedence over the inputs: a dead axis senses no rate
/// (as `gyro_scale = 0`: it reads `gyro_bias + gyro_drift·(t −
/// gyro_fault_time)` once those are active, plus noise); a stuck axis reads
/// `gyro_stuck_value` exactly (no bias, drift, scale or noise).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GyroAxisFault {
    pub mode: [i32; 3],
    pub stuck_value: Vec3,
    pub time: f64,
}

impl GyroAxisFault {
    pub const DEAD: i32 = 1;
    pub const STUCK: i32 = 2;

    fn active(&self, k: usize, time: f64) -> i32 {
        if time >= self.time { self.mode[k] } else { 0 }
    }

    /// The rate the sensing elements see: the body rate, 0 on a dead axis.
    pub fn sensed_rate(&self, body_rate: Vec3, time: f64) -> Vec3 {
        std::array::from_fn(|k| if self.active(k, time) == Self::DEAD { 0.0 } else { body_rate[k] })
    }

    /// The final reading (after noise): stuck axes replaced by their value.
    pub fn hold_stuck(&self, reading: Vec3, time: f64) -> Vec3 {
        std::array::from_fn(|k| if self.active(k, time) == Self::STUCK { self.stuck_value[k] } else { reading[k] })
    }
}

/// Specific force in body axes: `Rᵀ (a − g)`, with g = [0 0 −g] world, so
/// an accelerometer at rest (or in hover) reads +g on body z and 0 in free
/// fall.
pub fn specific_force(r: &[[f64; 3]; 3], accel_world: Vec3, gravity: f64) -> Vec3 {
    crate::physics::rotate_inv(r, add(accel_world, [0.0, 0.0, gravity]))
}

#[cfg(test)]
mod tests {
    use super::Rng;

    /// Known-answer test, so the noise stream can never change silently.
    /// The expected words were computed independently of this code: the
    /// reference C algorithms (splitmix64.c seeding four words, then
    /// xoshiro256plusplus.c's next(), by Blackman and Vigna) transcribed to
    /// Python with explicit 64-bit masking and run by hand. The seeding is
    /// checked against splitmix64's published first output for seed 0,
    /// 0xe220a8397b1dcdaf.
    #[test]
    fn xoshiro256plusplus_matches_the_reference_stream() {
        let cases: [(u64, [u64; 6]); 3] = [
            (
                0,
                [
                    0x53175d61490b23df,
                    0x61da6f3dc380d507,
                    0x5c0fdf91ec9a7bfc,
                    0x02eebf8c3bbe5e1a,
                    0x7eca04ebaf4a5eea,
                    0x0543c37757f08d9a,
                ],
            ),
            (
                42,
                [
                    0xd0764d4f4476689f,
                    0x519e4174576f3791,
                    0xfbe07cfb0c24ed8c,
                    0xb37d9f600cd835b8,
                    0xcb231c3874846a73,
                    0x968d9f004e50de7d,
                ],
            ),
            // noise_seed = -1 (an FMI Integer) maps to u64::MAX.
            (
                u64::MAX,
                [
                    0x56ccf8ce948e27b2,
                    0xe68588432e5a5b90,
                    0xe3e9b5a48119ca8b,
                    0x460f19495532ae73,
                    0xa7d62040ea9263e1,
                    0x66f1fb2ac9402c14,
                ],
            ),
        ];
        for (seed, expected) in cases {
            let mut rng = Rng::new(seed);
            let got: [u64; 6] = std::array::from_fn(|_| rng.next_u64());
            assert_eq!(got, expected, "seed {seed}");
        }
        assert_eq!(Rng::new(0).s[0], 0xe220a8397b1dcdaf, "splitmix64 seeding");
    }

    /// Pins the Gaussian stream (rand_distr 0.6.0's ziggurat over our
    /// xoshiro256++), so that a dependency bump that changes the values is
    /// seen, not shipped silently. Unlike the test above these are not
    /// independent reference values: they were recorded from this code once
    /// its distribution had been checked (tests/noise_distribution.rs);
    /// only the first (0.8344, layer 159, fast path) was re-derived by hand
    /// from the first word and rand_distr's table. The first draws pin the
    /// fast path; the FNV-1a hash of 100 000 draws also
    /// covers the wedges (~1 %) and the tail (~0.03 %), whose extra words
    /// shift everything after them; the final state pins how many words
    /// were drawn.
    #[test]
    fn the_gaussian_stream_is_pinned() {
        let mut rng = Rng::new(42);
        let first: [u64; 4] = std::array::from_fn(|_| rng.gaussian().to_bits());
        let mut hash = 0xcbf2_9ce4_8422_2325u64;
        for _ in 0..100_000 {
            hash = (hash ^ rng.gaussian().to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
        }
        assert_eq!(first, [0x3feab3627bf1d0be, 0xbfe07a9388e170e3, 0x3ff6860d5903a0df, 0x3fddb9a0e1db8f0b]);
        assert_eq!(hash, 0x42505e5b88ba89a7);
        assert_eq!(rng.s, [0x81f58cd5ade65d91, 0x28814603bcc96eb0, 0x8a8a784ccfe43d7a, 0x298e87c99bc8f578]);
    }
}
