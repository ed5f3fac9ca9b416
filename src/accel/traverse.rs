//! Single-ray traversal of the wide BVH: front-to-back by slab entry distance for the
//! closest hit, depth-first without ordering for occlusion. Box tests follow Ize 2013,
//! "Robust BVH Ray Traversal" (far distances scaled by 1 + 2γ₃ so rounding never culls a
//! box the watertight triangle test would hit), with NaN from `0 · ∞` (origin on a slab
//! plane, direction component ±0) treated as "no constraint from this axis".

use super::build::{Bvh, Hit};
use super::leaf::PACK;
use super::node::{ChildRef, WideNode, WIDTH};
use crate::geometry::offset::gamma;
use crate::geometry::triangle::WatertightRay;
use crate::geometry::Ray;

/// Entries on the traversal stack: a child and the distance at which the ray enters it.
#[derive(Clone, Copy)]
struct Entry {
    child: ChildRef,
    t_near: f32,
}

const EMPTY_ENTRY: Entry = Entry {
    child: ChildRef::EMPTY,
    t_near: 0.0,
};

/// Stack depth that covers trees up to this many wide levels without a heap allocation.
const INLINE_STACK: usize = 64;

/// A slab test of one ray against the children of a node: their entry distances and the
/// bit mask of those entered in `[0, t_max]`.
trait NodeTest {
    fn new(ray: &Ray) -> Self;
    fn test(&self, node: &WideNode, t_max: f32) -> ([f32; WIDTH], u32);
}

/// Per-ray constants of the slab test.
struct SlabRay {
    origin: [f32; 3],
    inv_dir: [f32; 3],
    /// Row of `WideNode::bounds` holding the near plane on each axis (upper when the
    /// direction is negative, including −0.0, whose reciprocal is −∞).
    near: [usize; 3],
    far: [usize; 3],
}

impl NodeTest for SlabRay {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        let inv_dir = [1.0 / ray.dir.x, 1.0 / ray.dir.y, 1.0 / ray.dir.z];
        let mut near = [0; 3];
        let mut far = [0; 3];
        for axis in 0..3 {
            let negative = inv_dir[axis].is_sign_negative();
            near[axis] = if negative { 3 + axis } else { axis };
            far[axis] = if negative { axis } else { 3 + axis };
        }
        SlabRay {
            origin: ray.origin.to_array(),
            inv_dir,
            near,
            far,
        }
    }

    /// Entry distances of the children and a bit mask of those the ray enters in
    /// `[0, t_max]` (bit `lane`).
    #[inline(always)]
    fn test(&self, node: &WideNode, t_max: f32) -> ([f32; WIDTH], u32) {
        const ROBUST: f32 = 1.0 + 2.0 * gamma(3);
        let b = &node.bounds;
        let mut t_near = [0.0f32; WIDTH];
        let mut t_far = [0.0f32; WIDTH];
        let (nx, ny, nz) = (&b[self.near[0]], &b[self.near[1]], &b[self.near[2]]);
        let (fx, fy, fz) = (&b[self.far[0]], &b[self.far[1]], &b[self.far[2]]);
        let [ox, oy, oz] = self.origin;
        let [ix, iy, iz] = self.inv_dir;
        for i in 0..WIDTH {
            // `max_nan_low(candidate, bound)` keeps `bound` when `candidate` is NaN.
            let mut lo = max_nan_low((nx[i] - ox) * ix, 0.0);
            lo = max_nan_low((ny[i] - oy) * iy, lo);
            lo = max_nan_low((nz[i] - oz) * iz, lo);
            let mut hi = min_nan_high((fx[i] - ox) * ix, f32::INFINITY);
            hi = min_nan_high((fy[i] - oy) * iy, hi);
            hi = min_nan_high((fz[i] - oz) * iz, hi);
            t_near[i] = lo;
            t_far[i] = min_nan_high(hi * ROBUST, t_max);
        }
        let mut hit = 0;
        for i in 0..WIDTH {
            hit |= ((t_near[i] <= t_far[i]) as u32) << i;
        }
        (t_near, hit)
    }
}

#[inline(always)]
fn max_nan_low(candidate: f32, bound: f32) -> f32 {
    if candidate > bound {
        candidate
    } else {
        bound
    }
}

#[inline(always)]
fn min_nan_high(candidate: f32, bound: f32) -> f32 {
    if candidate < bound {
        candidate
    } else {
        bound
    }
}

/// A NaN or infinite origin or direction would make every box test pass (NaN compares
/// as "no constraint"), so such rays miss everything up front.
fn traceable(ray: &Ray) -> bool {
    ray.origin.is_finite() && ray.dir.is_finite()
}

