//! Regular patches: the closed-form limit surface where subdivision is stationary and
//! regular. Catmull-Clark: the uniform bicubic B-spline patch on a 4×4 grid (creases and
//! boundaries by phantom points 2p₁ − p₂, which reproduce the crease rules). Loop: the
//! quartic box-spline patch on 12 points (Stam 1998), whose 12 basis polynomials we
//! derive once from Loop's own rules (see [`loop_basis`]).

use std::sync::OnceLock;

use glam::{DVec2, DVec3};

use super::level::Level;
use super::loop_scheme::{Loop, LoopWeights};
use super::rules::Rules;
use super::stencil::Mask;
use crate::tess::LimitSample;

/// Position and first derivatives of a patch at a parameter.
#[derive(Clone, Copy, Debug)]
pub struct PatchSample {
    pub position: DVec3,
    pub du: DVec3,
    pub dv: DVec3,
}

/// The bilinear patch through corners `c` (at (0,0), (1,0), (1,1), (0,1)) at `uv`.
pub fn bilinear(c: [DVec3; 4], uv: DVec2) -> PatchSample {
    let (u, v) = (uv.x, uv.y);
    PatchSample {
        position: c[0] * (1.0 - u) * (1.0 - v)
            + c[1] * u * (1.0 - v)
            + c[2] * u * v
            + c[3] * (1.0 - u) * v,
        du: (c[1] - c[0]) * (1.0 - v) + (c[2] - c[3]) * v,
        dv: (c[3] - c[0]) * (1.0 - u) + (c[2] - c[1]) * u,
    }
}

impl PatchSample {
    /// The tessellator's single-precision sample: `normal` where the scheme knows it
    /// (extraordinary points, one-sided limits), else du × dv normalised; NaN where
    /// neither exists.
    #[inline]
    pub fn to_limit_sample(self, normal: Option<DVec3>) -> LimitSample {
        let n = normal
            .or_else(|| self.du.cross(self.dv).try_normalize())
            .unwrap_or(DVec3::NAN);
        LimitSample {
            position: self.position.as_vec3(),
            du: self.du.as_vec3(),
            dv: self.dv.as_vec3(),
            normal: n.as_vec3(),
        }
    }
}

/// [`bspline_basis`] at t = i / [`DYADIC`], i = 0..=DYADIC, computed at compile time
/// (IEEE arithmetic: the same bits as at run time). Tessellations at power-of-two rates
/// sample such t, and the basis' four divisions were a visible part of a sample's cost.
const DYADIC: usize = 64;
static BSPLINE_DYADIC: [([f64; 4], [f64; 4]); DYADIC + 1] = {
    let mut table = [([0.0; 4], [0.0; 4]); DYADIC + 1];
    let mut i = 0;
    while i <= DYADIC {
        table[i] = bspline_basis(i as f64 * (1.0 / DYADIC as f64));
        i += 1;
    }
    table
};

/// Uniform cubic B-spline basis and derivative at t ∈ [0, 1] (from the table where t is
/// one of its parameters, bit for bit).
fn bspline(t: f64) -> ([f64; 4], [f64; 4]) {
    // To i32, not usize: the same index wherever t can be in the table (t·64 is exact),
    // in fewer instructions (a saturating conversion to u64 takes two).
    let i = (t * DYADIC as f64) as i32;
    let table = 0..=DYADIC as i32;
    if table.contains(&i) && (i as f64 * (1.0 / DYADIC as f64)).to_bits() == t.to_bits() {
        return BSPLINE_DYADIC[i as usize];
    }
    bspline_basis(t)
}

