//! [`SubdivSurface`]: a validated cage with its tags and options, ready for refinement,
//! limit evaluation and tessellation.

use glam::{DVec2, DVec3, Vec3};
use rayon::prelude::*;
use std::collections::HashMap;

use crate::geometry::{SurfaceParam, TriMesh};
use crate::mesh::{BoundaryMode, Cage, CreaseMethod, Tags, Topology};
use crate::tess::Domain;
use crate::{Error, Result};

use super::bilinear::Bilinear;
use super::butterfly::{self, Butterfly};
use super::catmull_clark::CatmullClark;
use super::doo_sabin::{self, DooSabin};
use super::level::Level;
use super::limit::{limit_point, limit_point_on_surface, sharp_sectors, LimitPoint, Sector};
use super::loop_scheme::Loop;
use super::rules::{Rules, Split};
use super::stencil::Stencils;
use super::{Options, Scheme};

/// The rules of a scheme (Doo–Sabin and butterfly refine through `SubdivSurface::refine_step`).
pub fn rules_for(options: &Options, _source: &str) -> Result<Box<dyn Rules>> {
    match options.scheme {
        Scheme::CatmullClark => Ok(Box::new(CatmullClark)),
        Scheme::Loop => Ok(Box::new(Loop {
            weights: options.loop_weights,
        })),
        Scheme::Bilinear => Ok(Box::new(Bilinear)),
        Scheme::DooSabin => Ok(Box::new(DooSabin)),
        Scheme::Butterfly => Ok(Box::new(Butterfly::new(options.butterfly_tension as f64))),
    }
}

/// A subdivision surface over a validated cage.
pub struct SubdivSurface {
    /// Distinguishes surfaces in the per-thread evaluation cache.
    id: u64,
    cage: Cage,
    options: Options,
    boundary: BoundaryMode,
    crease_method: CreaseMethod,
    rules: Box<dyn Rules>,
    base: Level,
    base_positions: Vec<DVec3>,
    /// Limit point per cage vertex (None where there is no limit surface).
    limits: Vec<Option<LimitPoint>>,
    limit_positions: Vec<Vec3>,
    /// The level of the original cage that `base` is (see [`SubdivSurface::decayed_cage`]).
    cage_level: usize,
    /// Doo–Sabin's per-face feature covers, built on first use (empty for other schemes).
    feature_covers: super::doo_sabin_eval::FeatureCovers,
}

/// The most faces a [`SubdivSurface::decayed_cage`] may have (2¹⁷): a little more than a
/// closed cube's level 7 (24·4⁶ + 2 = 98 306 faces; sharpness 6.5 needs 7 levels). Each
/// level-K face is at least one patch, so beyond this the uniform fallback is cheaper.
pub const MAX_DECAYED_FACES: usize = 1 << 17;

impl SubdivSurface {
    /// Validate the cage and tags for the scheme and compute the cage's limit points.
    pub fn new(cage: Cage, tags: &Tags, options: Options) -> Result<Self> {
        let source = cage.source.clone();
        let rules = rules_for(&options, &source)?;
        let boundary = options.boundary.or(tags.boundary).unwrap_or_default();
        let crease_method = options
            .crease_method
            .or(tags.crease_method)
            .unwrap_or_default();
        let topo = Topology::new(&cage)?;
        if rules.split() == Split::Triangles {
            if let Some(f) = (0..topo.face_count()).find(|&f| topo.face_size(f) != 3) {
                return Err(Error::cage(
                    &source,
                    format!("face {f}"),
                    format!(
                        "the {} scheme needs triangles; this face has {} vertices",
                        options.scheme,
                        topo.face_size(f)
                    ),
                ));
            }
        }
        let mut features = topo.feature_sharpness(&source, tags)?;
        // Boundary rules (OpenSubdiv's Far factory): boundary edges are infinitely sharp;
        // edge-and-corner also pins valence-2 corners; `none` leaves no surface on faces
        // touching the boundary (for schemes whose vertices move).
        for e in 0..topo.edge_count() as u32 {
            if topo.is_boundary_edge(e) {
                features.edge[e as usize] = crate::mesh::tags::SHARPNESS_INFINITE;
            }
        }
        for v in 0..topo.vertex_count() as u32 {
            if !topo.is_boundary_vertex(v) {
                continue;
            }
            match boundary {
                BoundaryMode::EdgeAndCorner if topo.vertex_ring(v).len() == 1 => {
                    features.vertex[v as usize] = crate::mesh::tags::SHARPNESS_INFINITE;
                }
                BoundaryMode::None if !rules.is_interpolating() => {
                    for f in topo.vertex_faces(v) {
                        features.hole[f as usize] = true;
                    }
                }
                _ => {}
            }
        }
        let base = Level::new(topo, features.edge, features.vertex, features.hole);
        let base_positions: Vec<DVec3> = cage.positions.iter().map(|p| p.as_dvec3()).collect();
        Ok(Self::from_base(
            cage,
            options,
            boundary,
            crease_method,
            rules,
            base,
            base_positions,
        ))
    }

