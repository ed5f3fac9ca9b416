//! The tessellator: edge rates on the shared skeleton, shared points evaluated once,
//! per-patch patterns in parallel, assembly in face order.

use std::mem::MaybeUninit;
use std::ops::Range;
use std::time::{Duration, Instant};

use glam::Vec3;
use rayon::prelude::*;

use super::edges::{
    self, lerp, mid, CurveIncidence, Patch, PatchKind, PatchRef, PointRef, Skeleton,
};
use super::options::TessOptions;
use super::pattern::{self, BoundaryPoint, FlipScratch, PatchPattern, VRef, INTERIOR};
use super::rates::{
    curve_bend, curve_segments, fold_free_rate, point_segment_distance, to_rate, CURVE_SAMPLES,
};
use super::{LimitSample, LimitSurface};
use crate::geometry::{SurfaceParam, TriMesh};
use crate::Result;

/// Two faces' normals at a shared point closer than this (cosine of 0.05°, the normal
/// accuracy the tessellation promises: a face that joins another's vertex is then never
/// further off) are one smooth normal and share one vertex; farther apart the point is
/// on a crease and each side gets its own vertex (same position bits, own normal).
/// Compared in f64, well above the f32 rounding of unit normals (≈1e-7 rad).
const SMOOTH_NORMAL_COS: f64 = 0.999_999_619_228;

/// What a tessellation produced.
#[derive(Clone, Debug, Default)]
pub struct TessStats {
    pub triangles: usize,
    pub vertices: usize,
    /// Vertices that exist only because a shared point sits on a crease (normals differ).
    pub crease_duplicates: usize,
    /// Quad/triangle patches (split n-gons count one per corner).
    pub patches: usize,
    /// Edge curves (base edges, halves, spokes) with their own rate.
    pub edge_curves: usize,
    pub max_edge_rate: u32,
    pub elapsed: Duration,
}

pub struct Tessellation {
    pub mesh: TriMesh,
    pub stats: TessStats,
}

#[derive(Clone, Copy)]
struct Vertex {
    position: Vec3,
    normal: Vec3,
    param: SurfaceParam,
}

fn param(at: PatchRef, uv: [f32; 2]) -> SurfaceParam {
    SurfaceParam {
        face: at.face,
        subface: at.subface,
        uv,
    }
}

/// The vertex copies of one shared point, given each incidence's face and evaluated
/// normal (canonical incidence first): incidences of one face share a copy; other faces
/// join the first copy whose normal is within [`SMOOTH_NORMAL_COS`], else get their own
/// (a crease). Every copy has the canonical position bits. Writes each slot's copy (an
/// index into `copies`) to `index[slot * stride]`.
fn cluster(
    slots: usize,
    face: impl Fn(usize) -> u32,
    normal: impl Fn(usize) -> Vec3,
    vertex: impl Fn(usize, Vec3) -> Vertex,
    copies: &mut Vec<Vertex>,
    index: &mut [u32],
    stride: usize,
) {
    let first_copy = copies.len();
    for slot in 0..slots {
        let f = face(slot);
        if let Some(earlier) = (0..slot).find(|&e| face(e) == f) {
            index[slot * stride] = index[earlier * stride];
            continue;
        }
        let n = normal(slot);
        let found = copies[first_copy..]
            .iter()
            .position(|c| c.normal.as_dvec3().dot(n.as_dvec3()) >= SMOOTH_NORMAL_COS);
        index[slot * stride] = match found {
            Some(k) => (first_copy + k) as u32,
            None => {
                copies.push(vertex(slot, n));
                (copies.len() - 1) as u32
            }
        };
    }
}

/// All shared vertices, numbered globally: points first, then curve points, each in
/// skeleton order with its crease copies together.
struct SharedVertices<'s> {
    /// The vertices, in order, in the pieces they were clustered in (copied straight
    /// into the output by [`SharedVertices::write`]).
    pieces: Vec<Vec<Vertex>>,
    count: usize,
    /// Global vertex of point p as seen from incidence `slot`: `point_index[point_slots[p] + slot]`.
    point_index: Vec<u32>,
    point_slots: &'s [u32],
    /// The curve points' global vertices, in the chunks they were clustered in (no
    /// array of them all is made: it would be built, and its pages faulted in, on one
    /// thread): point k (1 ≤ k < rate) of curve c from incidence `slot` is
    /// `curve_index[chunk][start + slot * (rate − 1) + k − 1]`, where
    /// `(chunk, start) = curve_at[c]`.
    curve_index: Vec<Vec<u32>>,
    curve_at: Vec<(u32, u32)>,
    /// Shared points and curve points without their crease copies.
    distinct: usize,
}

/// Per-thread buffers for batches of evaluations.
#[derive(Default)]
struct EvalScratch {
    uvs: Vec<[f32; 2]>,
    /// Samples that only measure: positions alone.
    position_uvs: Vec<[f32; 2]>,
    positions: Vec<Vec3>,
    samples: Vec<LimitSample>,
    index: Vec<u32>,
    /// Curve points: where each comes from (see [`owned_curve_points`]), the ones not
    /// among the rate samples, and the other faces' samples of a curve.
    sources: Vec<u32>,
    extra_uvs: Vec<[f32; 2]>,
    extra: Vec<LimitSample>,
    curve_samples: Vec<LimitSample>,
}

/// The points of the curves a chunk of patches owns (`curves` of them from
/// `first_curve`, in curve order), clustered: vertex copies, and their chunk-local copy
/// indices, curve after curve (curve `first_curve + i` from `starts[i]`), each in the
/// layout of [`SharedVertices::curve_index`] (incidence after incidence, `rate − 1`
/// points each).
struct CurvePoints {
    first_curve: u32,
    curves: u32,
    copies: Vec<Vertex>,
    starts: Vec<u32>,
    index: Vec<u32>,
}

/// Shared points per parallel job when clustering.
const SHARED_CHUNK: usize = 1024;

/// Patches per parallel job when measuring.
const MEASURE_CHUNK: usize = 64;

