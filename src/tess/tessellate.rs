//! The tessellator: edge rates on the shared skeleton, shared points evaluated once,
//! per-patch patterns in parallel, assembly in face order.

use std::time::{Duration, Instant};

use glam::Vec3;
use rayon::prelude::*;

use super::edges::{
    self, lerp, CurveIncidence, DetHashMap, Patch, PatchKind, PatchRef, PointRef, Skeleton,
};
use super::options::TessOptions;
use super::pattern::{self, BoundaryPoint, VRef, INTERIOR};
use super::rates::{curve_segments, to_rate, CURVE_SAMPLES};
use super::{LimitSample, LimitSurface};
use crate::geometry::{SurfaceParam, TriMesh};
use crate::Result;

/// Two faces' normals at a shared point closer than this (cosine; ≈0.08°) are one
/// smooth normal and share one vertex; farther apart the point is on a crease and each
/// side gets its own vertex (same position bits, own normal).
const SMOOTH_NORMAL_COS: f32 = 1.0 - 1e-6;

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

fn eval(surface: &dyn LimitSurface, at: PatchRef, uv: [f32; 2]) -> LimitSample {
    surface.evaluate(at.face as usize, at.subface, uv)
}

fn param(at: PatchRef, uv: [f32; 2]) -> SurfaceParam {
    SurfaceParam {
        face: at.face,
        subface: at.subface,
        uv,
    }
}

/// The vertex copies of one shared point and which copy each incidence uses.
/// `incidences` = (patch, uv) per incidence, canonical first.
fn cluster(
    surface: &dyn LimitSurface,
    incidences: impl Iterator<Item = (PatchRef, [f32; 2])>,
    copies: &mut Vec<Vertex>,
    copy_of_slot: &mut Vec<u32>,
) {
    let first_copy = copies.len();
    let mut position = Vec3::ZERO;
    // (face, copy) of incidences seen so far: patches of one face share a vertex.
    let mut faces: Vec<(u32, u32)> = Vec::new();
    for (slot, (at, uv)) in incidences.enumerate() {
        if let Some(&(_, copy)) = faces.iter().find(|(f, _)| *f == at.face) {
            copy_of_slot.push(copy);
            continue;
        }
        let sample = eval(surface, at, uv);
        if slot == 0 {
            position = sample.position;
        }
        let found = copies[first_copy..]
            .iter()
            .position(|c| c.normal.dot(sample.normal) >= SMOOTH_NORMAL_COS);
        let copy = match found {
            Some(k) => (first_copy + k) as u32,
            None => {
                copies.push(Vertex {
                    position,
                    normal: sample.normal,
                    param: param(at, uv),
                });
                (copies.len() - 1) as u32
            }
        };
        faces.push((at.face, copy));
        copy_of_slot.push(copy);
    }
}

/// Vertices of one shared point (local copy indices).
struct PointVertices {
    copies: Vec<Vertex>,
    copy_of_slot: Vec<u32>,
}

/// Vertices of an edge curve's interior points: for incidence `slot` and point k
/// (1 ≤ k < rate), `index[slot * (rate − 1) + k − 1]` (local copy indices).
struct CurveVertices {
    copies: Vec<Vertex>,
    index: Vec<u32>,
}

/// All shared vertices, numbered globally: points first, then curve points.
struct SharedVertices {
    points: Vec<PointVertices>,
    curves: Vec<CurveVertices>,
    point_base: Vec<u32>,
    curve_base: Vec<u32>,
    count: u32,
}