    /// A surface over an already validated level (boundary sharpening and holes applied)
    /// with its positions; `cage` holds the same faces (its f32 positions are for display
    /// only: refinement and evaluation read `base_positions`).
    fn from_base(
        cage: Cage,
        options: Options,
        boundary: BoundaryMode,
        crease_method: CreaseMethod,
        rules: Box<dyn Rules>,
        base: Level,
        base_positions: Vec<DVec3>,
    ) -> Self {
        let cover_slots = if options.scheme == Scheme::DooSabin {
            base.topo.face_count()
        } else {
            0
        };
        static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let mut surface = SubdivSurface {
            id: NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            cage,
            options,
            boundary,
            crease_method,
            rules,
            base,
            base_positions,
            limits: Vec::new(),
            limit_positions: Vec::new(),
            cage_level: 0,
            feature_covers: super::doo_sabin_eval::FeatureCovers::new(cover_slots),
        };
        surface.limits = surface.limits_of_level(0).1;
        surface.limit_positions = surface
            .limits
            .iter()
            .map(|l| l.map_or(Vec3::NAN, |l| l.position.as_vec3()))
            .collect();
        surface
    }

    pub(crate) fn id(&self) -> u64 {
        self.id
    }
    pub(crate) fn feature_covers(&self) -> &super::doo_sabin_eval::FeatureCovers {
        &self.feature_covers
    }
    pub fn cage(&self) -> &Cage {
        &self.cage
    }
    pub fn options(&self) -> &Options {
        &self.options
    }
    pub fn scheme(&self) -> Scheme {
        self.options.scheme
    }
    /// The boundary mode in effect (options, else the cage's tag, else the default).
    pub fn boundary(&self) -> BoundaryMode {
        self.boundary
    }
    pub fn crease_method(&self) -> CreaseMethod {
        self.crease_method
    }
    pub fn rules(&self) -> &dyn Rules {
        self.rules.as_ref()
    }
    /// Level 0: the cage topology with boundary sharpening applied.
    pub fn base_level(&self) -> &Level {
        &self.base
    }
    pub fn base_positions(&self) -> &[DVec3] {
        &self.base_positions
    }
    pub fn is_hole(&self, face: usize) -> bool {
        self.base.hole[face]
    }

    /// Whether `evaluate` (the `LimitSurface` impl) is exact on every non-hole face.
    /// Doo–Sabin's evaluator is exact on a face whose corners have smooth cage stars
    /// (holes do not count), and on a face next to infinitely sharp creases, boundaries
    /// and corner vertices whose level-1 nodes (and crease-sector triangles, at crease
    /// vertices with sectors of three or more faces) tile it, or whose corners are all
    /// one-face sectors (a flat face), or a quad or triangle with one one-face-sector
    /// corner next to other faces (an open grid's corner in edge-only mode: its chain node,
    /// or its two crease sectors, over most of the chart and a flat part at the corner, a
    /// documented convention exact to the chain's planarity, docs/tessellation.md
    /// "One-face sectors next to other features"), or that lies next to an isolated sharp
    /// edge with darts at both ends (docs/tessellation.md "Darts"); true when every
    /// non-hole face is one of these (`doo_sabin_eval::exact_everywhere`). Next to
    /// semi-sharp features it is false, but its [`SubdivSurface::decayed_cage`] may be
    /// exact ([`SubdivSurface::into_exact`]); elsewhere (other darts: see `into_exact`)
    /// callers tessellate the uniform limit mesh instead.
    pub fn has_exact_evaluation(&self) -> bool {
        self.options.scheme != Scheme::DooSabin || super::doo_sabin_eval::exact_everywhere(self)
    }

