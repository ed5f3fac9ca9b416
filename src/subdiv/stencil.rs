//! Masks and stencil tables: every refined vertex as a weighted sum of parent vertices.
//! Applying a table is the same for any primvar (positions, uvs), as in OpenSubdiv's
//! `Far::PrimvarRefiner`.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

/// A weighted sum of vertices of one level: (vertex, weight) pairs.
pub type Mask = Vec<(u32, f64)>;

/// Where a rule's (vertex, weight) terms go: into a [`Mask`], or straight into the
/// weighted sum of values the mask would give ([`WeightedSum`]).
pub trait MaskSink {
    fn add(&mut self, v: u32, w: f64);
}

impl MaskSink for Mask {
    fn add(&mut self, v: u32, w: f64) {
        self.push((v, w));
    }
}

/// A mask applied as its terms arrive: the same sum as [`apply_mask`] of the mask, bit
/// for bit (same terms, same order), without storing it.
pub struct WeightedSum<'a, T> {
    values: &'a [T],
    pub sum: T,
}

impl<'a, T: Primvar> WeightedSum<'a, T> {
    pub fn new(values: &'a [T]) -> Self {
        WeightedSum {
            values,
            sum: T::ZERO,
        }
    }
}

impl<T: Primvar> MaskSink for WeightedSum<'_, T> {
    fn add(&mut self, v: u32, w: f64) {
        self.sum = self.sum.add_scaled(w, self.values[v as usize]);
    }
}

/// Scale every weight of `mask` by `s`.
pub fn scale(mask: &mut Mask, s: f64) {
    for (_, w) in mask.iter_mut() {
        *w *= s;
    }
}

/// `a·s + b·(1 − s)` as one mask (duplicates are harmless: they are summed on apply).
pub fn blend(a: &[(u32, f64)], b: &[(u32, f64)], s: f64) -> Mask {
    let mut out = Vec::with_capacity(a.len() + b.len());
    out.extend(a.iter().map(|&(v, w)| (v, w * s)));
    out.extend(b.iter().map(|&(v, w)| (v, w * (1.0 - s))));
    out
}

/// Data that can be averaged: the primvars refinement and limit masks act on.
pub trait Primvar: Copy + Send + Sync {
    const ZERO: Self;
    /// `self + w · other`
    fn add_scaled(self, w: f64, other: Self) -> Self;
}

impl Primvar for f64 {
    const ZERO: Self = 0.0;
    fn add_scaled(self, w: f64, other: Self) -> Self {
        self + w * other
    }
}

impl Primvar for DVec2 {
    const ZERO: Self = DVec2::ZERO;
    fn add_scaled(self, w: f64, other: Self) -> Self {
        self + w * other
    }
}

impl Primvar for DVec3 {
    const ZERO: Self = DVec3::ZERO;
    fn add_scaled(self, w: f64, other: Self) -> Self {
        self + w * other
    }
}

/// Evaluate a mask over `values`.
pub fn apply_mask<T: Primvar>(mask: &[(u32, f64)], values: &[T]) -> T {
    mask.iter().fold(T::ZERO, |acc, &(v, w)| {
        acc.add_scaled(w, values[v as usize])
    })
}

/// Masks per block of a stencil table: blocks are built and applied independently, on
/// the thread pool for large tables, without a final concatenation.
const BLOCK: usize = 4096;

/// Tables smaller than this are built and applied on the calling thread.
const PARALLEL_MIN: usize = 8192;

/// The compact masks of up to [`BLOCK`] consecutive destination vertices.
#[derive(Clone, Debug)]
struct Block {
    offsets: Vec<u32>,
    indices: Vec<u32>,
    weights: Vec<f64>,
}

impl Block {
    fn with_capacity(masks: usize) -> Self {
        let mut offsets = Vec::with_capacity(masks + 1);
        offsets.push(0);
        Block {
            offsets,
            indices: Vec::with_capacity(masks * 8),
            weights: Vec::with_capacity(masks * 8),
        }
    }

    fn push(&mut self, mask: &[(u32, f64)]) {
        for &(v, w) in mask {
            self.indices.push(v);
            self.weights.push(w);
        }
        self.offsets.push(self.indices.len() as u32);
    }