impl SharedVertices {
    /// Evaluates every shared point and curve point once, from its canonical incidence.
    fn evaluate(surface: &dyn LimitSurface, skeleton: &Skeleton, rates: &[u32]) -> SharedVertices {
        let points: Vec<PointVertices> = skeleton
            .points
            .par_iter()
            .map(|p| {
                let mut v = PointVertices {
                    copies: Vec::new(),
                    copy_of_slot: Vec::with_capacity(p.incidences.len()),
                };
                let incidences = p.incidences.iter().map(|i| (i.patch, i.uv));
                cluster(surface, incidences, &mut v.copies, &mut v.copy_of_slot);
                v
            })
            .collect();
        let curves: Vec<CurveVertices> = skeleton
            .curves
            .par_iter()
            .zip(rates.par_iter())
            .map(|(c, &rate)| {
                let slots = c.incidences.len();
                let inner = rate as usize - 1;
                let mut copies = Vec::new();
                let mut index = vec![0u32; slots * inner];
                let mut copy_of_slot = Vec::with_capacity(slots);
                for k in 1..rate {
                    let t = k as f32 / rate as f32;
                    copy_of_slot.clear();
                    let incidences = c.incidences.iter().map(|i| (i.patch, i.uv_at(t)));
                    cluster(surface, incidences, &mut copies, &mut copy_of_slot);
                    for (slot, &copy) in copy_of_slot.iter().enumerate() {
                        index[slot * inner + k as usize - 1] = copy;
                    }
                }
                CurveVertices { copies, index }
            })
            .collect();
        let mut next = 0u32;
        let mut base = |n: usize| {
            let b = next;
            next += n as u32;
            b
        };
        let point_base = points.iter().map(|p| base(p.copies.len())).collect();
        let curve_base = curves.iter().map(|c| base(c.copies.len())).collect();
        SharedVertices {
            points,
            curves,
            point_base,
            curve_base,
            count: next,
        }
    }

    fn point_vertex(&self, r: PointRef) -> u32 {
        let p = r.point as usize;
        self.point_base[p] + self.points[p].copy_of_slot[r.slot as usize]
    }

    /// Vertex of point k (1 ≤ k < rate) of a curve, as seen from incidence `slot`.
    fn curve_vertex(&self, curve: u32, rate: u32, slot: u32, k: u32) -> u32 {
        let c = curve as usize;
        let inner = rate as usize - 1;
        self.curve_base[c] + self.curves[c].index[slot as usize * inner + k as usize - 1]
    }

    fn position(&self, v: u32) -> Vec3 {
        let find = |bases: &[u32]| bases.partition_point(|&b| b <= v) - 1;
        if v < self.curve_base.first().copied().unwrap_or(self.count) {
            let i = find(&self.point_base);
            self.points[i].copies[(v - self.point_base[i]) as usize].position
        } else {
            let i = find(&self.curve_base);
            self.curves[i].copies[(v - self.curve_base[i]) as usize].position
        }
    }

    fn crease_duplicates(&self, rates: &[u32]) -> usize {
        let at_points: usize = self.points.iter().map(|p| p.copies.len() - 1).sum();
        let on_curves: usize = self
            .curves
            .iter()
            .zip(rates)
            .map(|(c, &r)| c.copies.len() - (r as usize - 1))
            .sum();
        at_points + on_curves
    }

    fn all(&self) -> impl Iterator<Item = &Vertex> {
        let points = self.points.iter().flat_map(|p| &p.copies);
        points.chain(self.curves.iter().flat_map(|c| &c.copies))
    }
}

fn curve_samples(surface: &dyn LimitSurface, canonical: &CurveIncidence) -> [Vec3; CURVE_SAMPLES] {
    std::array::from_fn(|i| {
        let t = i as f32 / (CURVE_SAMPLES - 1) as f32;
        eval(surface, canonical.patch, canonical.uv_at(t)).position
    })
}

/// The fractional rates of a patch's interior, from its mid-lines, per direction.
fn inner_segments(surface: &dyn LimitSurface, patch: &Patch, opts: &TessOptions) -> (f32, f32) {
    let line = |a: [f32; 2], b: [f32; 2]| {
        let samples: [Vec3; CURVE_SAMPLES] = std::array::from_fn(|i| {
            let t = i as f32 / (CURVE_SAMPLES - 1) as f32;
            eval(
                surface,
                patch.at,
                [lerp(a[0], b[0], t), lerp(a[1], b[1], t)],
            )
            .position
        });
        curve_segments(&samples, opts)
    };
    match patch.kind {
        PatchKind::Quad => (line([0.0, 0.5], [1.0, 0.5]), line([0.5, 0.0], [0.5, 1.0])),
        PatchKind::Triangle => {
            // Each mid-line is half as long as the edge it parallels.
            let n = 2.0
                * line([0.5, 0.0], [0.0, 0.5])
                    .max(line([0.5, 0.0], [0.5, 0.5]))
                    .max(line([0.0, 0.5], [0.5, 0.5]));
            (n, n)
        }
    }
}

