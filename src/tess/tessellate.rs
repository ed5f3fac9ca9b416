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

/// Tessellates every non-hole face of `surface`.
pub fn tessellate(surface: &dyn LimitSurface, opts: &TessOptions) -> Result<Tessellation> {
    let start = Instant::now();
    opts.validate()?;
    let max_rate = opts.max_rate();
    let Skeleton {
        points,
        curves,
        patches,
    } = edges::build(surface)?;

    // 1. Rates, from the canonical incidence of each curve (so both sides agree).
    let rates: Vec<u32> = curves
        .par_iter()
        .map(|c| {
            to_rate(
                curve_segments(&curve_samples(surface, &c.incidences[0]), opts),
                max_rate,
            )
        })
        .collect();

    // 2. Shared vertices: each point and curve point evaluated once from its canonical
    //    incidence; other faces index it (or, on a crease, copy its position bits).
    let point_vertices: Vec<PointVertices> = points
        .par_iter()
        .map(|p| {
            let mut v = PointVertices {
                copies: Vec::new(),
                copy_of_slot: Vec::with_capacity(p.incidences.len()),
            };
            cluster(
                surface,
                p.incidences.iter().map(|i| (i.patch, i.uv)),
                &mut v.copies,
                &mut v.copy_of_slot,
            );
            v
        })
        .collect();
    let curve_vertices: Vec<CurveVertices> = curves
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
                cluster(
                    surface,
                    c.incidences.iter().map(|i| (i.patch, i.uv_at(t))),
                    &mut copies,
                    &mut copy_of_slot,
                );
                for (slot, &copy) in copy_of_slot.iter().enumerate() {
                    index[slot * inner + k as usize - 1] = copy;
                }
            }
            CurveVertices { copies, index }
        })
        .collect();

    // Global numbering: shared points, then curve points, then patch interiors.
    let mut point_base = Vec::with_capacity(points.len());
    let mut curve_base = Vec::with_capacity(curves.len());
    let mut next = 0u32;
    for p in &point_vertices {
        point_base.push(next);
        next += p.copies.len() as u32;
    }
    for c in &curve_vertices {
        curve_base.push(next);
        next += c.copies.len() as u32;
    }
    let shared_count = next;
    let crease_duplicates = point_vertices
        .iter()
        .map(|p| p.copies.len().saturating_sub(1))
        .sum::<usize>()
        + curve_vertices
            .iter()
            .zip(&rates)
            .map(|(c, &r)| c.copies.len() - (r as usize - 1))
            .sum::<usize>();

    let point_vertex = |r: PointRef| -> u32 {
        point_base[r.point as usize]
            + point_vertices[r.point as usize].copy_of_slot[r.slot as usize]
    };

    let shared_position = |v: u32| -> Vec3 {
        // Shared vertices are numbered points first, then curves (see above).
        let find = |bases: &[u32], v: u32| bases.partition_point(|&b| b <= v) - 1;
        if v < curve_base.first().copied().unwrap_or(shared_count) {
            let i = find(&point_base, v);
            point_vertices[i].copies[(v - point_base[i]) as usize].position
        } else {
            let i = find(&curve_base, v);
            curve_vertices[i].copies[(v - curve_base[i]) as usize].position
        }
    };

    // Inner rates, and a bound on the output before anything large is allocated: vertex
    // indices (and the interior flag bit) must fit in 31 bits.
    let inner_rates: Vec<(u32, u32)> = patches
        .par_iter()
        .map(|patch| {
            let (su, sv) = inner_segments(surface, patch, opts);
            (to_rate(su, max_rate), to_rate(sv, max_rate))
        })
        .collect();
    let patch_vertices: u64 = patches
        .iter()
        .zip(&inner_rates)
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
        .sum();
    if patch_vertices >= INTERIOR as u64 {
        return Err(crate::Error::Usage(format!(
            "tessellation would have about {patch_vertices} vertices (limit 2^31): lower \
             max_level or raise the dicing rate"
        )));
    }

    // 3. Patches, in parallel; interior vertices local to each patch.
    let patterns: Vec<(Vec<Vertex>, Vec<[VRef; 3]>)> = patches
        .par_iter()
        .zip(inner_rates.par_iter())
        .map(|(patch, &inner)| {
            let corner_uvs = patch.kind.corner_uvs();
            let n = patch.corners.len();
            let boundary: Vec<Vec<BoundaryPoint>> = (0..n)
                .map(|k| {
                    let mut line = vec![BoundaryPoint {
                        vertex: point_vertex(patch.corners[k]),
                        uv: corner_uvs[k],
                    }];
                    let edge = &patch.edges[k];
                    for (p, piece) in edge.pieces.iter().enumerate() {
                        if p > 0 {
                            if let Some(m) = edge.midpoint {
                                let c = corner_uvs[k];
                                let d = corner_uvs[(k + 1) % n];
                                line.push(BoundaryPoint {
                                    vertex: point_vertex(m),
                                    uv: [0.5 * (c[0] + d[0]), 0.5 * (c[1] + d[1])],
                                });
                            }
                        }
                        let rate = rates[piece.curve as usize];
                        let inc = &curves[piece.curve as usize].incidences[piece.slot as usize];
                        let cv = &curve_vertices[piece.curve as usize];
                        let base = curve_base[piece.curve as usize];
                        let inner = rate as usize - 1;
                        let mut push = |k: u32| {
                            line.push(BoundaryPoint {
                                vertex: base
                                    + cv.index[piece.slot as usize * inner + k as usize - 1],
                                uv: inc.uv_at(k as f32 / rate as f32),
                            })
                        };
                        if piece.reversed {
                            (1..rate).rev().for_each(&mut push);
                        } else {
                            (1..rate).for_each(&mut push);
                        }
                    }
                    line.push(BoundaryPoint {
                        vertex: point_vertex(patch.corners[(k + 1) % n]),
                        uv: corner_uvs[(k + 1) % n],
                    });
                    line
                })
                .collect();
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
            // Flips only among the ring (stitched) triangles, where long diagonals arise
            // (e.g. the acute centre corner of an n-gon sub-face); grid cells were split
            // along their shorter diagonal. Shared (boundary) vertices: position and this
            // patch's uv.
            let mut shared: DetHashMap<VRef, (Vec3, [f32; 2])> = DetHashMap::default();
            for p in boundary.iter().flatten() {
                shared.insert(p.vertex, (shared_position(p.vertex), p.uv));
            }
            let local = |v: VRef| &vertices[(v & !INTERIOR) as usize];
            pattern::flip_long_edges(
                &mut triangles,
                &|v| {
                    if v & INTERIOR != 0 {
                        local(v).position
                    } else {
                        shared[&v].0
                    }
                },
                &|v| {
                    if v & INTERIOR != 0 {
                        local(v).param.uv
                    } else {
                        shared[&v].1
                    }
                },
            );
            triangles.reserve(pat.grid_triangles.len() + 2 * pat.quads.len());
            triangles.extend(&pat.grid_triangles);
            for q in &pat.quads {
                // Grid cells are interior: all four corners are local vertices.
                let p = q.map(|v| vertices[(v & !INTERIOR) as usize].position);
                if p[0].distance_squared(p[2]) <= p[1].distance_squared(p[3]) {
                    triangles.extend([[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
                } else {
                    triangles.extend([[q[0], q[1], q[3]], [q[1], q[2], q[3]]]);
                }
            }
            (vertices, triangles)
        })
        .collect();

    // 4. Assembly in face order.
    let interior_total: usize = patterns.iter().map(|(v, _)| v.len()).sum();
    let triangle_total: usize = patterns.iter().map(|(_, t)| t.len()).sum();
    let vertex_total = shared_count as usize + interior_total;
    debug_assert!(vertex_total < INTERIOR as usize, "bounded above");
    let mut positions = Vec::with_capacity(vertex_total);
    let mut normals = Vec::with_capacity(vertex_total);
    let mut params = Vec::with_capacity(vertex_total);
    let mut push = |v: &Vertex| {
        positions.push(v.position);
        normals.push(v.normal);
        params.push(v.param);
    };
    point_vertices
        .iter()
        .flat_map(|p| &p.copies)
        .for_each(&mut push);
    curve_vertices
        .iter()
        .flat_map(|c| &c.copies)
        .for_each(&mut push);
    let mut triangles = Vec::with_capacity(triangle_total);
    let mut base = shared_count;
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
        crease_duplicates,
        patches: patches.len(),
        edge_curves: curves.len(),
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
