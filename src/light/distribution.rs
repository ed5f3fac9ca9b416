//! Piecewise-constant distributions on [0,1) and [0,1)², sampled by inverting their
//! CDFs (pbrt-v4 §A.1, "Sampling Piecewise-Constant Functions"). The environment map
//! builds a [`Distribution2D`] over its texels; light selection can use a
//! [`Distribution1D`] over light powers.
//!
//! Negative and non-finite function values count as zero. An all-zero function gives
//! the uniform distribution, so a black environment still samples something valid.

use glam::Vec2;

/// Piecewise-constant density on [0, 1) with `n` equal cells, proportional to `func`.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    func: Vec<f32>,
    /// cdf[i] = ∫₀^{i/n} p; cdf[0] = 0, cdf[n] = 1, non-decreasing.
    cdf: Vec<f32>,
    /// ∫₀¹ func (with the sanitized values); 0 for an all-zero function.
    integral: f32,
}

/// A continuous sample from a [`Distribution1D`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample1D {
    /// Position in [0, 1).
    pub x: f32,
    /// Density at `x`.
    pub pdf: f32,
    /// Index of the cell containing `x`.
    pub offset: usize,
}

/// A discrete sample from a [`Distribution1D`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteSample {
    pub index: usize,
    /// Probability of picking `index`.
    pub pmf: f32,
    /// `u` rescaled to [0, 1) within the chosen cell, reusable as a fresh uniform number.
    pub u_remapped: f32,
}

