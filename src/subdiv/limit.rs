//! Limit positions and unit limit normals at the vertices of a level whose rules no
//! longer change (every sharpness 0 or infinite from here on), from the schemes' limit
//! and tangent masks.
//!
//! Normals: at smooth and dart vertices `t1 × t2`; at crease vertices each side of the
//! crease has its own tangent plane (along-crease tangent × that side's cross tangent)
//! and the normal is the normalized mean of the one-sided normals; at corners the same
//! over the sectors between sharp edges, each sector's plane spanned by its two bounding
//! crease tangents. All oriented by the face winding.

use std::cell::RefCell;

use glam::DVec3;

use super::crease::{self, Rule};
use super::level::Level;
use super::rules::{ring_vertices, Rules};
use super::stencil::{apply_mask, Mask};

/// A point on the limit surface with its unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitPoint {
    pub position: DVec3,
    pub normal: DVec3,
    /// The rule the vertex follows (for diagnostics and reference comparisons).
    pub rule: Rule,
}

thread_local! {
    /// Limit and tangent masks reused across calls: limit points are computed for every
    /// vertex of a level, and allocating them dominated the pass.
    static MASKS: RefCell<[Mask; 3]> = RefCell::new([
        Mask::with_capacity(64),
        Mask::with_capacity(64),
        Mask::with_capacity(64),
    ]);
}

/// Limit position and normal of vertex `v` of `level`, or `None` where there is no limit
/// surface (isolated vertices, vertices only touching holes).
pub fn limit_point(
    level: &Level,
    rules: &dyn Rules,
    positions: &[DVec3],
    v: u32,
) -> Option<LimitPoint> {
    if !level.has_limit(v) {
        return None;
    }
    Some(limit_point_on_surface(level, rules, positions, v))
}

/// [`limit_point`] of a vertex known to have a limit surface ([`Level::has_limit`]).
pub fn limit_point_on_surface(
    level: &Level,
    rules: &dyn Rules,
    positions: &[DVec3],
    v: u32,
) -> LimitPoint {
    let rule = level.rule[v as usize];
    if matches!(rule, Rule::Smooth | Rule::Dart) && !rules.is_interpolating() {
        if let Some([position, t1, t2]) = rules.smooth_limit_frame_at(level, v, positions) {
            let normal = t1
                .cross(t2)
                .try_normalize()
                .or_else(|| fan_normal(level, positions, v, 0, usize::MAX).try_normalize())
                .unwrap_or(DVec3::NAN);
            return LimitPoint {
                position,
                normal,
                rule,
            };
        }
    }
    // Rules never evaluate limit points themselves, so the masks are never borrowed twice.
    MASKS.with(|masks| {
        let [mask, t1, t2] = &mut *masks.borrow_mut();
        mask.clear();
        t1.clear();
        t2.clear();
        let tangents = !rules.is_interpolating() && matches!(rule, Rule::Smooth | Rule::Dart);
        match rule {
            Rule::Smooth | Rule::Dart if tangents => {
                rules.smooth_limit_frame(level, v, mask, t1, t2)
            }
            Rule::Smooth | Rule::Dart => rules.smooth_limit(level, v, mask),
            Rule::Crease => {
                let pair = crease::crease_pair(&level.ring_sharpness(v));
                rules.crease_limit(level, v, pair, mask)
            }
            Rule::Corner => mask.push((v, 1.0)),
        }
        let position = apply_mask(mask, positions);
        // The fan of face normals: the normal of interpolating schemes, and the fallback
        // where tangents degenerate (computed only then).
        let fan = || fan_normal(level, positions, v, 0, usize::MAX);
        let normal = if rules.is_interpolating() {
            None
        } else {
            match rule {
                Rule::Smooth | Rule::Dart => {
                    Some(apply_mask(t1, positions).cross(apply_mask(t2, positions)))
                }
                Rule::Crease | Rule::Corner => {
                    let sectors = sharp_sectors(level, rules, positions, v);
                    (!sectors.is_empty()).then(|| sectors.iter().map(|s| s.normal).sum())
                }
            }
        };
        let normal = normal
            .and_then(DVec3::try_normalize)
            .or_else(|| fan().try_normalize())
            .unwrap_or(DVec3::NAN);
        LimitPoint {
            position,
            normal,
            rule,
        }
    })
}