    fn mask(&self, i: usize) -> impl Iterator<Item = (u32, f64)> + '_ {
        let r = self.offsets[i] as usize..self.offsets[i + 1] as usize;
        self.indices[r.clone()]
            .iter()
            .copied()
            .zip(self.weights[r].iter().copied())
    }

    /// The block's destination values, into `out` (one per mask).
    fn apply<T: Primvar>(&self, src: &[T], out: &mut [T]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self
                .mask(i)
                .fold(T::ZERO, |acc, (v, w)| acc.add_scaled(w, src[v as usize]));
        }
    }
}

/// One mask per destination vertex, stored compactly (in blocks of [`BLOCK`] masks).
#[derive(Clone, Debug, Default)]
pub struct Stencils {
    blocks: Vec<Block>,
    len: usize,
    /// Destination vertices expected by [`Stencils::with_capacity`] (sizes new blocks).
    expected: usize,
}

impl Stencils {
    pub fn with_capacity(vertices: usize) -> Self {
        Stencils {
            blocks: Vec::with_capacity(vertices.div_ceil(BLOCK)),
            len: 0,
            expected: vertices,
        }
    }

    /// The table of `count` destination vertices whose masks `mask_of(i, mask)` appends
    /// to an empty `mask`; built on the thread pool when large (the same table either way).
    pub fn build<F>(count: usize, mask_of: F) -> Self
    where
        F: Fn(usize, &mut Mask) + Sync,
    {
        let block = |b: usize| {
            let range = b * BLOCK..count.min((b + 1) * BLOCK);
            let mut out = Block::with_capacity(range.len());
            let mut mask = Mask::with_capacity(64);
            for i in range {
                mask.clear();
                mask_of(i, &mut mask);
                out.push(&mask);
            }
            out
        };
        let n = count.div_ceil(BLOCK);
        let blocks = if count >= PARALLEL_MIN {
            (0..n).into_par_iter().map(block).collect()
        } else {
            (0..n).map(block).collect()
        };
        Stencils {
            blocks,
            len: count,
            expected: count,
        }
    }

    pub fn push(&mut self, mask: &[(u32, f64)]) {
        if self.len.is_multiple_of(BLOCK) {
            let masks = self.expected.saturating_sub(self.len).clamp(1, BLOCK);
            self.blocks.push(Block::with_capacity(masks));
        }
        self.blocks.last_mut().expect("a block").push(mask);
        self.len += 1;
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The mask of destination vertex `i`.
    pub fn mask(&self, i: usize) -> impl Iterator<Item = (u32, f64)> + '_ {
        self.blocks[i / BLOCK].mask(i % BLOCK)
    }

    /// Apply to a primvar of the source level; parallel when it pays.
    pub fn apply<T: Primvar>(&self, src: &[T]) -> Vec<T> {
        let mut out = vec![T::ZERO; self.len];
        if self.len >= PARALLEL_MIN {
            out.par_chunks_mut(BLOCK)
                .zip(self.blocks.par_iter())
                .for_each(|(o, b)| b.apply(src, o));
        } else {
            for (o, b) in out.chunks_mut(BLOCK).zip(&self.blocks) {
                b.apply(src, o);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table built block-parallel equals one pushed mask by mask, across block ends.
    #[test]
    fn built_and_pushed_tables_agree() {
        let count = 3 * BLOCK + 17;
        let mask_of = |i: usize, m: &mut Mask| {
            m.extend((0..1 + i % 5).map(|k| (((i * 7 + k) % 101) as u32, 1.0 / (1 + k) as f64)));
        };
        let built = Stencils::build(count, mask_of);
        let mut pushed = Stencils::with_capacity(count);
        let mut m = Mask::new();
        for i in 0..count {
            m.clear();
            mask_of(i, &mut m);
            pushed.push(&m);
        }
        assert_eq!(built.len(), count);
        let src: Vec<f64> = (0..101).map(|i| (i as f64).sin()).collect();
        assert_eq!(built.apply(&src), pushed.apply(&src));
        for i in [0, BLOCK - 1, BLOCK, count - 1] {
            assert_eq!(
                built.mask(i).collect::<Vec<_>>(),
                pushed.mask(i).collect::<Vec<_>>()
            );
            let expect: f64 = built.mask(i).map(|(v, w)| w * src[v as usize]).sum();
            assert!((built.apply(&src)[i] - expect).abs() < 1e-12);
        }
    }
}