    /// The number of uniform levels after which no semi-sharp sharpness is left: the first
    /// refined level whose every edge and vertex sharpness is 0 or infinite (decay as
    /// [`SubdivSurface::refine`] applies it, uniform or Chaikin); 0 without semi-sharp
    /// tags. Each level lowers every tagged value by at least 1 (Doo–Sabin's chord of a
    /// crease vertex takes the mean of its finite sides only, `crease::chord_sharpness`,
    /// so it decays with them); `None` when a level still has them past
    /// [`MAX_DECAYED_FACES`] faces (as [`SubdivSurface::decayed_cage`] gives up there).
    pub fn semi_sharp_levels(&self) -> Option<usize> {
        let mut level = self.base.clone();
        let mut k = 0;
        while level.max_semi_sharpness() > 0.0 {
            if level.topo.face_count() > MAX_DECAYED_FACES {
                return None;
            }
            level = self.refine_step(&level).0;
            k += 1;
        }
        Some(k)
    }

    /// The *decayed cage*: this surface's level-K refinement (K =
    /// [`SubdivSurface::semi_sharp_levels`]) taken as a cage of its own — same scheme,
    /// options, boundary mode and crease method; the level's holes and its infinitely
    /// sharp edges and corners carried over; no semi-sharp sharpness left. It is the same
    /// limit surface (its level m is this surface's level K + m, to the bit), but its faces
    /// are the level-K faces, and every rule from there on is smooth or infinitely sharp,
    /// so Doo–Sabin's evaluator can be exact on it where it is not on the cage
    /// (docs/tessellation.md, "Doo-Sabin over the decayed cage"). `None` when there is
    /// nothing semi-sharp (K = 0) or when level K would have more than
    /// [`MAX_DECAYED_FACES`] faces.
    pub fn decayed_cage(&self) -> Option<SubdivSurface> {
        let mut level = self.base.clone();
        let mut positions = self.base_positions.clone();
        let mut k = 0;
        while level.max_semi_sharpness() > 0.0 {
            let (child, stencils) = self.refine_step(&level);
            if child.topo.face_count() > MAX_DECAYED_FACES {
                return None;
            }
            positions = stencils.apply(&positions);
            level = child;
            k += 1;
        }
        (k > 0).then(|| self.cage_of_level(k, level, positions))
    }

    /// The level-`levels` refinement taken as a cage of its own, as
    /// [`SubdivSurface::decayed_cage`] does at K (any level: for comparisons).
    pub fn refined_cage(&self, levels: usize) -> SubdivSurface {
        let (level, positions) = self.refine(levels);
        self.cage_of_level(levels, level, positions)
    }

    fn cage_of_level(&self, k: usize, level: Level, positions: Vec<DVec3>) -> SubdivSurface {
        let topo = &level.topo;
        let cage = Cage::from_parts(
            format!("{} (level {k})", self.cage.source),
            positions.iter().map(|p| p.as_vec3()).collect(),
            topo.face_offsets().to_vec(),
            topo.face_indices().to_vec(),
        )
        .expect("a refined level is a valid cage");
        let rules = rules_for(&self.options, &cage.source).expect("the cage's rules");
        let mut refined = Self::from_base(
            cage,
            self.options,
            self.boundary,
            self.crease_method,
            rules,
            level,
            positions,
        );
        refined.cage_level = self.cage_level + k;
        refined
    }

    /// The surface to tessellate adaptively: `self` where `evaluate` is exact, else its
    /// [`SubdivSurface::decayed_cage`] where that is exact (the same limit surface,
    /// parameterized over the level-K faces), else `Err(self)` (boxed: a surface is
    /// large): callers tessellate the uniform limit mesh instead (Doo–Sabin with darts
    /// other than an isolated sharp edge, one from a dart to a corner vertex between
    /// triangles or between quads and the end edge of a sharp chain, e.g. a dart next to a
    /// boundary but an isolated one whose face has the boundary edge opposite it; faces of
    /// more than four corners with one sharp edge; or a decayed cage over
    /// [`MAX_DECAYED_FACES`]). 25 of the 26 corpus cages have an exact Doo–Sabin surface
    /// (not: cube_crease_high).
    pub fn into_exact(self) -> std::result::Result<SubdivSurface, Box<SubdivSurface>> {
        if self.has_exact_evaluation() {
            return Ok(self);
        }
        match self.decayed_cage() {
            Some(decayed) if decayed.has_exact_evaluation() => Ok(decayed),
            _ => Err(Box::new(self)),
        }
    }

