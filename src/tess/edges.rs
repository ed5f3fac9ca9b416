//! The shared skeleton of a tessellation: the points and curves that more than one
//! patch touches, each with one canonical owner and a canonical direction.
//!
//! * A **shared point** is a base vertex, the midpoint of a base edge that a split
//!   n-gon cuts in two, or the centre of a split n-gon.
//! * An **edge curve** is an unoriented base edge (key: its (min, max) vertex ids,
//!   running min → max), a half of a split base edge (key: (end vertex, other vertex),
//!   running end → midpoint), or an n-gon spoke (key: (face, i), running from the
//!   midpoint of edge i to the centre).
//! * A **patch** is one quad or triangle domain: a whole quad/triangle face or one
//!   sub-face of a split n-gon.
//!
//! Every patch that touches a point or curve is recorded as an *incidence* with its own
//! parameters; the first incidence (lowest face, then sub-face) is the canonical one
//! that positions are evaluated from, so every patch indexes the same points.

use std::collections::HashMap;
use std::mem::MaybeUninit;
use std::ops::Range;
use std::sync::Mutex;

use rayon::prelude::*;

use super::{Domain, LimitSurface};
use crate::{Error, Result};

/// Deterministic hashing (no per-process random seed) with the Fx hash: the keys are a
/// few small integers, where SipHash was 17% of tessellation time (BENCHMARKS.md).
pub type DetHashMap<K, V> = HashMap<K, V, rustc_hash::FxBuildHasher>;
pub type DetHashSet<K> = std::collections::HashSet<K, rustc_hash::FxBuildHasher>;

/// A patch: a whole face, or one sub-face of a split n-gon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatchRef {
    pub face: u32,
    pub subface: Option<u32>,
}

/// A shared point as seen from one patch: its (u, v) there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointIncidence {
    pub patch: PatchRef,
    pub uv: [f32; 2],
}

/// A curve seen from one patch: canonical parameter t ∈ [0,1] maps to lerp(uv0, uv1, t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveIncidence {
    pub patch: PatchRef,
    pub uv0: [f32; 2],
    pub uv1: [f32; 2],
}

impl CurveIncidence {
    pub fn uv_at(&self, t: f32) -> [f32; 2] {
        [
            lerp(self.uv0[0], self.uv1[0], t),
            lerp(self.uv0[1], self.uv1[1], t),
        ]
    }
}

pub fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// One edge curve as a piece of a patch edge.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Piece {
    pub curve: u32,
    /// Which incidence of the curve is this patch's.
    pub slot: u32,
    /// The patch edge runs against the curve's canonical direction.
    pub reversed: bool,
}

/// A reference to a shared point from one patch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointRef {
    pub point: u32,
    pub slot: u32,
}

/// Patch edge k runs from corner k to corner k+1: one curve, or two halves meeting at
/// the split midpoint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PatchEdge {
    pieces: [Piece; 2],
    piece_count: u8,
    pub midpoint: Option<PointRef>,
}

impl PatchEdge {
    fn single(piece: Piece) -> PatchEdge {
        PatchEdge {
            pieces: [piece, Piece::default()],
            piece_count: 1,
            midpoint: None,
        }
    }

    fn split(first: Piece, second: Piece, midpoint: PointRef) -> PatchEdge {
        PatchEdge {
            pieces: [first, second],
            piece_count: 2,
            midpoint: Some(midpoint),
        }
    }

    /// One curve, or the two halves (corner k side first).
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces[..self.piece_count as usize]
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PatchKind {
    Quad,
    Triangle,
}

/// Fixed-size arrays (3 or 4 used): a skeleton of a large cage is built without an
/// allocation per patch.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    pub at: PatchRef,
    pub kind: PatchKind,
    corners: [PointRef; 4],
    edges: [PatchEdge; 4],
}

impl Patch {
    pub fn corners(&self) -> &[PointRef] {
        &self.corners[..self.kind.corner_uvs().len()]
    }

    /// Edge k runs from corner k to corner k+1.
    pub fn edges(&self) -> &[PatchEdge] {
        &self.edges[..self.kind.corner_uvs().len()]
    }
}

impl PatchKind {
    /// Domain corners in the Bfr convention.
    pub fn corner_uvs(self) -> &'static [[f32; 2]] {
        match self {
            PatchKind::Quad => &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            PatchKind::Triangle => &[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        }
    }
}

