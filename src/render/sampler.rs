//! Deterministic sample generation: every number is a pure function of
//! (seed, pixel, sample index, dimension), so an image is bit-identical for any thread
//! count or tile order.
//!
//! [`SamplerKind::Sobol`] is Burley's shuffled, Owen-scrambled Sobol sequence (B. Burley,
//! "Practical Hash-based Owen Scrambling", JCGT 9(4), 2020), padded two dimensions at a
//! time as in pbrt-v4's `PaddedSobolSampler`: each `get_2d` draws Sobol dimensions 0 and 1
//! — a (0,2)-sequence, so every 2D request is stratified in all elementary intervals —
//! with the sample index shuffled by a hash of (seed, pixel, dimension) and each
//! coordinate nested-uniform scrambled by its own hash. Each pixel therefore sees an
//! independent randomization of the same well-distributed point set, and different
//! dimension pairs are decorrelated by their different index shuffles.
//!
//! [`SamplerKind::Independent`] hashes (seed, pixel, sample index, dimension) straight to
//! a uniform number: the fallback, and the reference that the low-discrepancy sampler
//! must beat.

use glam::Vec2;

/// Largest `f32` below 1, i.e. 1 − 2⁻²⁴. Every sample is `<=` this.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// Which point set a [`PixelSampler`] draws from. Spelled `sobol` / `independent` in
/// scene files and on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SamplerKind {
    /// Shuffled Owen-scrambled Sobol (0,2)-sequence, padded per dimension pair.
    #[default]
    Sobol,
    /// Independent uniform numbers from a hash; no stratification.
    Independent,
}

impl std::str::FromStr for SamplerKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "sobol" => Ok(SamplerKind::Sobol),
            "independent" => Ok(SamplerKind::Independent),
            other => Err(format!(
                "unknown sampler `{other}` (expected `sobol` or `independent`)"
            )),
        }
    }
}

/// The first dimension that `get_1d` / `get_2d` hand out; dimensions 0 and 1 are the
/// film position within the pixel ([`PixelSampler::get_pixel_2d`]).
pub const FIRST_FREE_DIMENSION: u32 = 2;

/// Sample source for one (pixel, sample index). Cheap to create: it holds a hash and two
/// counters, no tables and no state shared with other pixels.
#[derive(Clone, Debug)]
pub struct PixelSampler {
    kind: SamplerKind,
    /// Hash of (seed, pixel); combined with the dimension for every draw.
    pixel_hash: u64,
    sample_index: u32,
    dimension: u32,
}

impl PixelSampler {
    pub fn new(kind: SamplerKind, seed: u64, pixel: (u32, u32), sample_index: u32) -> Self {
        let pixel_word = ((pixel.0 as u64) << 32) | pixel.1 as u64;
        let pixel_hash = mix64(mix64(seed ^ 0x5bd1_e995_a3c5_9d27) ^ pixel_word);
        PixelSampler {
            kind,
            pixel_hash,
            sample_index,
            dimension: FIRST_FREE_DIMENSION,
        }
    }

    pub fn kind(&self) -> SamplerKind {
        self.kind
    }

    pub fn sample_index(&self) -> u32 {
        self.sample_index
    }

    /// The dimension the next `get_1d` / `get_2d` will use.
    pub fn dimension(&self) -> u32 {
        self.dimension
    }

    /// Next dimension, uniform in [0, 1).
    pub fn get_1d(&mut self) -> f32 {
        let dim = self.dimension;
        self.dimension += 1;
        match self.kind {
            SamplerKind::Independent => self.independent(dim),
            SamplerKind::Sobol => {
                let h = self.dimension_hash(dim);
                let index = owen_scramble(self.sample_index, h as u32);
                // Sobol dimension 0 is the van der Corput sequence: bit-reversed index.
                to_unit_float(owen_scramble(index.reverse_bits(), (h >> 32) as u32))
            }
        }
    }