/// Uniform cubic B-spline basis and derivative at t ∈ [0, 1].
const fn bspline_basis(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    let b = [
        s * s * s / 6.0,
        (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
        (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
        t * t * t / 6.0,
    ];
    let d = [
        -s * s / 2.0,
        (3.0 * t * t - 4.0 * t) / 2.0,
        (-3.0 * t * t + 2.0 * t + 1.0) / 2.0,
        t * t / 2.0,
    ];
    (b, d)
}

/// Evaluate a bicubic B-spline patch; `grid[i][j]`, i along u, j along v, the patch
/// spanning grid points 1..2 in both directions.
pub fn eval_bspline(grid: &[[DVec3; 4]; 4], uv: DVec2) -> PatchSample {
    BsplineRow::new(grid, uv.y).eval(uv.x)
}

/// A B-spline patch contracted along v at one fixed v: the tensor-product basis in v is
/// applied once per row of samples, leaving a cubic curve (and its v-derivative) in u, so
/// each sample of the row costs 12 point-weight products instead of 48.
/// [`eval_bspline`] goes through it too, so a row and single samples agree bit for bit.
///
/// On x86-64 each point is kept as (x, y, z, 0), 32-byte aligned, so that on a CPU with
/// AVX2 a point is one 4-lane vector: the set-up and the evaluation then take one multiply
/// or add per point-weight product for all three coordinates (against two, x and y paired
/// and z on its own, in the baseline x86-64 build). Both paths do the same IEEE
/// operations in the same order per coordinate (no fused multiply-add), so they give the
/// same bits; which one runs is decided at run time ([`avx2`]). Other architectures have
/// no AVX2 path and keep the plain points ([`RowPoint`]), which the portable code reads
/// without copying the padding out.
#[derive(Clone, Copy, Debug, Default)]
#[cfg_attr(target_arch = "x86_64", repr(C, align(32)))]
pub struct BsplineRow {
    /// Σ_j B_j(v) P_ij and Σ_j B'_j(v) P_ij, for i along u.
    curve: [RowPoint; 4],
    curve_dv: [RowPoint; 4],
}

/// A point of a [`BsplineRow`]'s curves: (x, y, z, 0) where the AVX2 path exists.
#[cfg(target_arch = "x86_64")]
type RowPoint = [f64; 4];
/// A point of a [`BsplineRow`]'s curves: the point itself (no AVX2 path here).
#[cfg(not(target_arch = "x86_64"))]
type RowPoint = DVec3;

/// Whether the running CPU has AVX2 (detected once, then a load and a test).
#[inline]
pub fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `((p₀w₀ + p₁w₁) + p₂w₂) + p₃w₃` per coordinate: the one order of operations both
/// paths of [`BsplineRow`] use.
#[inline(always)]
fn combine(p: [DVec3; 4], w: [f64; 4]) -> DVec3 {
    p[0] * w[0] + p[1] * w[1] + p[2] * w[2] + p[3] * w[3]
}

#[cfg(target_arch = "x86_64")]
const ZERO_POINT: RowPoint = [0.0; 4];
#[cfg(not(target_arch = "x86_64"))]
const ZERO_POINT: RowPoint = DVec3::ZERO;

#[inline(always)]
#[cfg(target_arch = "x86_64")]
fn point(p: &RowPoint) -> DVec3 {
    DVec3::new(p[0], p[1], p[2])
}

#[inline(always)]
#[cfg(not(target_arch = "x86_64"))]
fn point(p: &RowPoint) -> DVec3 {
    *p
}

#[inline(always)]
#[cfg(target_arch = "x86_64")]
fn padded(p: DVec3) -> RowPoint {
    [p.x, p.y, p.z, 0.0]
}

#[inline(always)]
#[cfg(not(target_arch = "x86_64"))]
fn padded(p: DVec3) -> RowPoint {
    p
}

impl BsplineRow {
    /// All zero (a placeholder until [`BsplineRow::set`]).
    pub const EMPTY: BsplineRow = BsplineRow {
        curve: [ZERO_POINT; 4],
        curve_dv: [ZERO_POINT; 4],
    };

    pub fn new(grid: &[[DVec3; 4]; 4], v: f64) -> BsplineRow {
        let mut row = BsplineRow::default();
        row.set(grid, v);
        row
    }

    /// [`BsplineRow::new`] in place.
    pub fn set(&mut self, grid: &[[DVec3; 4]; 4], v: f64) {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU reported AVX2.
            unsafe { self.set_avx2(grid, v) };
            return;
        }
        let (bv, dv) = bspline(v);
        self.set_portable(grid, bv, dv);
    }

    /// [`BsplineRow::set`] without AVX.
    fn set_portable(&mut self, grid: &[[DVec3; 4]; 4], bv: [f64; 4], dv: [f64; 4]) {
        for (i, g) in grid.iter().enumerate() {
            self.curve[i] = padded(combine(*g, bv));
            self.curve_dv[i] = padded(combine(*g, dv));
        }
    }

    /// The position of [`BsplineRow::eval`] alone (the same bits).
    #[inline]
    pub fn eval_position(&self, u: f64) -> DVec3 {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU reported AVX2.
            return unsafe { self.position_avx(u) };
        }
        self.eval_position_portable(u)
    }

    #[inline(always)]
    fn eval_position_portable(&self, u: f64) -> DVec3 {
        let (bu, _) = bspline(u);
        combine(self.curve.each_ref().map(point), bu)
    }

    #[inline]
    pub fn eval(&self, u: f64) -> PatchSample {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU reported AVX2.
            return unsafe { self.eval_avx(u) };
        }
        self.eval_portable(u)
    }

    #[inline(always)]
    fn eval_portable(&self, u: f64) -> PatchSample {
        let (bu, du) = bspline(u);
        let c = self.curve.each_ref().map(point);
        let d = self.curve_dv.each_ref().map(point);
        PatchSample {
            position: combine(c, bu),
            du: combine(c, du),
            dv: combine(d, bu),
        }
    }

    /// [`BsplineRow::eval`] at the u of every parameter (their v is the row's), appended
    /// to `out`: one dispatch per run of samples.
    pub fn eval_run(&self, uvs: &[[f32; 2]], out: &mut Vec<PatchSample>) {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU reported AVX2.
            unsafe { self.eval_run_avx(uvs, out) };
            return;
        }
        out.extend(uvs.iter().map(|uv| self.eval_portable(uv[0] as f64)));
    }

    /// [`PatchSample::to_limit_sample`] (normals from the derivatives) of
    /// [`BsplineRow::eval`] at the u of every parameter, appended to `out`: with AVX2 in
    /// one pass, each sample's derivatives normalised while still in registers.
    pub fn limit_samples_run(&self, uvs: &[[f32; 2]], out: &mut Vec<LimitSample>) {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU reported AVX2.
            unsafe { self.limit_samples_run_avx2(uvs, out) };
            return;
        }
        out.extend(
            uvs.iter()
                .map(|uv| self.eval_portable(uv[0] as f64).to_limit_sample(None)),
        );
    }

    /// [`BsplineRow::eval_position`] at the u of every parameter, appended to `out` in
    /// single precision.
    pub fn positions_run(&self, uvs: &[[f32; 2]], out: &mut Vec<glam::Vec3>) {
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: the CPU reported AVX2.
            unsafe { self.positions_run_avx(uvs, out) };
            return;
        }
        out.extend(
            uvs.iter()
                .map(|uv| self.eval_position_portable(uv[0] as f64).as_vec3()),
        );
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    //! [`BsplineRow`]'s AVX2 path: a point (x, y, z, 0) per 256-bit vector.
    use super::{bspline, BsplineRow, PatchSample};
    use crate::tess::LimitSample;
    use glam::{DVec3, Vec3};
    use std::arch::x86_64::*;

    /// [`PatchSample::to_limit_sample`] (`normal` None) of a sample in vectors (x, y, z,
    /// 0): `du × dv` as glam's `cross` computes it (`a.y b.z − b.y a.z`, …), its length
    /// as `dot` sums (`(x² + y²) + z²`), `try_normalize`'s test and product, and the
    /// conversions to f32 as `as_vec3` (round to nearest). See `combine` for SAFETY.
    #[inline(always)]
    fn limit_sample(p: __m256d, du: __m256d, dv: __m256d) -> LimitSample {
        unsafe {
            // (y, z, x) and (z, x, y) of each.
            const YZX: i32 = 0b11_00_10_01;
            const ZXY: i32 = 0b11_01_00_10;
            let n = _mm256_sub_pd(
                _mm256_mul_pd(
                    _mm256_permute4x64_pd::<YZX>(du),
                    _mm256_permute4x64_pd::<ZXY>(dv),
                ),
                _mm256_mul_pd(
                    _mm256_permute4x64_pd::<YZX>(dv),
                    _mm256_permute4x64_pd::<ZXY>(du),
                ),
            );
            let sq = _mm256_mul_pd(n, n);
            let lo = _mm256_castpd256_pd128(sq);
            let xy = _mm_add_sd(lo, _mm_unpackhi_pd(lo, lo));
            let dot = _mm_cvtsd_f64(_mm_add_sd(xy, _mm256_extractf128_pd::<1>(sq)));
            let rcp = 1.0 / dot.sqrt();
            let normal = if rcp.is_finite() && rcp > 0.0 {
                _mm256_mul_pd(n, _mm256_set1_pd(rcp))
            } else {
                _mm256_set1_pd(f64::NAN)
            };
            // Each triple as four f32 (the fourth unused), written overlapping.
            let mut f = [0.0f32; 16];
            // Every store writes four f32 inside `f`.
            _mm_storeu_ps(f.as_mut_ptr(), _mm256_cvtpd_ps(p));
            _mm_storeu_ps(f.as_mut_ptr().add(3), _mm256_cvtpd_ps(du));
            _mm_storeu_ps(f.as_mut_ptr().add(6), _mm256_cvtpd_ps(dv));
            _mm_storeu_ps(f.as_mut_ptr().add(9), _mm256_cvtpd_ps(normal));
            let v = |k: usize| Vec3::new(f[k], f[k + 1], f[k + 2]);
            LimitSample {
                position: v(0),
                du: v(3),
                dv: v(6),
                normal: v(9),
            }
        }
    }

    /// `((p₀w₀ + p₁w₁) + p₂w₂) + p₃w₃` in every lane: [`super::combine`]'s order.
    ///
    /// SAFETY (of the intrinsics): only called from `#[target_feature(enable = "avx2")]`
    /// functions, which run after the CPU reported AVX.
    #[inline(always)]
    fn combine(p: [__m256d; 4], w: [f64; 4]) -> __m256d {
        unsafe {
            let t = |k: usize| _mm256_mul_pd(p[k], _mm256_set1_pd(w[k]));
            _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(t(0), t(1)), t(2)), t(3))
        }
    }

    #[inline(always)]
    fn load(p: &[f64; 4]) -> __m256d {
        // SAFETY: `p` is 32-byte aligned (`BsplineRow` is `align(32)`); see `combine`.
        unsafe { _mm256_load_pd(p.as_ptr()) }
    }

    #[inline(always)]
    fn to_dvec3(v: __m256d) -> DVec3 {
        let mut a = [0.0f64; 4];
        // SAFETY: see `combine`; `a` holds four f64.
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
        DVec3::new(a[0], a[1], a[2])
    }

    impl BsplineRow {
        #[target_feature(enable = "avx2")]
        pub(super) fn set_avx2(&mut self, grid: &[[DVec3; 4]; 4], v: f64) {
            // The basis looked up here, its weights loaded straight into the broadcasts.
            let (bv, dv) = bspline(v);
            // x, y, z of a grid point and a zero: the fourth lane is not read (masked),
            // so the last point's load stays inside the grid.
            let mask = _mm256_setr_epi64x(-1, -1, -1, 0);
            for (i, g) in grid.iter().enumerate() {
                // SAFETY: a `DVec3` is three f64 (`repr(C)`); the masked lane is not read.
                let p = g
                    .each_ref()
                    .map(|p| unsafe { _mm256_maskload_pd(p as *const DVec3 as *const f64, mask) });
                // SAFETY: the rows' points are 32-byte aligned.
                unsafe {
                    _mm256_store_pd(self.curve[i].as_mut_ptr(), combine(p, bv));
                    _mm256_store_pd(self.curve_dv[i].as_mut_ptr(), combine(p, dv));
                }
            }
        }

        #[inline(always)]
        fn eval_in_avx(&self, u: f64) -> PatchSample {
            let (bu, du) = bspline(u);
            let c = self.curve.each_ref().map(load);
            let d = self.curve_dv.each_ref().map(load);
            PatchSample {
                position: to_dvec3(combine(c, bu)),
                du: to_dvec3(combine(c, du)),
                dv: to_dvec3(combine(d, bu)),
            }
        }

        #[inline(always)]
        fn position_in_avx(&self, u: f64) -> DVec3 {
            let (bu, _) = bspline(u);
            to_dvec3(combine(self.curve.each_ref().map(load), bu))
        }

        #[target_feature(enable = "avx2")]
        pub(super) fn eval_avx(&self, u: f64) -> PatchSample {
            self.eval_in_avx(u)
        }

        #[target_feature(enable = "avx2")]
        pub(super) fn position_avx(&self, u: f64) -> DVec3 {
            self.position_in_avx(u)
        }

        #[target_feature(enable = "avx2")]
        pub(super) fn eval_run_avx(&self, uvs: &[[f32; 2]], out: &mut Vec<PatchSample>) {
            out.reserve(uvs.len());
            for uv in uvs {
                out.push(self.eval_in_avx(uv[0] as f64));
            }
        }

        #[target_feature(enable = "avx2")]
        pub(super) fn limit_samples_run_avx2(&self, uvs: &[[f32; 2]], out: &mut Vec<LimitSample>) {
            out.reserve(uvs.len());
            let c = self.curve.each_ref().map(load);
            let d = self.curve_dv.each_ref().map(load);
            for uv in uvs {
                let (bu, du) = bspline(uv[0] as f64);
                out.push(limit_sample(combine(c, bu), combine(c, du), combine(d, bu)));
            }
        }

        #[target_feature(enable = "avx2")]
        pub(super) fn positions_run_avx(&self, uvs: &[[f32; 2]], out: &mut Vec<glam::Vec3>) {
            out.reserve(uvs.len());
            for uv in uvs {
                out.push(self.position_in_avx(uv[0] as f64).as_vec3());
            }
        }
    }
}