impl<'s> SharedVertices<'s> {
    /// Clusters every shared point from the samples the patches took of it
    /// (`point_samples[point_slots[p] + slot]`, position and normal), and appends the
    /// curve points the patches clustered while measuring (`curves`, in curve order).
    /// Each chunk's indices are made global in place, all chunks in parallel (the
    /// vertices before a chunk's are a prefix sum of the chunks' copy counts).
    fn assemble(
        skeleton: &'s Skeleton,
        rates: &[u32],
        point_samples: &[(Vec3, Vec3)],
        curves: Vec<CurvePoints>,
    ) -> SharedVertices<'s> {
        let point_slots = skeleton.point_starts();
        let point_count = skeleton.point_count();
        // Each chunk of points fills its own range of the per-incidence index.
        let mut point_index = vec![0u32; point_samples.len()];
        let mut ranges = Vec::with_capacity(point_count.div_ceil(SHARED_CHUNK));
        let mut rest = &mut point_index[..];
        for first in (0..point_count).step_by(SHARED_CHUNK) {
            let points = first..(first + SHARED_CHUNK).min(point_count);
            let len = (point_slots[points.end] - point_slots[points.start]) as usize;
            let range;
            (range, rest) = std::mem::take(&mut rest).split_at_mut(len);
            ranges.push((points, range));
        }
        let point_copies: Vec<Vec<Vertex>> = ranges
            .par_iter_mut()
            .map(|(points, index)| {
                let mut copies = Vec::with_capacity(points.len());
                let first = point_slots[points.start] as usize;
                for p in points.clone() {
                    let at = point_slots[p] as usize;
                    let samples = &point_samples[at..];
                    let inc = skeleton.point(p as u32);
                    cluster(
                        inc.len(),
                        |slot| inc[slot].patch.face,
                        |slot| samples[slot].1,
                        |slot, normal| Vertex {
                            position: samples[0].0,
                            normal,
                            param: param(inc[slot].patch, inc[slot].uv),
                        },
                        &mut copies,
                        &mut index[at - first..],
                        1,
                    );
                }
                copies
            })
            .collect();
        let distinct = point_count + rates.iter().map(|&r| r as usize - 1).sum::<usize>();
        // The vertices before each chunk's, points first.
        let mut pieces = Vec::with_capacity(point_copies.len() + curves.len());
        let mut count = 0;
        let mut point_jobs = Vec::with_capacity(ranges.len());
        for ((_, index), copies) in ranges.into_iter().zip(point_copies) {
            point_jobs.push((count as u32, index));
            count += copies.len();
            pieces.push(copies);
        }
        let mut curve_at = vec![(0u32, 0u32); skeleton.curve_count()];
        let mut curve_index = Vec::with_capacity(curves.len());
        let mut curve_jobs = Vec::with_capacity(curves.len());
        let mut rest = &mut curve_at[..];
        for chunk in curves.into_iter().filter(|c| c.curves > 0) {
            let owned = skeleton.curve_count() - rest.len();
            assert!(
                chunk.first_curve as usize == owned,
                "curves are owned in patch order"
            );
            let at;
            (at, rest) = std::mem::take(&mut rest).split_at_mut(chunk.curves as usize);
            assert_eq!(chunk.starts.len(), at.len());
            curve_jobs.push((count as u32, chunk.starts, at));
            count += chunk.copies.len();
            pieces.push(chunk.copies);
            curve_index.push(chunk.index);
        }
        assert!(rest.is_empty(), "every curve is owned");
        let (points, curves) = (&mut point_jobs, &mut curve_jobs);
        rayon::join(
            || {
                points.par_iter_mut().for_each(|(base, index)| {
                    index.iter_mut().for_each(|i| *i += *base);
                })
            },
            || {
                let jobs = curves.par_iter_mut().zip(curve_index.par_iter_mut());
                jobs.enumerate()
                    .for_each(|(chunk, ((base, starts, at), index))| {
                        for (at, &start) in at.iter_mut().zip(&*starts) {
                            *at = (chunk as u32, start);
                        }
                        *starts = Vec::new();
                        index.iter_mut().for_each(|i| *i += *base);
                    })
            },
        );
        drop((point_jobs, curve_jobs));
        SharedVertices {
            pieces,
            count,
            point_index,
            point_slots,
            curve_index,
            curve_at,
            distinct,
        }
    }

    fn count(&self) -> u32 {
        self.count as u32
    }

    /// Writes the vertices to the start of the output arrays (in parallel by pieces):
    /// every one of the first [`Self::count`] elements of each.
    fn write(
        &self,
        positions: &mut [MaybeUninit<Vec3>],
        normals: &mut [MaybeUninit<Vec3>],
        params: &mut [MaybeUninit<SurfaceParam>],
    ) {
        assert_eq!(
            self.pieces.iter().map(Vec::len).sum::<usize>(),
            self.count,
            "the pieces hold every shared vertex"
        );
        let mut jobs = Vec::with_capacity(self.pieces.len());
        let (mut p, mut n, mut q) = (positions, normals, params);
        for piece in &self.pieces {
            let len = piece.len();
            let (p0, p1) = p.split_at_mut(len);
            let (n0, n1) = n.split_at_mut(len);
            let (q0, q1) = q.split_at_mut(len);
            jobs.push((piece, p0, n0, q0));
            (p, n, q) = (p1, n1, q1);
        }
        jobs.into_par_iter().for_each(|(piece, p, n, q)| {
            for (i, v) in piece.iter().enumerate() {
                p[i].write(v.position);
                n[i].write(v.normal);
                q[i].write(v.param);
            }
        });
    }

    fn point_vertex(&self, r: PointRef) -> u32 {
        self.point_index[(self.point_slots[r.point as usize] + r.slot) as usize]
    }

    /// Vertices of points 1..rate of a curve (in order), as seen from incidence `slot`.
    fn curve_vertices(&self, curve: u32, rate: u32, slot: u32) -> &[u32] {
        let (chunk, start) = self.curve_at[curve as usize];
        let at = (start + slot * (rate - 1)) as usize;
        &self.curve_index[chunk as usize][at..at + rate as usize - 1]
    }

    fn crease_duplicates(&self) -> usize {
        self.count - self.distinct
    }
}

/// What a chunk of patches measures: per patch its inner rates; the rate of every
/// curve they are the canonical incidence of; their samples (position, normal) of the
/// shared points they touch (corners and split-edge midpoints), with their index in
/// the flat per-(point, slot) array; and the points of the curves they own.
struct ChunkRates {
    inner: Vec<(u32, u32)>,
    owned: Vec<(u32, u32)>,
    /// The [`curve_bend`] of each owned curve (same order).
    bends: Vec<f32>,
    /// Per patch, the sine of the angle its surface makes at each corner (between the
    /// images of the two domain edges there; see [`keep_rings_unfolded`]).
    corner_sines: Vec<[f32; 4]>,
    points: Vec<(u32, Vec3, Vec3)>,
    curve_points: CurvePoints,
}

/// Measures a patch: the limit curves it owns (canonical incidence, [`CURVE_SAMPLES`]
/// points each) and its shared points in one batch of evaluations, then the mid-lines
/// whose rate can still matter in another (positions only). Then clusters the points
/// of the curves it owns ([`owned_curve_points`]).
fn measure_patch(
    surface: &dyn LimitSurface,
    skeleton: &Skeleton,
    point_slots: &[u32],
    patch: &Patch,
    opts: &TessOptions,
    scratch: &mut EvalScratch,
    out: &mut ChunkRates,
) {
    let max_rate = opts.max_rate();
    let t_of = |i: usize| i as f32 / (CURVE_SAMPLES - 1) as f32;
    // Taken for the call, so that the curve points can use the rest of the scratch.
    let mut index = std::mem::take(&mut scratch.index);
    let mut batch = MeasureBatch {
        lattice: [[u32::MAX; 3]; 3],
        uvs: &mut scratch.uvs,
        position_uvs: &mut scratch.position_uvs,
        index: &mut index,
    };
    batch.uvs.clear();
    batch.position_uvs.clear();
    batch.index.clear();
    // Owned curves and points are evaluated in full (curve samples may become curve
    // points, which need normals). `edge_of[o]`: the patch edge of owned curve o.
    let mut owned = [(0u32, 0u32); 8];
    let mut edge_of = [0usize; 8];
    let mut owned_count = 0;
    for (k, e) in patch.edges().iter().enumerate() {
        for piece in e.pieces().iter().filter(|p| p.slot == 0) {
            let canonical = &skeleton.curve(piece.curve)[0];
            (0..CURVE_SAMPLES).for_each(|i| batch.sample(canonical.uv_at(t_of(i)), true));
            owned[owned_count].0 = piece.curve;
            edge_of[owned_count] = k;
            owned_count += 1;
        }
    }
    let curve_samples = owned_count * CURVE_SAMPLES;
    let point_refs = patch
        .corners()
        .iter()
        .chain(patch.edges().iter().filter_map(|e| e.midpoint.as_ref()));
    let mut points = [(0u32, Vec3::ZERO, Vec3::ZERO); 8];
    let mut point_count = 0;
    for r in point_refs {
        batch.sample(skeleton.point(r.point)[r.slot as usize].uv, true);
        points[point_count].0 = point_slots[r.point as usize] + r.slot;
        point_count += 1;
    }
    let at = patch.at;
    scratch.samples.clear();
    let (uvs, samples) = (&batch.uvs, &mut scratch.samples);
    surface.evaluate_many(at.face as usize, at.subface, uvs, samples);
    let samples = &scratch.samples;
    for (o, chunk) in owned[..owned_count]
        .iter_mut()
        .zip(batch.index.chunks_exact(CURVE_SAMPLES))
    {
        let points: [Vec3; CURVE_SAMPLES] =
            std::array::from_fn(|i| samples[chunk[i] as usize].position);
        o.1 = to_rate(curve_segments(&points, opts), max_rate);
        // A curve at `max_rate` is never raised (`keep_rings_unfolded`): no bend needed.
        out.bends.push(match o.1 < max_rate {
            true => curve_bend(&points),
            false => 0.0,
        });
    }
    // Lower bounds of the edge rates (curves owned elsewhere are at least 1): a patch
    // dices each direction at the larger of its inner rate and the rates of the edges
    // along it (`pattern::sizes`), and no rate exceeds `max_rate`, so a mid-line is
    // measured only where no edge along it has reached `max_rate` already.
    let mut edge_rates = [0u32; 4];
    for (r, e) in edge_rates.iter_mut().zip(patch.edges()) {
        *r = e.pieces().len() as u32;
    }
    for (&(_, rate), &k) in owned[..owned_count].iter().zip(&edge_of) {
        edge_rates[k] += rate - 1;
    }
    let decided = |edges: &[usize]| edges.iter().any(|&k| edge_rates[k] >= max_rate);
    // Mid-line samples only measure: positions alone (`POSITION | k` indexes those);
    // parameters at halves of the domain reuse the full samples.
    let line_start = batch.index.len();
    let mut line = |a: [f32; 2], b: [f32; 2]| {
        for i in 0..CURVE_SAMPLES {
            let t = t_of(i);
            batch.sample([lerp(a[0], b[0], t), lerp(a[1], b[1], t)], false);
        }
    };
    // (measured u, measured v): which inner rates come from mid-lines.
    let measured = match patch.kind {
        PatchKind::Quad => {
            let (u, v) = (!decided(&[0, 2]), !decided(&[1, 3]));
            if u {
                line([0.0, 0.5], [1.0, 0.5]);
            }
            if v {
                line([0.5, 0.0], [0.5, 1.0]);
            }
            (u, v)
        }
        PatchKind::Triangle => {
            let n = !decided(&[0, 1, 2]);
            if n {
                line([0.5, 0.0], [0.0, 0.5]);
                line([0.5, 0.0], [0.5, 0.5]);
                line([0.0, 0.5], [0.5, 0.5]);
            }
            (n, n)
        }
    };
    scratch.positions.clear();
    if !batch.position_uvs.is_empty() {
        let (uvs, positions) = (&batch.position_uvs, &mut scratch.positions);
        surface.evaluate_positions(at.face as usize, at.subface, uvs, positions);
    }
    let positions = &scratch.positions;
    let position = |k: u32| {
        if k & POSITION != 0 {
            positions[(k & !POSITION) as usize]
        } else {
            samples[k as usize].position
        }
    };
    // The measured mid-lines, in order.
    let mut mid = index[line_start..]
        .chunks_exact(CURVE_SAMPLES)
        .map(|chunk| {
            curve_segments(
                &std::array::from_fn::<_, CURVE_SAMPLES, _>(|i| position(chunk[i])),
                opts,
            )
        });
    // A direction decided by its edges gets `max_rate` (the pattern uses the same).
    let inner = match patch.kind {
        PatchKind::Quad => {
            let mut rate = |measured: bool| match measured {
                true => to_rate(mid.next().expect("a measured mid-line"), max_rate),
                false => max_rate,
            };
            (rate(measured.0), rate(measured.1))
        }
        // Each mid-line is half as long as the edge it parallels.
        PatchKind::Triangle if measured.0 => {
            let n = to_rate(2.0 * mid.fold(0.0, f32::max), max_rate);
            (n, n)
        }
        PatchKind::Triangle => (max_rate, max_rate),
    };
    owned_curve_points(
        surface,
        skeleton,
        patch,
        &owned[..owned_count],
        &index[..curve_samples],
        scratch,
        &mut out.curve_points,
    );
    out.owned.extend_from_slice(&owned[..owned_count]);
    let samples = &scratch.samples;
    let point_index = &index[curve_samples..line_start];
    for (p, &i) in points.iter_mut().zip(point_index) {
        let sample = &samples[i as usize];
        (p.1, p.2) = (sample.position, sample.normal);
    }
    let uvs = patch.kind.corner_uvs();
    let mut sines = [1.0f32; 4];
    for (k, (sine, &i)) in sines
        .iter_mut()
        .zip(point_index)
        .take(uvs.len())
        .enumerate()
    {
        let s = &samples[i as usize];
        let image = |a: [f32; 2], b: [f32; 2]| s.du * (b[0] - a[0]) + s.dv * (b[1] - a[1]);
        let n = uvs.len();
        let incoming = image(uvs[(k + n - 1) % n], uvs[k]);
        let outgoing = image(uvs[k], uvs[(k + 1) % n]);
        let sin = incoming.cross(outgoing).length() / (incoming.length() * outgoing.length());
        *sine = if sin.is_finite() { sin } else { 0.0 };
    }
    out.corner_sines.push(sines);
    scratch.index = index;
    out.inner.push(inner);
    out.points.extend_from_slice(&points[..point_count]);
}

