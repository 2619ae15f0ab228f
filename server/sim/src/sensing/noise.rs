//! Standard normal samples for the sensor noise, drawn as
//! `rand_distr::StandardNormal` draws them and inlined into the caller.
//!
//! `StandardNormal` is a ziggurat (Marsaglia & Tsang): one 64-bit draw picks
//! a layer `i` (low 8 bits) and a uniform `u` in [−1, 1) (high 52 bits), and
//! `x = u·x_i` is accepted at once when |x| < x_{i+1} — about 99 % of
//! draws. `rand::Rng::sample` is not inlined into the sensor loop, so each
//! of a sample's twelve draws paid a call with its register saves. Here the
//! accepting case runs inline on a copy of the generator; every other case
//! replays the same draw through `StandardNormal` itself from the unchanged
//! generator, so the stream is the library's, bit for bit (tested).
//!
//! The layer table x_i is read out of `StandardNormal` once: with u an exact
//! power of two, the accepted sample is x_i scaled exactly.

use std::sync::LazyLock;

use rand::{Rng, RngCore};
use rand_distr::StandardNormal;
use rand_pcg::Pcg64Mcg;

/// u = 2⁻³⁰: the high 52 bits m with 2 + m·2⁻⁵¹ − 3 = 2⁻³⁰.
const PROBE_MANTISSA: u64 = (1 << 51) + (1 << 21);
const PROBE_SCALE: f64 = (1u64 << 30) as f64;
/// Exponent bits of 2.0: `(bits >> 12) | TWO` is a float in [2, 4).
const TWO_EXPONENT: u64 = 1024 << 52;

/// Layer widths x_i and the acceptance bounds x_{i+1} of the fast case
/// (0 where a layer's bound is not known: that layer always takes the
/// library's path).
struct Layers {
    x: [f64; 256],
    bound: [f64; 256],
}

/// A generator that returns `first`, then a draw that the fast case of
/// layer 1 accepts (so that every rejection path ends), and counts draws.
struct Probe {
    first: u64,
    draws: u32,
}

impl RngCore for Probe {
    fn next_u32(&mut self) -> u32 {
        self.next_u64() as u32
    }
    fn next_u64(&mut self) -> u64 {
        self.draws += 1;
        if self.draws == 1 {
            self.first
        } else {
            (PROBE_MANTISSA << 12) | 1
        }
    }
    fn fill_bytes(&mut self, dst: &mut [u8]) {
        rand::rand_core::impls::fill_bytes_via_next(self, dst)
    }
}

static LAYERS: LazyLock<Layers> = LazyLock::new(|| {
    let mut x = [0.0; 256];
    let mut known = [false; 256];
    for i in 0..256 {
        let mut p = Probe {
            first: (PROBE_MANTISSA << 12) | i as u64,
            draws: 0,
        };
        let v: f64 = p.sample(StandardNormal);
        if p.draws == 1 {
            x[i] = v * PROBE_SCALE;
            known[i] = true;
        }
    }
    let mut bound = [0.0; 256];
    for i in 0..255 {
        if known[i] && known[i + 1] {
            bound[i] = x[i + 1];
        }
    }
    Layers { x, bound }
});

/// Sampler of N(0, 1) with the table resolved once per use site.
#[derive(Clone, Copy)]
pub struct Gauss {
    layers: &'static Layers,
}

impl std::fmt::Debug for Gauss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Gauss")
    }
}

impl Default for Gauss {
    fn default() -> Self {
        Gauss { layers: &LAYERS }
    }
}

impl Gauss {
    /// One standard normal draw: the same value, and the same generator
    /// state afterwards, as `rng.sample(StandardNormal)`.
    #[inline(always)]
    pub fn draw(self, rng: &mut Pcg64Mcg) -> f64 {
        let mut next = rng.clone();
        let (i, u) = layer_and_u(next.next_u64());
        let x = u * self.layers.x[i];
        if x.abs() < self.layers.bound[i] {
            *rng = next;
            x
        } else {
            slow(rng)
        }
    }
}

/// The ziggurat's split of one 64-bit draw: the layer (low 8 bits) and
/// u ∈ [−1, 1) from the high 52 bits, as `StandardNormal` makes them.
#[inline(always)]
fn layer_and_u(bits: u64) -> (usize, f64) {
    (
        (bits & 0xff) as usize,
        f64::from_bits((bits >> 12) | TWO_EXPONENT) - 3.0,
    )
}

#[cold]
#[inline(never)]
fn slow(rng: &mut Pcg64Mcg) -> f64 {
    rng.sample(StandardNormal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn same_stream_as_standard_normal() {
        let g = Gauss::default();
        let (mut fast_layers, mut library_path) = (0, 0);
        for seed in 0..20u64 {
            let mut a = Pcg64Mcg::seed_from_u64(seed);
            let mut b = a.clone();
            for _ in 0..50_000 {
                let (i, u) = layer_and_u(a.clone().next_u64());
                if (u * LAYERS.x[i]).abs() >= LAYERS.bound[i] {
                    library_path += 1;
                }
                let x = g.draw(&mut a);
                let y: f64 = b.sample(StandardNormal);
                assert_eq!(x.to_bits(), y.to_bits(), "seed {seed}");
            }
            assert_eq!(a.next_u64(), b.next_u64(), "generator state, seed {seed}");
        }
        for i in 0..256 {
            if LAYERS.bound[i] > 0.0 {
                fast_layers += 1;
            }
        }
        // Every layer but the top one has a known bound, and the draws
        // covered the tail, the top layer and the rejections (about 1.6 %).
        assert!(fast_layers >= 254, "{fast_layers}");
        assert!(library_path > 5_000, "{library_path}");
    }
}