impl Bvh {
    /// The closest hit with `t` in `(0, ray.t_max)`, or `None`.
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        if self.nodes.is_empty() || !traceable(ray) {
            return None;
        }
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only when the running CPU reports AVX2, BMI1 and POPCNT
            // (Bvh::build).
            return unsafe { self.intersect_avx2(ray) };
        }
        self.intersect_portable(ray)
    }

    /// Whether anything lies on the ray for `t` in `(0, ray.t_max)`.
    pub fn occluded(&self, ray: &Ray) -> bool {
        if self.nodes.is_empty() || !traceable(ray) {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: as in `intersect`.
            return unsafe { self.occluded_avx2(ray) };
        }
        self.occluded_portable(ray)
    }

    /// The same traversal compiled for AVX2 with the slab test in AVX intrinsics (one
    /// instruction per step for all eight children, `movmskps` for the mask). No FMA:
    /// results stay bit-identical to the portable path.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,bmi1,popcnt")]
    fn intersect_avx2(&self, ray: &Ray) -> Option<Hit> {
        self.intersect_with::<avx2::SlabRay8>(ray)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,bmi1,popcnt")]
    fn occluded_avx2(&self, ray: &Ray) -> bool {
        self.occluded_with::<avx2::SlabRay8>(ray)
    }

    #[inline(always)]
    fn intersect_portable(&self, ray: &Ray) -> Option<Hit> {
        self.intersect_with::<SlabRay>(ray)
    }

    #[inline(always)]
    fn occluded_portable(&self, ray: &Ray) -> bool {
        self.occluded_with::<SlabRay>(ray)
    }

    #[inline(always)]
    fn intersect_with<S: NodeTest>(&self, ray: &Ray) -> Option<Hit> {
        let needed = self.stack_size();
        if needed <= INLINE_STACK {
            let mut stack = [EMPTY_ENTRY; INLINE_STACK];
            self.closest_hit::<S>(ray, &mut stack)
        } else {
            let mut stack = vec![EMPTY_ENTRY; needed];
            self.closest_hit::<S>(ray, &mut stack)
        }
    }

    #[inline(always)]
    fn occluded_with<S: NodeTest>(&self, ray: &Ray) -> bool {
        let needed = self.stack_size();
        if needed <= INLINE_STACK {
            let mut stack = [ChildRef::EMPTY; INLINE_STACK];
            self.any_hit::<S>(ray, &mut stack)
        } else {
            let mut stack = vec![ChildRef::EMPTY; needed];
            self.any_hit::<S>(ray, &mut stack)
        }
    }

    /// Each wide level pushes at most `WIDTH - 1` siblings.
    fn stack_size(&self) -> usize {
        self.depth * (WIDTH - 1) + 1
    }

    #[inline(always)]
    fn closest_hit<S: NodeTest>(&self, ray: &Ray, stack: &mut [Entry]) -> Option<Hit> {
        let slab = S::new(ray);
        let tri_ray = WatertightRay::new(ray);
        let mut t_max = ray.t_max;
        let mut best: Option<(usize, [f32; 3])> = None;
        let mut sp = 0;
        let mut current = ChildRef::inner(0);
        loop {
            if current.is_leaf() {
                let (first, count) = current.leaf_triangles();
                for (k, pack) in self.packs[first..]
                    .iter()
                    .enumerate()
                    .take(count.div_ceil(PACK))
                {
                    let lanes = (count - k * PACK).min(PACK);
                    if let Some((lane, h)) = tri_ray.intersect_pack(pack, lanes, t_max) {
                        t_max = h.t;
                        best = Some(((first + k) * PACK + lane, h.b));
                    }
                }
            } else {
                let node = &self.nodes[current.node_index()];
                let (t_near, mut hit) = slab.test(node, t_max);
                if hit != 0 && hit & (hit - 1) == 0 {
                    // One child entered: descend without touching the stack.
                    current = node.children[hit.trailing_zeros() as usize];
                    continue;
                }
                if hit.count_ones() == 2 {
                    // Two (the common case): push the farther, take the nearer.
                    let a = hit.trailing_zeros() as usize;
                    let b = (hit & (hit - 1)).trailing_zeros() as usize;
                    let (near, far) = if t_near[b] < t_near[a] {
                        (b, a)
                    } else {
                        (a, b)
                    };
                    stack[sp] = Entry {
                        child: node.children[far],
                        t_near: t_near[far],
                    };
                    sp += 1;
                    current = node.children[near];
                    continue;
                }
                if hit != 0 {
                    // More: push them sorted so the nearest is taken first.
                    let mut entered = [EMPTY_ENTRY; WIDTH];
                    let mut count = 0;
                    while hit != 0 {
                        let lane = hit.trailing_zeros() as usize;
                        hit &= hit - 1;
                        let e = Entry {
                            child: node.children[lane],
                            t_near: t_near[lane],
                        };
                        // Insertion sort by decreasing entry distance.
                        let mut j = count;
                        while j > 0 && entered[j - 1].t_near < e.t_near {
                            entered[j] = entered[j - 1];
                            j -= 1;
                        }
                        entered[j] = e;
                        count += 1;
                    }
                    stack[sp..sp + count - 1].copy_from_slice(&entered[..count - 1]);
                    sp += count - 1;
                    current = entered[count - 1].child;
                    continue;
                }
            }
            // Pop the next child the ray can still reach before the closest hit so far.
            loop {
                if sp == 0 {
                    return best.map(|(i, b)| {
                        let (mesh, triangle) = self.ids[i];
                        Hit {
                            t: t_max,
                            mesh,
                            triangle,
                            b,
                        }
                    });
                }
                sp -= 1;
                let e = stack[sp];
                if e.t_near <= t_max {
                    current = e.child;
                    break;
                }
            }
        }
    }

    #[inline(always)]
    fn any_hit<S: NodeTest>(&self, ray: &Ray, stack: &mut [ChildRef]) -> bool {
        let slab = S::new(ray);
        let tri_ray = WatertightRay::new(ray);
        let t_max = ray.t_max;
        let mut sp = 0;
        let mut current = ChildRef::inner(0);
        loop {
            if current.is_leaf() {
                let (first, count) = current.leaf_triangles();
                for (k, pack) in self.packs[first..]
                    .iter()
                    .enumerate()
                    .take(count.div_ceil(PACK))
                {
                    let lanes = (count - k * PACK).min(PACK);
                    if tri_ray.occludes_pack(pack, lanes, t_max) {
                        return true;
                    }
                }
            } else {
                let node = &self.nodes[current.node_index()];
                let (_, mut hit) = slab.test(node, t_max);
                if hit != 0 {
                    // Descend into the first entered child, push the others.
                    current = node.children[hit.trailing_zeros() as usize];
                    hit &= hit - 1;
                    while hit != 0 {
                        stack[sp] = node.children[hit.trailing_zeros() as usize];
                        sp += 1;
                        hit &= hit - 1;
                    }
                    continue;
                }
            }
            if sp == 0 {
                return false;
            }
            sp -= 1;
            current = stack[sp];
        }
    }
}