/// The boundary of a patch: per patch edge, the shared vertices from corner k to
/// corner k+1 (inclusive) with this patch's (u, v) for each.
fn patch_boundary(
    patch: &Patch,
    skeleton: &Skeleton,
    rates: &[u32],
    shared: &SharedVertices,
) -> Vec<Vec<BoundaryPoint>> {
    let corner_uvs = patch.kind.corner_uvs();
    let n = patch.corners.len();
    (0..n)
        .map(|k| {
            let (uv_start, uv_end) = (corner_uvs[k], corner_uvs[(k + 1) % n]);
            let mut line = vec![BoundaryPoint {
                vertex: shared.point_vertex(patch.corners[k]),
                uv: uv_start,
            }];
            let edge = &patch.edges[k];
            for (p, piece) in edge.pieces.iter().enumerate() {
                if let (true, Some(m)) = (p > 0, edge.midpoint) {
                    line.push(BoundaryPoint {
                        vertex: shared.point_vertex(m),
                        uv: [
                            0.5 * (uv_start[0] + uv_end[0]),
                            0.5 * (uv_start[1] + uv_end[1]),
                        ],
                    });
                }
                let rate = rates[piece.curve as usize];
                let incidence =
                    &skeleton.curves[piece.curve as usize].incidences[piece.slot as usize];
                let mut push = |k: u32| {
                    line.push(BoundaryPoint {
                        vertex: shared.curve_vertex(piece.curve, rate, piece.slot, k),
                        uv: incidence.uv_at(k as f32 / rate as f32),
                    })
                };
                if piece.reversed {
                    (1..rate).rev().for_each(&mut push);
                } else {
                    (1..rate).for_each(&mut push);
                }
            }
            line.push(BoundaryPoint {
                vertex: shared.point_vertex(patch.corners[(k + 1) % n]),
                uv: uv_end,
            });
            line
        })
        .collect()
}