/// Points and curves with their incidences in flat arrays (point p's are
/// `point_incidences[point_start[p]..point_start[p + 1]]`, in slot order), so a skeleton
/// costs a handful of allocations, not one per point and curve.
#[derive(Debug, PartialEq)]
pub struct Skeleton {
    point_start: Vec<u32>,
    point_incidences: Vec<PointIncidence>,
    curve_start: Vec<u32>,
    curve_incidences: Vec<CurveIncidence>,
    /// Per curve: the surface's limit normal is continuous across it
    /// ([`LimitSurface::normal_continuous_across`]), so its points need one normal.
    pub curve_smooth: Vec<bool>,
    pub patches: Vec<Patch>,
    /// The quad patches whose limit pinches a mid-line to one point
    /// ([`LimitSurface::pinched_mid_lines`]): (patch, [u = ½, v = ½]).
    pub pinches: Vec<(u32, [bool; 2])>,
}

impl Skeleton {
    pub fn point_count(&self) -> usize {
        self.point_start.len() - 1
    }

    pub fn curve_count(&self) -> usize {
        self.curve_start.len() - 1
    }

    /// Point p's incidences, canonical first.
    pub fn point(&self, p: u32) -> &[PointIncidence] {
        let p = p as usize;
        &self.point_incidences[self.point_start[p] as usize..self.point_start[p + 1] as usize]
    }

    /// Curve c's incidences, canonical first.
    pub fn curve(&self, c: u32) -> &[CurveIncidence] {
        let c = c as usize;
        &self.curve_incidences[self.curve_start[c] as usize..self.curve_start[c + 1] as usize]
    }

    /// Where each point's incidences start in one flat array of all of them (and their
    /// total at the end): the numbering of per-incidence data.
    pub fn point_starts(&self) -> &[u32] {
        &self.point_start
    }
}

/// Incidences per owner (point or curve) while the skeleton is built: an incidence's
/// slot is its owner's count so far. The incidences themselves are filled in from the
/// finished patches ([`incidences`]), so building stores nothing per incidence twice.
#[derive(Default)]
struct Counts {
    counts: Vec<u32>,
}

impl Counts {
    /// Counts an incidence of `owner` (a new one when it equals the owner count); its slot.
    #[inline(always)]
    fn push(&mut self, owner: u32) -> u32 {
        if owner as usize == self.counts.len() {
            self.counts.push(0);
        }
        let slot = self.counts[owner as usize];
        self.counts[owner as usize] += 1;
        slot
    }

    fn owners(&self) -> u32 {
        self.counts.len() as u32
    }

    /// Where each owner's incidences start, and their total at the end.
    fn starts(&self) -> Vec<u32> {
        let mut start = Vec::with_capacity(self.counts.len() + 1);
        let mut next = 0u32;
        for &c in &self.counts {
            start.push(next);
            next += c;
        }
        start.push(next);
        start
    }
}

/// Every patch's incidences at their (owner, slot) in flat arrays (`points` and
/// `curves`, of [`incidence_totals`]' sizes): corner k at `corner_uvs[k]`, a split
/// midpoint halfway along its edge, and each piece of edge k (corner k to k+1, halves
/// meeting at the midpoint) from its canonical start to end. Points and curves are
/// filled at once (on two threads where there are; each slot is written by its one
/// patch, the same for any thread count).
fn incidences(
    patches: &[Patch],
    point_start: &[u32],
    curve_start: &[u32],
    (mut points, mut curves): (Vec<PointIncidence>, Vec<CurveIncidence>),
) -> (Vec<PointIncidence>, Vec<CurveIncidence>) {
    assert_eq!(
        points.len(),
        total(point_start),
        "incidence_totals disagrees"
    );
    assert_eq!(
        curves.len(),
        total(curve_start),
        "incidence_totals disagrees"
    );
    rayon::join(
        || point_incidences(patches, point_start, &mut points),
        || curve_incidences(patches, curve_start, &mut curves),
    );
    (points, curves)
}

const NOWHERE: PatchRef = PatchRef {
    face: 0,
    subface: None,
};

fn total(start: &[u32]) -> usize {
    *start.last().expect("starts end with the total") as usize
}

