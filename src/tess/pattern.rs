//! Per-patch tessellation patterns (in the spirit of OpenSubdiv `Bfr::Tessellation`):
//! a regular interior at the patch's inner rate, and an outer ring stitched to whatever
//! points each edge already has, so unequal edge rates never leave a T-junction.
//!
//! Everything here works in the patch's (u, v) domain. Each region that gets
//! triangulated (a ring strip between an outer edge and the parallel inner side, or
//! the whole patch when one inner rate is 1) is convex and all its vertices lie on its
//! boundary, so any zipper between its two sides is a valid triangulation.

use super::edges::PatchKind;

/// A vertex of a patch: bit 31 set = interior vertex (local index), else a shared
/// (global) vertex index.
pub type VRef = u32;
pub const INTERIOR: u32 = 1 << 31;

#[derive(Clone, Copy, Debug)]
pub struct BoundaryPoint {
    pub vertex: VRef,
    pub uv: [f32; 2],
}

/// Interior vertices to evaluate, the outer ring's triangles, the regular interior's
/// triangles (triangle domains) and cells (quad domains), all counter-clockwise in
/// (u, v). Quad cells are left whole so the caller can split each along its shorter
/// diagonal once the corners are evaluated, and ring triangles may be flipped (see
/// [`flip_long_edges`]): on sheared cells (the acute centre corner of an n-gon
/// sub-face) the longer diagonal deviates most from the surface. Reused from patch to
/// patch ([`triangulate_into`]), so a tessellation allocates per thread, not per patch.
#[derive(Default, Debug)]
pub struct PatchPattern {
    pub interior_uvs: Vec<[f32; 2]>,
    pub triangles: Vec<[VRef; 3]>,
    pub grid_triangles: Vec<[VRef; 3]>,
    pub quads: Vec<[VRef; 4]>,
    /// Per ring triangle, its edge (0 or 1) shared with the next ring triangle; edge 2
    /// is shared with the previous one (see [`stitch`]).
    pub ring_next: Vec<u8>,
    pub ring: Ring,
    /// Scratch: the inner side being stitched.
    side: Vec<BoundaryPoint>,
    /// What the pattern was made from (see [`PatternInput`]).
    input: PatternInput,
    /// The ring's links as zipped, for [`flip_ring_edges`]; made on its first call.
    links: RingLinks,
}

/// The arguments of [`triangulate_into`] a pattern was made from, its edges' points in
/// one array: a pattern is a pure function of them, and at uniform rates neighbouring
/// patches ask for the same one, so it is made again only when they change.
#[derive(Default, Debug)]
struct PatternInput {
    /// None: not made (or cleared).
    kind: Option<PatchKind>,
    inner: (u32, u32),
    edge_ends: [usize; 4],
    points: Vec<BoundaryPoint>,
}

impl PatternInput {
    /// The same arguments, compared bit for bit.
    fn is(&self, kind: PatchKind, edges: &[&[BoundaryPoint]], inner: (u32, u32)) -> bool {
        let bits = |p: &BoundaryPoint| (p.vertex, p.uv[0].to_bits(), p.uv[1].to_bits());
        let mut at = 0;
        self.kind == Some(kind)
            && self.inner == inner
            && edges.len() <= 4
            && edges.iter().zip(&self.edge_ends).all(|(e, &end)| {
                let start = at;
                at = end;
                end - start == e.len()
                    && e.iter()
                        .zip(&self.points[start..end])
                        .all(|(p, q)| bits(p) == bits(q))
            })
            && at == self.points.len()
    }

    fn set(&mut self, kind: PatchKind, edges: &[&[BoundaryPoint]], inner: (u32, u32)) {
        self.points.clear();
        for (end, e) in self.edge_ends.iter_mut().zip(edges) {
            self.points.extend_from_slice(e);
            *end = self.points.len();
        }
        (self.kind, self.inner) = ((edges.len() <= 4).then_some(kind), inner);
    }
}

/// How the ring triangles of a pattern neighbour each other.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ring {
    /// Each shares an edge with the next, the last with the first, and no other edge
    /// with a ring triangle (the zipped strips around a grid of at least 2 × 2 points,
    /// or a fan around one centre).
    Closed,
    /// The same without the last–first link (one strip between two opposite edges).
    Open,
    /// Anything else (an inner grid one point wide, whose strips meet across it).
    #[default]
    General,
}

impl PatchPattern {
    fn clear(&mut self) {
        self.input.kind = None;
        self.interior_uvs.clear();
        self.triangles.clear();
        self.grid_triangles.clear();
        self.quads.clear();
        self.ring_next.clear();
        self.ring = Ring::General;
        self.side.clear();
        self.links.made = false;
    }
}

/// Triangulates one patch. `edges[k]` runs from corner k to corner k+1 and includes
/// both corners (so `edges[k].len() - 1` is its rate). `inner` is the inner rate per
/// parametric direction for quads (u, v), or (n, n) for triangles; it should be at
/// least the rates of the edges along that direction (it is raised to them here).
pub fn triangulate(kind: PatchKind, edges: &[&[BoundaryPoint]], inner: (u32, u32)) -> PatchPattern {
    let mut out = PatchPattern::default();
    triangulate_into(kind, edges, inner, &mut out);
    out
}

/// [`triangulate`] into a pattern whose buffers are reused; nothing to do when it was
/// made from the same arguments last time.
pub fn triangulate_into(
    kind: PatchKind,
    edges: &[&[BoundaryPoint]],
    inner: (u32, u32),
    out: &mut PatchPattern,
) {
    if out.input.is(kind, edges, inner) {
        return;
    }
    out.clear();
    out.input.set(kind, edges, inner);
    let rate = |k: usize| (edges[k].len() - 1) as u32;
    match kind {
        PatchKind::Quad => {
            let nu = inner.0.max(rate(0)).max(rate(2));
            let nv = inner.1.max(rate(1)).max(rate(3));
            quad(edges, nu, nv, out)
        }
        PatchKind::Triangle => {
            let n = inner.0.max(rate(0)).max(rate(1)).max(rate(2));
            triangle(edges, n, out)
        }
    }
}

/// The number of interior vertices and of triangles [`triangulate`] makes for these
/// edge rates (corner k to k+1) and inner rates, so outputs can be sized exactly
/// before any patch is diced.
pub fn sizes(kind: PatchKind, rates: &[u32], inner: (u32, u32)) -> (usize, usize) {
    let r = |k: usize| rates[k] as usize;
    match kind {
        PatchKind::Quad => {
            let nu = inner.0.max(rates[0]).max(rates[2]) as usize;
            let nv = inner.1.max(rates[1]).max(rates[3]) as usize;
            if nv == 1 {
                (0, r(0) + r(2))
            } else if nu == 1 {
                (0, r(1) + r(3))
            } else {
                let ring = r(0) + r(1) + r(2) + r(3) + 2 * (nu - 2) + 2 * (nv - 2);
                ((nu - 1) * (nv - 1), ring + 2 * (nu - 2) * (nv - 2))
            }
        }
        PatchKind::Triangle => {
            let n = inner.0.max(rates[0]).max(rates[1]).max(rates[2]) as usize;
            let outer = r(0) + r(1) + r(2);
            match n {
                1 => (0, 1),
                2 | 3 => (1, outer),
                _ => (
                    (n - 1) * (n - 2) / 2,
                    outer + 3 * (n - 3) + (n - 3) * (n - 3),
                ),
            }
        }
    }
}

