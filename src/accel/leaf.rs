//! Leaf storage: triangles in packs of four, structure-of-arrays, so one watertight test
//! (Woop et al. 2013) runs on four triangles in the same SIMD instructions (the layout of
//! Embree's `Triangle4`). Each lane computes exactly the scalar test's operations in the
//! same order, so a pack gives bit-identical results to `WatertightRay::intersect` and
//! keeps its watertightness; the rare lane whose edge function is exactly 0 falls back to
//! the scalar test with its double-precision recomputation.

use glam::Vec3;

use crate::geometry::triangle::{TriangleHit, WatertightRay};

/// Triangles per pack.
pub const PACK: usize = 4;

/// Four triangles: `corners[k][axis][lane]` is coordinate `axis` of corner `k`.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub struct TrianglePack {
    pub corners: [[[f32; PACK]; 3]; 3],
}

impl TrianglePack {
    /// Packs up to four triangles; unused lanes repeat the first triangle and are masked
    /// by the lane count at intersection time.
    pub fn new(tris: &[[Vec3; 3]]) -> Self {
        debug_assert!((1..=PACK).contains(&tris.len()));
        let mut corners = [[[0.0; PACK]; 3]; 3];
        let padded = tris.iter().chain(std::iter::repeat(&tris[0]));
        for (lane, tri) in padded.take(PACK).enumerate() {
            for (k, corner) in tri.iter().enumerate() {
                for axis in 0..3 {
                    corners[k][axis][lane] = corner[axis];
                }
            }
        }
        TrianglePack { corners }
    }

    pub fn triangle(&self, lane: usize) -> [Vec3; 3] {
        let c = &self.corners;
        std::array::from_fn(|k| Vec3::new(c[k][0][lane], c[k][1][lane], c[k][2][lane]))
    }
}

/// Per-lane intermediate values of the watertight test.
struct Lanes {
    /// Ray-space corner coordinates `[corner][lane]`, kept for the t error bound.
    x: [[f32; PACK]; 3],
    y: [[f32; PACK]; 3],
    z: [[f32; PACK]; 3],
    u: [f32; PACK],
    v: [f32; PACK],
    w: [f32; PACK],
    t_scaled: [f32; PACK],
    det: [f32; PACK],
}

impl Lanes {
    /// pbrt-v4's bound on the rounding error of lane `i`'s hit distance (see
    /// `WatertightRay::t_error_bound`): hits at or below it are not trusted.
    #[inline(always)]
    fn t_error_bound(&self, ray: &WatertightRay, i: usize, inv_det: f32) -> f32 {
        let c = |a: &[[f32; PACK]; 3]| [a[0][i], a[1][i], a[2][i]];
        ray.t_error_bound(
            c(&self.x),
            c(&self.y),
            c(&self.z),
            [self.u[i], self.v[i], self.w[i]],
            inv_det,
        )
    }
}

/// Bit `lane` set for each lane whose value satisfies `f`.
#[inline(always)]
fn mask(f: impl Fn(usize) -> bool) -> u32 {
    let mut m = 0;
    for lane in 0..PACK {
        m |= (f(lane) as u32) << lane;
    }
    m
}

impl WatertightRay {
    /// Ray-space edge functions and scaled distance for the four lanes (eq. 3–6 of the
    /// paper, the same operations as the scalar test).
    #[inline(always)]
    fn pack_lanes(&self, pack: &TrianglePack) -> Lanes {
        // In structure-of-arrays form the permutation is a choice of rows, so the paper's
        // formula `x = a[kx] − sx a[kz]` costs two operations (the scalar test's shear
        // rows give the same bits; see `shear_rows_are_bit_identical_to_the_paper_formula`).
        let o = self.origin.to_array();
        let (kx, ky, kz) = (self.kx, self.ky, self.kz);
        let (ox, oy, oz) = (o[kx], o[ky], o[kz]);
        let (sx, sy, sz) = (self.sx, self.sy, self.sz);
        // Sheared corner coordinates: [corner][lane].
        let mut x = [[0.0f32; PACK]; 3];
        let mut y = [[0.0f32; PACK]; 3];
        let mut z = [[0.0f32; PACK]; 3];
        for k in 0..3 {
            let c = &pack.corners[k];
            let (cx, cy, cz) = (&c[kx], &c[ky], &c[kz]);
            for lane in 0..PACK {
                let dz = cz[lane] - oz;
                x[k][lane] = (cx[lane] - ox) - sx * dz;
                y[k][lane] = (cy[lane] - oy) - sy * dz;
                z[k][lane] = sz * dz;
            }
        }
        let mut l = Lanes {
            x,
            y,
            z,
            u: [0.0; PACK],
            v: [0.0; PACK],
            w: [0.0; PACK],
            t_scaled: [0.0; PACK],
            det: [0.0; PACK],
        };
        for lane in 0..PACK {
            let (ax, ay, az) = (x[0][lane], y[0][lane], z[0][lane]);
            let (bx, by, bz) = (x[1][lane], y[1][lane], z[1][lane]);
            let (cx, cy, cz) = (x[2][lane], y[2][lane], z[2][lane]);
            let u = cx * by - cy * bx;
            let v = ax * cy - ay * cx;
            let w = bx * ay - by * ax;
            l.u[lane] = u;
            l.v[lane] = v;
            l.w[lane] = w;
            l.det[lane] = u + v + w;
            l.t_scaled[lane] = u * az + v * bz + w * cz;
        }
        l
    }