impl Distribution1D {
    /// Builds the distribution of `func` (which must not be empty; an empty slice gives
    /// a single cell of zero, i.e. the uniform distribution).
    pub fn new(func: &[f32]) -> Self {
        let func: Vec<f32> = if func.is_empty() {
            vec![0.0]
        } else {
            func.iter()
                .map(|&f| if f.is_finite() && f > 0.0 { f } else { 0.0 })
                .collect()
        };
        let n = func.len();
        // Accumulate in f64 so a long function keeps its small cells.
        let mut running = vec![0.0f64; n + 1];
        for i in 0..n {
            running[i + 1] = running[i] + func[i] as f64;
        }
        let total = running[n];
        let cdf: Vec<f32> = if total > 0.0 {
            running.iter().map(|&c| (c / total) as f32).collect()
        } else {
            (0..=n).map(|i| i as f32 / n as f32).collect()
        };
        let mut cdf = cdf;
        cdf[n] = 1.0;
        Distribution1D {
            func,
            cdf,
            integral: (total / n as f64) as f32,
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// ∫₀¹ of the (sanitized) function; 0 if it was all zero.
    pub fn integral(&self) -> f32 {
        self.integral
    }

    /// The sanitized function values.
    pub fn func(&self) -> &[f32] {
        &self.func
    }

    /// Index of the cell whose CDF interval [cdf[i], cdf[i+1]) contains `u`; never a
    /// cell of zero probability for u in [0, 1).
    fn find_cell(&self, u: f32) -> usize {
        let n = self.func.len();
        // First index with cdf > u, minus one; cdf[0] = 0 <= u so it is at least 1.
        let above = self.cdf.partition_point(|&c| c <= u);
        above.saturating_sub(1).min(n - 1)
    }

    /// Density of the continuous distribution at `x` in [0, 1).
    pub fn pdf(&self, x: f32) -> f32 {
        self.cell_pdf(self.cell_of(x))
    }

    /// Cell containing `x` (clamped to the domain).
    pub fn cell_of(&self, x: f32) -> usize {
        let n = self.func.len();
        ((x.max(0.0) * n as f32) as usize).min(n - 1)
    }

    fn cell_pdf(&self, i: usize) -> f32 {
        if self.integral > 0.0 {
            self.func[i] / self.integral
        } else {
            1.0
        }
    }

    /// Probability of cell `i` under [`Self::sample_discrete`].
    pub fn pmf(&self, i: usize) -> f32 {
        self.cdf[i + 1] - self.cdf[i]
    }

    /// Inverts the CDF at `u` in [0, 1): a point distributed with density
    /// func / ∫func, linear within its cell.
    pub fn sample_continuous(&self, u: f32) -> Sample1D {
        let n = self.func.len();
        let offset = self.find_cell(u);
        let width = self.cdf[offset + 1] - self.cdf[offset];
        let du = if width > 0.0 {
            ((u - self.cdf[offset]) / width).clamp(0.0, 1.0)
        } else {
            0.5
        };
        // Rounding may put x on a neighbouring cell's side of an edge; step back by ulps
        // so that `pdf(x)` always reports the cell that was sampled.
        let mut x =
            ((offset as f32 + du) / n as f32).min(crate::render::sampler::ONE_MINUS_EPSILON);
        while self.cell_of(x) > offset {
            x = x.next_down();
        }
        while self.cell_of(x) < offset {
            x = x.next_up();
        }
        Sample1D {
            x,
            pdf: self.cell_pdf(offset),
            offset,
        }
    }

    /// Picks cell i with probability `func[i] / Σ func`.
    pub fn sample_discrete(&self, u: f32) -> DiscreteSample {
        let index = self.find_cell(u);
        let pmf = self.pmf(index);
        let u_remapped = if pmf > 0.0 {
            ((u - self.cdf[index]) / pmf).clamp(0.0, crate::render::sampler::ONE_MINUS_EPSILON)
        } else {
            0.0
        };
        DiscreteSample {
            index,
            pmf,
            u_remapped,
        }
    }
}

/// Piecewise-constant density on [0,1)² over an `nu × nv` grid: a marginal
/// distribution over rows (v) and one conditional distribution per row (u).
#[derive(Clone, Debug)]
pub struct Distribution2D {
    conditionals: Vec<Distribution1D>,
    marginal: Distribution1D,
}

/// A sample from a [`Distribution2D`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample2D {
    /// Point (u, v) in [0, 1)².
    pub point: Vec2,
    /// Density at `point` per unit area of [0,1)².
    pub pdf: f32,
    /// Grid cell (column, row).
    pub cell: (usize, usize),
}

impl Distribution2D {
    /// `func` is row-major, `nv` rows of `nu` values: func[v·nu + u]. Panics if the
    /// length is not nu·nv (a programming error; callers build the grid themselves).
    pub fn new(func: &[f32], nu: usize, nv: usize) -> Self {
        assert!(
            nu > 0 && nv > 0 && func.len() == nu * nv,
            "Distribution2D: {} values for a {nu}×{nv} grid",
            func.len()
        );
        let conditionals: Vec<Distribution1D> =
            func.chunks_exact(nu).map(Distribution1D::new).collect();
        let row_integrals: Vec<f32> = conditionals.iter().map(Distribution1D::integral).collect();
        let marginal = Distribution1D::new(&row_integrals);
        Distribution2D {
            conditionals,
            marginal,
        }
    }

    pub fn resolution(&self) -> (usize, usize) {
        (self.conditionals[0].len(), self.marginal.len())
    }

    /// ∫∫ func over [0,1)².
    pub fn integral(&self) -> f32 {
        self.marginal.integral()
    }

    /// Draws v from the marginal, then u from that row's conditional.
    pub fn sample_continuous(&self, u: Vec2) -> Sample2D {
        let v = self.marginal.sample_continuous(u.y);
        let row = &self.conditionals[v.offset];
        let s = row.sample_continuous(u.x);
        Sample2D {
            point: Vec2::new(s.x, v.x),
            pdf: v.pdf * s.pdf,
            cell: (s.offset, v.offset),
        }
    }