/// Upper bound on the vertices of all patches (boundaries included), from the rates
/// the patterns will use.
fn vertex_bound(patches: &[Patch], inner_rates: &[(u32, u32)], rates: &[u32]) -> u64 {
    patches
        .iter()
        .zip(inner_rates)
        .map(|(patch, &(iu, iv))| {
            let edge_rate = |k: usize| -> u64 {
                let pieces = &patch.edges[k].pieces;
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

/// Dices one patch: its interior vertices (local) and triangles (shared vertices by
/// global index, interior ones flagged with [`INTERIOR`]).
fn dice_patch(
    surface: &dyn LimitSurface,
    patch: &Patch,
    inner: (u32, u32),
    skeleton: &Skeleton,
    rates: &[u32],
    shared: &SharedVertices,
) -> (Vec<Vertex>, Vec<[VRef; 3]>) {
    let boundary = patch_boundary(patch, skeleton, rates, shared);
    let pat = pattern::triangulate(patch.kind, &boundary, inner);
    let vertices: Vec<Vertex> = pat
        .interior_uvs
        .iter()
        .map(|&uv| {
            let s = eval(surface, patch.at, uv);
            Vertex {
                position: s.position,
                normal: s.normal,
                param: param(patch.at, uv),
            }
        })
        .collect();
    let mut triangles = pat.triangles;
    // Flips only among the ring (stitched) triangles, where long diagonals arise (e.g.
    // the acute centre corner of an n-gon sub-face); grid cells are split along their
    // shorter diagonal below.
    let mut on_boundary: DetHashMap<VRef, (Vec3, [f32; 2])> = DetHashMap::default();
    for p in boundary.iter().flatten() {
        on_boundary.insert(p.vertex, (shared.position(p.vertex), p.uv));
    }
    let local = |v: VRef| &vertices[(v & !INTERIOR) as usize];
    let position = |v: VRef| {
        if v & INTERIOR != 0 {
            local(v).position
        } else {
            on_boundary[&v].0
        }
    };
    let uv = |v: VRef| {
        if v & INTERIOR != 0 {
            local(v).param.uv
        } else {
            on_boundary[&v].1
        }
    };
    pattern::flip_long_edges(&mut triangles, &position, &uv);
    triangles.reserve(pat.grid_triangles.len() + 2 * pat.quads.len());
    triangles.extend(&pat.grid_triangles);
    for q in &pat.quads {
        let p = q.map(position);
        if p[0].distance_squared(p[2]) <= p[1].distance_squared(p[3]) {
            triangles.extend([[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
        } else {
            triangles.extend([[q[0], q[1], q[3]], [q[1], q[2], q[3]]]);
        }
    }
    (vertices, triangles)
}

/// Tessellates every non-hole face of `surface`.
pub fn tessellate(surface: &dyn LimitSurface, opts: &TessOptions) -> Result<Tessellation> {
    let start = Instant::now();
    opts.validate()?;
    let max_rate = opts.max_rate();
    let skeleton = edges::build(surface)?;

    // 1. Rates: each curve from its canonical incidence (so both sides agree), each
    //    patch interior from its mid-lines.
    let rates: Vec<u32> = skeleton
        .curves
        .par_iter()
        .map(|c| {
            let samples = curve_samples(surface, &c.incidences[0]);
            to_rate(curve_segments(&samples, opts), max_rate)
        })
        .collect();
    let inner_rates: Vec<(u32, u32)> = skeleton
        .patches
        .par_iter()
        .map(|patch| {
            let (su, sv) = inner_segments(surface, patch, opts);
            (to_rate(su, max_rate), to_rate(sv, max_rate))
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

    // 2. Shared vertices: evaluated once; other faces index them (or, on a crease,
    //    copy their position bits).
    let shared = SharedVertices::evaluate(surface, &skeleton, &rates);

    // 3. Patches, in parallel; interior vertices local to each patch.
    let patterns: Vec<(Vec<Vertex>, Vec<[VRef; 3]>)> = skeleton
        .patches
        .par_iter()
        .zip(inner_rates.par_iter())
        .map(|(patch, &inner)| dice_patch(surface, patch, inner, &skeleton, &rates, &shared))
        .collect();

    // 4. Assembly in face order: shared vertices, then each patch's interior.
    let interior_total: usize = patterns.iter().map(|(v, _)| v.len()).sum();
    let triangle_total: usize = patterns.iter().map(|(_, t)| t.len()).sum();
    let vertex_total = shared.count as usize + interior_total;
    let mut positions = Vec::with_capacity(vertex_total);
    let mut normals = Vec::with_capacity(vertex_total);
    let mut params = Vec::with_capacity(vertex_total);
    let mut push = |v: &Vertex| {
        positions.push(v.position);
        normals.push(v.normal);
        params.push(v.param);
    };
    shared.all().for_each(&mut push);
    let mut triangles = Vec::with_capacity(triangle_total);
    let mut base = shared.count;
    for (verts, tris) in &patterns {
        verts.iter().for_each(&mut push);
        let resolve = |v: VRef| {
            if v & INTERIOR != 0 {
                base + (v & !INTERIOR)
            } else {
                v
            }
        };
        triangles.extend(tris.iter().map(|t| t.map(resolve)));
        base += verts.len() as u32;
    }

    let stats = TessStats {
        triangles: triangles.len(),
        vertices: positions.len(),
        crease_duplicates: shared.crease_duplicates(&rates),
        patches: skeleton.patches.len(),
        edge_curves: skeleton.curves.len(),
        max_edge_rate: rates.iter().copied().max().unwrap_or(0),
        elapsed: start.elapsed(),
    };
    Ok(Tessellation {
        mesh: TriMesh {
            positions,
            normals: Some(normals),
            params: Some(params),
            triangles,
            material: 0,
        },
        stats,
    })
}