/// The arrays of [`incidences`], allocated and written once (so their pages are faulted
/// in), sized from the faces alone: another thread makes them while the skeleton is
/// built. Per non-hole face: a quad or triangle has a point incidence per corner and
/// split midpoint and a curve incidence per edge and extra half; a split n-gon has 4 of
/// each per sub-face.
fn incidence_totals(
    surface: &dyn LimitSurface,
    split_edges: &DetHashSet<(u32, u32)>,
) -> (Vec<PointIncidence>, Vec<CurveIncidence>) {
    let (mut points, mut curves) = (0usize, 0usize);
    for f in 0..surface.face_count() {
        if surface.is_hole(f) {
            continue;
        }
        let verts = surface.face_vertices(f);
        let n = verts.len();
        let each = match surface.domain(f) {
            Domain::SplitNgon(_) => 4 * n,
            Domain::Quad | Domain::Triangle if split_edges.is_empty() => n,
            Domain::Quad | Domain::Triangle => {
                let split = (0..n)
                    .filter(|&i| split_edges.contains(&edge_key(verts[i], verts[(i + 1) % n])))
                    .count();
                n + split
            }
        };
        points += each;
        curves += each;
    }
    let point = PointIncidence {
        patch: NOWHERE,
        uv: [0.0; 2],
    };
    let curve = CurveIncidence {
        patch: NOWHERE,
        uv0: [0.0; 2],
        uv1: [0.0; 2],
    };
    (vec![point; points], vec![curve; curves])
}

/// The point incidences of [`incidences`].
fn point_incidences(patches: &[Patch], point_start: &[u32], points: &mut [PointIncidence]) {
    for patch in patches {
        let at = patch.at;
        let mut point = |r: PointRef, uv: [f32; 2]| {
            points[(point_start[r.point as usize] + r.slot) as usize] =
                PointIncidence { patch: at, uv };
        };
        let uvs = patch.kind.corner_uvs();
        let n = uvs.len();
        for (k, &r) in patch.corners().iter().enumerate() {
            point(r, uvs[k]);
        }
        for (k, edge) in patch.edges().iter().enumerate() {
            if let Some(m) = edge.midpoint {
                point(m, mid(uvs[k], uvs[(k + 1) % n]));
            }
        }
    }
}