/// The 12 points of a regular Loop patch, in triangular-lattice coordinates (a, b) with
/// the patch triangle at (0,0), (1,0), (0,1) and (u, v) = (a, b) inside it.
pub const LOOP_LATTICE: [(i32, i32); 12] = [
    (0, 0),
    (1, 0),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (0, -1),
    (1, -1),
    (2, -1),
    (2, 0),
    (1, 1),
    (0, 2),
    (-1, 2),
];

/// Lattice directions counter-clockwise, 60° apart.
pub const LOOP_DIRECTIONS: [(i32, i32); 6] = [(1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1)];

/// Monomials uᵖvᵠ, p + q ≤ 4, in a fixed order.
const MONOMIALS: [(i32, i32); 15] = [
    (0, 0),
    (1, 0),
    (0, 1),
    (2, 0),
    (1, 1),
    (0, 2),
    (3, 0),
    (2, 1),
    (1, 2),
    (0, 3),
    (4, 0),
    (3, 1),
    (2, 2),
    (1, 3),
    (0, 4),
];

/// Coefficients of the 12 box-spline basis functions in [`MONOMIALS`].
///
/// Derived, not transcribed: on a regular triangulated lattice (valence 6 everywhere)
/// we put a hat function (1 at one of the 12 points, 0 elsewhere) through two levels of
/// Loop refinement and take exact limit values (the valence-6 limit mask ½, 1/12) at the
/// 15 level-2 points (i/4, j/4) of the patch triangle; a quartic is fixed by those 15
/// values.
pub fn loop_basis() -> &'static [[f64; 15]; 12] {
    static BASIS: OnceLock<[[f64; 15]; 12]> = OnceLock::new();
    BASIS.get_or_init(derive_loop_basis)
}