    /// Next two dimensions, uniform in [0, 1)².
    pub fn get_2d(&mut self) -> Vec2 {
        let dim = self.dimension;
        self.dimension += 2;
        self.pair(dim)
    }

    /// The film offset within the pixel: always dimensions 0–1, independent of how many
    /// other dimensions were drawn, so the camera sample never shifts.
    pub fn get_pixel_2d(&mut self) -> Vec2 {
        self.pair(0)
    }

    fn pair(&self, dim: u32) -> Vec2 {
        match self.kind {
            SamplerKind::Independent => Vec2::new(self.independent(dim), self.independent(dim + 1)),
            SamplerKind::Sobol => {
                let h = self.dimension_hash(dim);
                let index = owen_scramble(self.sample_index, h as u32);
                let h2 = mix64(h);
                Vec2::new(
                    to_unit_float(owen_scramble(sobol(index, 0), h2 as u32)),
                    to_unit_float(owen_scramble(sobol(index, 1), (h2 >> 32) as u32)),
                )
            }
        }
    }

    fn dimension_hash(&self, dim: u32) -> u64 {
        mix64(self.pixel_hash ^ (dim as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15))
    }

    fn independent(&self, dim: u32) -> f32 {
        let word = ((self.sample_index as u64) << 32) | dim as u64;
        let h = mix64(self.pixel_hash ^ mix64(word ^ 0xd6e8_feb8_6659_fd93));
        to_unit_float((h >> 32) as u32)
    }
}

/// Top 24 bits of a 32-bit fixed-point fraction as an exact `f32` in [0, 1 − 2⁻²⁴].
#[inline]
fn to_unit_float(x: u32) -> f32 {
    ((x >> 8) as f32 * (1.0 / (1u32 << 24) as f32)).min(ONE_MINUS_EPSILON)
}

/// 64-bit finalizer (Stafford's "Mix13" variant of the SplitMix64/MurmurHash3 mixer): a
/// bijection with full avalanche, used to derive every seed.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Laine–Karras style hash in which bit k of the result depends only on bits ≤ k of `x`,
/// so on bit-reversed values it is a nested uniform (Owen) scramble. Constants from
/// N. Vegdahl, "Building a Better LK Hash" (2021), which improves Burley's avalanche.
#[inline]
fn laine_karras_permutation(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

/// Owen scramble of a 32-bit binary fraction (Burley 2020, §3): bit j from the top is
/// flipped by a hash of the bits above it. Applied to a sample index it is Burley's
/// shuffle: the first 2^m indices map to a permuted aligned block of 2^m Sobol points,
/// which is again a (0,m,2)-net.
#[inline]
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras_permutation(x.reverse_bits(), seed).reverse_bits()
}

/// Primitive-polynomial parameters (degree s, coefficients a, initial m_1..m_s) of
/// Sobol dimensions 2–4 from S. Joe and F. Y. Kuo, "Constructing Sobol sequences with
/// better two-dimensional projections", SIAM J. Sci. Comput. 30 (2008), file
/// new-joe-kuo-6.21201. Dimension 1 (the first) is the identity matrix.
const JOE_KUO: [(u32, u32, [u32; 3]); 3] =
    [(1, 0, [1, 0, 0]), (2, 1, [1, 3, 0]), (3, 1, [1, 3, 1])];

/// Number of Sobol dimensions [`sobol`] supports.
pub const SOBOL_DIMENSIONS: usize = 1 + JOE_KUO.len();

/// Direction numbers v_1..v_32 (as 32-bit fractions, MSB first) of every dimension,
/// built by the Bratley–Fox recurrence at compile time.
const SOBOL_MATRICES: [[u32; 32]; SOBOL_DIMENSIONS] = sobol_matrices();

