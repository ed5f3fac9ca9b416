//! Crease sectors: the side of a crease vertex between its two sharp edges, a fan of `k`
//! faces that subdivides on its own once the crease is infinitely sharp (the child one
//! ring of the vertex depends only on the parent one ring of that side). A sector's limit
//! cross tangent is a left eigenvector of its subdivision matrix; the schemes build the
//! matrix from the rules they refine with and find the eigenvector here, so the normal
//! matches the surface those rules converge to.

use std::borrow::Cow;
use std::sync::OnceLock;

/// A sector's subdivision matrix over its one ring (vertex first), with the ring's
/// reflection that swaps the two crease edges. Rows are child points, columns parent
/// points; the crease rows (vertex ¾–⅛–⅛, crease edge points halved) are filled in by
/// [`Matrix::new`].
pub struct Matrix {
    m: usize,
    s: Vec<f64>,
    /// The crease limit mask ⅔–⅙–⅙: the left eigenvector of the eigenvalue 1.
    limit: Vec<f64>,
    mirror: Vec<usize>,
}

impl Matrix {
    /// `m` ring points; the crease edges end at ring points 1 and `last_edge`.
    pub fn new(m: usize, last_edge: usize, mirror: Vec<usize>) -> Matrix {
        assert_eq!(mirror.len(), m);
        let mut matrix = Matrix {
            m,
            s: vec![0.0; m * m],
            limit: vec![0.0; m],
            mirror,
        };
        matrix.add(0, 0, 0.75);
        for e in [1, last_edge] {
            matrix.add(0, e, 0.125);
            matrix.add(e, 0, 0.5);
            matrix.add(e, e, 0.5);
            matrix.limit[e] = 1.0 / 6.0;
        }
        matrix.limit[0] = 2.0 / 3.0;
        matrix
    }

    pub fn add(&mut self, row: usize, col: usize, w: f64) {
        self.s[row * self.m + col] += w;
    }

    /// The row vector x·S.
    fn left_multiply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.m];
        for (row, &xi) in x.iter().enumerate() {
            for (yj, &sij) in y.iter_mut().zip(&self.s[row * self.m..(row + 1) * self.m]) {
                *yj += xi * sij;
            }
        }
        y
    }

    /// The Rayleigh quotient λ of x and the residual max|x·S − λx| (for tests).
    pub fn rayleigh(&self, x: &[f64]) -> (f64, f64) {
        let y = self.left_multiply(x);
        let lambda = dot(&y, x) / dot(x, x);
        let residual = y
            .iter()
            .zip(x)
            .map(|(a, b)| (a - lambda * b).abs())
            .fold(0.0, f64::max);
        (lambda, residual)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The cross-tangent mask: the left eigenvector of the largest eigenvalue below 1 among
/// the reflection-symmetric vectors (the along-crease tangent is antisymmetric), by power
/// iteration from `start` (a scheme's closed-form mask) within the symmetric, zero-sum
/// row vectors (the zero sum removes the eigenvalue 1, whose right eigenvector is the
/// constant). Scaled to the length of `start`, with its sign.
pub fn cross_tangent(matrix: &Matrix, start: &[f64]) -> Vec<f64> {
    let length = dot(start, start).sqrt();
    let mut x: Vec<f64> = start.iter().map(|w| w / length).collect();
    for _ in 0..100_000 {
        let mut y = matrix.left_multiply(&x);
        let sum: f64 = y.iter().sum();
        for (yj, lj) in y.iter_mut().zip(&matrix.limit) {
            *yj -= sum * lj;
        }
        let mut y: Vec<f64> = (0..matrix.m)
            .map(|j| 0.5 * (y[j] + y[matrix.mirror[j]]))
            .collect();
        let n = dot(&y, &y).sqrt();
        y.iter_mut().for_each(|a| *a /= n);
        let change = y
            .iter()
            .zip(&x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        x = y;
        if change < 1e-15 {
            break;
        }
    }
    x.iter().map(|a| a * length).collect()
}

/// Largest sector whose mask is cached; wider sectors compute it per call.
const CACHED: usize = 32;

/// Per-scheme cache of cross-tangent masks by sector size.
pub struct Cache([OnceLock<Vec<f64>>; CACHED + 1]);

impl Default for Cache {
    fn default() -> Cache {
        Cache::new()
    }
}

impl Cache {
    pub const fn new() -> Cache {
        Cache([const { OnceLock::new() }; CACHED + 1])
    }

    pub fn get(&'static self, k: usize, compute: impl FnOnce() -> Vec<f64>) -> Cow<'static, [f64]> {
        match self.0.get(k) {
            Some(cell) => Cow::Borrowed(cell.get_or_init(compute)),
            None => Cow::Owned(compute()),
        }
    }
}