fn quad(edges: &[&[BoundaryPoint]], nu: u32, nv: u32, out: &mut PatchPattern) {
    if nv == 1 || nu == 1 {
        // Two opposite edges are single segments: zip the other two directly.
        let (from, across, dir) = if nv == 1 {
            (edges[0], edges[2], [1.0, 0.0])
        } else {
            (edges[1], edges[3], [0.0, 1.0])
        };
        out.side.extend(across.iter().rev());
        stitch(from, &out.side, dir, &mut out.triangles, &mut out.ring_next);
        out.ring = Ring::Open;
        return;
    }
    // Interior grid points (i, j), 1 ≤ i ≤ nu−1, 1 ≤ j ≤ nv−1.
    let cols = nu - 1;
    let grid = |i: u32, j: u32| INTERIOR | ((j - 1) * cols + (i - 1));
    let uv = |i: u32, j: u32| [i as f32 / nu as f32, j as f32 / nv as f32];
    for j in 1..nv {
        for i in 1..nu {
            out.interior_uvs.push(uv(i, j));
        }
    }
    let rate = |k: usize| (edges[k].len() - 1) as u32;
    if rate(0) == nu && rate(2) == nu && rate(1) == nv && rate(3) == nv {
        // Uniform: every edge at the inner rate, so the ring is a row of cells too (as
        // OpenSubdiv's `Bfr::Tessellation` has its uniform case): the whole patch is a
        // grid, each cell split along its shorter diagonal like the interior's, and no
        // ring is left to stitch or flip. Edge k's points run from corner k.
        let vertex = |i: u32, j: u32| match (i, j) {
            (_, 0) => edges[0][i as usize].vertex,
            (i, _) if i == nu => edges[1][j as usize].vertex,
            (_, j) if j == nv => edges[2][(nu - i) as usize].vertex,
            (0, _) => edges[3][(nv - j) as usize].vertex,
            _ => grid(i, j),
        };
        for j in 0..nv {
            for i in 0..nu {
                out.quads.push([
                    vertex(i, j),
                    vertex(i + 1, j),
                    vertex(i + 1, j + 1),
                    vertex(i, j + 1),
                ]);
            }
        }
        out.ring = Ring::Open;
        return;
    }
    for j in 1..nv - 1 {
        for i in 1..nu - 1 {
            out.quads.push([
                grid(i, j),
                grid(i + 1, j),
                grid(i + 1, j + 1),
                grid(i, j + 1),
            ]);
        }
    }
    let at = |i: u32, j: u32| BoundaryPoint {
        vertex: grid(i, j),
        uv: uv(i, j),
    };
    // Inner sides, each in the direction of its outer edge.
    let dirs = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];
    for (k, dir) in dirs.iter().enumerate() {
        out.side.clear();
        match k {
            0 => out.side.extend((1..nu).map(|i| at(i, 1))),
            1 => out.side.extend((1..nv).map(|j| at(nu - 1, j))),
            2 => out.side.extend((1..nu).rev().map(|i| at(i, nv - 1))),
            _ => out.side.extend((1..nv).rev().map(|j| at(1, j))),
        }
        stitch(
            edges[k],
            &out.side,
            *dir,
            &mut out.triangles,
            &mut out.ring_next,
        );
    }
    out.ring = if nu == 2 || nv == 2 {
        Ring::General
    } else {
        Ring::Closed
    };
}

fn triangle(edges: &[&[BoundaryPoint]], n: u32, out: &mut PatchPattern) {
    if n == 1 {
        out.triangles
            .push([edges[0][0].vertex, edges[1][0].vertex, edges[2][0].vertex]);
        out.ring_next.push(0);
        out.ring = Ring::Open;
        return;
    }
    let dirs = [[1.0, 0.0], [-1.0, 1.0], [0.0, -1.0]];
    if n <= 3 {
        // Too coarse for an interior ring: fan every edge to the centroid.
        out.interior_uvs.push([1.0 / 3.0, 1.0 / 3.0]);
        let centre = [BoundaryPoint {
            vertex: INTERIOR,
            uv: out.interior_uvs[0],
        }];
        for k in 0..3 {
            stitch(
                edges[k],
                &centre,
                dirs[k],
                &mut out.triangles,
                &mut out.ring_next,
            );
        }
        out.ring = Ring::Closed;
        return;
    }
    // Interior grid points (i, j): i, j ≥ 1, i + j ≤ n − 1, stored row by row (j).
    let row_start = |j: u32| (j - 1) * (n - 1) - (j - 1) * j / 2;
    let grid = |i: u32, j: u32| INTERIOR | (row_start(j) + (i - 1));
    let uv = |i: u32, j: u32| [i as f32 / n as f32, j as f32 / n as f32];
    for j in 1..n - 1 {
        for i in 1..n - j {
            out.interior_uvs.push(uv(i, j));
        }
    }
    for j in 1..n - 1 {
        for i in 1..n - j {
            if i + j + 1 < n {
                out.grid_triangles
                    .push([grid(i, j), grid(i + 1, j), grid(i, j + 1)]);
            }
            if i + j + 2 < n {
                out.grid_triangles
                    .push([grid(i + 1, j), grid(i + 1, j + 1), grid(i, j + 1)]);
            }
        }
    }
    let at = |i: u32, j: u32| BoundaryPoint {
        vertex: grid(i, j),
        uv: uv(i, j),
    };
    for (k, dir) in dirs.iter().enumerate() {
        out.side.clear();
        match k {
            0 => out.side.extend((1..n - 1).map(|i| at(i, 1))),
            1 => out.side.extend((1..n - 1).map(|j| at(n - 1 - j, j))),
            _ => out.side.extend((1..n - 1).rev().map(|j| at(1, j))),
        }
        stitch(
            edges[k],
            &out.side,
            *dir,
            &mut out.triangles,
            &mut out.ring_next,
        );
    }
    out.ring = Ring::Closed;
}

/// Zips the outer polyline `a` to the inner polyline `b` (both running along `dir`,
/// the region lying to the left of `a`): advance along whichever side's next segment
/// has the earlier midpoint, so triangles stay as even as the two rates allow.
///
/// Each triangle shares its edge 2 with the previous one and edge 1 (after advancing
/// `a`) or 0 (after advancing `b`) with the next, recorded in `next`.
fn stitch(
    a: &[BoundaryPoint],
    b: &[BoundaryPoint],
    dir: [f32; 2],
    tris: &mut Vec<[VRef; 3]>,
    next: &mut Vec<u8>,
) {
    let s = |p: &BoundaryPoint| p.uv[0] * dir[0] + p.uv[1] * dir[1];
    let (mut i, mut j) = (0, 0);
    while i + 1 < a.len() || j + 1 < b.len() {
        let advance_a = if i + 1 == a.len() {
            false
        } else if j + 1 == b.len() {
            true
        } else {
            s(&a[i]) + s(&a[i + 1]) <= s(&b[j]) + s(&b[j + 1])
        };
        if advance_a {
            tris.push([a[i].vertex, a[i + 1].vertex, b[j].vertex]);
            next.push(1);
            i += 1;
        } else {
            tris.push([a[i].vertex, b[j + 1].vertex, b[j].vertex]);
            next.push(0);
            j += 1;
        }
    }
}

const NONE: u32 = u32::MAX;

/// Edge adjacency of a patch's triangles without hashing: vertices are renumbered
/// densely (shared ones are small patch-local ids, interior ones carry [`INTERIOR`]) and
/// each unoriented edge is filed under its lower end in a singly linked list.
#[derive(Default, Debug)]
pub struct FlipScratch {
    head: Vec<u32>,
    next: Vec<u32>,
    far: Vec<u32>,
    /// Per triangle edge (3t + k): the other triangle on it, or NONE.
    neighbour: Vec<u32>,
    touched: Vec<bool>,
    /// `touched` of the first pass.
    touched_before: Vec<bool>,
    /// The edges (3t + k) the first pass looks at, in order, and whether they are known
    /// to pass [`may_shorten`] as long as their triangles are untouched.
    candidates: Vec<u32>,
    candidates_shorter: bool,
    /// Per triangle, its edge that a flip of the first pass made (or `NO_EDGE`).
    diagonal: Vec<u8>,
    /// The triangles the first pass flipped, and the edges next to them that the
    /// second looks at (a bit set, [`second_pass`]).
    flipped: Vec<u32>,
    second_edges: Vec<u64>,
    /// The edges (3t + k) the passes found folding but could not flip, not convex in
    /// (u, v): where [`unfold_by_sliding`] looks.
    stuck: Vec<u32>,
    /// The second pass as the plain scan of every edge, to test the visit against.
    #[cfg(test)]
    scan_every_edge: bool,
}