/// The curve incidences of [`incidences`].
fn curve_incidences(patches: &[Patch], curve_start: &[u32], curves: &mut [CurveIncidence]) {
    for patch in patches {
        let at = patch.at;
        let uvs = patch.kind.corner_uvs();
        let n = uvs.len();
        let mut curve = |p: &Piece, start: [f32; 2], end: [f32; 2]| {
            let (uv0, uv1) = if p.reversed {
                (end, start)
            } else {
                (start, end)
            };
            curves[(curve_start[p.curve as usize] + p.slot) as usize] = CurveIncidence {
                patch: at,
                uv0,
                uv1,
            };
        };
        for (k, edge) in patch.edges().iter().enumerate() {
            let (ua, ub) = (uvs[k], uvs[(k + 1) % n]);
            match edge.pieces() {
                [first, second] => {
                    let um = mid(ua, ub);
                    curve(first, ua, um);
                    curve(second, um, ub);
                }
                [single] => curve(single, ua, ub),
                _ => unreachable!("an edge is one curve or two halves around a midpoint"),
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum PointKey {
    Vertex(u32),
    Midpoint(u32, u32),
    Centre(u32),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum CurveKey {
    /// (min, max) vertex ids, running min → max.
    Full(u32, u32),
    /// (end, other): the half of base edge {end, other} at `end`, running end → midpoint.
    Half(u32, u32),
    /// (face, i): midpoint of edge i → centre.
    Spoke(u32, u32),
}

fn edge_key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

pub fn mid(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
}

/// Numbers the points and curves of a run of faces in first-occurrence order and counts
/// their incidences (an incidence's slot is its owner's count so far).
#[derive(Default)]
struct Builder {
    /// Point id of each base vertex (by vertex id; u32::MAX: none yet), other points by key.
    vertex_points: Vec<u32>,
    point_ids: DetHashMap<PointKey, u32>,
    /// Base-edge curves (whole or half) filed under one end vertex, a linked list per
    /// vertex through `edge_curves` (other end, half?, curve id, next): no hashing for
    /// the bulk of the curves. Spokes by key.
    vertex_curves: Vec<u32>,
    edge_curves: Vec<(u32, bool, u32, u32)>,
    curve_ids: DetHashMap<CurveKey, u32>,
    points: Counts,
    curves: Counts,
    curve_smooth: Vec<bool>,
    /// Every point's and curve's key by id, kept (`keeps_keys`) only by the later run of
    /// a split build, whose keys [`Builder::append`] looks up in the earlier run.
    keeps_keys: bool,
    point_keys: Vec<PointKey>,
    curve_keys: Vec<CurveKey>,
}

impl Builder {
    /// A builder with room for `faces` faces of a closed quad mesh (V ≈ F, E ≈ 2F): no
    /// rehashing or regrowing while building.
    fn for_faces(faces: usize, keeps_keys: bool) -> Builder {
        let mut b = Builder {
            keeps_keys,
            ..Builder::default()
        };
        b.point_ids.reserve(faces / 4);
        b.edge_curves.reserve(2 * faces + faces / 4);
        b.points.counts.reserve(faces + faces / 4);
        b.curves.counts.reserve(2 * faces + faces / 4);
        b.curve_smooth.reserve(2 * faces + faces / 4);
        if keeps_keys {
            b.point_keys.reserve(faces + faces / 4);
            b.curve_keys.reserve(2 * faces + faces / 4);
        }
        b
    }

    /// Inlined into [`Builder::add_face`], as `curve`, `curve_id`, `find_curve` and
    /// `Counts::push` are: each call site knows its key's variant, so the matches fold
    /// away, and the keys and pieces stay in registers. As calls (the compiler's choice)
    /// they took 43% of a build's time (1.52 → 0.86 ms on one thread, BENCHMARKS.md).
    #[inline(always)]
    fn point(&mut self, key: PointKey) -> PointRef {
        let next = self.points.owners();
        let id = match key {
            PointKey::Vertex(v) => {
                let v = v as usize;
                if v >= self.vertex_points.len() {
                    self.vertex_points.resize(v + 1, u32::MAX);
                }
                if self.vertex_points[v] == u32::MAX {
                    self.vertex_points[v] = next;
                }
                self.vertex_points[v]
            }
            _ => *self.point_ids.entry(key).or_insert(next),
        };
        if id == next && self.keeps_keys {
            self.point_keys.push(key);
        }
        PointRef {
            point: id,
            slot: self.points.push(id),
        }
    }

    /// The id of the point with this key, if this builder has seen it.
    fn find_point(&self, key: PointKey) -> Option<u32> {
        match key {
            PointKey::Vertex(v) => {
                let id = *self.vertex_points.get(v as usize)?;
                (id != u32::MAX).then_some(id)
            }
            _ => self.point_ids.get(&key).copied(),
        }
    }

    /// `reversed`: the patch edge runs against the curve's canonical direction.
    #[inline(always)]
    fn curve(&mut self, key: CurveKey, reversed: bool, smooth: impl FnOnce() -> bool) -> Piece {
        let id = self.curve_id(key);
        if id as usize == self.curve_smooth.len() {
            self.curve_smooth.push(smooth());
            if self.keeps_keys {
                self.curve_keys.push(key);
            }
        }
        Piece {
            curve: id,
            slot: self.curves.push(id),
            reversed,
        }
    }

    /// The id of the curve with this key, if this builder has seen it.
    #[inline(always)]
    fn find_curve(&self, key: CurveKey) -> Option<u32> {
        let (at, other, half) = match key {
            CurveKey::Full(a, b) => (a as usize, b, false),
            CurveKey::Half(end, other) => (end as usize, other, true),
            CurveKey::Spoke(..) => return self.curve_ids.get(&key).copied(),
        };
        let mut e = *self.vertex_curves.get(at)?;
        while e != u32::MAX {
            let (o, h, id, next_entry) = self.edge_curves[e as usize];
            if o == other && h == half {
                return Some(id);
            }
            e = next_entry;
        }
        None
    }

    /// The id of the curve with this key; the next free id if it is new.
    #[inline(always)]
    fn curve_id(&mut self, key: CurveKey) -> u32 {
        if let Some(id) = self.find_curve(key) {
            return id;
        }
        let next = self.curves.owners();
        let (at, other, half) = match key {
            CurveKey::Full(a, b) => (a as usize, b, false),
            CurveKey::Half(end, other) => (end as usize, other, true),
            CurveKey::Spoke(..) => {
                self.curve_ids.insert(key, next);
                return next;
            }
        };
        if at >= self.vertex_curves.len() {
            self.vertex_curves.resize(at + 1, u32::MAX);
        }
        self.edge_curves
            .push((other, half, next, self.vertex_curves[at]));
        self.vertex_curves[at] = (self.edge_curves.len() - 1) as u32;
        next
    }

    /// The patches of non-hole face `f`, appended to `patches`.
    fn add_face(
        &mut self,
        surface: &dyn LimitSurface,
        split_edges: &DetHashSet<(u32, u32)>,
        f: usize,
        patches: &mut PatchSlots,
    ) {
        let verts = surface.face_vertices(f);
        let n = verts.len();
        let fid = f as u32;
        match surface.domain(f) {
            Domain::Quad | Domain::Triangle => {
                let kind = if n == 4 {
                    PatchKind::Quad
                } else {
                    PatchKind::Triangle
                };
                let at = PatchRef {
                    face: fid,
                    subface: None,
                };
                let mut corners = [PointRef::default(); 4];
                for i in 0..n {
                    corners[i] = self.point(PointKey::Vertex(verts[i]));
                }
                let mut edges = [PatchEdge::default(); 4];
                for (i, edge) in edges.iter_mut().enumerate().take(n) {
                    *edge = {
                        let (va, vb) = (verts[i], verts[(i + 1) % n]);
                        let key = edge_key(va, vb);
                        let smooth = || surface.normal_continuous_across(f, i);
                        if split_edges.contains(&key) {
                            let first = self.curve(CurveKey::Half(va, vb), false, smooth);
                            let second = self.curve(CurveKey::Half(vb, va), true, smooth);
                            let m = self.point(PointKey::Midpoint(key.0, key.1));
                            PatchEdge::split(first, second, m)
                        } else {
                            PatchEdge::single(if va <= vb {
                                self.curve(CurveKey::Full(key.0, key.1), false, smooth)
                            } else {
                                self.curve(CurveKey::Full(key.0, key.1), true, smooth)
                            })
                        }
                    };
                }
                patches.push(Patch {
                    at,
                    kind,
                    corners,
                    edges,
                });
            }
            Domain::SplitNgon(_) => {
                for j in 0..n {
                    let at = PatchRef {
                        face: fid,
                        subface: Some(j as u32),
                    };
                    let prev = (j + n - 1) % n;
                    let (vj, vnext, vprev) = (verts[j], verts[(j + 1) % n], verts[prev]);
                    let key_next = edge_key(vj, vnext);
                    let key_prev = edge_key(vprev, vj);
                    let corners = [
                        self.point(PointKey::Vertex(vj)),
                        self.point(PointKey::Midpoint(key_next.0, key_next.1)),
                        self.point(PointKey::Centre(fid)),
                        self.point(PointKey::Midpoint(key_prev.0, key_prev.1)),
                    ];
                    let single = PatchEdge::single;
                    let smooth = |i: usize| move || surface.normal_continuous_across(f, i);
                    // Spokes lie inside the face: all their incidences are this face's.
                    let inside = || false;
                    let edges = [
                        // vertex j → midpoint of edge j: the half at vj.
                        single(self.curve(CurveKey::Half(vj, vnext), false, smooth(j))),
                        // midpoint of edge j → centre: spoke j.
                        single(self.curve(CurveKey::Spoke(fid, j as u32), false, inside)),
                        // centre → midpoint of edge j−1: spoke j−1 backwards.
                        single(self.curve(CurveKey::Spoke(fid, prev as u32), true, inside)),
                        // midpoint of edge j−1 → vertex j: the half at vj backwards.
                        single(self.curve(CurveKey::Half(vj, vprev), true, smooth(prev))),
                    ];
                    patches.push(Patch {
                        at,
                        kind: PatchKind::Quad,
                        corners,
                        edges,
                    });
                }
            }
        }
    }

    /// The non-hole faces of `faces`, in face order, added to this builder; their
    /// patches written into `patches`, which they fill exactly.
    fn extend(
        &mut self,
        surface: &dyn LimitSurface,
        split_edges: &DetHashSet<(u32, u32)>,
        faces: Range<usize>,
        patches: &mut [MaybeUninit<Patch>],
    ) {
        let mut out = PatchSlots {
            slots: patches,
            written: 0,
        };
        for f in faces {
            if !surface.is_hole(f) {
                self.add_face(surface, split_edges, f, &mut out);
            }
        }
        assert_eq!(out.written, out.slots.len(), "patch count disagrees");
    }

    /// The numbering of two consecutive runs of faces as if they were one: the later
    /// run's (built with `keeps_keys`) points and curves that the earlier run has keep
    /// the earlier ids, their slots after the earlier run's incidences; the others are
    /// numbered after the earlier run's in the later run's own first-occurrence order,
    /// which is their order in one run. So the result is the one-run build's, bit for
    /// bit, once the later run's patches are [`Patch::renumber`]ed with the returned
    /// (id, slot offset) per later point and curve. The merged builder's lookups know
    /// only the earlier run's keys.
    fn append(mut self, later: Builder) -> (Builder, Renumbering) {
        debug_assert!(later.keeps_keys, "the later run keeps its keys");
        let (points, curves) = rayon::join(
            || renumbering(&later.point_keys, |k| self.find_point(k), &self.points),
            || renumbering(&later.curve_keys, |k| self.find_curve(k), &self.curves),
        );
        for (local, &(id, _)) in curves.iter().enumerate() {
            if id as usize == self.curve_smooth.len() {
                self.curve_smooth.push(later.curve_smooth[local]);
            }
        }
        self.points.append(&later.points, &points);
        self.curves.append(&later.curves, &curves);
        (self, Renumbering { points, curves })
    }
}

/// Where a run writes its patches: its range of the skeleton's patch array, in order.
struct PatchSlots<'a> {
    slots: &'a mut [MaybeUninit<Patch>],
    written: usize,
}

impl PatchSlots<'_> {
    fn push(&mut self, patch: Patch) {
        self.slots[self.written].write(patch);
        self.written += 1;
    }
}

/// Per point and per curve of a later run ([`Builder::append`]): its merged id and the
/// offset of its slots.
struct Renumbering {
    points: Vec<(u32, u32)>,
    curves: Vec<(u32, u32)>,
}

/// Per id of a later run ([`Builder::append`]): its id in the merged build (the earlier
/// run's where `find` knows its key, else the next new one) and the earlier run's
/// incidence count of it (0 for a new one), which the later run's slots come after.
fn renumbering<K: Copy>(
    keys: &[K],
    find: impl Fn(K) -> Option<u32>,
    earlier: &Counts,
) -> Vec<(u32, u32)> {
    let mut next = earlier.owners();
    keys.iter()
        .map(|&key| match find(key) {
            Some(id) => (id, earlier.counts[id as usize]),
            None => {
                next += 1;
                (next - 1, 0)
            }
        })
        .collect()
}

impl Counts {
    /// The counts of a later run ([`Builder::append`]) added under their merged ids.
    fn append(&mut self, later: &Counts, ids: &[(u32, u32)]) {
        for (&count, &(id, _)) in later.counts.iter().zip(ids) {
            if id == self.owners() {
                self.counts.push(count);
            } else {
                self.counts[id as usize] += count;
            }
        }
    }
}

impl Patch {
    /// A later run's patch with its merged ids and slots ([`Builder::append`]); the
    /// unused corners and pieces are left as they are, as a one-run build leaves them.
    fn renumber(&mut self, to: &Renumbering) {
        let point = |r: &mut PointRef| {
            let (id, offset) = to.points[r.point as usize];
            *r = PointRef {
                point: id,
                slot: r.slot + offset,
            };
        };
        let n = self.kind.corner_uvs().len();
        self.corners[..n].iter_mut().for_each(point);
        for edge in &mut self.edges[..n] {
            for piece in &mut edge.pieces[..edge.piece_count as usize] {
                let (id, offset) = to.curves[piece.curve as usize];
                piece.curve = id;
                piece.slot += offset;
            }
            if let Some(m) = &mut edge.midpoint {
                point(m);
            }
        }
    }
}

/// Faces from which a build is split into two runs on two threads ([`Builder::append`]);
/// smaller cages, whose skeleton takes well under a millisecond, are built in one.
const SPLIT_MIN_FACES: usize = 2048;

/// Builds the skeleton of all non-hole faces, in face order (deterministic: the same
/// for any thread count).
pub fn build(surface: &dyn LimitSurface) -> Result<Skeleton> {
    let faces = surface.face_count();
    let split = rayon::current_num_threads() > 1 && faces >= SPLIT_MIN_FACES;
    // Built on the pool's threads (as everything else is): the skeleton then comes from
    // a worker's malloc arena, not the calling thread's with the output arrays, which
    // glibc gives back to the system after each call, and with them a skeleton beside
    // them (≈ 470 more 4 KB faults per rate-4 call of the bench when it did).
    rayon::scope(|_| build_split_at(surface, split.then_some(faces / 2), true))
}

/// What the runs need to know of their faces before they start.
struct FaceCensus {
    /// Patches of the non-hole faces (one per quad or triangle, n per split n-gon).
    patches: usize,
    /// Base edges that a split n-gon cuts at its midpoint: its neighbours must cut too.
    split_edges: DetHashSet<(u32, u32)>,
}

/// The [`FaceCensus`] of `faces`, or the first face whose domain does not fit it.
fn face_census(surface: &dyn LimitSurface, faces: Range<usize>) -> Result<FaceCensus> {
    let mut census = FaceCensus {
        patches: 0,
        split_edges: DetHashSet::default(),
    };
    for f in faces {
        let verts = surface.face_vertices(f);
        let n = verts.len();
        let domain = surface.domain(f);
        let ok = match domain {
            Domain::Quad => n == 4,
            Domain::Triangle => n == 3,
            Domain::SplitNgon(k) => k as usize == n && n >= 3,
        };
        if !ok {
            return Err(Error::Internal(format!(
                "face {f}: domain {domain:?} does not fit its {n} vertices"
            )));
        }
        if surface.is_hole(f) {
            continue;
        }
        if let Domain::SplitNgon(_) = domain {
            census.patches += n;
            for i in 0..n {
                census
                    .split_edges
                    .insert(edge_key(verts[i], verts[(i + 1) % n]));
            }
        } else {
            census.patches += 1;
        }
    }
    Ok(census)
}

/// [`build`], in two halves split before face `split_at` when it is given; the first
/// run goes on through the second half when no other thread has started it if
/// `may_continue` (false in tests, so the two runs are merged).
fn build_split_at(
    surface: &dyn LimitSurface,
    split_at: Option<usize>,
    may_continue: bool,
) -> Result<Skeleton> {
    let faces = surface.face_count();
    let split_at = split_at.unwrap_or(faces);
    // The faces are checked and counted in the runs' halves, on two threads where the
    // build is split; an error is the first face's in face order.
    let (earlier, later) = rayon::join(
        || face_census(surface, 0..split_at),
        || face_census(surface, split_at..faces),
    );
    let (earlier, later) = (earlier?, later?);
    let patches_before = earlier.patches;
    let patch_total = earlier.patches + later.patches;
    let mut split_edges = earlier.split_edges;
    split_edges.extend(later.split_edges);

    // Each run writes its patches straight into its range of the one array (no copy);
    // the incidence arrays are made (their pages faulted in) by another thread while
    // this one builds.
    let split_edges = &split_edges;
    let mut b = Builder::for_faces(faces, false);
    let mut patches = Vec::with_capacity(patch_total);
    let (earlier, later) = patches.spare_capacity_mut()[..patch_total].split_at_mut(patches_before);
    // The later half goes to whichever thread comes to it first: another one (then it
    // is built apart and merged), or this one once it has built the earlier half
    // (then it simply goes on, as in one run, with nothing to merge).
    let later = Mutex::new(Some(later));
    // The later half and the incidence arrays are the job another thread can take, the
    // later half first: taken the other way round (as a join of the halves inside a
    // join with the arrays is), the other thread begins with the arrays and starts
    // the later half ≈ 0.15 ms late.
    let (b, (later, arrays)) = rayon::join(
        || {
            b.extend(surface, split_edges, 0..split_at, earlier);
            let unclaimed = match may_continue {
                true => later.lock().expect("not poisoned").take(),
                false => None,
            };
            if let Some(slots) = unclaimed {
                b.extend(surface, split_edges, split_at..faces, slots);
            }
            b
        },
        || {
            rayon::join(
                || {
                    if split_at == faces {
                        return None;
                    }
                    let slots = later.lock().expect("not poisoned").take()?;
                    let mut b = Builder::for_faces(faces - split_at, true);
                    b.extend(surface, split_edges, split_at..faces, slots);
                    Some(b)
                },
                || incidence_totals(surface, split_edges),
            )
        },
    );
    let (b, renumbering) = match later {
        Some(later) => {
            let (b, renumbering) = b.append(later);
            (b, Some(renumbering))
        }
        None => (b, None),
    };
    // SAFETY: the first `patch_total` slots are initialised: each half was built by one
    // of the two runs, which fill their ranges (asserted in `Builder::extend`), and the
    // two ranges cover them.
    unsafe { patches.set_len(patch_total) };
    if let Some(to) = renumbering {
        patches[patches_before..]
            .par_iter_mut()
            .with_min_len(256)
            .for_each(|p| p.renumber(&to));
    }
    let (point_start, curve_start) = (b.points.starts(), b.curves.starts());
    let (point_incidences, curve_incidences) =
        incidences(&patches, &point_start, &curve_start, arrays);
    // Asked only of a surface that may have such a face: no work for any other. One
    // patch per job: a face's answer may build its evaluation cover (which its
    // evaluation needs anyway), as expensive as evaluating it.
    let pinches = if surface.has_pinched_faces() {
        patches
            .par_iter()
            .enumerate()
            .filter(|(_, p)| p.kind == PatchKind::Quad && p.at.subface.is_none())
            .map(|(i, p)| (i as u32, surface.pinched_mid_lines(p.at.face as usize)))
            .filter(|(_, lines)| lines.contains(&true))
            .collect()
    } else {
        Vec::new()
    };
    Ok(Skeleton {
        point_start,
        point_incidences,
        curve_start,
        curve_incidences,
        curve_smooth: b.curve_smooth,
        patches,
        pinches,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Cage;
    use crate::subdiv::{Options, Scheme, SubdivSurface};
    use crate::tess::test_surfaces::{BilinearSurface, PolygonCage, SphereSurface};

    /// Surfaces with quads, triangles, split n-gons, holes, boundaries, creases and a
    /// repeated vertex id: the test cages, and Catmull-Clark and Loop over every cage of
    /// scenes/cages/ where they build.
    fn surfaces() -> Vec<(String, Box<dyn LimitSurface>)> {
        let mut out: Vec<(String, Box<dyn LimitSurface>)> = Vec::new();
        let repeated = PolygonCage::new(
            vec![glam::Vec3::ZERO; 5],
            vec![vec![0, 1, 2, 3], vec![1, 4, 4, 2]],
        );
        for (name, cage) in [
            ("cube", PolygonCage::cube()),
            ("capped prism", PolygonCage::capped_prism()),
            (
                "capped prism, hole",
                PolygonCage::capped_prism().with_hole(0),
            ),
            ("pentagonal prism", PolygonCage::pentagonal_prism()),
            ("planar mixed", PolygonCage::planar_mixed(0.3)),
            (
                "planar mixed, hole",
                PolygonCage::planar_mixed(0.3).with_hole(6),
            ),
            ("repeated vertex", repeated),
        ] {
            let sphere = SphereSurface {
                cage: cage.clone(),
                radius: 1.0,
            };
            out.push((format!("sphere {name}"), Box::new(sphere)));
            out.push((
                format!("bilinear {name}"),
                Box::new(BilinearSurface { cage }),
            ));
        }
        let paths = crate::mesh::corpus_cage_paths();
        for path in paths {
            for scheme in [Scheme::CatmullClark, Scheme::Loop] {
                let (cage, tags) = Cage::from_obj(&path).unwrap();
                if let Ok(surface) = SubdivSurface::new(cage, &tags, Options::new(scheme)) {
                    out.push((format!("{} {scheme:?}", path.display()), Box::new(surface)));
                }
            }
        }
        out
    }

    #[test]
    fn a_build_split_anywhere_equals_one_run() {
        let surfaces = surfaces();
        assert!(surfaces.len() >= 40, "{} surfaces", surfaces.len());
        let mut splits = 0;
        for (name, surface) in &surfaces {
            let one_run = build_split_at(surface.as_ref(), None, true).unwrap();
            // Every split point of the small cages, 17 spread over the larger ones.
            let faces = surface.face_count();
            let step = faces.div_ceil(16).max(1);
            for at in (0..=faces).step_by(step).chain([faces]) {
                for may_continue in [false, true] {
                    let split = build_split_at(surface.as_ref(), Some(at), may_continue);
                    assert!(split.unwrap() == one_run, "{name}: split before face {at}");
                }
                splits += 1;
            }
        }
        assert!(splits > 500, "{splits} splits");
    }
}