    /// The level of the original cage this surface's base is (0 but for a
    /// [`SubdivSurface::decayed_cage`]): its faces, and the `face` of its parameters, are
    /// faces of that level.
    pub fn cage_level(&self) -> usize {
        self.cage_level
    }

    /// Limit position and unit normal of every cage vertex, in cage order (`None` where
    /// there is no limit surface).
    pub fn limit_points(&self) -> &[Option<LimitPoint>] {
        &self.limits
    }

    /// Refine `levels` times uniformly: the finest level and its vertex positions.
    pub fn refine(&self, levels: usize) -> (Level, Vec<DVec3>) {
        let mut level = self.base.clone();
        let mut positions = self.base_positions.clone();
        for _ in 0..levels {
            (level, positions) = match self.options.scheme {
                Scheme::DooSabin | Scheme::Butterfly => {
                    let (child, stencils) = self.refine_step(&level);
                    let refined = stencils.apply(&positions);
                    (child, refined)
                }
                // Catmull-Clark sums its smooth children without building their masks.
                Scheme::CatmullClark => {
                    level.refine_values_with(self.rules(), self.crease_method, &positions, |c| {
                        Some(CatmullClark.smooth_child_value(&level, c, &positions))
                    })
                }
                // Primal schemes apply their masks on the fly (no stencil table).
                _ => level.refine_values(self.rules.as_ref(), self.crease_method, &positions),
            };
        }
        (level, positions)
    }

    /// One uniform step: the primal split of the scheme's rules, or the schemes with
    /// their own refinement (Doo–Sabin is dual; butterfly's crease edges use the
    /// 4-point rule).
    fn refine_step(&self, level: &Level) -> (Level, Stencils) {
        let source = &self.cage.source;
        match self.options.scheme {
            Scheme::DooSabin => doo_sabin::refine(level, self.crease_method, source),
            Scheme::Butterfly => butterfly::refine(
                level,
                self.options.butterfly_tension as f64,
                self.crease_method,
                source,
            ),
            _ => level.refine(self.rules.as_ref(), self.crease_method, source),
        }
        .expect("the refinement of a valid level is valid")
    }

    /// Levels after which no rule changes any more and limit masks are exact: enough for
    /// every semi-sharp feature to decay, and (Catmull-Clark) for every face to be a quad.
    pub fn stationary_level(&self) -> usize {
        let semi = self.base.max_semi_sharpness().ceil() as usize;
        let quads = usize::from(self.rules.limit_needs_quads() && !self.base.all_quads());
        // Butterfly's one-ring tangent masks are exact at an extraordinary vertex once its
        // neighbours are regular: after one level.
        let ring = usize::from(self.options.scheme == Scheme::Butterfly);
        semi.max(quads).max(ring)
    }

    /// The refined level `level` and the exact limit point of each of its vertices
    /// (neighbourhoods whose rules still change are refined further locally, see
    /// [`SubdivSurface::exact_limit_point`]).
    pub fn limits_of_level(&self, level: usize) -> (Level, Vec<Option<LimitPoint>>) {
        if matches!(self.options.scheme, Scheme::DooSabin | Scheme::Butterfly) {
            return self.limits_of_level_by_refinement(level);
        }
        let (refined, positions) = self.refine(level);
        // Where no rule changes any more anywhere (nothing semi-sharp; quads where the
        // scheme needs them), every vertex but a dart takes its limit mask directly:
        // what `exact_limit_point` does per vertex, without asking per vertex.
        let stationary = refined.max_semi_sharpness() == 0.0
            && (!self.rules.limit_needs_quads() || refined.all_quads());
        // Without holes a vertex has a limit surface exactly when it has a face.
        let no_holes = !refined.hole.iter().any(|&h| h);
        let limits = (0..refined.topo.vertex_count() as u32)
            .into_par_iter()
            .map(|v| {
                let topo = &refined.topo;
                if stationary && refined.rule[v as usize] != super::crease::Rule::Dart {
                    if no_holes && !topo.vertex_ring(v).is_empty() {
                        let rules = self.rules.as_ref();
                        Some(limit_point_on_surface(&refined, rules, &positions, v))
                    } else {
                        limit_point(&refined, self.rules.as_ref(), &positions, v)
                    }
                } else {
                    self.exact_limit_point(&refined, &positions, v)
                }
            })
            .collect();
        (refined, limits)
    }