impl FlipScratch {
    /// Fills `neighbour`; false when some edge has three or more triangles.
    fn adjacency(&mut self, triangles: &[[VRef; 3]]) -> bool {
        let (mut shared, mut interior) = (0u32, 0u32);
        for &v in triangles.iter().flatten() {
            if v & INTERIOR != 0 {
                interior = interior.max((v & !INTERIOR) + 1);
            } else {
                shared = shared.max(v + 1);
            }
        }
        let dense = |v: VRef| {
            if v & INTERIOR != 0 {
                shared + (v & !INTERIOR)
            } else {
                v
            }
        };
        let key = |tri: &[VRef; 3], k: usize| {
            let (a, b) = (dense(tri[k]), dense(tri[(k + 1) % 3]));
            (a.min(b), a.max(b))
        };
        self.head.clear();
        self.head.resize((shared + interior) as usize, NONE);
        self.next.clear();
        self.far.clear();
        for tri in triangles {
            for k in 0..3 {
                let (lo, hi) = key(tri, k);
                self.next.push(self.head[lo as usize]);
                self.far.push(hi);
                self.head[lo as usize] = (self.far.len() - 1) as u32;
            }
        }
        self.neighbour.clear();
        self.neighbour.resize(3 * triangles.len(), NONE);
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let e = (3 * t + k) as u32;
                let (lo, hi) = key(tri, k);
                let mut f = self.head[lo as usize];
                let mut found = 0;
                while f != NONE {
                    if f != e && self.far[f as usize] == hi {
                        found += 1;
                        if found > 1 {
                            return false;
                        }
                        self.neighbour[e as usize] = f / 3;
                    }
                    f = self.next[f as usize];
                }
            }
        }
        true
    }
}

/// Adjacency of a chain of triangles, each sharing edge `next[t]` with its successor
/// and edge 2 with its predecessor (per triangle edge 3t + k: the other triangle, or
/// NONE).
fn chain_adjacency(next: &[u8], closed: bool, neighbour: &mut Vec<u32>) {
    let n = next.len();
    neighbour.clear();
    neighbour.resize(3 * n, NONE);
    for (t, &k) in next.iter().enumerate() {
        let succ = if t + 1 < n {
            t + 1
        } else if closed && n > 1 {
            0
        } else {
            continue;
        };
        neighbour[3 * t + k as usize] = succ as u32;
        neighbour[3 * succ + 2] = t as u32;
    }
}

/// Edge flips towards shorter 3D diagonals, inside one patch: an edge shared by two of
/// the patch's triangles is replaced by the other diagonal of their quad when that is
/// shorter on the surface and the quad is strictly convex in (u, v) (so the result is
/// still a valid parametric triangulation). Patch-boundary edges have one triangle here
/// and are never touched, so crack-freeness is unaffected. Two passes in triangle
/// order: deterministic.
pub fn flip_long_edges(
    triangles: &mut [[VRef; 3]],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
    scratch: &mut FlipScratch,
) {
    if !scratch.adjacency(triangles) {
        return; // not a manifold patch (degenerate input): leave it alone
    }
    scratch.candidates.clear();
    scratch.candidates.extend(0..3 * triangles.len() as u32);
    scratch.candidates_shorter = false;
    flip_with_adjacency(triangles, position, uv, scratch);
}

/// [`flip_long_edges`] on the ring triangles of `pattern` (`triangles` is
/// `pattern.triangles`, copied), with their adjacency read off the zipper instead of
/// searched for where the pattern knows it. Same result. `uv` must give the pattern's
/// own (u, v) of its vertices (those of its edges' points and `interior_uvs`): what
/// the first pass learns of a chain's links from them is kept with the pattern, for
/// the next patch that uses it.
pub fn flip_ring_edges(
    pattern: &mut PatchPattern,
    triangles: &mut [[VRef; 3]],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
    scratch: &mut FlipScratch,
) {
    match pattern.ring {
        _ if triangles.is_empty() => {}
        Ring::General => flip_long_edges(triangles, position, uv, scratch),
        _ if triangles.len() == 2 => flip_one_quad(triangles, position, uv),
        ring => {
            let closed = ring == Ring::Closed;
            let links = &mut pattern.links;
            if !links.made {
                links.make(&pattern.triangles, &pattern.ring_next, closed);
            }
            if links.usable && triangles.len() == pattern.triangles.len() {
                flip_chain(triangles, position, uv, links, scratch);
            } else {
                chain_adjacency(&pattern.ring_next, closed, &mut scratch.neighbour);
                scratch.chain_candidates(triangles, &pattern.ring_next, closed, &position);
                flip_with_adjacency(triangles, position, uv, scratch);
            }
        }
    }
}

/// A chain ring's links as zipped, in the order the first flip pass looks at them (see
/// [`FlipScratch::chain_candidates`]), each with the quad a, d, b, c of its two
/// triangles; only links that can flip (four distinct corners, consistent winding).
/// A pure function of the pattern, so made once per pattern; whether each quad is
/// convex in (u, v) is found the first time a patch asks.
#[derive(Default, Debug)]
struct RingLinks {
    made: bool,
    /// False when the zipper's links are not what [`FlipScratch::chain_candidates`] and
    /// [`try_flip`] both take them to be (never, for the patterns made here): the
    /// chain is then flipped without them.
    usable: bool,
    /// The chain's adjacency as zipped (see [`chain_adjacency`]).
    neighbour: Vec<u32>,
    links: Vec<RingLink>,
}