/// The sample indices of one patch's measuring batches, each distinct parameter at a
/// half of the domain (corners, edge midpoints, the centre: asked for by several
/// curves, mid-lines and points) evaluated once (same bits).
struct MeasureBatch<'a> {
    lattice: [[u32; 3]; 3],
    uvs: &'a mut Vec<[f32; 2]>,
    position_uvs: &'a mut Vec<[f32; 2]>,
    index: &'a mut Vec<u32>,
}

impl MeasureBatch<'_> {
    /// Asks for `uv`: in full, or (`!full`) its position alone.
    fn sample(&mut self, uv: [f32; 2], full: bool) {
        let half = |x: f32| {
            [0.0f32, 0.5, 1.0]
                .iter()
                .position(|h| h.to_bits() == x.to_bits())
        };
        let known = match (half(uv[0]), half(uv[1])) {
            (Some(i), Some(j)) => Some(&mut self.lattice[i][j]),
            _ => None,
        };
        match known {
            Some(&mut k) if k != u32::MAX && (k & POSITION == 0 || !full) => self.index.push(k),
            known => {
                let k = if full {
                    self.uvs.push(uv);
                    (self.uvs.len() - 1) as u32
                } else {
                    self.position_uvs.push(uv);
                    POSITION | (self.position_uvs.len() - 1) as u32
                };
                self.index.push(k);
                if let Some(slot) = known {
                    *slot = k;
                }
            }
        }
    }
}

/// Marks a curve point's sample as one of [`owned_curve_points`]'s extra batch.
const EXTRA: u32 = 1 << 31;

/// Marks a measuring sample as one evaluated for its position alone.
const POSITION: u32 = 1 << 31;

/// Evaluates and clusters the inner points of the curves `patch` owns (`owned`: curve,
/// rate), appending to `out`. The patch is each curve's canonical incidence: points
/// that coincide with its rate samples (`rate_index[o * CURVE_SAMPLES + i]` indexes
/// `scratch.samples` for sample i of owned curve o) reuse them, the rest are evaluated
/// in one more batch. Other faces evaluate a curve only where the surface does not
/// promise one normal across it (to find creases).
fn owned_curve_points(
    surface: &dyn LimitSurface,
    skeleton: &Skeleton,
    patch: &Patch,
    owned: &[(u32, u32)],
    rate_index: &[u32],
    scratch: &mut EvalScratch,
    out: &mut CurvePoints,
) {
    let t_of = |i: usize| i as f32 / (CURVE_SAMPLES - 1) as f32;
    scratch.sources.clear();
    scratch.extra_uvs.clear();
    for (o, &(curve, rate)) in owned.iter().enumerate() {
        if out.curves == 0 {
            out.first_curve = curve;
        }
        // The chunk's curves are one run of ids ([`SharedVertices::curve_vertices`]).
        assert_eq!(
            curve,
            out.first_curve + out.curves,
            "curves are owned in order"
        );
        out.curves += 1;
        let canonical = &skeleton.curve(curve)[0];
        for k in 1..rate {
            let t = k as f32 / rate as f32;
            let i = (t * (CURVE_SAMPLES - 1) as f32) as usize;
            let source = if i < CURVE_SAMPLES && t_of(i).to_bits() == t.to_bits() {
                rate_index[o * CURVE_SAMPLES + i]
            } else {
                scratch.extra_uvs.push(canonical.uv_at(t));
                EXTRA | (scratch.extra_uvs.len() - 1) as u32
            };
            scratch.sources.push(source);
        }
    }
    scratch.extra.clear();
    if !scratch.extra_uvs.is_empty() {
        let at = patch.at;
        surface.evaluate_many(
            at.face as usize,
            at.subface,
            &scratch.extra_uvs,
            &mut scratch.extra,
        );
    }
    let mut sources = &scratch.sources[..];
    for &(curve, rate) in owned {
        let inner = rate as usize - 1;
        let (mine, rest) = sources.split_at(inner);
        sources = rest;
        out.starts.push(out.index.len() as u32);
        if inner == 0 {
            continue;
        }
        let sample = |k: usize| {
            let s = mine[k];
            if s & EXTRA != 0 {
                scratch.extra[(s & !EXTRA) as usize]
            } else {
                scratch.samples[s as usize]
            }
        };
        let inc = skeleton.curve(curve);
        let at = out.index.len();
        out.index.resize(at + inc.len() * inner, 0);
        let t = |k: usize| (k + 1) as f32 / rate as f32;
        let one_face = inc.iter().all(|i| i.patch.face == inc[0].patch.face);
        if skeleton.curve_smooth[curve as usize] || one_face {
            // Every incidence shares the canonical vertex.
            for k in 0..inner {
                let s = sample(k);
                let copy = out.copies.len() as u32;
                out.copies.push(Vertex {
                    position: s.position,
                    normal: s.normal,
                    param: param(inc[0].patch, inc[0].uv_at(t(k))),
                });
                for slot in 0..inc.len() {
                    out.index[at + slot * inner + k] = copy;
                }
            }
            continue;
        }
        // samples[slot * inner + k], evaluated for the first slot of each face only
        // (patches of one face share a vertex).
        let samples = &mut scratch.curve_samples;
        samples.clear();
        samples.extend((0..inner).map(sample));
        for (slot, incidence) in inc.iter().enumerate().skip(1) {
            let face = incidence.patch.face;
            if inc[..slot].iter().any(|e| e.patch.face == face) {
                let any = samples[0];
                samples.extend(std::iter::repeat_n(any, inner));
                continue;
            }
            scratch.uvs.clear();
            scratch
                .uvs
                .extend((0..inner).map(|k| incidence.uv_at(t(k))));
            let p = incidence.patch;
            surface.evaluate_many(p.face as usize, p.subface, &scratch.uvs, samples);
        }
        for k in 0..inner {
            cluster(
                inc.len(),
                |slot| inc[slot].patch.face,
                |slot| samples[slot * inner + k].normal,
                |slot, normal| Vertex {
                    position: samples[k].position,
                    normal,
                    param: param(inc[slot].patch, inc[slot].uv_at(t(k))),
                },
                &mut out.copies,
                &mut out.index[at + k..],
                inner,
            );
        }
    }
}