fn derive_loop_basis() -> [[f64; 15]; 12] {
    use crate::mesh::Topology;
    // A lattice disk of radius R around the patch: 2 refinements disturb 2 rings at
    // its rim, far from the patch.
    const R: i32 = 6;
    let inside = |a: i32, b: i32| {
        let c = -a - b;
        a.abs().max(b.abs()).max(c.abs()) <= R
    };
    let mut index = std::collections::HashMap::new();
    let mut points = Vec::new();
    for a in -R..=R {
        for b in -R..=R {
            if inside(a, b) {
                index.insert((a, b), points.len() as u32);
                points.push((a, b));
            }
        }
    }
    let mut offsets = vec![0u32];
    let mut indices = Vec::new();
    for &(a, b) in &points {
        for tri in [
            [(a, b), (a + 1, b), (a, b + 1)],
            [(a + 1, b), (a + 1, b + 1), (a, b + 1)],
        ] {
            if tri.iter().all(|&(x, y)| inside(x, y)) {
                indices.extend(tri.iter().map(|k| index[k]));
                offsets.push(indices.len() as u32);
            }
        }
    }
    let n = points.len();
    let topo = Topology::build("loop lattice", n, offsets, indices).expect("lattice is manifold");
    let ne = topo.edge_count();
    let nf = topo.face_count();
    let level = Level::new(topo, vec![0.0; ne], vec![0.0; n], vec![false; nf]);
    let rules = Loop {
        weights: LoopWeights::Loop,
    };
    let method = crate::mesh::CreaseMethod::Uniform;
    let (l1, s1) = level
        .refine(&rules, method, "loop lattice")
        .expect("refines");
    let (l2, s2) = l1.refine(&rules, method, "loop lattice").expect("refines");
    // Lattice coordinates of every level-2 vertex, to find the 15 sample points.
    let coords0: Vec<DVec2> = points
        .iter()
        .map(|&(a, b)| DVec2::new(a as f64, b as f64))
        .collect();
    let coords2 = {
        let mid = |l: &Level, c: &[DVec2]| -> Vec<DVec2> {
            let mut out = c.to_vec();
            for e in 0..l.topo.edge_count() as u32 {
                let [x, y] = l.topo.edge_vertices(e);
                out.push((c[x as usize] + c[y as usize]) * 0.5);
            }
            out
        };
        let c1 = mid(&level, &coords0);
        mid(&l1, &c1)
    };
    let samples: Vec<(u32, DVec2)> = (0..=4)
        .flat_map(|i| (0..=4 - i).map(move |j| DVec2::new(i as f64 / 4.0, j as f64 / 4.0)))
        .map(|uv| {
            let v = coords2
                .iter()
                .position(|c| (*c - uv).length() < 1e-9)
                .expect("sample point") as u32;
            (v, uv)
        })
        .collect();
    let mut basis = [[0.0; 15]; 12];
    for (k, &(a, b)) in LOOP_LATTICE.iter().enumerate() {
        let mut hat = vec![0.0f64; n];
        hat[index[&(a, b)] as usize] = 1.0;
        let values2 = s2.apply(&s1.apply(&hat));
        // System: Σ_m c_m · uᵖvᵠ(sample) = limit(sample).
        let mut rows: Vec<[f64; 16]> = samples
            .iter()
            .map(|&(v, uv)| {
                let mut mask = Mask::new();
                rules.smooth_limit(&l2, v, &mut mask);
                let value = super::stencil::apply_mask(&mask, &values2);
                let mut row = [0.0; 16];
                for (m, &(p, q)) in MONOMIALS.iter().enumerate() {
                    row[m] = uv.x.powi(p) * uv.y.powi(q);
                }
                row[15] = value;
                row
            })
            .collect();
        basis[k] = solve15(&mut rows);
    }
    basis
}