#[derive(Clone, Copy, Debug)]
struct RingLink {
    /// Edge k (a → b) of triangle t, shared with `other` (b → a is its edge j).
    t: u32,
    other: u32,
    k: u8,
    j: u8,
    /// [`convex_in_uv`]: not known yet, yes or no.
    convex: Convex,
    /// The quad a, d, b, c: c is t's third corner, d the other's.
    a: VRef,
    b: VRef,
    c: VRef,
    d: VRef,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Convex {
    Unknown,
    Yes,
    No,
}

/// The edge k (from corner k to corner k + 1) of `tri` between `a` and `b`, either way
/// round.
fn edge_index(tri: [VRef; 3], a: VRef, b: VRef) -> Option<usize> {
    (0..3).find(|&k| {
        let (p, q) = (tri[k], tri[NEXT[k]]);
        (p == a && q == b) || (p == b && q == a)
    })
}

/// The edge j (b → a) of `o`, when it has one, and its third corner.
fn opposite(o: [VRef; 3], a: VRef, b: VRef) -> Option<(usize, VRef)> {
    let j = (0..3).find(|&j| o[j] == b && o[NEXT[j]] == a)?;
    Some((j, o[NEXT[NEXT[j]]]))
}

impl RingLinks {
    fn make(&mut self, triangles: &[[VRef; 3]], next: &[u8], closed: bool) {
        self.made = true;
        self.usable = false;
        self.links.clear();
        chain_adjacency(next, closed, &mut self.neighbour);
        let n = next.len();
        if triangles.len() != n || next.iter().any(|&k| k > 1) {
            return;
        }
        // The link (t, k) to `o` as chain_candidates and try_flip see it: the same
        // quad, or the links are not used.
        let mut link = |t: usize, k: usize, o: usize| -> bool {
            if self.neighbour[3 * t + k] != o as u32 {
                return false;
            }
            let tri = triangles[t];
            let (a, b, c) = (tri[k], tri[NEXT[k]], tri[NEXT[NEXT[k]]]);
            let Some((j, d)) = opposite(triangles[o], a, b) else {
                return true; // never a candidate, never flipped
            };
            if a == b || d == a || d == b || c == d || o < t {
                return true; // shortens fails (a == b: a zero length), or try_flip does
            }
            self.links.push(RingLink {
                t: t as u32,
                other: o as u32,
                k: k as u8,
                j: j as u8,
                convex: Convex::Unknown,
                a,
                b,
                c,
                d,
            });
            true
        };
        for (t, &k) in next.iter().enumerate().take(n.saturating_sub(1)) {
            if !link(t, k as usize, t + 1) {
                return;
            }
            if t == 0 && closed && !link(0, 2, n - 1) {
                return;
            }
        }
        self.usable = true;
    }
}

/// [`flip_with_adjacency`] on a chain ring from its links as zipped: the first pass
/// tests each link whose two triangles are still untouched (they are then the
/// triangles as zipped) with the tests of [`try_flip`], in the same order, the length
/// test first ([`shortens_or_folds`]); the second pass is the same.
fn flip_chain(
    triangles: &mut [[VRef; 3]],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
    links: &mut RingLinks,
    scratch: &mut FlipScratch,
) {
    let nb = &mut scratch.neighbour;
    nb.clear();
    nb.extend_from_slice(&links.neighbour);
    let touched = &mut scratch.touched;
    touched.clear();
    touched.resize(triangles.len(), false);
    let diagonal = &mut scratch.diagonal;
    diagonal.clear();
    diagonal.resize(triangles.len(), NO_EDGE);
    scratch.flipped.clear();
    scratch.stuck.clear();
    let mut flipped = false;
    for link in &mut links.links {
        let (t, other) = (link.t as usize, link.other as usize);
        if touched[t] || touched[other] {
            continue;
        }
        let (a, b, c, d) = (link.a, link.b, link.c, link.d);
        let (pa, pb, pc, pd) = (position(a), position(b), position(c), position(d));
        if !shortens_or_folds(pa, pb, pc, pd) {
            continue;
        }
        if link.convex == Convex::Unknown {
            link.convex = match convex_in_uv(uv(a), uv(b), uv(c), uv(d)) {
                true => Convex::Yes,
                false => Convex::No,
            };
        }
        if link.convex == Convex::No {
            if SurfaceQuad::new(pa, pb, pc, pd).ab_folds() {
                scratch.stuck.push(3 * t as u32 + link.k as u32);
            }
            continue;
        }
        if !flip_faces_surface(pa, pb, pc, pd) {
            continue;
        }
        let quad = [a, b, c, d];
        apply_flip(
            t,
            link.k as usize,
            other,
            link.j as usize,
            quad,
            triangles,
            nb,
            touched,
        );
        (diagonal[t], diagonal[other]) = (FLIPPED_T, FLIPPED_OTHER);
        scratch.flipped.push(t as u32);
        scratch.flipped.push(other as u32);
        flipped = true;
    }
    if flipped {
        second_pass(triangles, &position, &uv, scratch);
    }
    unfold_by_sliding(triangles, position, uv, scratch);
}

impl FlipScratch {
    /// The chain's links (see [`chain_adjacency`]) that pass the length
    /// test of [`try_flip`] on the triangles as zipped, in the order the first pass
    /// looks at edges: triangle by triangle, each edge from its lower triangle. The
    /// first pass may skip the other links without changing its result: when it reaches
    /// a link whose triangles are both still untouched, they are the triangles as
    /// zipped, on which the test failed.
    fn chain_candidates(
        &mut self,
        triangles: &[[VRef; 3]],
        next: &[u8],
        closed: bool,
        position: impl Fn(VRef) -> glam::Vec3,
    ) {
        self.candidates.clear();
        self.candidates_shorter = true;
        let n = next.len();
        for (t, &k) in next.iter().enumerate().take(n.saturating_sub(1)) {
            let (tri, o) = (triangles[t], triangles[t + 1]);
            // The zipper's link a → b (edge k = 0 or 1 of t) is b → a, edge 2, of its
            // successor (see [`stitch`]): no search for the shared edge.
            let (a, b, c) = if k == 0 {
                (tri[0], tri[1], tri[2])
            } else {
                (tri[1], tri[2], tri[0])
            };
            let shorter = if k < 2 && o[2] == b && o[0] == a {
                shortens(a, b, c, o[1], &position)
            } else {
                may_shorten(tri, k as usize, o, &position)
            };
            if shorter {
                self.candidates.push((3 * t + k as usize) as u32);
            }
            if t == 0 && closed && may_shorten(tri, 2, triangles[n - 1], &position) {
                self.candidates.push(2);
            }
        }
    }
}

/// The next corner of a triangle.
const NEXT: [usize; 3] = [1, 2, 0];

/// The first tests of [`try_flip`] for edge k (a → b) of `tri` against its neighbour
/// `o`: consistent winding, a quad of four distinct corners, and a shorter other
/// diagonal.
fn may_shorten(
    tri: [VRef; 3],
    k: usize,
    o: [VRef; 3],
    position: impl Fn(VRef) -> glam::Vec3,
) -> bool {
    let (a, b, c) = (tri[k], tri[NEXT[k]], tri[NEXT[NEXT[k]]]);
    // The neighbour must run b → a (consistent winding); d is its third vertex.
    let Some(j) = (0..3).find(|&j| o[j] == b && o[NEXT[j]] == a) else {
        return false;
    };
    shortens(a, b, c, o[NEXT[NEXT[j]]], position)
}

/// The quad a, d, b, c (edge a → b between triangles a b c and b a d) has four distinct
/// corners, and its diagonal c d is shorter than a b by the margin, or its triangles
/// fold as they are ([`shortens_or_folds`]).
#[inline(always)]
fn shortens(a: VRef, b: VRef, c: VRef, d: VRef, position: impl Fn(VRef) -> glam::Vec3) -> bool {
    if d == a || d == b || c == d {
        return false;
    }
    shortens_or_folds(position(a), position(b), position(c), position(d))
}

/// The length test of a flip: the other diagonal c d shorter than a b by the margin, or
/// the two triangles a b c and b a d folding as they are ([`SurfaceQuad::ab_folds`]),
/// whatever the lengths (the flip's other tests still apply). Beside a straight rate-1
/// edge the inner row can bow toward the edge's end, so that the line through two inner
/// points passes outside it: the zipper's triangle from that end to them faces away
/// while the other diagonal is 1.3% longer (grid_wavy with the quad (3, 4, 9, 8) split
/// at 3, beside its boundary vertex 9;
/// `sweep_of_dart_to_corner_edges_between_quads_has_no_folds`).
#[inline(always)]
fn shortens_or_folds(pa: glam::Vec3, pb: glam::Vec3, pc: glam::Vec3, pd: glam::Vec3) -> bool {
    pc.distance_squared(pd) < pa.distance_squared(pb) * (1.0 - 1e-4)
        || SurfaceQuad::new(pa, pb, pc, pd).ab_folds()
}

/// The flips, given `scratch.neighbour` (which each flip keeps up to date) and the
/// edges the first pass looks at (`scratch.candidates`, in triangle order).
fn flip_with_adjacency(
    triangles: &mut [[VRef; 3]],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
    scratch: &mut FlipScratch,
) {
    let nb = &mut scratch.neighbour;
    let touched = &mut scratch.touched;
    touched.clear();
    touched.resize(triangles.len(), false);
    // Per triangle, the edge that is the new diagonal of its flip in the first pass.
    let diagonal = &mut scratch.diagonal;
    diagonal.clear();
    diagonal.resize(triangles.len(), NO_EDGE);
    scratch.flipped.clear();
    let stuck = &mut scratch.stuck;
    stuck.clear();
    let mut flipped = false;
    let shorter = scratch.candidates_shorter;
    for &e in &scratch.candidates {
        let (t, k) = (e as usize / 3, e as usize % 3);
        if touched[t] {
            continue;
        }
        if let Some(other) = try_flip(t, k, shorter, triangles, nb, touched, stuck, &position, &uv)
        {
            (diagonal[t], diagonal[other]) = (FLIPPED_T, FLIPPED_OTHER);
            scratch.flipped.push(t as u32);
            scratch.flipped.push(other as u32);
            flipped = true;
        }
    }
    if flipped {
        second_pass(triangles, &position, &uv, scratch);
    }
    unfold_by_sliding(triangles, position, uv, scratch);
}

/// After the flips, each link whose two triangles still fold ([`SurfaceQuad::ab_folds`])
/// while its own flip is not convex in (u, v) (three of its corners on one inner side)
/// gets a second chance: the fan of triangles around one end E of the link, from one of
/// its two triangles on (at most [`MAX_SLIDE`] + 2 triangles), is flipped edge by edge from its far
/// end, each flip convex in (u, v), so that the far triangle's corner P replaces E in
/// all of them; that is kept where every triangle of the fan then faces the fan's
/// normal (its vector area, the same whatever its triangulation) by the margin of
/// [`convex_in_uv`]. In a ring strip that moves a fan's apex along the outer edge, as if
/// the zipper had advanced there earlier or later. Next to a line where the chart
/// shears (Doo-Sabin's corner faces of grid_wavy_edge_only, where the flat part's
/// radial map meets the boundary at the E-anchors) an outer point fans to inner points
/// nearly in line with it and a triangle of the fan faces away (docs/tessellation.md
/// "Folds outside the sweeps' views"). The flip passes note such links as they test
/// them (`FlipScratch::stuck`), so where none is found this costs nothing.
fn unfold_by_sliding(
    triangles: &mut [[VRef; 3]],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
    scratch: &mut FlipScratch,
) {
    let FlipScratch {
        neighbour: nb,
        touched,
        stuck,
        ..
    } = scratch;
    if stuck.is_empty() {
        return;
    }
    if nb.len() != 3 * triangles.len() {
        return;
    }
    touched.resize(triangles.len(), false);
    for &e in stuck.iter() {
        let (t, k) = (e as usize / 3, e as usize % 3);
        let o = nb[e as usize];
        if o == NONE {
            continue;
        }
        // The edge as it is now (flips after it was found may have changed it).
        let (tri, other) = (triangles[t], triangles[o as usize]);
        let (a, b, c) = (tri[k], tri[NEXT[k]], tri[NEXT[NEXT[k]]]);
        let Some((_, d)) = opposite(other, a, b) else {
            continue;
        };
        if d == a || d == b || c == d {
            continue;
        }
        let (pa, pb, pc, pd) = (position(a), position(b), position(c), position(d));
        if !SurfaceQuad::new(pa, pb, pc, pd).ab_folds() || convex_in_uv(uv(a), uv(b), uv(c), uv(d))
        {
            continue;
        }
        let o = o as usize;
        for (apex, from, to) in [(a, t, o), (b, t, o), (a, o, t), (b, o, t)] {
            if slide_apex(apex, from, to, triangles, nb, touched, &position, &uv) {
                break;
            }
        }
    }
}

/// The most triangles beyond the link's two that [`unfold_by_sliding`] flips, less one.
const MAX_SLIDE: usize = 4;

/// [`unfold_by_sliding`] around `apex`, a corner of triangles `first` and `next`,
/// from `first` over `next` on: true when it flipped (else everything is left as it
/// was).
#[allow(clippy::too_many_arguments)]
fn slide_apex(
    apex: VRef,
    first: usize,
    next: usize,
    triangles: &mut [[VRef; 3]],
    nb: &mut [u32],
    touched: &mut [bool],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
) -> bool {
    let cross = |tri: [VRef; 3]| {
        let [p, q, r] = tri.map(&position);
        (q - p).cross(r - p)
    };
    // The corner of `tri` after `v` and the one before it.
    let around = |tri: [VRef; 3], v: VRef| {
        let i = tri.iter().position(|&x| x == v)?;
        Some((tri[NEXT[i]], tri[NEXT[NEXT[i]]]))
    };
    let Some((f1, f2)) = around(triangles[first], apex) else {
        return false;
    };
    // The fan's edges from the apex (v_1 shared by `first` and `next`, ...) and triangles.
    let Some(n_next) = around(triangles[next], apex) else {
        return false;
    };
    // Which way round the apex the fan turns: `next` shares the apex's edge to f1 or f2.
    let forward = n_next.1 == f1;
    if !forward && n_next.0 != f2 {
        return false;
    }
    let mut window = vec![first, next];
    let mut spokes = vec![if forward { f1 } else { f2 }];
    while window.len() <= MAX_SLIDE + 1 {
        let last = *window.last().unwrap();
        let Some((p, q)) = around(triangles[last], apex) else {
            return false;
        };
        let spoke = if forward { p } else { q };
        spokes.push(spoke);
        // The far triangle across the spoke, as the next candidate end of the fan.
        let Some(k) = edge_index(triangles[last], apex, spoke) else {
            return false;
        };
        let far = nb[3 * last + k];
        if far == NONE || window.contains(&(far as usize)) {
            return false;
        }
        window.push(far as usize);
        if slide_window(apex, &window, &spokes, triangles, nb, touched, cross, &uv) {
            return true;
        }
    }
    false
}

/// Flips the spokes (apex, `spokes[i]`) of the fan `window` (in order, each spoke
/// between window[i] and window[i + 1]) from the far end, each convex in (u, v), and
/// keeps them when every triangle then faces the fan's normal: true; else puts
/// everything back.
#[allow(clippy::too_many_arguments)]
fn slide_window(
    apex: VRef,
    window: &[usize],
    spokes: &[VRef],
    triangles: &mut [[VRef; 3]],
    nb: &mut [u32],
    touched: &mut [bool],
    cross: impl Fn([VRef; 3]) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
) -> bool {
    let normal: glam::Vec3 = window.iter().map(|&i| cross(triangles[i])).sum();
    // What the flips change, to put back if they do not unfold: the window's triangles
    // and adjacency, and that of its neighbours outside it.
    let edges_of = |nb: &[u32], i: usize| [nb[3 * i], nb[3 * i + 1], nb[3 * i + 2]];
    let saved: Vec<_> = window
        .iter()
        .map(|&i| (i, triangles[i], edges_of(nb, i)))
        .collect();
    let outside: Vec<(usize, [u32; 3])> = window
        .iter()
        .flat_map(|&i| edges_of(nb, i))
        .filter(|&n| n != NONE && !window.contains(&(n as usize)))
        .map(|n| (n as usize, edges_of(nb, n as usize)))
        .collect();
    let flipped = spokes.iter().rev().all(|&spoke| {
        // The spoke's two triangles now, in the window.
        let Some((i, k)) = window
            .iter()
            .find_map(|&i| Some((i, edge_index(triangles[i], apex, spoke)?)))
        else {
            return false;
        };
        let tri = triangles[i];
        let (a, b, c) = (tri[k], tri[NEXT[k]], tri[NEXT[NEXT[k]]]);
        let o = nb[3 * i + k];
        if o == NONE || !window.contains(&(o as usize)) {
            return false;
        }
        let Some((j, d)) = opposite(triangles[o as usize], a, b) else {
            return false;
        };
        if d == a || d == b || c == d || !convex_in_uv(uv(a), uv(b), uv(c), uv(d)) {
            return false;
        }
        apply_flip(i, k, o as usize, j, [a, b, c, d], triangles, nb, touched);
        true
    });
    let faces = flipped
        && window.iter().all(|&i| {
            let n = cross(triangles[i]);
            n.dot(normal) > 1e-2 * n.length() * normal.length()
        });
    if faces {
        return true;
    }
    for (i, tri, n) in saved {
        triangles[i] = tri;
        nb[3 * i..3 * i + 3].copy_from_slice(&n);
    }
    for (i, n) in outside {
        nb[3 * i..3 * i + 3].copy_from_slice(&n);
    }
    false
}

/// The second pass of [`flip_with_adjacency`], after a first that flipped.
fn second_pass(
    triangles: &mut [[VRef; 3]],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
    scratch: &mut FlipScratch,
) {
    let nb = &mut scratch.neighbour;
    let touched = &mut scratch.touched;
    let stuck = &mut scratch.stuck;
    let diagonal = &scratch.diagonal;
    // The second pass looks only at edges next to a flip of the first: where the first
    // left both triangles alone, it saw them as they are, and the test failed. Nor at
    // the diagonal a flip made while its triangles stay: its other diagonal is the one
    // it replaced, longer by the margin.
    let before = &mut scratch.touched_before;
    std::mem::swap(touched, before);
    touched.clear();
    touched.resize(triangles.len(), false);
    // Those edges, each from its lower triangle (the adjacency is symmetric: the other
    // triangle of an edge has it too), as bits 3t + k of a set, visited in the order of
    // a scan triangle by triangle, edge by edge: until this pass flips, nothing
    // changes, and the scan would pass over every other edge.
    let edges = &mut scratch.second_edges;
    edges.clear();
    edges.resize((3 * triangles.len()).div_ceil(64), 0);
    let mut mark = |e: usize| edges[e / 64] |= 1 << (e % 64);
    for &x in &scratch.flipped {
        let x = x as usize;
        for k in 0..3 {
            let y = nb[3 * x + k];
            if y == NONE {
                continue;
            }
            let y = y as usize;
            if x < y {
                mark(3 * x + k);
            } else {
                (0..3)
                    .filter(|&m| nb[3 * y + m] == x as u32)
                    .for_each(|m| mark(3 * y + m));
            }
        }
    }
    // After a flip of this pass (which changes the adjacency), the scan itself, from
    // the next triangle on (the flip touched this one).
    let mut scan_from = triangles.len();
    #[cfg(test)]
    if scratch.scan_every_edge {
        edges.clear();
        scan_from = 0;
    }
    'edges: for (w, &word) in edges.iter().enumerate() {
        let mut bits = word;
        while bits != 0 {
            let e = 64 * w + bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let (t, k) = (e / 3, e % 3);
            let (tris, pos, uv) = (&mut *triangles, &position, &uv);
            if second_test(t, k, before, diagonal, tris, nb, touched, stuck, pos, uv) {
                scan_from = t + 1;
                break 'edges;
            }
        }
    }
    for t in scan_from..triangles.len() {
        for k in 0..3 {
            if touched[t] {
                break;
            }
            let (tris, pos, uv) = (&mut *triangles, &position, &uv);
            second_test(t, k, before, diagonal, tris, nb, touched, stuck, pos, uv);
        }
    }
}