    /// Doo–Sabin and butterfly: refine globally to the stationary level (Doo–Sabin: the
    /// requested level, since its vertices do not persist across levels) and apply the
    /// limit masks there.
    fn limits_of_level_by_refinement(&self, level: usize) -> (Level, Vec<Option<LimitPoint>>) {
        // Doo–Sabin vertices do not persist across levels: its masks act on this level.
        let deep = if self.options.scheme == Scheme::DooSabin {
            level
        } else {
            level.max(self.stationary_level())
        };
        let mut current = self.base.clone();
        let mut positions = self.base_positions.clone();
        let mut at_level = None;
        for l in 0..deep {
            if l == level {
                at_level = Some(current.clone());
            }
            let (child, stencils) = self.refine_step(&current);
            positions = stencils.apply(&positions);
            current = child;
        }
        let requested = at_level.unwrap_or_else(|| current.clone());
        let count = requested.topo.vertex_count();
        let limits = (0..count as u32)
            .map(|v| {
                if requested.has_limit(v) {
                    limit_point(&current, self.rules.as_ref(), &positions, v)
                } else {
                    None
                }
            })
            .collect();
        (requested, limits)
    }

    /// The parametric domain of a cage face (OpenSubdiv Bfr convention).
    pub fn face_domain(&self, face: usize) -> Domain {
        let n = self.base.topo.face_size(face);
        match (self.rules.split(), n) {
            (Split::Triangles, _) => Domain::Triangle,
            (Split::Quads, 4) => Domain::Quad,
            (Split::Quads, n) => Domain::SplitNgon(n as u32),
        }
    }

    /// Refine `level` times, move every vertex to its limit position with its limit
    /// normal, and triangulate (quads split along their 0–2 diagonal); hole faces are
    /// skipped. Each vertex carries the (face, sub-face, uv) of one face it lies on. At
    /// infinitely sharp creases and corners a vertex is emitted once per sector, with
    /// that sector's normal, so shading stays sharp there.
    pub fn uniform_limit_mesh(&self, level: usize) -> TriMesh {
        if self.options.scheme == Scheme::DooSabin {
            let (refined, positions, params, face_params) = doo_sabin::refine_with_params(
                &self.base,
                Some(&self.base_positions),
                level,
                self.crease_method,
                &self.cage.source,
            );
            return doo_sabin::uniform_limit_mesh(&refined, &positions, &params, &face_params);
        }
        let (refined, positions) = self.refine(level);
        let limits: Vec<Option<LimitPoint>> = if self.options.scheme == Scheme::Butterfly {
            self.limits_of_level_by_refinement(level).1
        } else {
            (0..refined.topo.vertex_count() as u32)
                .into_par_iter()
                .map(|v| self.exact_limit_point(&refined, &positions, v))
                .collect()
        };
        // Infinitely sharp creases and corners have one tangent plane per sector: faces
        // get the normal of their own sector (vertices are duplicated, positions shared).
        let sectors: Vec<Vec<Sector>> = (0..refined.topo.vertex_count() as u32)
            .into_par_iter()
            .map(|v| {
                if refined.has_limit(v) && super::eval::stationary_at(&refined, v) {
                    let s = sharp_sectors(&refined, self.rules.as_ref(), &positions, v);
                    if s.len() >= 2 {
                        return s;
                    }
                }
                Vec::new()
            })
            .collect();
        let params = self.face_params(level);
        let topo = &refined.topo;
        let mut remap = vec![u32::MAX; topo.vertex_count()];
        let mut split_remap: HashMap<(u32, usize), u32> = HashMap::new();
        let mut mesh = TriMesh::default();
        let mut normals = Vec::new();
        let mut vertex_params = Vec::new();
        for (f, (base, sub, uv)) in params.iter().enumerate() {
            if refined.hole[f] {
                continue;
            }
            let face = topo.face(f);
            let mut ids = vec![0u32; face.len()];
            for (i, &v) in face.iter().enumerate() {
                // A vertex of a non-hole face always has a limit surface.
                let limit = limits[v as usize].expect("vertex of a non-hole face has a limit");
                let vs = &sectors[v as usize];
                let (slot, normal) = if vs.is_empty() {
                    (&mut remap[v as usize], limit.normal)
                } else {
                    let ring = topo.vertex_ring(v);
                    let k = ring
                        .iter()
                        .position(|&h| topo.half_edge(h).face as usize == f)
                        .expect("face in its vertex's ring");
                    let n = ring.len();
                    let s = vs
                        .iter()
                        .position(|s| (k + n - s.first) % n < s.count)
                        .unwrap_or(0);
                    (split_remap.entry((v, s)).or_insert(u32::MAX), vs[s].normal)
                };
                if *slot == u32::MAX {
                    *slot = mesh.positions.len() as u32;
                    mesh.positions.push(limit.position.as_vec3());
                    normals.push(normal.as_vec3());
                    // An unsplit n-gon (level 0): corner i is the origin of sub-face i.
                    vertex_params.push(match uv.get(i) {
                        Some(p) => SurfaceParam {
                            face: *base,
                            subface: *sub,
                            uv: [p.x as f32, p.y as f32],
                        },
                        None => SurfaceParam {
                            face: *base,
                            subface: Some(i as u32),
                            uv: [0.0, 0.0],
                        },
                    });
                }
                ids[i] = *slot;
            }
            // A fan from corner 0: quads split along their 0–2 diagonal.
            for k in 1..face.len() - 1 {
                mesh.triangles.push([ids[0], ids[k], ids[k + 1]]);
            }
        }
        mesh.normals = Some(normals);
        mesh.params = Some(vertex_params);
        mesh
    }