/// The slab test in AVX intrinsics, used only from the `avx2` traversal copies.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    use super::{NodeTest, Ray, WideNode, WIDTH};
    use crate::geometry::offset::gamma;

    const _: () = assert!(WIDTH == 8);

    pub struct SlabRay8 {
        origin: [__m256; 3],
        inv_dir: [__m256; 3],
        near: [usize; 3],
        far: [usize; 3],
    }

    impl NodeTest for SlabRay8 {
        #[inline(always)]
        fn new(ray: &Ray) -> Self {
            let inv = [1.0 / ray.dir.x, 1.0 / ray.dir.y, 1.0 / ray.dir.z];
            let o = ray.origin.to_array();
            let mut near = [0; 3];
            let mut far = [0; 3];
            for axis in 0..3 {
                let negative = inv[axis].is_sign_negative();
                near[axis] = if negative { 3 + axis } else { axis };
                far[axis] = if negative { axis } else { 3 + axis };
            }
            // SAFETY: only reached from `#[target_feature(enable = "avx2,bmi1,popcnt")]` functions,
            // which run after the CPU reported AVX2.
            unsafe {
                SlabRay8 {
                    origin: [
                        _mm256_set1_ps(o[0]),
                        _mm256_set1_ps(o[1]),
                        _mm256_set1_ps(o[2]),
                    ],
                    inv_dir: [
                        _mm256_set1_ps(inv[0]),
                        _mm256_set1_ps(inv[1]),
                        _mm256_set1_ps(inv[2]),
                    ],
                    near,
                    far,
                }
            }
        }

        /// The same operations as the portable test, lane for lane: `_mm256_max_ps(a, b)`
        /// returns `b` when either is NaN, which is `max_nan_low(a, b)`.
        #[inline(always)]
        fn test(&self, node: &WideNode, t_max: f32) -> ([f32; WIDTH], u32) {
            const ROBUST: f32 = 1.0 + 2.0 * gamma(3);
            let b = &node.bounds;
            // SAFETY: as in `new`; the loads read the node's own 8-float rows and the
            // store writes a local array of 8 floats.
            unsafe {
                let slab = |row: usize, axis: usize| {
                    let bound = _mm256_loadu_ps(b[row].as_ptr());
                    _mm256_mul_ps(_mm256_sub_ps(bound, self.origin[axis]), self.inv_dir[axis])
                };
                let mut lo = _mm256_max_ps(slab(self.near[0], 0), _mm256_setzero_ps());
                lo = _mm256_max_ps(slab(self.near[1], 1), lo);
                lo = _mm256_max_ps(slab(self.near[2], 2), lo);
                let mut hi = _mm256_min_ps(slab(self.far[0], 0), _mm256_set1_ps(f32::INFINITY));
                hi = _mm256_min_ps(slab(self.far[1], 1), hi);
                hi = _mm256_min_ps(slab(self.far[2], 2), hi);
                hi = _mm256_min_ps(
                    _mm256_mul_ps(hi, _mm256_set1_ps(ROBUST)),
                    _mm256_set1_ps(t_max),
                );
                let mask = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(lo, hi)) as u32;
                let mut t_near = [0.0f32; WIDTH];
                _mm256_storeu_ps(t_near.as_mut_ptr(), lo);
                (t_near, mask)
            }
        }
    }
}