/// The second pass at edge k of triangle t: flipped (true) if it looks at it and the
/// flip shortens it.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn second_test(
    t: usize,
    k: usize,
    before: &[bool],
    diagonal: &[u8],
    triangles: &mut [[VRef; 3]],
    nb: &mut [u32],
    touched: &mut [bool],
    stuck: &mut Vec<u32>,
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
) -> bool {
    let other = nb[3 * t + k];
    other != NONE
        && (other as usize) > t
        && (before[t] || before[other as usize])
        && diagonal[t] != k as u8
        && try_flip(t, k, false, triangles, nb, touched, stuck, position, uv).is_some()
}

/// The new triangles a d c and d b c of a flip (edge a → b between triangles a b c and
/// b a d, see [`try_flip`]) face the way the old ones did: seen along the normal of the
/// old two, the new diagonal c → d has b strictly to its left and a to its right, by the
/// relative margin of [`convex_in_uv`]. A quad convex in (u, v) need not be on the
/// surface: a patch's map is not affine, and on the quad sub-face of a split triangle (a
/// kite with a 60° corner) a ring point, its corner's far edge midpoint and a point on
/// its near edge can be nearly collinear in 3D, so the flipped triangle's winding was
/// noise and turned it over (`grid_tris`, `torus_tris` close up;
/// `wide_sweep_of_every_cage_and_scheme_has_no_folds`).
#[inline(always)]
fn flip_faces_surface(pa: glam::Vec3, pb: glam::Vec3, pc: glam::Vec3, pd: glam::Vec3) -> bool {
    SurfaceQuad::new(pa, pb, pc, pd).cd_splits()
}