    /// For each face of refined level `level`: its base face, sub-face, and the base-face
    /// parameter of each of its corners.
    pub fn face_params(&self, level: usize) -> Vec<(u32, Option<u32>, Vec<DVec2>)> {
        let split = self.rules.split();
        let topo = &self.base.topo;
        let quad = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let tri = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ];
        let mut faces: Vec<(u32, Option<u32>, Vec<DVec2>)> = (0..topo.face_count())
            .map(|f| match self.face_domain(f) {
                Domain::Quad => (f as u32, None, quad.to_vec()),
                Domain::Triangle => (f as u32, None, tri.to_vec()),
                // Filled in at the first split: sub-face i is the quad at corner i.
                Domain::SplitNgon(_) => (f as u32, None, Vec::new()),
            })
            .collect();
        for l in 0..level {
            let mut children = Vec::with_capacity(faces.len() * 4);
            for (f, (base, sub, uv)) in faces.iter().enumerate() {
                let n = if l == 0 { topo.face_size(f) } else { uv.len() };
                if uv.is_empty() {
                    for i in 0..n {
                        children.push((*base, Some(i as u32), quad.to_vec()));
                    }
                    continue;
                }
                let mid = |a: usize, b: usize| (uv[a] + uv[b]) * 0.5;
                match split {
                    Split::Quads => {
                        let centre = uv.iter().copied().sum::<DVec2>() / n as f64;
                        for (i, &corner) in uv.iter().enumerate() {
                            let prev = (i + n - 1) % n;
                            children.push((
                                *base,
                                *sub,
                                vec![corner, mid(i, (i + 1) % n), centre, mid(prev, i)],
                            ));
                        }
                    }
                    Split::Triangles => {
                        let (m01, m12, m20) = (mid(0, 1), mid(1, 2), mid(2, 0));
                        children.push((*base, *sub, vec![uv[0], m01, m20]));
                        children.push((*base, *sub, vec![m01, uv[1], m12]));
                        children.push((*base, *sub, vec![m20, m12, uv[2]]));
                        children.push((*base, *sub, vec![m12, m20, m01]));
                    }
                }
            }
            faces = children;
        }
        faces
    }

    /// Limit position of a cage vertex (NaN where there is none).
    pub fn vertex_limit_position(&self, vertex: u32) -> Vec3 {
        self.limit_positions[vertex as usize]
    }
}