    /// Density at `p` in [0, 1)²; the product of marginal and conditional densities, so
    /// exactly what [`Self::sample_continuous`] reports for the same cell.
    pub fn pdf(&self, p: Vec2) -> f32 {
        let iv = self.marginal.cell_of(p.y);
        let iu = self.conditionals[iv].cell_of(p.x);
        self.marginal.cell_pdf(iv) * self.conditionals[iv].cell_pdf(iu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn continuous_sampling_inverts_the_cdf() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, 4.0]);
        assert_eq!(d.integral(), 2.0);
        assert_eq!(d.pdf(0.1), 0.5);
        assert_eq!(d.pdf(0.3), 0.0);
        assert_eq!(d.pdf(0.6), 1.5);
        // cdf = [0, 1/8, 1/8, 1/2, 1]
        let s = d.sample_continuous(0.0625);
        assert_eq!(s.offset, 0);
        assert!((s.x - 0.125).abs() < 1e-6 && s.pdf == 0.5);
        let s = d.sample_continuous(0.125); // exactly at the empty cell: skip it
        assert_eq!(s.offset, 2);
        assert!((s.x - 0.5).abs() < 1e-6);
        let s = d.sample_continuous(0.75);
        assert_eq!(s.offset, 3);
        assert!((s.x - 0.875).abs() < 1e-6 && s.pdf == 2.0);
        let s = d.sample_continuous(crate::render::sampler::ONE_MINUS_EPSILON);
        assert!(s.x < 1.0 && s.offset == 3);
    }

    /// Near every cell edge of an awkward (non-power-of-two) grid, the sampled point
    /// maps back to the sampled cell.
    #[test]
    fn samples_map_back_to_their_cell() {
        let func: Vec<f32> = (0..7)
            .map(|i| if i % 3 == 1 { 0.0 } else { 1.0 + i as f32 })
            .collect();
        let d = Distribution1D::new(&func);
        for i in 0..=7 {
            let c = if i < 7 { d.cdf[i] } else { 1.0 };
            let mut u = c;
            for _ in 0..64 {
                u = u.next_down();
            }
            for _ in 0..128 {
                if (0.0..1.0).contains(&u) {
                    let s = d.sample_continuous(u);
                    assert_eq!(d.cell_of(s.x), s.offset, "u = {u}");
                    assert!(s.pdf > 0.0 && s.x < 1.0);
                    assert_eq!(d.pdf(s.x), s.pdf);
                }
                u = u.next_up();
            }
        }
    }

    #[test]
    fn discrete_sampling_matches_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0]);
        assert_eq!(d.sample_discrete(0.1).index, 0);
        assert_eq!(d.sample_discrete(0.25).index, 2);
        let s = d.sample_discrete(0.625);
        assert_eq!(s.index, 2);
        assert!((s.pmf - 0.75).abs() < 1e-6 && (s.u_remapped - 0.5).abs() < 1e-6);
        assert_eq!(d.pmf(1), 0.0);
    }

    #[test]
    fn degenerate_functions_are_uniform() {
        for f in [
            vec![0.0; 5],
            vec![f32::NAN, -1.0, 0.0, f32::INFINITY, -0.0],
            vec![],
        ] {
            let d = Distribution1D::new(&f);
            assert_eq!(d.integral(), 0.0);
            let n = d.len() as f32;
            for u in [0.0, 0.3, 0.999] {
                let s = d.sample_continuous(u);
                assert!((s.x - u).abs() < 1e-6 && s.pdf == 1.0, "{f:?} at {u}");
                assert!((d.sample_discrete(u).pmf - 1.0 / n).abs() < 1e-6);
            }
        }
        let d2 = Distribution2D::new(&[0.0; 6], 3, 2);
        let s = d2.sample_continuous(Vec2::new(0.4, 0.7));
        assert!((s.point - Vec2::new(0.4, 0.7)).length() < 1e-6 && s.pdf == 1.0);
    }

    #[test]
    fn two_dimensional_pdf_is_normalized_function() {
        let func = [1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.5, 4.0];
        let d = Distribution2D::new(&func, 3, 3);
        let mean: f32 = func.iter().sum::<f32>() / 9.0;
        for (i, &f) in func.iter().enumerate() {
            let p = Vec2::new(((i % 3) as f32 + 0.5) / 3.0, ((i / 3) as f32 + 0.5) / 3.0);
            assert!((d.pdf(p) - f / mean).abs() < 1e-5, "cell {i}");
        }
        for k in 0..100 {
            let u = Vec2::new((k as f32 * 0.618_034).fract(), (k as f32 + 0.5) / 100.0);
            let s = d.sample_continuous(u);
            assert!(s.pdf > 0.0);
            assert_eq!(s.pdf, d.pdf(s.point));
            assert_eq!(
                s.cell,
                ((s.point.x * 3.0) as usize, (s.point.y * 3.0) as usize)
            );
        }
    }
}