/// Whether a grid cell (corners `p` counter-clockwise in (u, v)) is split along its
/// diagonal 0–2 (else 1–3): the shorter one on the surface, unless its two triangles
/// fold as they are while the other diagonal's face the surface ([`SurfaceQuad`], as
/// [`flip_one_quad`] decides). A chart can be continuous with a positive Jacobian and
/// still shear strongly on one side of a line, so that a cell across the line folds
/// along the shorter diagonal and not along the other, which follows the line
/// (Doo-Sabin's corner faces of grid_wavy_edge_only: the flat part's radial map along
/// the diagonals of its quadrant, docs/tessellation.md "Folds outside the sweeps'
/// views").
#[inline(always)]
pub fn split_cell_along_02(p: [glam::Vec3; 4]) -> bool {
    let (e02, e13) = (p[2] - p[0], p[3] - p[1]);
    let (d02, d13) = (e02.dot(e02), e13.dot(e13));
    let shorter_02 = d02 <= d13;
    // The chosen diagonal a → b (e = b − a, e·e) and the cell's other two corners x, y
    // (to its right and left in (u, v)). Its triangles' normals x × e and e × y point
    // apart exactly when (x·e)(y·e) < (x·y)(e·e) (Lagrange's identity): never where the
    // cell does not fold, which the full test below needs.
    let (a, e, ee, x, y) = if shorter_02 {
        (p[0], e02, d02, p[1], p[3])
    } else {
        (p[1], e13, d13, p[2], p[0])
    };
    let (x, y) = (x - a, y - a);
    if x.dot(e) * y.dot(e) >= x.dot(y) * ee {
        return shorter_02;
    }
    shorter_02 != other_diagonal_unfolds(p, shorter_02)
}

/// The rest of [`split_cell_along_02`] where its triangles point apart: the chosen
/// diagonal's fold and the other's split, as a flip's quad a, d, b, c with a → b the
/// chosen diagonal. Out of line: the grid loop runs it about never.
#[cold]
#[inline(never)]
fn other_diagonal_unfolds(p: [glam::Vec3; 4], shorter_02: bool) -> bool {
    let quad = if shorter_02 {
        SurfaceQuad::new(p[0], p[2], p[3], p[1])
    } else {
        SurfaceQuad::new(p[1], p[3], p[0], p[2])
    };
    quad.ab_folds() && quad.cd_splits()
}

/// The 3D quad a, d, b, c of a flip (a → b the shared edge, c and d the far corners)
/// seen along the normal of its two triangles as they are, N = (b − a) × (c − d) (their
/// normals' sum): the orientations of each diagonal's far corners about it, in 2D
/// terms (u × v · N), against a margin of 1e-2 |a b| |c d| |N| (the relative margin of
/// [`convex_in_uv`]). By Lagrange's identity (x × y) · (z × w) = (x·z)(y·w) − (x·w)(y·z)
/// they all come from five dot products, and the margin is compared squared: this runs
/// on every flip the length test proposes.
struct SurfaceQuad {
    /// e = b − a, f = c − d, u = c − a: e·e, f·f, e·f, u·e, u·f.
    ee: f32,
    ff: f32,
    ef: f32,
    ue: f32,
    uf: f32,
    /// The margin squared.
    margin2: f32,
}

impl SurfaceQuad {
    #[inline(always)]
    fn new(pa: glam::Vec3, pb: glam::Vec3, pc: glam::Vec3, pd: glam::Vec3) -> Self {
        let (e, f, u) = (pb - pa, pc - pd, pc - pa);
        let (ee, ff, ef) = (e.dot(e), f.dot(f), e.dot(f));
        SurfaceQuad {
            ee,
            ff,
            ef,
            ue: u.dot(e),
            uf: u.dot(f),
            margin2: 1e-4 * ee * ff * (ee * ff - ef * ef),
        }
    }

    /// `left` > margin and `right` < −margin.
    #[inline(always)]
    fn separates(&self, left: f32, right: f32) -> bool {
        left > 0.0 && right < 0.0 && left * left > self.margin2 && right * right > self.margin2
    }

    /// Split along a → b (c to its left, d to its right), the triangles a b c and b a d
    /// face the way of N.
    #[inline(always)]
    fn ab_splits(&self) -> bool {
        let Self {
            ee, ff, ef, ue, uf, ..
        } = *self;
        self.separates(ee * uf - ef * ue, ee * (uf - ff) - ef * (ue - ef))
    }

    /// Split along a → b, one of the triangles a b c and b a d faces away from N (not
    /// merely within the margin): the ring folds there.
    #[inline(always)]
    fn ab_folds(&self) -> bool {
        let Self {
            ee, ff, ef, ue, uf, ..
        } = *self;
        let (left, right) = (ee * uf - ef * ue, ee * (uf - ff) - ef * (ue - ef));
        left < 0.0 || right > 0.0
    }

    /// Split along c → d (b to its left, a to its right), the triangles a d c and d b c
    /// face the way of N.
    #[inline(always)]
    fn cd_splits(&self) -> bool {
        let Self {
            ee, ff, ef, ue, uf, ..
        } = *self;
        self.separates(ff * (ee - ue) - ef * (ef - uf), ef * uf - ff * ue)
    }
}

/// The flips of a patch diced as one quad (two ring triangles: every rate 1). Its one
/// edge is flipped as [`try_flip`] would (the other diagonal shorter, the quad convex
/// in (u, v) and on the surface; nothing is left for a second pass), and also where only
/// the other diagonal keeps both triangles facing the surface, whatever the lengths. On
/// Doo-Sabin's quad sub-faces of triangles the shorter diagonal runs between the two
/// edge midpoints, and the face centre's limit point can lie within 1e-4 of it: the
/// triangle with the centre was a sliver whose winding was noise (`grid_tris` at the
/// off-screen rate; `wide_sweep_of_every_cage_and_scheme_has_no_folds`). Its own path
/// keeps that test out of the chains' flips, which run on every patch.
fn flip_one_quad(
    triangles: &mut [[VRef; 3]],
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
) {
    let [tri, o] = *triangles else {
        return;
    };
    // The shared edge a → b of `tri` (b → a in `o`); d is `o`'s third corner.
    let Some((k, j)) = (0..3).find_map(|k| {
        let (a, b) = (tri[k], tri[NEXT[k]]);
        (0..3)
            .find(|&j| o[j] == b && o[NEXT[j]] == a)
            .map(|j| (k, j))
    }) else {
        return;
    };
    let (a, b, c) = (tri[k], tri[NEXT[k]], tri[NEXT[NEXT[k]]]);
    let d = o[NEXT[NEXT[j]]];
    if d == a || d == b || c == d || !convex_in_uv(uv(a), uv(b), uv(c), uv(d)) {
        return;
    }
    let quad = SurfaceQuad::new(position(a), position(b), position(c), position(d));
    if quad.cd_splits() && (!quad.ab_splits() || shortens(a, b, c, d, &position)) {
        triangles[0] = [a, d, c];
        triangles[1] = [d, b, c];
    }
}