/// [`owned_curve_points`] of a chunk of patches again, at `rates` (raised by
/// [`keep_rings_unfolded`] after the chunk measured): the same evaluations (per patch,
/// its owned curves' rate samples, then the other points) at the new rates.
fn recluster_curve_points(
    surface: &dyn LimitSurface,
    skeleton: &Skeleton,
    patches: &[Patch],
    rates: &[u32],
    scratch: &mut EvalScratch,
) -> CurvePoints {
    let t_of = |i: usize| i as f32 / (CURVE_SAMPLES - 1) as f32;
    let mut out = CurvePoints {
        first_curve: 0,
        curves: 0,
        copies: Vec::new(),
        starts: Vec::new(),
        index: Vec::new(),
    };
    let mut owned = Vec::new();
    let mut index = Vec::new();
    for patch in patches {
        owned.clear();
        scratch.uvs.clear();
        for e in patch.edges() {
            for piece in e.pieces().iter().filter(|p| p.slot == 0) {
                let canonical = &skeleton.curve(piece.curve)[0];
                scratch
                    .uvs
                    .extend((0..CURVE_SAMPLES).map(|i| canonical.uv_at(t_of(i))));
                owned.push((piece.curve, rates[piece.curve as usize]));
            }
        }
        if owned.is_empty() {
            continue;
        }
        scratch.samples.clear();
        let at = patch.at;
        surface.evaluate_many(
            at.face as usize,
            at.subface,
            &scratch.uvs,
            &mut scratch.samples,
        );
        index.clear();
        index.extend(0..scratch.samples.len() as u32);
        owned_curve_points(surface, skeleton, patch, &owned, &index, scratch, &mut out);
    }
    out
}

/// Per-thread buffers for dicing patches.
#[derive(Default)]
struct DiceScratch {
    /// The patch boundary edge by edge, each including both corners; vertices are
    /// patch-local loop indices into `loop_vertices`.
    boundary: Vec<BoundaryPoint>,
    /// Global vertex, position and (u, v) of each boundary loop point (positions and
    /// parameters followed by those of the interior vertices once they are evaluated).
    loop_vertices: Vec<u32>,
    loop_positions: Vec<Vec3>,
    loop_uvs: Vec<[f32; 2]>,
    pattern: PatchPattern,
    flips: FlipScratch,
    eval: EvalScratch,
    triangles: Vec<[VRef; 3]>,
    /// What `boundary` and the loop's (u, v) were made from, with the edges' starts in
    /// `boundary` and the loop's length.
    shape: Option<(BoundaryShape, [usize; 5], usize)>,
    /// The inner rates `pattern` was last made (or found made) for.
    pattern_inner: Option<(u32, u32)>,
}

/// What a patch's boundary points and loop (u, v) are a function of: its kind and, per
/// edge, its pieces' rates and directions and whether it is split. At uniform rates
/// neighbouring patches have the same one, and only their loop's vertices and
/// positions differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct BoundaryShape {
    kind: PatchKind,
    /// Per edge, per piece: its rate (0: no such piece) and whether it is reversed.
    pieces: [[(u32, bool); 2]; 4],
    split: [bool; 4],
}

impl BoundaryShape {
    fn of(patch: &Patch, rates: &[u32]) -> BoundaryShape {
        let mut shape = BoundaryShape {
            kind: patch.kind,
            pieces: [[(0, false); 2]; 4],
            split: [false; 4],
        };
        for (k, edge) in patch.edges().iter().enumerate() {
            for (p, piece) in edge.pieces().iter().enumerate() {
                shape.pieces[k][p] = (rates[piece.curve as usize], piece.reversed);
            }
            shape.split[k] = edge.midpoint.is_some();
        }
        shape
    }
}

/// Fills `s.boundary` (edge k is `s.boundary[starts[k]..starts[k + 1]]`) and the loop;
/// true where the boundary points are the last patch's (only the loop's vertices and
/// positions were made again).
fn patch_boundary(
    patch: &Patch,
    rates: &[u32],
    shared: &SharedVertices,
    shared_positions: &[Vec3],
    s: &mut DiceScratch,
) -> ([usize; 5], bool) {
    s.loop_vertices.clear();
    s.loop_positions.clear();
    let shape = BoundaryShape::of(patch, rates);
    if let Some((last, starts, loop_len)) = s.shape {
        if last == shape {
            // The same boundary points and loop (u, v) as the last patch's: only the
            // loop's vertices, in the same order.
            s.loop_uvs.truncate(loop_len);
            let mut push = |vertex: u32| {
                s.loop_vertices.push(vertex);
                s.loop_positions.push(shared_positions[vertex as usize]);
            };
            for (k, edge) in patch.edges().iter().enumerate() {
                push(shared.point_vertex(patch.corners()[k]));
                for (p, piece) in edge.pieces().iter().enumerate() {
                    if let (true, Some(m)) = (p > 0, edge.midpoint) {
                        push(shared.point_vertex(m));
                    }
                    let rate = rates[piece.curve as usize];
                    let vertices = shared.curve_vertices(piece.curve, rate, piece.slot);
                    if piece.reversed {
                        vertices.iter().rev().for_each(|&v| push(v));
                    } else {
                        vertices.iter().for_each(|&v| push(v));
                    }
                }
            }
            debug_assert_eq!(s.loop_vertices.len(), loop_len);
            return (starts, true);
        }
    }
    s.boundary.clear();
    s.loop_uvs.clear();
    let corner_uvs = patch.kind.corner_uvs();
    let n = patch.corners().len();
    let mut starts = [0usize; 5];
    let push = |s: &mut DiceScratch, vertex: u32, uv: [f32; 2]| {
        s.boundary.push(BoundaryPoint {
            vertex: s.loop_vertices.len() as u32,
            uv,
        });
        s.loop_vertices.push(vertex);
        s.loop_positions.push(shared_positions[vertex as usize]);
        s.loop_uvs.push(uv);
    };
    for k in 0..n {
        starts[k] = s.boundary.len();
        let (uv_start, uv_end) = (corner_uvs[k], corner_uvs[(k + 1) % n]);
        push(s, shared.point_vertex(patch.corners()[k]), uv_start);
        let edge = &patch.edges()[k];
        let uv_mid = mid(uv_start, uv_end);
        for (p, piece) in edge.pieces().iter().enumerate() {
            if let (true, Some(m)) = (p > 0, edge.midpoint) {
                push(s, shared.point_vertex(m), uv_mid);
            }
            let rate = rates[piece.curve as usize];
            // This patch's incidence of the curve, as the skeleton has it (the same
            // values, without looking it up): the piece's span of the edge, reversed
            // where it runs against the curve.
            let (from, to) = match (edge.pieces().len(), p) {
                (1, _) => (uv_start, uv_end),
                (_, 0) => (uv_start, uv_mid),
                _ => (uv_mid, uv_end),
            };
            let (uv0, uv1) = if piece.reversed {
                (to, from)
            } else {
                (from, to)
            };
            let incidence = CurveIncidence {
                patch: patch.at,
                uv0,
                uv1,
            };
            let vertices = shared.curve_vertices(piece.curve, rate, piece.slot);
            let mut point = |k: u32| {
                let vertex = vertices[k as usize - 1];
                push(s, vertex, incidence.uv_at(k as f32 / rate as f32));
            };
            if piece.reversed {
                (1..rate).rev().for_each(&mut point);
            } else {
                (1..rate).for_each(&mut point);
            }
        }
        // The end corner is the next edge's first loop point (the first one for the last).
        let end = if k + 1 == n {
            0
        } else {
            s.loop_vertices.len() as u32
        };
        s.boundary.push(BoundaryPoint {
            vertex: end,
            uv: uv_end,
        });
    }
    starts[n] = s.boundary.len();
    s.shape = Some((shape, starts, s.loop_vertices.len()));
    (starts, false)
}