impl crate::tess::LimitSurface for SubdivSurface {
    fn face_count(&self) -> usize {
        self.cage.face_count()
    }
    fn face_vertices(&self, face: usize) -> &[u32] {
        self.cage.face(face)
    }
    fn domain(&self, face: usize) -> Domain {
        self.face_domain(face)
    }
    fn is_hole(&self, face: usize) -> bool {
        self.base.hole[face]
    }
    fn vertex_limit_position(&self, vertex: u32) -> Vec3 {
        self.limit_positions[vertex as usize]
    }
    /// Catmull-Clark and Loop limit surfaces are tangent-plane continuous everywhere but
    /// at extraordinary vertices and infinitely sharp features (semi-sharp ones decay to
    /// smooth rules after finitely many levels), so an interior edge without sharpness
    /// has one normal along it away from its ends (which are never edge-curve points).
    fn normal_continuous_across(&self, face: usize, edge: usize) -> bool {
        if !matches!(self.scheme(), Scheme::CatmullClark | Scheme::Loop) {
            return false;
        }
        let level = self.base_level();
        let Some(e) = level.topo.face_edges(face).nth(edge) else {
            return false;
        };
        !level.topo.is_boundary_edge(e) && level.edge_sharpness[e as usize] == 0.0
    }
    /// Only Doo-Sabin with a dart in the cage.
    fn has_pinched_faces(&self) -> bool {
        self.scheme() == Scheme::DooSabin
            && self.base_level().rule.contains(&super::crease::Rule::Dart)
    }
    /// Doo-Sabin's face with the boundary edge opposite an isolated dart edge is pinched
    /// along the mid-line between the two edges' midpoints; no other face is.
    fn pinched_mid_lines(&self, face: usize) -> [bool; 2] {
        match self.scheme() {
            Scheme::DooSabin => super::doo_sabin_eval::pinched_mid_lines(self, face),
            _ => [false; 2],
        }
    }
    /// Doo-Sabin's faces with a radial reparameterization (cone points, flat faces,
    /// chain corners and triangles); no other face.
    fn chart_shears(&self, face: usize) -> bool {
        self.scheme() == Scheme::DooSabin && super::doo_sabin_eval::chart_shears(self, face)
    }
    fn evaluate(
        &self,
        face: usize,
        subface: Option<u32>,
        uv: [f32; 2],
    ) -> crate::tess::LimitSample {
        self.evaluate_limit(face, subface, uv)
    }
    fn evaluate_many(
        &self,
        face: usize,
        subface: Option<u32>,
        uvs: &[[f32; 2]],
        out: &mut Vec<crate::tess::LimitSample>,
    ) {
        self.evaluate_limit_many(face, subface, uvs, out)
    }
    fn evaluate_positions(
        &self,
        face: usize,
        subface: Option<u32>,
        uvs: &[[f32; 2]],
        out: &mut Vec<Vec3>,
    ) {
        self.evaluate_limit_positions(face, subface, uvs, out)
    }
}

/// The corpus cage scenes/cages/`name`.obj with `scheme`'s default options (the unit
/// tests' surfaces).
#[cfg(test)]
pub(crate) fn corpus_surface(name: &str, scheme: super::Scheme) -> SubdivSurface {
    let path = format!("{}/scenes/cages/{name}.obj", env!("CARGO_MANIFEST_DIR"));
    let (cage, tags) = Cage::from_obj(path).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

/// The corpus cage scenes/cages/`name`.obj with the OBJ tag lines `tags` appended, under
/// `options` (the unit tests' tagged variants).
#[cfg(test)]
pub(crate) fn corpus_surface_tagged(name: &str, tags: &str, options: Options) -> SubdivSurface {
    let path = format!("{}/scenes/cages/{name}.obj", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap() + tags;
    let (cage, tags) = crate::mesh::obj::parse_obj(name, &text).unwrap();
    SubdivSurface::new(cage, &tags, options).unwrap()
}

/// The bounding-box diagonal of `s`'s uniform level-2 limit mesh: the unit tests' scale
/// for distances.
#[cfg(test)]
pub(crate) fn level_two_diagonal(s: &SubdivSurface) -> f64 {
    let p = &s.uniform_limit_mesh(2).positions;
    let lo = p.iter().fold(glam::Vec3::INFINITY, |a, q| a.min(*q));
    let hi = p.iter().fold(glam::Vec3::NEG_INFINITY, |a, q| a.max(*q));
    (hi - lo).length() as f64
}