/// The quad a, d, b, c (edge a → b between triangles a b c and b a d) is strictly
/// convex in (u, v), with a margin: no new triangle of its flip may be a near-sliver.
#[inline(always)]
fn convex_in_uv(ua: [f32; 2], ub: [f32; 2], uc: [f32; 2], ud: [f32; 2]) -> bool {
    let orient = |p: [f32; 2], q: [f32; 2], r: [f32; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let len = |p: [f32; 2], q: [f32; 2]| {
        let (x, y) = (q[0] - p[0], q[1] - p[1]);
        (x * x + y * y).sqrt()
    };
    let margin = 1e-2 * len(ua, ub) * len(uc, ud);
    orient(uc, ud, ua) < -margin
        && orient(uc, ud, ub) > margin
        && orient(ua, ub, uc) > margin
        && orient(ua, ub, ud) < -margin
}

/// No edge (see `FlipScratch::diagonal`).
const NO_EDGE: u8 = 3;
/// The edges of the new diagonal in the two triangles of a flip ([`try_flip`]).
const FLIPPED_T: u8 = 1;
const FLIPPED_OTHER: u8 = 2;

/// Flips edge k of triangle t if that shortens it (see [`flip_long_edges`]); the other
/// triangle of the flip if it did. `shorter`: [`may_shorten`] is known to hold for the
/// edge if both its triangles are untouched.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn try_flip(
    t: usize,
    k: usize,
    shorter: bool,
    triangles: &mut [[VRef; 3]],
    nb: &mut [u32],
    touched: &mut [bool],
    stuck: &mut Vec<u32>,
    position: impl Fn(VRef) -> glam::Vec3,
    uv: impl Fn(VRef) -> [f32; 2],
) -> Option<usize> {
    let other = nb[3 * t + k];
    // An edge is looked at from its lower triangle only: seen from the higher one, both
    // are untouched and the test (symmetric up to rounding) failed.
    if other == NONE || (other as usize) < t || touched[other as usize] {
        return None;
    }
    let other = other as usize;
    let (tri, o) = (triangles[t], triangles[other]);
    let (a, b, c) = (tri[k], tri[NEXT[k]], tri[NEXT[NEXT[k]]]);
    // The tests of [`may_shorten`], the shared edge found once.
    let j = (0..3).find(|&j| o[j] == b && o[NEXT[j]] == a)?;
    let d = o[NEXT[NEXT[j]]];
    if d == a || d == b || c == d {
        return None;
    }
    // The corners' positions once, for the length test of [`shortens`] and the surface's.
    let (pa, pb, pc, pd) = (position(a), position(b), position(c), position(d));
    if !shorter && !shortens_or_folds(pa, pb, pc, pd) {
        return None;
    }
    if !convex_in_uv(uv(a), uv(b), uv(c), uv(d)) {
        if SurfaceQuad::new(pa, pb, pc, pd).ab_folds() {
            stuck.push((3 * t + k) as u32);
        }
        return None;
    }
    if !flip_faces_surface(pa, pb, pc, pd) {
        return None;
    }
    apply_flip(t, k, other, j, [a, b, c, d], triangles, nb, touched);
    Some(other)
}