/// Gaussian elimination with partial pivoting on a 15×15 augmented system.
fn solve15(rows: &mut [[f64; 16]]) -> [f64; 15] {
    for col in 0..15 {
        let pivot = (col..15)
            .max_by(|&a, &b| rows[a][col].abs().total_cmp(&rows[b][col].abs()))
            .unwrap();
        rows.swap(col, pivot);
        let pivot_row = rows[col];
        for (r, row) in rows.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (x, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= f * p;
                }
            }
        }
    }
    std::array::from_fn(|i| rows[i][15] / rows[i][i])
}

/// Evaluate a regular Loop patch from its 12 points (in [`LOOP_LATTICE`] order).
pub fn eval_loop(points: &[DVec3; 12], uv: DVec2) -> PatchSample {
    let basis = loop_basis();
    let (u, v) = (uv.x, uv.y);
    let mut s = PatchSample {
        position: DVec3::ZERO,
        du: DVec3::ZERO,
        dv: DVec3::ZERO,
    };
    for (k, coeffs) in basis.iter().enumerate() {
        let (mut b, mut bu, mut bv) = (0.0, 0.0, 0.0);
        for (m, &(p, q)) in MONOMIALS.iter().enumerate() {
            let c = coeffs[m];
            b += c * u.powi(p) * v.powi(q);
            if p > 0 {
                bu += c * p as f64 * u.powi(p - 1) * v.powi(q);
            }
            if q > 0 {
                bv += c * q as f64 * u.powi(p) * v.powi(q - 1);
            }
        }
        s.position += b * points[k];
        s.du += bu * points[k];
        s.dv += bv * points[k];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX2 path of [`BsplineRow`] gives the portable path's bits (set-up, samples,
    /// positions, runs, and runs of limit samples against `to_limit_sample`), on grids of mixed magnitudes and signs (cancellation, where a
    /// different order of additions would show) at dyadic and other parameters, and on
    /// degenerate grids (no normal: NaN; parallel derivatives). On a CPU without AVX2
    /// both sides are the portable path.
    #[test]
    fn bspline_row_avx_has_the_portable_bits() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let bits = |p: DVec3| p.to_array().map(f64::to_bits);
        let params = [
            0.0,
            0.25,
            0.5,
            0.75,
            1.0,
            0.1,
            1.0 / 3.0,
            0.7,
            1.0 / 64.0,
            0.999,
        ];
        let mut grids: Vec<[[DVec3; 4]; 4]> = (0..50)
            .map(|_| {
                std::array::from_fn(|_| {
                    std::array::from_fn(|_| {
                        let mut c = || (next() - 0.5) * 10f64.powi((next() * 12.0) as i32 - 6);
                        DVec3::new(c(), c(), c())
                    })
                })
            })
            .collect();
        // No normal anywhere (one point), and derivatives along one line.
        let d = DVec3::new(1.0, -2.0, 3.0);
        grids.push([[d; 4]; 4]);
        grids.push(std::array::from_fn(|i| {
            std::array::from_fn(|j| d * (i as f64 + 2.0 * j as f64))
        }));
        let sample_bits = |s: &LimitSample| {
            [s.position, s.du, s.dv, s.normal].map(|v| v.to_array().map(f32::to_bits))
        };
        for grid in grids {
            for &v in &params {
                let (bv, dv) = bspline(v);
                let mut portable = BsplineRow::EMPTY;
                portable.set_portable(&grid, bv, dv);
                let row = BsplineRow::new(&grid, v);
                for i in 0..4 {
                    assert_eq!(bits(point(&row.curve[i])), bits(point(&portable.curve[i])));
                    assert_eq!(
                        bits(point(&row.curve_dv[i])),
                        bits(point(&portable.curve_dv[i]))
                    );
                }
                let uvs: Vec<[f32; 2]> = params.iter().map(|&u| [u as f32, v as f32]).collect();
                let (mut run, mut positions, mut limit) = (Vec::new(), Vec::new(), Vec::new());
                row.eval_run(&uvs, &mut run);
                row.positions_run(&uvs, &mut positions);
                row.limit_samples_run(&uvs, &mut limit);
                for (k, uv) in uvs.iter().enumerate() {
                    let u = uv[0] as f64;
                    let want = portable.eval_portable(u);
                    for got in [row.eval(u), run[k]] {
                        assert_eq!(bits(got.position), bits(want.position), "u {u} v {v}");
                        assert_eq!(bits(got.du), bits(want.du), "u {u} v {v}");
                        assert_eq!(bits(got.dv), bits(want.dv), "u {u} v {v}");
                    }
                    assert_eq!(bits(row.eval_position(u)), bits(want.position));
                    let p = want.position.as_vec3().to_array().map(f32::to_bits);
                    assert_eq!(positions[k].to_array().map(f32::to_bits), p);
                    let want = want.to_limit_sample(None);
                    assert_eq!(sample_bits(&limit[k]), sample_bits(&want), "u {u} v {v}");
                }
            }
        }
        eprintln!("AVX2 path tested: {}", avx2());
    }

    #[test]
    fn the_dyadic_basis_table_has_the_run_time_bits() {
        let bits = |(b, d): ([f64; 4], [f64; 4])| (b.map(f64::to_bits), d.map(f64::to_bits));
        for (i, &table) in BSPLINE_DYADIC.iter().enumerate() {
            let t = std::hint::black_box(i as f64 / DYADIC as f64);
            assert_eq!(bits(bspline(t)), bits(bspline_basis(t)), "t = {t}");
            assert_eq!(bits(table), bits(bspline_basis(t)), "t = {t}");
        }
        for t in [0.1, 1.0 / 3.0, 0.3, 0.7, 1.0 / 128.0, -0.0, 1.5] {
            let t = std::hint::black_box(t);
            assert_eq!(bits(bspline(t)), bits(bspline_basis(t)), "t = {t}");
        }
    }

    #[test]
    fn loop_basis_is_a_partition_of_unity() {
        for uv in [
            DVec2::new(0.1, 0.2),
            DVec2::new(0.5, 0.5),
            DVec2::new(0.0, 0.0),
            DVec2::new(0.3, 0.6),
        ] {
            let ones = [DVec3::ONE; 12];
            let s = eval_loop(&ones, uv);
            assert!((s.position - DVec3::ONE).length() < 1e-9);
            assert!(s.du.length() < 1e-9 && s.dv.length() < 1e-9);
        }
        // Linear precision: lattice coordinates reproduce (u, v).
        let lin: [DVec3; 12] = std::array::from_fn(|k| {
            DVec3::new(LOOP_LATTICE[k].0 as f64, LOOP_LATTICE[k].1 as f64, 0.0)
        });
        let s = eval_loop(&lin, DVec2::new(0.2, 0.3));
        assert!((s.position - DVec3::new(0.2, 0.3, 0.0)).length() < 1e-9);
        assert!((s.du - DVec3::X).length() < 1e-9 && (s.dv - DVec3::Y).length() < 1e-9);
    }

    #[test]
    fn bspline_reproduces_linear_functions() {
        let grid: [[DVec3; 4]; 4] = std::array::from_fn(|i| {
            std::array::from_fn(|j| DVec3::new(i as f64 - 1.0, j as f64 - 1.0, 0.0))
        });
        let s = eval_bspline(&grid, DVec2::new(0.25, 0.75));
        assert!((s.position - DVec3::new(0.25, 0.75, 0.0)).length() < 1e-12);
        assert!((s.du - DVec3::X).length() < 1e-12 && (s.dv - DVec3::Y).length() < 1e-12);
    }
}