/// Where one patch writes: its interior vertices and its triangles in the output (not
/// yet initialised: [`dice_patch`] writes every element).
struct PatchOut<'a> {
    positions: &'a mut [MaybeUninit<Vec3>],
    normals: &'a mut [MaybeUninit<Vec3>],
    params: &'a mut [MaybeUninit<SurfaceParam>],
    triangles: &'a mut [MaybeUninit<[u32; 3]>],
    /// Global index of the first interior vertex.
    first_vertex: u32,
}

impl<'a> PatchOut<'a> {
    /// The first `vertices` vertices and `triangles` triangles, and the rest.
    fn split(self, vertices: usize, triangles: usize) -> (PatchOut<'a>, PatchOut<'a>) {
        let (p, p_rest) = self.positions.split_at_mut(vertices);
        let (n, n_rest) = self.normals.split_at_mut(vertices);
        let (q, q_rest) = self.params.split_at_mut(vertices);
        let (t, t_rest) = self.triangles.split_at_mut(triangles);
        let first_vertex = self.first_vertex;
        (
            PatchOut {
                positions: p,
                normals: n,
                params: q,
                triangles: t,
                first_vertex,
            },
            PatchOut {
                positions: p_rest,
                normals: n_rest,
                params: q_rest,
                triangles: t_rest,
                first_vertex: first_vertex + vertices as u32,
            },
        )
    }
}