const fn sobol_matrices() -> [[u32; 32]; SOBOL_DIMENSIONS] {
    let mut out = [[0u32; 32]; SOBOL_DIMENSIONS];
    let mut i = 0;
    while i < 32 {
        out[0][i] = 1u32 << (31 - i);
        i += 1;
    }
    let mut d = 0;
    while d < JOE_KUO.len() {
        let (s, a, m) = JOE_KUO[d];
        let s = s as usize;
        let v = &mut out[d + 1];
        let mut i = 0;
        while i < 32 {
            if i < s {
                v[i] = m[i] << (31 - i);
            } else {
                // v_i = v_{i-s} ^ (v_{i-s} >> s) ^ Σ_k a_k v_{i-k}
                let mut x = v[i - s] ^ (v[i - s] >> s);
                let mut k = 1;
                while k < s {
                    if (a >> (s - 1 - k)) & 1 == 1 {
                        x ^= v[i - k];
                    }
                    k += 1;
                }
                v[i] = x;
            }
            i += 1;
        }
        d += 1;
    }
    out
}

/// Unscrambled Sobol point `index` in dimension `dim` (< [`SOBOL_DIMENSIONS`]) as a
/// 32-bit fraction: the XOR of the direction numbers selected by the index bits.
#[inline]
pub fn sobol(index: u32, dim: usize) -> u32 {
    let m = &SOBOL_MATRICES[dim];
    let mut x = 0;
    let mut bits = index;
    let mut i = 0;
    while bits != 0 {
        if bits & 1 == 1 {
            x ^= m[i];
        }
        bits >>= 1;
        i += 1;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sobol dimension 2 (x+1) has the Pascal matrix mod 2 as generator: column j
    /// holds binom(j, i) mod 2 in row i. Closed form, independent of the recurrence.
    #[test]
    fn second_dimension_is_pascal_matrix() {
        for (j, &col) in SOBOL_MATRICES[1].iter().enumerate() {
            for i in 0..32 {
                // Lucas: binom(j, i) is odd iff i's bits are a subset of j's.
                let expected = (i & j) == i;
                let bit = (col >> (31 - i)) & 1 == 1;
                assert_eq!(bit, expected, "column {j} row {i}");
            }
        }
    }

    /// Every Sobol dimension is a (0,1)-sequence: any aligned block of 2^m points puts
    /// one point in each interval of width 2^-m.
    #[test]
    fn every_dimension_is_stratified() {
        for dim in 0..SOBOL_DIMENSIONS {
            for m in 0..10 {
                let n = 1u32 << m;
                for block in 0..3 {
                    let mut seen = vec![false; n as usize];
                    for i in 0..n {
                        let cell = (sobol(block * n + i, dim) as u64 * n as u64) >> 32;
                        assert!(!seen[cell as usize], "dim {dim} m {m} block {block}");
                        seen[cell as usize] = true;
                    }
                }
            }
        }
    }

    #[test]
    fn sampler_names_parse() {
        assert_eq!("sobol".parse(), Ok(SamplerKind::Sobol));
        assert_eq!("independent".parse(), Ok(SamplerKind::Independent));
        let err = "halton".parse::<SamplerKind>().unwrap_err();
        assert!(err.contains("halton") && err.contains("sobol"), "{err}");
    }

    /// Owen scrambling must be a bijection that keeps prefixes: values sharing their
    /// top k bits still share their top k bits after scrambling.
    #[test]
    fn owen_scramble_preserves_prefixes() {
        for seed in [0u32, 1, 0xdead_beef, 0x1234_5678] {
            for k in 1..12 {
                for x in (0u32..4096).map(|i| i.wrapping_mul(0x9e37_79b9)) {
                    let y = x ^ (0xffff_ffff >> k); // same top k bits, all others flipped
                    let (sx, sy) = (owen_scramble(x, seed), owen_scramble(y, seed));
                    assert_eq!(sx >> (32 - k), sy >> (32 - k));
                    assert_ne!(sx, sy);
                }
            }
        }
    }
}