/// The unit normal of the surface spanned counter-clockwise from ring edge `lead` to `trail`.
fn one_sided_normal(
    level: &Level,
    rules: &dyn Rules,
    positions: &[DVec3],
    v: u32,
    lead: usize,
    trail: usize,
) -> DVec3 {
    let ring = ring_vertices(level, v);
    let along = positions[ring[lead] as usize] - positions[ring[trail] as usize];
    let mut t = Mask::new();
    rules.crease_cross_tangent(level, v, lead, trail, &mut t);
    let across = apply_mask(&t, positions);
    along.cross(across).try_normalize().unwrap_or(DVec3::ZERO)
}

/// The part of a vertex's neighbourhood between two consecutive sharp edges: faces
/// `first .. first + count` of its ring (counter-clockwise), with that part's own unit
/// limit normal. At an infinitely sharp crease or corner each sector is a smooth piece of
/// surface with its own tangent plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sector {
    pub first: usize,
    pub count: usize,
    pub normal: DVec3,
}

/// The sectors of a crease or corner vertex (empty for smooth and dart vertices, and for
/// corners without two sharp edges). Crease sectors: along-crease tangent × the side's
/// cross tangent; corner sectors: the plane of the two bounding crease tangents.
pub fn sharp_sectors(level: &Level, rules: &dyn Rules, positions: &[DVec3], v: u32) -> Vec<Sector> {
    let rule = level.rule[v as usize];
    if !matches!(rule, Rule::Crease | Rule::Corner) || rules.is_interpolating() {
        return Vec::new();
    }
    let sharp = level.ring_sharpness(v);
    let ring = ring_vertices(level, v);
    let n_edges = ring.len();
    let n_faces = level.topo.vertex_ring(v).len();
    let sharp_edges: Vec<usize> = (0..n_edges)
        .filter(|&i| crease::is_sharp(sharp[i]))
        .collect();
    if sharp_edges.len() < 2 {
        return Vec::new();
    }
    let p = positions[v as usize];
    let mut sectors = Vec::new();
    for (k, &lead) in sharp_edges.iter().enumerate() {
        let trail = sharp_edges[(k + 1) % sharp_edges.len()];
        let span = (trail + n_edges - lead) % n_edges;
        // At a boundary vertex the span from the last edge back to the first has no faces.
        if lead >= n_faces || span == 0 {
            continue;
        }
        let fan = fan_normal(level, positions, v, lead, span);
        let normal = if rule == Rule::Crease {
            one_sided_normal(level, rules, positions, v, lead, trail)
        } else {
            let (a, b) = (
                positions[ring[lead] as usize] - p,
                positions[ring[trail] as usize] - p,
            );
            let plane = a.cross(b);
            match plane.try_normalize() {
                // A sector of nearly π: the two crease tangents do not span a plane.
                Some(n) if plane.length() > 1e-3 * a.length() * b.length() => {
                    if n.dot(fan) < 0.0 {
                        -n
                    } else {
                        n
                    }
                }
                _ => fan.try_normalize().unwrap_or(DVec3::ZERO),
            }
        };
        sectors.push(Sector {
            first: lead,
            count: span,
            normal,
        });
    }
    sectors
}

/// Σ of face-corner normals (a − v) × (b − v) over `count` faces of the ring starting at
/// `first` (all faces when `count` is usize::MAX), skipping holes.
fn fan_normal(level: &Level, positions: &[DVec3], v: u32, first: usize, count: usize) -> DVec3 {
    let t = &level.topo;
    let ring = t.vertex_ring(v);
    let n = ring.len();
    let p = positions[v as usize];
    let mut sum = DVec3::ZERO;
    for k in 0..count.min(n) {
        let h = ring[(first + k) % n];
        if level.hole[t.half_edge(h).face as usize] {
            continue;
        }
        let a = positions[t.dest(h) as usize];
        let b = positions[t.half_edge(t.prev(h)).origin as usize];
        sum += (a - p).cross(b - p).try_normalize().unwrap_or(DVec3::ZERO);
    }
    sum
}