/// Flips edge k (a → b) of triangle t, edge j (b → a) of `other`, to c → d: the
/// triangles become a d c and d b c, and the neighbours are kept up to date.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn apply_flip(
    t: usize,
    k: usize,
    other: usize,
    j: usize,
    [a, b, c, d]: [VRef; 4],
    triangles: &mut [[VRef; 3]],
    nb: &mut [u32],
    touched: &mut [bool],
) {
    // Neighbours across the quad's four sides, before the flip.
    let n_bc = nb[3 * t + NEXT[k]];
    let n_ca = nb[3 * t + NEXT[NEXT[k]]];
    let n_ad = nb[3 * other + NEXT[j]];
    let n_db = nb[3 * other + NEXT[NEXT[j]]];
    triangles[t] = [a, d, c];
    triangles[other] = [d, b, c];
    nb[3 * t..3 * t + 3].copy_from_slice(&[n_ad, other as u32, n_ca]);
    nb[3 * other..3 * other + 3].copy_from_slice(&[n_db, n_bc, t as u32]);
    // n_ad used to neighbour `other`, n_bc used to neighbour t (both found before
    // either changes: they may be one triangle).
    let slot = |nb: &[u32], tri: u32, of: usize| {
        (tri != NONE)
            .then(|| {
                (0..3)
                    .map(|m| 3 * tri as usize + m)
                    .find(|&e| nb[e] == of as u32)
            })
            .flatten()
    };
    let (e_ad, e_bc) = (slot(nb, n_ad, other), slot(nb, n_bc, t));
    if let Some(e) = e_ad {
        nb[e] = t as u32;
    }
    if let Some(e) = e_bc {
        nb[e] = other as u32;
    }
    touched[t] = true;
    touched[other] = true;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Boundary of a patch with the given edge rates; shared vertices numbered in order.
    fn boundary(kind: PatchKind, rates: &[u32]) -> Vec<Vec<BoundaryPoint>> {
        let corners = kind.corner_uvs();
        let n = corners.len();
        let mut next = 0u32;
        let corner_ids: Vec<u32> = (0..n as u32).collect();
        next += n as u32;
        (0..n)
            .map(|k| {
                let (a, b) = (corners[k], corners[(k + 1) % n]);
                let r = rates[k];
                (0..=r)
                    .map(|t| {
                        let f = t as f32 / r as f32;
                        let vertex = if t == 0 {
                            corner_ids[k]
                        } else if t == r {
                            corner_ids[(k + 1) % n]
                        } else {
                            next += 1;
                            next - 1
                        };
                        BoundaryPoint {
                            vertex,
                            uv: [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f],
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// Checks the triangulation covers the domain exactly once: positive areas summing
    /// to the domain area, and every edge used once per side (boundary edges once).
    /// With `flip`, edges are then flipped towards shorter diagonals on a strongly
    /// anisotropic, curved embedding, which must keep the triangulation valid.
    fn check(kind: PatchKind, rates: &[u32], inner: (u32, u32), flip: bool) {
        let edges = boundary(kind, rates);
        let slices: Vec<&[BoundaryPoint]> = edges.iter().map(|e| &e[..]).collect();
        let mut pattern = triangulate(kind, &slices, inner);
        let (interior, total) = sizes(kind, rates, inner);
        assert_eq!(
            pattern.interior_uvs.len(),
            interior,
            "{kind:?} {rates:?} {inner:?}"
        );
        assert_eq!(
            pattern.triangles.len() + pattern.grid_triangles.len() + 2 * pattern.quads.len(),
            total,
            "{kind:?} {rates:?} {inner:?}"
        );
        let mut uv_of = std::collections::HashMap::new();
        for e in &edges {
            for p in e {
                uv_of.insert(p.vertex, p.uv);
            }
        }
        for (i, uv) in pattern.interior_uvs.iter().enumerate() {
            uv_of.insert(INTERIOR | i as u32, *uv);
        }
        let mut area = 0.0f64;
        let mut directed = std::collections::HashMap::new();
        let mut triangles = pattern.triangles.clone();
        triangles.extend(&pattern.grid_triangles);
        for q in &pattern.quads {
            triangles.push([q[0], q[1], q[2]]);
            triangles.push([q[0], q[2], q[3]]);
        }
        if flip {
            // A curved embedding of (u, v), so that flips happen.
            let position = |v: VRef| {
                let uv = uv_of[&v];
                glam::Vec3::new(
                    4.0 * uv[0],
                    uv[1],
                    (3.0 * uv[0]).sin() * (2.0 * uv[1]).cos(),
                )
            };
            let uv = |v: VRef| uv_of[&v];
            let mut scratch = FlipScratch::default();
            // The ring's own adjacency gives the same flips as the searched one.
            let (mut searched, mut zipped) = (pattern.triangles.clone(), pattern.triangles.clone());
            flip_long_edges(&mut searched, position, uv, &mut scratch);
            flip_ring_edges(&mut pattern, &mut zipped, position, uv, &mut scratch);
            assert_eq!(searched, zipped, "{kind:?} {rates:?} {inner:?}");
            // Again on the same pattern (its links as learnt above) with other
            // positions: still the same flips.
            let bent = |v: VRef| {
                let uv = uv_of[&v];
                glam::Vec3::new(uv[0], 3.0 * uv[1], (2.0 * uv[1]).sin() * uv[0])
            };
            let (mut searched, mut zipped) = (pattern.triangles.clone(), pattern.triangles.clone());
            flip_long_edges(&mut searched, bent, uv, &mut scratch);
            flip_ring_edges(&mut pattern, &mut zipped, bent, uv, &mut scratch);
            assert_eq!(searched, zipped, "{kind:?} {rates:?} {inner:?} (bent)");
            // The second pass's visit of the edges next to the first's flips flips as
            // its scan of every edge.
            let mut scanned = triangles.clone();
            let mut scan = FlipScratch {
                scan_every_edge: true,
                ..FlipScratch::default()
            };
            flip_long_edges(&mut scanned, position, uv, &mut scan);
            flip_long_edges(&mut triangles, position, uv, &mut scratch);
            assert_eq!(triangles, scanned, "{kind:?} {rates:?} {inner:?} (scan)");
        }
        for t in &triangles {
            let [a, b, c] = t.map(|v| uv_of[&v]);
            let cross = (b[0] - a[0]) as f64 * (c[1] - a[1]) as f64
                - (b[1] - a[1]) as f64 * (c[0] - a[0]) as f64;
            assert!(
                cross > 0.0,
                "{kind:?} {rates:?}: triangle {t:?} not counter-clockwise"
            );
            area += 0.5 * cross;
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        let expected = if kind == PatchKind::Quad { 1.0 } else { 0.5 };
        assert!(
            (area - expected).abs() < 1e-5,
            "{kind:?} {rates:?}: area {area}"
        );
        let boundary_edges: std::collections::HashSet<(u32, u32)> = edges
            .iter()
            .flat_map(|e| e.windows(2).map(|w| (w[0].vertex, w[1].vertex)))
            .collect();
        for (&(a, b), &count) in &directed {
            assert_eq!(
                count, 1,
                "{kind:?} {rates:?}: edge ({a},{b}) used {count} times"
            );
            if !boundary_edges.contains(&(a, b)) {
                assert_eq!(
                    directed.get(&(b, a)),
                    Some(&1),
                    "{kind:?} {rates:?}: interior edge ({a},{b}) has no twin"
                );
            }
        }
        for e in &boundary_edges {
            assert!(
                directed.contains_key(e),
                "{kind:?} {rates:?}: boundary edge {e:?} missing"
            );
        }
    }

    #[test]
    fn quad_patterns_tile_the_domain() {
        for rates in [
            [1, 1, 1, 1],
            [2, 1, 1, 1],
            [1, 3, 1, 1],
            [2, 2, 2, 2],
            [1, 64, 1, 1],
            [64, 1, 1, 1],
            [5, 3, 7, 2],
            [1, 2, 1, 64],
            [8, 8, 8, 8],
            // Some edges at the inner rate, the others not: zipped.
            [6, 4, 5, 4],
            [6, 4, 6, 3],
            [2, 3, 1, 3],
        ] {
            for inner in [(1, 1), (2, 2), (9, 4)] {
                check(PatchKind::Quad, &rates, inner, false);
                check(PatchKind::Quad, &rates, inner, true);
            }
        }
    }

    #[test]
    fn triangle_patterns_tile_the_domain() {
        for rates in [
            [1, 1, 1],
            [2, 1, 1],
            [1, 1, 3],
            [3, 3, 3],
            [4, 4, 4],
            [64, 1, 1],
            [1, 64, 2],
            [5, 9, 7],
        ] {
            for inner in [(1, 1), (5, 5)] {
                check(PatchKind::Triangle, &rates, inner, false);
                check(PatchKind::Triangle, &rates, inner, true);
            }
        }
    }

    #[test]
    fn flips_shorten_long_diagonals() {
        // A unit cell embedded as a flat rhombus: diagonal 0–2 is 2 long, 1–3 only
        // 0.4, so the split along 0–2 must be flipped to 1–3.
        let uv = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let pos = [
            glam::Vec3::new(0.0, 0.0, 0.0),
            glam::Vec3::new(1.0, 0.2, 0.0),
            glam::Vec3::new(2.0, 0.0, 0.0),
            glam::Vec3::new(1.0, -0.2, 0.0),
        ];
        let mut tris = vec![[0, 1, 2], [0, 2, 3]];
        let mut scratch = FlipScratch::default();
        flip_long_edges(
            &mut tris,
            |v| pos[v as usize],
            |v| uv[v as usize],
            &mut scratch,
        );
        let mut edges: Vec<(u32, u32)> = tris
            .iter()
            .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
            .collect();
        edges.sort();
        edges.dedup();
        assert!(
            edges.contains(&(1, 3)) && !edges.contains(&(0, 2)),
            "{tris:?}"
        );
    }

    #[test]
    fn a_reused_pattern_is_made_again_only_from_other_arguments() {
        fn shape(p: &PatchPattern) -> String {
            format!(
                "{:?} {:?} {:?} {:?} {:?} {:?}",
                p.interior_uvs, p.triangles, p.grid_triangles, p.quads, p.ring_next, p.ring
            )
        }
        let fresh = |kind, rates: &[u32], inner| {
            let edges = boundary(kind, rates);
            let slices: Vec<&[BoundaryPoint]> = edges.iter().map(|e| &e[..]).collect();
            shape(&triangulate(kind, &slices, inner))
        };

        let mut reused = PatchPattern::default();
        for (kind, rates, inner) in [
            (PatchKind::Quad, &[4, 4, 4, 4][..], (4, 4)),
            (PatchKind::Quad, &[4, 4, 4, 4][..], (4, 4)),
            (PatchKind::Quad, &[4, 4, 4, 4][..], (5, 4)),
            (PatchKind::Quad, &[4, 3, 4, 4][..], (5, 4)),
            (PatchKind::Triangle, &[4, 3, 4][..], (5, 5)),
            (PatchKind::Triangle, &[4, 3, 4][..], (5, 5)),
            (PatchKind::Quad, &[4, 4, 4, 4][..], (4, 4)),
        ] {
            let edges = boundary(kind, rates);
            let slices: Vec<&[BoundaryPoint]> = edges.iter().map(|e| &e[..]).collect();
            triangulate_into(kind, &slices, inner, &mut reused);
            assert_eq!(shape(&reused), fresh(kind, rates, inner));
        }
    }

    #[test]
    fn uniform_quad_has_two_triangles_per_cell() {
        let edges = boundary(PatchKind::Quad, &[6, 6, 6, 6]);
        let slices: Vec<&[BoundaryPoint]> = edges.iter().map(|e| &e[..]).collect();
        let quad = triangulate(PatchKind::Quad, &slices, (6, 6));
        assert_eq!(quad.triangles.len() + 2 * quad.quads.len(), 72);
        // Every edge at the inner rate: the ring is cells too, each a (u, v) square of
        // side 1/6 with its corners counter-clockwise from its lower left, none left to
        // zip.
        assert!(quad.triangles.is_empty(), "{:?}", quad.triangles);
        assert_eq!(quad.quads.len(), 36);
        let mut uv_of = std::collections::HashMap::new();
        for p in edges.iter().flatten() {
            uv_of.insert(p.vertex, p.uv);
        }
        for (i, uv) in quad.interior_uvs.iter().enumerate() {
            uv_of.insert(INTERIOR | i as u32, *uv);
        }
        for q in &quad.quads {
            let [a, b, c, d] = q.map(|v| uv_of[&v]);
            let h = 1.0 / 6.0;
            for (p, (du, dv)) in [b, c, d].iter().zip([(h, 0.0), (h, h), (0.0, h)]) {
                assert!(
                    (p[0] - a[0] - du).abs() < 1e-6 && (p[1] - a[1] - dv).abs() < 1e-6,
                    "{q:?}"
                );
            }
        }
        // One edge off the inner rate: the ring is zipped as before.
        let edges = boundary(PatchKind::Quad, &[6, 6, 5, 6]);
        let slices: Vec<&[BoundaryPoint]> = edges.iter().map(|e| &e[..]).collect();
        let quad = triangulate(PatchKind::Quad, &slices, (6, 6));
        assert_eq!(quad.quads.len(), 16);
        let edges = boundary(PatchKind::Triangle, &[6, 6, 6]);
        let slices: Vec<&[BoundaryPoint]> = edges.iter().map(|e| &e[..]).collect();
        let tri = triangulate(PatchKind::Triangle, &slices, (6, 6));
        assert_eq!(tri.triangles.len() + tri.grid_triangles.len(), 36);
    }
}