/// Dices one patch straight into the output: interior vertices evaluated as one batch
/// (grid rows share their v), ring triangles flipped, grid cells split along their
/// shorter diagonal (or, where the surface's chart shears, the other where only that one
/// keeps the cell from folding).
#[allow(clippy::too_many_arguments)]
fn dice_patch(
    surface: &dyn LimitSurface,
    patch: &Patch,
    inner: (u32, u32),
    rates: &[u32],
    shared: &SharedVertices,
    shared_positions: &[Vec3],
    s: &mut DiceScratch,
    out: PatchOut,
) {
    let (starts, same_boundary) = patch_boundary(patch, rates, shared, shared_positions, s);
    // The pattern's arguments are the last patch's: it is already made from them.
    if !same_boundary || s.pattern_inner != Some(inner) {
        let n = patch.corners().len();
        let edges: [&[BoundaryPoint]; 4] = std::array::from_fn(|k| {
            if k < n {
                &s.boundary[starts[k]..starts[k + 1]]
            } else {
                &[]
            }
        });
        pattern::triangulate_into(patch.kind, &edges[..n], inner, &mut s.pattern);
        s.pattern_inner = Some(inner);
    }
    let pat = &s.pattern;
    s.eval.samples.clear();
    let at = patch.at;
    surface.evaluate_many(
        at.face as usize,
        at.subface,
        &pat.interior_uvs,
        &mut s.eval.samples,
    );
    let samples = &s.eval.samples;
    let outputs = (out.positions.iter_mut())
        .zip(out.normals.iter_mut())
        .zip(out.params.iter_mut());
    for (((p, n), q), (sample, &uv)) in outputs.zip(samples.iter().zip(&pat.interior_uvs)) {
        p.write(sample.position);
        n.write(sample.normal);
        q.write(param(at, uv));
    }
    // Loop and interior positions in one array, indexed without a branch (flips and
    // cell splits look up a few per triangle).
    let loop_len = s.loop_positions.len();
    s.loop_positions.extend(samples.iter().map(|s| s.position));
    s.loop_uvs.extend_from_slice(&pat.interior_uvs);
    // Closures over the slices and the length themselves (not references to them), so
    // the many lookups need no loads through the closures' captures.
    let positions: &[Vec3] = &s.loop_positions;
    let at = move |v: VRef| (v & !INTERIOR) as usize + (v >> 31) as usize * loop_len;
    let position = move |v: VRef| positions[at(v)];
    let uvs: &[[f32; 2]] = &s.loop_uvs;
    let uv = move |v: VRef| uvs[at(v)];
    // Flips only among the ring (stitched) triangles, where long diagonals arise (e.g.
    // the acute centre corner of an n-gon sub-face); grid cells are split along their
    // shorter diagonal below (`pattern::split_cell_along_02`).
    let shears = !pat.quads.is_empty() && surface.chart_shears(patch.at.face as usize);
    let triangles = &mut s.triangles;
    triangles.clear();
    triangles.extend_from_slice(&pat.triangles);
    pattern::flip_ring_edges(&mut s.pattern, triangles, position, uv, &mut s.flips);
    let pat = &s.pattern;
    triangles.extend(&pat.grid_triangles);
    for q in &pat.quads {
        // Element by element, not `q.map`: `array::map` was a call per quad.
        let p = [
            position(q[0]),
            position(q[1]),
            position(q[2]),
            position(q[3]),
        ];
        let along_02 = if shears {
            pattern::split_cell_along_02(p)
        } else {
            p[0].distance_squared(p[2]) <= p[1].distance_squared(p[3])
        };
        if along_02 {
            triangles.extend([[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
        } else {
            triangles.extend([[q[0], q[1], q[3]], [q[1], q[2], q[3]]]);
        }
    }
    let resolve = |v: VRef| {
        if v & INTERIOR != 0 {
            out.first_vertex + (v & !INTERIOR)
        } else {
            s.loop_vertices[v as usize]
        }
    };
    for (o, t) in out.triangles.iter_mut().zip(triangles.iter()) {
        o.write([resolve(t[0]), resolve(t[1]), resolve(t[2])]);
    }
    assert_eq!(
        out.triangles.len(),
        triangles.len(),
        "pattern::sizes disagrees"
    );
    assert!(
        out.positions.len() == samples.len() && samples.len() == pat.interior_uvs.len(),
        "pattern::sizes disagrees (or the surface's batch does)"
    );
}

/// `rate` raised to the next even one where `max_rate` allows.
fn even_rate(rate: u32, max_rate: u32) -> u32 {
    if rate % 2 == 1 && rate < max_rate {
        rate + 1
    } else {
        rate
    }
}

/// Makes the ends of every pinched mid-line ([`Skeleton::pinches`]) vertices: the
/// edges it crosses (edges 0 and 2 for u = ½, 1 and 3 for v = ½) get even rates where
/// they are one curve (a split edge has its midpoint already). The whole mid-line maps
/// to one point, so a triangle with a corner on either side of it would span the pinch,
/// and an edge chord past the point would fold the ring beside it. Rates live on the
/// curves, so the face across gets the same rate. True when a rate changed.
fn pinched_edges_even(skeleton: &Skeleton, max_rate: u32, rates: &mut [u32]) -> bool {
    let mut changed = false;
    for &(p, lines) in &skeleton.pinches {
        let edges = skeleton.patches[p as usize].edges();
        for (k, edge) in edges.iter().enumerate() {
            if let (true, [piece]) = (lines[k % 2], edge.pieces()) {
                let rate = &mut rates[piece.curve as usize];
                let even = even_rate(*rate, max_rate);
                changed |= even != *rate;
                *rate = even;
            }
        }
    }
    changed
}

/// Raises edge rates until no curve's chords stray farther from it than the inner
/// spacing beside it allows ([`fold_free_rate`]), in every patch it bounds: a patch's
/// inner rates can be far above its edges' (a face close to the camera whose edges are
/// off screen, diced coarser), and the grid row next to a coarse curved edge, on the
/// limit surface, would lie beyond the edge's chords. The spacing across edge k is the
/// patch's extent across it (the mean of the two side chords of a quad, the height of a
/// triangle over the edge) over the pattern's row count across it; raising one rate
/// refines others' spacing, so it repeats until nothing changes (rates only grow and
/// are capped by `max_rate`, so it ends, at the least such rates whatever the order).
/// A rate is raised at most to the patch's column count along the edge (its share of
/// it for a piece of a split edge), where the ring is a strip of the grid's own cells.
/// Each curve keeps one rate, so both faces of an edge still dice it alike.
fn keep_rings_unfolded(
    skeleton: &Skeleton,
    position: impl Fn(&PointRef) -> Vec3 + Sync,
    inner_rates: &[(u32, u32)],
    corner_sines: &[[f32; 4]],
    bends: &[f32],
    max_rate: u32,
    rates: &mut [u32],
) {
    // No rate exceeds `max_rate`: with every curve there (uniform rates), none can rise.
    if rates.iter().all(|&r| r >= max_rate) {
        return;
    }
    loop {
        // A sweep over every patch against the rates as they stand, on all threads, its
        // raises applied after it: steps that only raise, as raising one patch's edges
        // after another's does, so the same least rates at the end.
        let rates_now = &*rates;
        let raises: Vec<Vec<(u32, u32)>> = skeleton
            .patches
            .par_chunks(RAISE_CHUNK)
            .zip(inner_rates.par_chunks(RAISE_CHUNK))
            .zip(corner_sines.par_chunks(RAISE_CHUNK))
            .map(|((patches, inner_rates), corner_sines)| {
                let mut raises = Vec::new();
                let patches = patches.iter().zip(inner_rates).zip(corner_sines);
                for ((patch, &inner), sines) in patches {
                    let rate = |c: u32| rates_now[c as usize];
                    raise_patch_edges(
                        patch,
                        &position,
                        inner,
                        sines,
                        bends,
                        max_rate,
                        rate,
                        &mut raises,
                    );
                }
                raises
            })
            .collect();
        if raises.iter().all(Vec::is_empty) {
            return;
        }
        for &(c, r) in raises.iter().flatten() {
            rates[c as usize] = rates[c as usize].max(r);
        }
    }
}

/// Patches per parallel job of a sweep of [`keep_rings_unfolded`].
const RAISE_CHUNK: usize = 256;

/// The raises (curve, rate) one patch asks of its edges' rates `rate` in a sweep of
/// [`keep_rings_unfolded`], each seen by its later edges.
#[allow(clippy::too_many_arguments)]
fn raise_patch_edges(
    patch: &Patch,
    position: impl Fn(&PointRef) -> Vec3,
    inner: (u32, u32),
    sines: &[f32; 4],
    bends: &[f32],
    max_rate: u32,
    rate: impl Fn(u32) -> u32,
    raises: &mut Vec<(u32, u32)>,
) {
    let edges = patch.edges();
    // Per edge, its pieces' rates with this patch's raises so far.
    let mut piece_rates = [[0u32; 2]; 4];
    let mut edge_rates = [0u32; 4];
    for ((r, pr), e) in edge_rates.iter_mut().zip(&mut piece_rates).zip(edges) {
        for (p, piece) in pr.iter_mut().zip(e.pieces()) {
            *p = rate(piece.curve);
        }
        *r = pr.iter().sum();
    }
    let corner = |k: usize| position(&patch.corners()[k % edges.len()]);
    for (k, e) in edges.iter().enumerate() {
        // (rows across the edge, columns along it, extent across it)
        let (rows, along, extent) = match patch.kind {
            PatchKind::Quad => {
                let count = |d: usize| {
                    [inner.0, inner.1][d]
                        .max(edge_rates[d])
                        .max(edge_rates[d + 2])
                };
                let sides =
                    corner(k + 1).distance(corner(k + 2)) + corner(k + 3).distance(corner(k));
                (count(1 - k % 2), count(k % 2), 0.5 * sides)
            }
            PatchKind::Triangle => {
                let n = edge_rates[..3].iter().fold(inner.0, |n, &r| n.max(r));
                let height = point_segment_distance(corner(k + 2), corner(k), corner(k + 1));
                (n, n, height)
            }
        };
        // Where the surface's corner angle closes (or opens to a straight angle) the
        // rows come in at a slant: their distance from the edge shrinks by the sine of
        // that angle.
        let slant = sines[k].min(sines[(k + 1) % edges.len()]);
        let spacing = slant * extent / rows as f32;
        // A piece of a split edge spans about its share of the columns.
        let share = along.div_ceil(e.pieces().len() as u32).min(max_rate);
        for (piece, now) in e.pieces().iter().zip(&mut piece_rates[k]) {
            let needed = fold_free_rate(bends[piece.curve as usize], spacing, share);
            if needed > *now {
                edge_rates[k] += needed - *now;
                *now = needed;
                raises.push((piece.curve, needed));
            }
        }
    }
}

/// Upper bound on the vertices of all patches (boundaries included), from the rates
/// the patterns will use.
fn vertex_bound(patches: &[Patch], inner_rates: &[(u32, u32)], rates: &[u32]) -> u64 {
    patches
        .par_iter()
        .zip(inner_rates)
        .map(|(patch, &(iu, iv))| {
            let edge_rate = |k: usize| -> u64 {
                let pieces = patch.edges()[k].pieces();
                pieces.iter().map(|p| rates[p.curve as usize] as u64).sum()
            };
            match patch.kind {
                PatchKind::Quad => {
                    let nu = (iu as u64).max(edge_rate(0)).max(edge_rate(2));
                    let nv = (iv as u64).max(edge_rate(1)).max(edge_rate(3));
                    (nu + 1) * (nv + 1)
                }
                PatchKind::Triangle => {
                    let n = (iu as u64)
                        .max(edge_rate(0))
                        .max(edge_rate(1))
                        .max(edge_rate(2));
                    (n + 1) * (n + 2) / 2
                }
            }
        })
        .sum()
}

/// Each patch's (interior vertex, triangle) counts at these rates ([`pattern::sizes`]).
fn patch_sizes(
    patches: &[Patch],
    inner_rates: &[(u32, u32)],
    rates: &[u32],
) -> Vec<(usize, usize)> {
    patches
        .par_iter()
        .zip(inner_rates)
        .map(|(patch, &inner)| {
            let mut edge_rates = [0u32; 4];
            for (r, e) in edge_rates.iter_mut().zip(patch.edges()) {
                *r = e.pieces().iter().map(|p| rates[p.curve as usize]).sum();
            }
            pattern::sizes(patch.kind, &edge_rates[..patch.edges().len()], inner)
        })
        .collect()
}

/// `v` emptied with room for `n` elements, returned uninitialised: the output is written
/// once, by the parallel jobs that fill it (so the first touches of fresh pages are
/// shared among the threads), not zeroed first. A new buffer only if `v`'s is too small;
/// its byte range goes to `fresh` (to be backed by huge pages, [`FreshBuffers`]).
fn spare<'v, T>(v: &'v mut Vec<T>, n: usize, fresh: &mut FreshBuffers) -> &'v mut [MaybeUninit<T>] {
    v.clear();
    if v.capacity() < n {
        *v = Vec::new();
        v.reserve_exact(n);
        let buffer = v.spare_capacity_mut();
        let start = buffer.as_ptr() as usize;
        fresh
            .ranges
            .push((start, start + std::mem::size_of_val(buffer)));
    }
    &mut v.spare_capacity_mut()[..n]
}

/// The byte ranges of the output buffers one call allocated afresh.
#[derive(Default)]
struct FreshBuffers {
    ranges: Vec<(usize, usize)>,
}

/// The size of a transparent huge page (x86-64, aarch64 with 4 KB pages).
const HUGE_PAGE: usize = 2 << 20;
/// The size of a base page (x86-64, aarch64 with 4 KB pages).
const SMALL_PAGE: usize = 4096;
/// Runs of 4 KB pages shorter than this (in bytes) are left to fault in page by page.
const MIN_POPULATE: usize = 8 * SMALL_PAGE;
/// Runs of 4 KB pages are made present in parallel pieces of this many bytes.
const POPULATE_CHUNK: usize = 64 * SMALL_PAGE;

impl FreshBuffers {
    /// Asks Linux to back the whole 2 MB pages inside the fresh buffers with transparent
    /// huge pages (where it is configured to do so on request, `madvise`), and makes
    /// them present at once: fresh memory is otherwise faulted in 4 KB at a time, ≈2 µs
    /// a page on a virtual machine, ≈ a sixth of a one-shot tessellation's time at rate 4
    /// on one thread (BENCHMARKS.md), against ≈0.3 ms per 2 MB page.
    ///
    /// Buffers that abut, with no more than an allocator's padding and bookkeeping
    /// between them (glibc places consecutive large allocations so), are advised as one
    /// range: the output's arrays are each only a few 2 MB pages long, and most of their
    /// whole 2 MB pages straddle two of them. The allocator has already written its
    /// bookkeeping at the buffers' ends, so the 2 MB pages there are mapped in 4 KB pages
    /// and would no longer fault in whole: those are collapsed into huge pages
    /// (`MADV_COLLAPSE`, Linux 6.1), one after the other on one thread (each drains
    /// every CPU's page lists), while the others are faulted in whole
    /// (`MADV_POPULATE_WRITE`, Linux 5.14) in parallel, each by one thread: left to the
    /// dicing jobs, whose output ranges interleave, two threads would fault on the same
    /// 2 MB page and one would wait while the other clears it. The whole 4 KB pages
    /// before a range's first whole 2 MB page and after its last (up to 2 MB at each
    /// end, ≈ 500 faults of a plain rate-4 call on the bench cage otherwise) are made
    /// present the same way, after the collapses and in pieces over the threads: ≈ 2 µs
    /// a page in the kernel too (a whole 2 MB page ≈ 0.25 ms), but without the fault's
    /// trap, ≈ 0.7 µs a page here (BENCHMARKS.md, eighth round). Every whole page of the
    /// buffers is written by the tessellation, so none is made present for nothing. A
    /// hint only: contents and results do not depend on it, and older kernels refuse the
    /// advice they do not know.
    fn advise_huge_pages(mut self) {
        /// At most this many bytes between two buffers that count as abutting: a page
        /// of padding (glibc maps large blocks in whole pages) and a block header.
        const GAP: usize = 4096 + 64;
        self.ranges.sort_unstable();
        let mut merged: Vec<(usize, usize)> = Vec::with_capacity(self.ranges.len());
        for &(start, end) in &self.ranges {
            match merged.last_mut() {
                Some(last) if start >= last.1 && start - last.1 <= GAP => last.1 = end,
                _ => merged.push((start, end)),
            }
        }
        // The whole 2 MB pages: those at a buffer's start or end (touched already) apart.
        // Before and after them, the whole 4 KB pages (`ends`).
        let (mut touched, mut untouched, mut ends) = (Vec::new(), Vec::new(), Vec::new());
        for (start, end) in merged {
            let small = start.next_multiple_of(SMALL_PAGE)..end / SMALL_PAGE * SMALL_PAGE;
            let whole = start.next_multiple_of(HUGE_PAGE)..end / HUGE_PAGE * HUGE_PAGE;
            if whole.is_empty() {
                ends.push(small);
                continue;
            }
            ends.push(small.start..whole.start);
            ends.push(whole.end..small.end);
            madvise(whole.start, whole.end, MADV_HUGEPAGE);
            for page in whole.step_by(HUGE_PAGE) {
                // A block header lies just before a buffer, or just after it.
                let near = page.saturating_sub(64)..page + HUGE_PAGE + 64;
                let holds_end = |&(a, b): &(usize, usize)| near.contains(&a) || near.contains(&b);
                if self.ranges.iter().any(holds_end) {
                    touched.push(page);
                } else {
                    untouched.push(page);
                }
            }
        }
        rayon::join(
            || {
                for &page in &touched {
                    madvise(page, page + HUGE_PAGE, MADV_COLLAPSE);
                }
            },
            || {
                untouched
                    .par_iter()
                    .for_each(|&page| madvise(page, page + HUGE_PAGE, MADV_POPULATE_WRITE));
            },
        );
        // After the collapses: beside them (each takes the mm lock) they took ≈ 2.5× as long.
        let ends: Vec<Range<usize>> = ends
            .into_iter()
            .filter(|pages| pages.len() >= MIN_POPULATE)
            .flat_map(|pages| {
                let end = pages.end;
                pages
                    .step_by(POPULATE_CHUNK)
                    .map(move |start| start..(start + POPULATE_CHUNK).min(end))
            })
            .collect();
        ends.par_iter()
            .for_each(|pages| madvise(pages.start, pages.end, MADV_POPULATE_WRITE));
    }
}

#[cfg(target_os = "linux")]
const MADV_HUGEPAGE: i32 = libc::MADV_HUGEPAGE;
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const MADV_COLLAPSE: i32 = libc::MADV_COLLAPSE;
#[cfg(all(target_os = "linux", not(target_env = "gnu")))]
const MADV_COLLAPSE: i32 = 25;
/// Linux's value (include/uapi/asm-generic/mman-common.h); not in the `libc` crate yet.
#[cfg(target_os = "linux")]
const MADV_POPULATE_WRITE: i32 = 23;
#[cfg(not(target_os = "linux"))]
const MADV_HUGEPAGE: i32 = 0;
#[cfg(not(target_os = "linux"))]
const MADV_COLLAPSE: i32 = 0;
#[cfg(not(target_os = "linux"))]
const MADV_POPULATE_WRITE: i32 = 0;

/// `madvise(start, end - start, advice)` on whole pages of the output's fresh buffers
/// (and the allocator's bookkeeping between them); errors ignored, it is a hint.
fn madvise(start: usize, end: usize, advice: i32) {
    #[cfg(target_os = "linux")]
    // SAFETY: the advice only changes how the kernel backs whole pages of this range,
    // our own allocations and the allocator's bookkeeping between them, which keep
    // their contents; it reads and writes no memory of ours.
    unsafe {
        libc::madvise(start as *mut libc::c_void, end - start, advice);
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (start, end, advice);
}

/// Patches per parallel job when dicing (each job writes one contiguous output range).
const DICE_CHUNK: usize = 64;

/// Tessellates every non-hole face of `surface`.
pub fn tessellate(surface: &dyn LimitSurface, opts: &TessOptions) -> Result<Tessellation> {
    let start = Instant::now();
    opts.validate()?;
    let tessellator = Tessellator::new(surface)?;
    let mut mesh = TriMesh::default();
    let stats = tessellate_skeleton(surface, &tessellator.skeleton, opts, &mut mesh, start)?;
    Ok(Tessellation { mesh, stats })
}

/// A surface with its tessellation skeleton (shared points, edge curves and patches:
/// topology only), for tessellating it again and again (a new camera, another frame)
/// without building the skeleton each time.
pub struct Tessellator<'a> {
    surface: &'a dyn LimitSurface,
    skeleton: Skeleton,
}

impl<'a> Tessellator<'a> {
    pub fn new(surface: &'a dyn LimitSurface) -> Result<Tessellator<'a>> {
        let skeleton = edges::build(surface)?;
        Ok(Tessellator { surface, skeleton })
    }

    /// [`tessellate`] into `mesh`, replacing its geometry (the material stays) and
    /// reusing its buffers where they are large enough: the output is then written into
    /// pages that are already there instead of fresh ones (≈2 µs to fault in per 4 KB
    /// page on a virtual machine, BENCHMARKS.md). The same bits as [`tessellate`]. On
    /// an error `mesh` is left alone.
    pub fn tessellate_into(&self, opts: &TessOptions, mesh: &mut TriMesh) -> Result<TessStats> {
        let start = Instant::now();
        opts.validate()?;
        tessellate_skeleton(self.surface, &self.skeleton, opts, mesh, start)
    }
}

/// The tessellation of `surface` over its `skeleton` into `mesh` (see
/// [`Tessellator::tessellate_into`]); `elapsed` counts from `start`.
fn tessellate_skeleton(
    surface: &dyn LimitSurface,
    skeleton: &Skeleton,
    opts: &TessOptions,
    mesh: &mut TriMesh,
    start: Instant,
) -> Result<TessStats> {
    // 1. Rates: each curve from its canonical incidence (so both sides agree), each
    //    patch interior from its mid-lines; one batch of evaluations per patch, which
    //    also samples the patch's corners (and split-edge midpoints).
    let point_slots = skeleton.point_starts();
    let slots = *point_slots.last().expect("starts end with the total");
    //    The patch that owns a curve also evaluates and clusters its points.
    let measured: Vec<ChunkRates> = skeleton
        .patches
        .par_chunks(MEASURE_CHUNK)
        .map_init(EvalScratch::default, |scratch, patches| {
            let n = patches.len();
            // Curve points: about two owned curves per patch, two incidences each, at
            // most `max_rate` − 1 points (reserved up to 8: no regrowth and copying at
            // the usual rates, no large reserve for a high cap).
            let owned = 2 * n + n / 4;
            let curve_points = owned * (opts.max_rate() as usize - 1).min(8);
            let mut out = ChunkRates {
                inner: Vec::with_capacity(n),
                owned: Vec::with_capacity(owned),
                bends: Vec::with_capacity(owned),
                corner_sines: Vec::with_capacity(n),
                points: Vec::with_capacity(4 * n),
                curve_points: CurvePoints {
                    first_curve: 0,
                    curves: 0,
                    copies: Vec::with_capacity(curve_points),
                    starts: Vec::with_capacity(owned),
                    index: Vec::with_capacity(2 * curve_points),
                },
            };
            for patch in patches {
                let points = point_slots;
                measure_patch(surface, skeleton, points, patch, opts, scratch, &mut out);
            }
            out
        })
        .collect();
    // Gathered in order (the same for any thread count); the rates and the point
    // samples at once.
    let (point_samples, rates) = rayon::join(
        || {
            let mut point_samples = vec![(Vec3::ZERO, Vec3::ZERO); slots as usize];
            for m in &measured {
                for &(at, position, normal) in &m.points {
                    point_samples[at as usize] = (position, normal);
                }
            }
            point_samples
        },
        || {
            let mut rates = vec![1u32; skeleton.curve_count()];
            let mut bends = vec![0.0f32; skeleton.curve_count()];
            let mut inner_rates = Vec::with_capacity(skeleton.patches.len());
            let mut corner_sines = Vec::with_capacity(skeleton.patches.len());
            for m in &measured {
                inner_rates.extend_from_slice(&m.inner);
                corner_sines.extend_from_slice(&m.corner_sines);
                for (&(curve, rate), &bend) in m.owned.iter().zip(&m.bends) {
                    rates[curve as usize] = rate;
                    bends[curve as usize] = bend;
                }
            }
            (rates, bends, inner_rates, corner_sines)
        },
    );
    let (mut rates, bends, mut inner_rates, corner_sines) = rates;
    // A pinched mid-line is a grid line of its patch (an even inner rate across it).
    for &(p, lines) in &skeleton.pinches {
        let inner = &mut inner_rates[p as usize];
        if lines[0] {
            inner.0 = even_rate(inner.0, opts.max_rate());
        }
        if lines[1] {
            inner.1 = even_rate(inner.1, opts.max_rate());
        }
    }
    loop {
        keep_rings_unfolded(
            skeleton,
            |r| point_samples[(point_slots[r.point as usize] + r.slot) as usize].0,
            &inner_rates,
            &corner_sines,
            &bends,
            opts.max_rate(),
            &mut rates,
        );
        // Raising a rate refines the rows beside other edges: until neither changes.
        if !pinched_edges_even(skeleton, opts.max_rate(), &mut rates) {
            break;
        }
    }
    // Curves raised since they were clustered are clustered again, chunk by chunk.
    let curve_points: Vec<CurvePoints> = measured
        .into_par_iter()
        .zip(skeleton.patches.par_chunks(MEASURE_CHUNK))
        .map_init(EvalScratch::default, |scratch, (m, patches)| {
            let raised = m.owned.iter().any(|&(c, r)| rates[c as usize] != r);
            match raised {
                false => m.curve_points,
                true => recluster_curve_points(surface, skeleton, patches, &rates, scratch),
            }
        })
        .collect();
    // Bound the output before anything large is allocated: vertex indices (and the
    // interior flag bit) must fit in 31 bits.
    let bound = vertex_bound(&skeleton.patches, &inner_rates, &rates);
    if bound >= INTERIOR as u64 {
        return Err(crate::Error::Usage(format!(
            "tessellation would have about {bound} vertices (limit 2^31): lower max_level \
             or raise the dicing rate"
        )));
    }

    // 2. Shared vertices: each point clustered from its patches' samples, curve points
    //    already clustered in step 1; other faces index them (or, on a crease, copy
    //    their position bits).
    // 3. Exact output sizes per patch, so every patch writes its own range of
    //    pre-sized buffers: shared vertices first, then each patch's interior, in face
    //    order (the same layout for any thread count). Independent of step 2, so beside
    //    it: its sequential concatenations then overlap the sizes.
    let (mut shared, sizes) = rayon::join(
        || SharedVertices::assemble(skeleton, &rates, &point_samples, curve_points),
        || patch_sizes(&skeleton.patches, &inner_rates, &rates),
    );
    drop(point_samples);
    let shared_count = shared.count() as usize;
    let vertex_total = shared_count + sizes.iter().map(|s| s.0).sum::<usize>();
    let triangle_total: usize = sizes.iter().map(|s| s.1).sum();
    // Written in parallel, so the first touches (page faults) of a fresh output are
    // shared among the threads too.
    let mut positions = std::mem::take(&mut mesh.positions);
    let mut normals = mesh.normals.take().unwrap_or_default();
    let mut params = mesh.params.take().unwrap_or_default();
    let mut triangles = std::mem::take(&mut mesh.triangles);
    let crease_duplicates = shared.crease_duplicates();
    let first_patch_vertex = shared.count();
    {
        let mut fresh = FreshBuffers::default();
        let positions = spare(&mut positions, vertex_total, &mut fresh);
        let normals = spare(&mut normals, vertex_total, &mut fresh);
        let params = spare(&mut params, vertex_total, &mut fresh);
        let triangles = spare(&mut triangles, triangle_total, &mut fresh);
        fresh.advise_huge_pages();
        shared.write(positions, normals, params);
        // The output holds them now; patches only need their indices.
        shared.pieces = Vec::new();
        let (shared_positions, patch_positions) = positions.split_at_mut(shared_count);
        // SAFETY: `shared.write` wrote each of the first `shared_count` elements (it
        // asserts that its pieces hold exactly that many).
        let shared_positions: &[Vec3] = unsafe { shared_positions.assume_init_ref() };

        // 4. Patches, in parallel chunks, each writing its own output range.
        let mut rest = PatchOut {
            positions: patch_positions,
            normals: &mut normals[shared_count..],
            params: &mut params[shared_count..],
            triangles,
            first_vertex: first_patch_vertex,
        };
        let mut jobs = Vec::with_capacity(skeleton.patches.len().div_ceil(DICE_CHUNK));
        for first in (0..skeleton.patches.len()).step_by(DICE_CHUNK) {
            let range = first..(first + DICE_CHUNK).min(skeleton.patches.len());
            let (nv, nt) = sizes[range.clone()]
                .iter()
                .fold((0, 0), |(v, t), s| (v + s.0, t + s.1));
            let out;
            (out, rest) = rest.split(nv, nt);
            jobs.push((range, out));
        }
        assert!(
            rest.positions.is_empty() && rest.triangles.is_empty(),
            "the jobs cover the output"
        );
        jobs.into_par_iter()
            .for_each_init(DiceScratch::default, |scratch, (range, mut rest)| {
                for p in range {
                    let (nv, nt) = sizes[p];
                    let out;
                    (out, rest) = rest.split(nv, nt);
                    dice_patch(
                        surface,
                        &skeleton.patches[p],
                        inner_rates[p],
                        &rates,
                        &shared,
                        shared_positions,
                        scratch,
                        out,
                    );
                }
                assert!(rest.positions.is_empty() && rest.triangles.is_empty());
            });
    }
    // SAFETY: every element below these lengths was written: the shared vertices by
    // `shared.write`, the rest by the dicing jobs, which cover the output exactly
    // (asserted above and in each job), each patch writing all of its range
    // (`dice_patch` asserts that). A panic in any of them
    // unwinds before this point, leaving the vectors empty.
    unsafe {
        positions.set_len(vertex_total);
        normals.set_len(vertex_total);
        params.set_len(vertex_total);
        triangles.set_len(triangle_total);
    }
    // A pinched mid-line maps to one point: the triangles beside it with two corners
    // there (the same position bits) have no area, and are left out.
    if !skeleton.pinches.is_empty() {
        let at = |k: u32| positions[k as usize].to_array().map(f32::to_bits);
        triangles.retain(|t| at(t[0]) != at(t[1]) && at(t[1]) != at(t[2]) && at(t[2]) != at(t[0]));
    }

    let stats = TessStats {
        triangles: triangles.len(),
        vertices: positions.len(),
        crease_duplicates,
        patches: skeleton.patches.len(),
        edge_curves: skeleton.curve_count(),
        max_edge_rate: rates.iter().copied().max().unwrap_or(0),
        elapsed: start.elapsed(),
    };
    mesh.positions = positions;
    mesh.normals = Some(normals);
    mesh.params = Some(params);
    mesh.triangles = triangles;
    Ok(stats)
}
