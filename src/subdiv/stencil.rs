//! Masks and stencil tables: every refined vertex as a weighted sum of parent vertices.
//! Applying a table is the same for any primvar (positions, uvs), as in OpenSubdiv's
//! `Far::PrimvarRefiner`.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

/// A weighted sum of vertices of one level: (vertex, weight) pairs.
pub type Mask = Vec<(u32, f64)>;

/// Scale every weight of `mask` by `s`.
pub fn scale(mask: &mut Mask, s: f64) {
    for (_, w) in mask.iter_mut() {
        *w *= s;
    }
}

/// `a·s + b·(1 − s)` as one mask (duplicates are harmless: they are summed on apply).
pub fn blend(a: &Mask, b: &Mask, s: f64) -> Mask {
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

/// One mask per destination vertex, stored compactly.
#[derive(Clone, Debug, Default)]
pub struct Stencils {
    offsets: Vec<u32>,
    indices: Vec<u32>,
    weights: Vec<f64>,
}

impl Stencils {
    pub fn with_capacity(vertices: usize) -> Self {
        let mut offsets = Vec::with_capacity(vertices + 1);
        offsets.push(0);
        Stencils {
            offsets,
            indices: Vec::with_capacity(vertices * 6),
            weights: Vec::with_capacity(vertices * 6),
        }
    }

    pub fn push(&mut self, mask: &[(u32, f64)]) {
        for &(v, w) in mask {
            self.indices.push(v);
            self.weights.push(w);
        }
        self.offsets.push(self.indices.len() as u32);
    }

    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The mask of destination vertex `i`.
    pub fn mask(&self, i: usize) -> impl Iterator<Item = (u32, f64)> + '_ {
        let r = self.offsets[i] as usize..self.offsets[i + 1] as usize;
        self.indices[r.clone()]
            .iter()
            .copied()
            .zip(self.weights[r].iter().copied())
    }

    /// Apply to a primvar of the source level; parallel when it pays.
    pub fn apply<T: Primvar>(&self, src: &[T]) -> Vec<T> {
        let one = |i: usize| {
            self.mask(i)
                .fold(T::ZERO, |acc, (v, w)| acc.add_scaled(w, src[v as usize]))
        };
        if self.len() >= 8192 {
            (0..self.len()).into_par_iter().map(one).collect()
        } else {
            (0..self.len()).map(one).collect()
        }
    }
}