    /// Lanes (below `count`) that hit in `(0, t_max)`, before the division; lanes with an
    /// edge function of exactly 0 are reported apart for the scalar fallback.
    #[inline(always)]
    fn pack_candidates(&self, l: &Lanes, count: usize, t_max: f32) -> (u32, u32) {
        let live = (1u32 << count) - 1;
        let zero = mask(|i| l.u[i] == 0.0 || l.v[i] == 0.0 || l.w[i] == 0.0) & live;
        let hit = mask(|i| {
            let (u, v, w, det) = (l.u[i], l.v[i], l.w[i], l.det[i]);
            let same_sign =
                (u >= 0.0 && v >= 0.0 && w >= 0.0) || (u <= 0.0 && v <= 0.0 && w <= 0.0);
            let (t_s, det_abs) = if det < 0.0 {
                (-l.t_scaled[i], -det)
            } else {
                (l.t_scaled[i], det)
            };
            same_sign && det != 0.0 && t_s > 0.0 && t_s < t_max * det_abs
        }) & live
            & !zero;
        (hit, zero)
    }

    /// The closest hit among the first `count` triangles of `pack` in `(0, t_max)`:
    /// its lane and hit.
    #[inline(always)]
    pub(crate) fn intersect_pack(
        &self,
        pack: &TrianglePack,
        count: usize,
        t_max: f32,
    ) -> Option<(usize, TriangleHit)> {
        let l = self.pack_lanes(pack);
        let (mut hit, zero) = self.pack_candidates(&l, count, t_max);
        let mut best: Option<(usize, TriangleHit)> = None;
        let mut t_best = t_max;
        while hit != 0 {
            let lane = hit.trailing_zeros() as usize;
            hit &= hit - 1;
            // Re-test against the closest hit so far exactly as the scalar test would.
            let (t_s, det_abs) = (l.t_scaled[lane].abs(), l.det[lane].abs());
            if t_s >= t_best * det_abs {
                continue;
            }
            let inv_det = 1.0 / l.det[lane];
            let t = l.t_scaled[lane] * inv_det;
            if t > 0.0 && t < t_best && t > l.t_error_bound(self, lane, inv_det) {
                t_best = t;
                best = Some((
                    lane,
                    TriangleHit {
                        t,
                        b: [
                            l.u[lane] * inv_det,
                            l.v[lane] * inv_det,
                            l.w[lane] * inv_det,
                        ],
                    },
                ));
            }
        }
        let mut zero = zero;
        while zero != 0 {
            let lane = zero.trailing_zeros() as usize;
            zero &= zero - 1;
            let [p0, p1, p2] = pack.triangle(lane);
            if let Some(h) = self.intersect(p0, p1, p2, t_best) {
                t_best = h.t;
                best = Some((lane, h));
            }
        }
        best
    }

    /// Whether any of the first `count` triangles of `pack` is hit in `(0, t_max)`.
    #[inline(always)]
    pub(crate) fn occludes_pack(&self, pack: &TrianglePack, count: usize, t_max: f32) -> bool {
        let l = self.pack_lanes(pack);
        let (mut hit, mut zero) = self.pack_candidates(&l, count, t_max);
        while hit != 0 {
            let lane = hit.trailing_zeros() as usize;
            hit &= hit - 1;
            let inv_det = 1.0 / l.det[lane];
            let t = l.t_scaled[lane] * inv_det;
            if t > 0.0 && t < t_max && t > l.t_error_bound(self, lane, inv_det) {
                return true;
            }
        }
        while zero != 0 {
            let lane = zero.trailing_zeros() as usize;
            zero &= zero - 1;
            let [p0, p1, p2] = pack.triangle(lane);
            if self.intersect(p0, p1, p2, t_max).is_some() {
                return true;
            }
        }
        false
    }
}
