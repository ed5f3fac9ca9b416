//! The adaptive tessellator on the real subdivision surfaces: every scheme that builds on
//! every cage of scenes/cages/, several dicing rates and cameras (far, close to one
//! face, half outside the frustum, behind the camera). After merging bit-identical
//! positions every interior edge has exactly two oppositely wound triangles, boundary
//! edges lie only on the limit curves of cage boundary edges or hole boundaries, no
//! vertex lies inside another triangle's edge, and every vertex is the limit surface at
//! its own (face, sub-face, uv) to the bit (what `limn render` dices).

use std::collections::HashMap;

use glam::Vec3;
use limn::geometry::{Camera, TriMesh};
use limn::mesh::Cage;
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::check;
use limn::tess::rates::point_segment_distance;
use limn::tess::{tessellate, Domain, LimitSurface, TessOptions, Tessellation};

mod tess_support;
use tess_support::{cage_paths, edge_param, folded_triangles};

/// Cages of triangles only (where Loop and butterfly must build).
fn triangle_cage_count() -> usize {
    let n = cage_paths()
        .iter()
        .filter(|p| {
            let (cage, _) = Cage::from_obj(p).unwrap();
            (0..cage.face_count()).all(|f| cage.face(f).len() == 3)
        })
        .count();
    assert!(n >= 8, "{n} triangle cages");
    n
}

/// Polylines (dense samples of the limit curve) of every edge where the surface ends:
/// a cage boundary edge, or an edge between a face with surface and a hole.
fn boundary_curves(surface: &dyn LimitSurface) -> Vec<Vec<Vec3>> {
    let mut edge_faces: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for f in 0..surface.face_count() {
        let vs = surface.face_vertices(f);
        for i in 0..vs.len() {
            let (a, b) = (vs[i], vs[(i + 1) % vs.len()]);
            edge_faces.entry((a.min(b), a.max(b))).or_default().push(f);
        }
    }
    let mut curves = Vec::new();
    for f in 0..surface.face_count() {
        if surface.is_hole(f) {
            continue;
        }
        let vs = surface.face_vertices(f);
        for i in 0..vs.len() {
            let (a, b) = (vs[i], vs[(i + 1) % vs.len()]);
            let open = edge_faces[&(a.min(b), a.max(b))]
                .iter()
                .all(|&g| g == f || surface.is_hole(g));
            if open {
                const SEGMENTS: usize = 128;
                curves.push(
                    (0..=SEGMENTS)
                        .map(|k| {
                            let (sub, uv) =
                                edge_param(surface.domain(f), i, k as f32 / SEGMENTS as f32);
                            surface.evaluate(f, sub, uv).position
                        })
                        .collect(),
                );
            }
        }
    }
    curves
}

fn near_curve(curve: &[Vec3], p: Vec3, tol: f32) -> bool {
    curve
        .windows(2)
        .any(|w| point_segment_distance(p, w[0], w[1]) <= tol)
}

struct Camera4 {
    name: &'static str,
    camera: Camera,
}

/// One tessellation of a sweep through `cam` (off-screen factor 8), with the name its
/// failures are reported under.
fn dice(
    surface: &SubdivSurface,
    cage_name: &str,
    scheme: Scheme,
    cam: &Camera4,
    dicing_rate: f32,
    max_level: u32,
) -> (String, Tessellation) {
    let mut opts = TessOptions::screen_space(cam.camera.clone());
    opts.dicing_rate = dicing_rate;
    opts.max_level = max_level;
    opts.offscreen = 8.0;
    let name = format!("{cage_name} / {scheme} / {} / rate {dicing_rate}", cam.name);
    let t = tessellate(surface, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
    (name, t)
}

/// Cameras placed from the cage's limit bounding box (centre c, radius r).
fn cameras(lo: Vec3, hi: Vec3) -> Vec<Camera4> {
    let (w, h) = (40, 30);
    let c = (lo + hi) * 0.5;
    let r = (hi - lo).length() * 0.5;
    let dir = Vec3::new(0.55, -0.7, 0.45).normalize();
    let up = Vec3::Z;
    vec![
        Camera4 {
            name: "far",
            camera: Camera::look_at(c + dir * 4.0 * r, c, up, 40.0, w, h),
        },
        Camera4 {
            // Just outside the box, looking at the box's top face region.
            name: "close to a face",
            camera: Camera::look_at(
                Vec3::new(c.x + 0.1 * r, c.y - 0.05 * r, hi.z + 0.15 * r),
                Vec3::new(c.x + 0.1 * r, c.y, lo.z),
                Vec3::Y,
                60.0,
                w,
                h,
            ),
        },
        Camera4 {
            name: "half outside the frustum",
            camera: Camera::look_at(
                c + dir * 3.0 * r,
                c + dir.cross(up).normalize() * 0.9 * r,
                up,
                30.0,
                w,
                h,
            ),
        },
        Camera4 {
            name: "behind the camera",
            camera: Camera::look_at(c + dir * 2.0 * r, c + dir * 5.0 * r, up, 40.0, w, h),
        },
        Camera4 {
            // The view the corpus outputs of `limn tessellate` are made from (the cube's
            // eye (3, 4, 5), 160×120), scaled to the cage: it found the folds of
            // grid_wavy_edge_only and cube_corner at dicing 1 (docs/tessellation.md,
            // "Folds outside the sweeps' views").
            name: "from (3, 4, 5)",
            camera: Camera::look_at(
                c + Vec3::new(3.0, 4.0, 5.0).normalize() * 4.08 * r,
                c,
                up,
                40.0,
                4 * w,
                4 * h,
            ),
        },
    ]
}

/// Every vertex lies on the limit surface at its own parameter. A shared point is
/// evaluated once, at its canonical patch: that vertex is `evaluate` at its parameter to
/// the bit. Copies of the point for other faces (crease duplicates: same position bits,
/// own normal) keep their own face's parameter, where `evaluate` may differ in the last
/// bits; they must be within `1e-6 · scale`. Returns the largest such difference.
fn check_vertices(name: &str, surface: &dyn LimitSurface, mesh: &TriMesh, scale: f32) -> f32 {
    let params = mesh.params.as_ref().expect("params");
    let normals = mesh.normals.as_ref().expect("normals");
    let mut exact: HashMap<[u32; 3], bool> = HashMap::new();
    let mut worst = 0.0f32;
    for (i, (p, s)) in mesh.positions.iter().zip(params).enumerate() {
        let e = surface.evaluate(s.face as usize, s.subface, s.uv);
        let bits = p.to_array().map(f32::to_bits);
        let same = e.position.to_array().map(f32::to_bits) == bits;
        *exact.entry(bits).or_default() |= same;
        let d = e.position.distance(*p);
        worst = worst.max(d);
        assert!(
            d <= 1e-6 * scale,
            "{name}: vertex {i} {p:?} at {s:?} is {d:e} off the limit surface there"
        );
        assert!(
            (normals[i].length() - 1.0).abs() < 1e-4,
            "{name}: vertex {i} at {s:?} normal {:?} (evaluate: {e:?})",
            normals[i]
        );
        assert!(
            normals[i].dot(e.normal) > 1.0 - 1e-6,
            "{name}: vertex {i} normal {:?} is not its face's {:?}",
            normals[i],
            e.normal
        );
    }
    for (bits, ok) in exact {
        assert!(
            ok,
            "{name}: no copy of point {bits:?} is its own parameter's evaluation"
        );
    }
    worst
}

/// Vertices lying inside an edge (within `rel_tol` of its length, strictly between its
/// ends) of a triangle they are not a corner of: T-junctions. (`check::t_junctions`
/// also counts the third corner of a flat sliver triangle, which a bilinear patch can
/// legitimately map onto the opposite edge.) Points are bucketed in a grid of cells of
/// the mean edge length.
fn t_junctions(mesh: &TriMesh, rel_tol: f32) -> usize {
    let bits = |p: Vec3| p.to_array().map(f32::to_bits);
    // Edge (by its ends' position bits) → its ends and the third corners of its triangles.
    type Bits = [u32; 3];
    let mut edges: HashMap<(Bits, Bits), (Vec3, Vec3, Vec<Bits>)> = HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b, c) = (
                mesh.positions[t[k] as usize],
                mesh.positions[t[(k + 1) % 3] as usize],
                mesh.positions[t[(k + 2) % 3] as usize],
            );
            let key = if bits(a) < bits(b) {
                (bits(a), bits(b))
            } else {
                (bits(b), bits(a))
            };
            edges
                .entry(key)
                .or_insert((a, b, Vec::new()))
                .2
                .push(bits(c));
        }
    }
    let mean =
        edges.values().map(|(a, b, _)| a.distance(*b)).sum::<f32>() / edges.len().max(1) as f32;
    let cell = |p: Vec3| (p / mean).floor().as_ivec3().to_array();
    let mut grid: HashMap<[i32; 3], Vec<Vec3>> = HashMap::new();
    let mut seen = std::collections::HashSet::new();
    for p in &mesh.positions {
        if seen.insert(bits(*p)) {
            grid.entry(cell(*p)).or_default().push(*p);
        }
    }
    let mut count = 0;
    for (a, b, thirds) in edges.values() {
        let len = a.distance(*b);
        let (lo, hi) = (cell(a.min(*b)), cell(a.max(*b)));
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    for p in grid.get(&[x, y, z]).into_iter().flatten() {
                        if p == a || p == b || thirds.contains(&bits(*p)) {
                            continue;
                        }
                        let t = (*p - *a).dot(*b - *a) / (len * len);
                        if t > 1e-3
                            && t < 1.0 - 1e-3
                            && point_segment_distance(*p, *a, *b) <= rel_tol * len
                        {
                            count += 1;
                        }
                    }
                }
            }
        }
    }
    count
}

fn assert_crack_free(
    name: &str,
    surface: &dyn LimitSurface,
    mesh: &TriMesh,
    curves: &[Vec<Vec3>],
    scale: f32,
) -> f32 {
    let tol = 1e-4 * scale;
    let on_boundary = |a: Vec3, b: Vec3| {
        curves
            .iter()
            .any(|c| near_curve(c, a, tol) && near_curve(c, b, tol))
    };
    let report = check::watertight(mesh, &on_boundary);
    assert!(report.is_watertight(), "{name}: {report:?}");
    assert_eq!(
        report.degenerate_triangles, 0,
        "{name}: degenerate triangles"
    );
    if curves.is_empty() {
        assert_eq!(
            report.boundary_edges, 0,
            "{name}: closed surface with a boundary"
        );
    }
    // And every place the surface ends is open: each boundary curve (cage boundary
    // edge or hole boundary) has mesh edges of one triangle along it (a filled hole
    // would pass the checks above).
    let bits = |p: Vec3| p.to_array().map(f32::to_bits);
    type Bits = [u32; 3];
    let mut uses: HashMap<(Bits, Bits), (Vec3, Vec3, u32)> = HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (
                mesh.positions[t[k] as usize],
                mesh.positions[t[(k + 1) % 3] as usize],
            );
            let key = if bits(a) < bits(b) {
                (bits(a), bits(b))
            } else {
                (bits(b), bits(a))
            };
            uses.entry(key).or_insert((a, b, 0)).2 += 1;
        }
    }
    let open: Vec<(Vec3, Vec3)> = uses
        .values()
        .filter(|u| u.2 == 1)
        .map(|u| (u.0, u.1))
        .collect();
    for (i, c) in curves.iter().enumerate() {
        assert!(
            open.iter()
                .any(|&(a, b)| near_curve(c, a, tol) && near_curve(c, b, tol)),
            "{name}: boundary curve {i} (from {:?} to {:?}) has no open edge along it",
            c[0],
            c[c.len() - 1]
        );
    }
    assert_eq!(t_junctions(mesh, 1e-5), 0, "{name}: T-junctions");
    check_vertices(name, surface, mesh, scale)
}

/// Tessellate every cage with each of `schemes` (those that build); returns how many
/// cages each scheme built on.
///
/// The uniform limit mesh of a Doo-Sabin surface without exact evaluation (what the
/// renderer tessellates instead) must close up everywhere except along the open edges of
/// the refined level it is built from: edges with one non-hole face (cage boundaries and
/// hole boundaries).
fn doo_sabin_uniform_closure(surface: &SubdivSurface, level: usize) -> check::WatertightReport {
    let mesh = surface.uniform_limit_mesh(level);
    let (refined, positions) = surface.refine(level);
    let limits = limn::subdiv::doo_sabin::limit_points(&refined, &positions);
    let t = &refined.topo;
    // Limit points of the vertices of open edges, by position bits.
    let mut open_ends = std::collections::HashSet::new();
    for e in 0..t.edge_count() as u32 {
        let live = t
            .edge_faces(e)
            .filter(|&f| !refined.hole[f as usize])
            .count();
        if live == 1 {
            for v in t.edge_vertices(e) {
                if let Some(l) = limits[v as usize] {
                    open_ends.insert(l.position.as_vec3().to_array().map(f32::to_bits));
                }
            }
        }
    }
    let bits = |p: Vec3| p.to_array().map(f32::to_bits);
    check::watertight(&mesh, &|a, b| {
        open_ends.contains(&bits(a)) && open_ends.contains(&bits(b))
    })
}

fn run(schemes: &[Scheme]) -> HashMap<Scheme, usize> {
    let mut built: HashMap<Scheme, usize> = HashMap::new();
    let mut tessellations = 0;
    let mut triangles = 0;
    let mut worst_copy = 0.0f32;
    for path in cage_paths() {
        let cage_name = path.file_stem().unwrap().to_string_lossy().to_string();
        for &scheme in schemes {
            let (cage, tags) = Cage::from_obj(&path).unwrap();
            let non_triangle = (0..cage.face_count()).find(|&f| cage.face(f).len() != 3);
            let surface = match SubdivSurface::new(cage, &tags, Options::new(scheme)) {
                Ok(s) => s,
                Err(e) => {
                    // Only triangle schemes on cages with other faces, or schemes this
                    // build does not have, may be refused — with an error naming the
                    // cage, never a panic.
                    let msg = e.to_string();
                    let triangle_scheme = matches!(scheme, Scheme::Loop | Scheme::Butterfly);
                    let unavailable = matches!(scheme, Scheme::DooSabin | Scheme::Butterfly);
                    assert!(
                        (triangle_scheme && non_triangle.is_some()) || unavailable,
                        "{cage_name} / {scheme}: rejected: {msg}"
                    );
                    assert!(
                        msg.contains(&cage_name),
                        "{cage_name} / {scheme}: error {msg}"
                    );
                    if triangle_scheme && !unavailable {
                        let f = non_triangle.unwrap();
                        assert!(msg.contains(&format!("face {f}")), "{msg}");
                    }
                    continue;
                }
            };
            *built.entry(scheme).or_default() += 1;
            let started = std::time::Instant::now();
            // What the renderer tessellates: the surface, or its decayed cage (Doo-Sabin
            // next to semi-sharp features, `SubdivSurface::into_exact`).
            let surface = match surface.into_exact() {
                Ok(exact) => exact,
                Err(surface) => {
                    // The renderer tessellates these from the uniform limit mesh (Doo-Sabin
                    // at darts, see
                    // scene/subdiv.rs): check that mesh instead, at two levels (open cages
                    // included: its open edges must be those of the refined level's
                    // boundary).
                    for level in [2, 3] {
                        let report = doo_sabin_uniform_closure(&surface, level);
                        assert!(
                            report.is_watertight() && report.degenerate_triangles == 0,
                            "{cage_name} / {scheme} / uniform limit mesh level {level}: \
                             {report:?}"
                        );
                        tessellations += 1;
                    }
                    continue;
                }
            };
            let curves = boundary_curves(&surface);
            let mut lo = Vec3::splat(f32::INFINITY);
            let mut hi = Vec3::splat(f32::NEG_INFINITY);
            for c in &curves {
                for p in c {
                    lo = lo.min(*p);
                    hi = hi.max(*p);
                }
            }
            let (clo, chi) = surface.cage().bounds();
            lo = lo.min(clo);
            hi = hi.max(chi);
            let scale = (hi - lo).length();
            // Butterfly evaluates by deep local refinement (about 1 ms a point): one view.
            let slow = scheme == Scheme::Butterfly;
            for cam in cameras(lo, hi)
                .into_iter()
                .filter(|c| !slow || c.name == "far")
            {
                // Two rates for the overview, one for the special views (keeps it fast).
                let rates: &[f32] = if slow {
                    &[12.0]
                } else if cam.name == "far" {
                    &[3.0, 10.0]
                } else {
                    &[5.0]
                };
                for &dicing_rate in rates {
                    let (name, t) = dice(&surface, &cage_name, scheme, &cam, dicing_rate, 6);
                    assert!(t.stats.triangles > 0, "{name}: no triangles");
                    let off = assert_crack_free(&name, &surface, &t.mesh, &curves, scale);
                    worst_copy = worst_copy.max(off / scale);
                    tessellations += 1;
                    triangles += t.stats.triangles;
                }
            }
            eprintln!("{cage_name} / {scheme}: {:?}", started.elapsed());
        }
    }
    eprintln!(
        "{tessellations} tessellations, {triangles} triangles, schemes built: {built:?}; \
         crease copies at most {worst_copy:e} of the diagonal from their own parameter's point"
    );
    built
}

#[test]
fn catmull_clark_on_every_cage_is_watertight() {
    assert_eq!(
        run(&[Scheme::CatmullClark])[&Scheme::CatmullClark],
        cage_paths().len()
    );
}

#[test]
fn loop_on_every_triangle_cage_is_watertight() {
    // The others are refused with an error naming the face (checked in `run`).
    assert_eq!(run(&[Scheme::Loop])[&Scheme::Loop], triangle_cage_count());
}

#[test]
fn bilinear_on_every_cage_is_watertight() {
    assert_eq!(
        run(&[Scheme::Bilinear])[&Scheme::Bilinear],
        cage_paths().len()
    );
}

/// Doo-Sabin and butterfly are covered as soon as this tree builds them; until then
/// they must be refused with an error, which `run` checks.
#[test]
fn the_other_schemes_build_or_are_refused_with_an_error() {
    let built = run(&[Scheme::DooSabin, Scheme::Butterfly]);
    eprintln!("Doo-Sabin / butterfly surfaces built: {built:?}");
    // Doo-Sabin takes any cage; butterfly every triangle cage.
    assert_eq!(built[&Scheme::DooSabin], cage_paths().len());
    assert_eq!(
        built[&Scheme::Butterfly],
        triangle_cage_count(),
        "{built:?}"
    );
}

/// The surface with [`LimitSurface::normal_continuous_across`] left at its default
/// (false), so the tessellator evaluates every edge from both sides.
struct BothSides<'a>(&'a SubdivSurface);

impl LimitSurface for BothSides<'_> {
    fn face_count(&self) -> usize {
        self.0.face_count()
    }
    fn face_vertices(&self, face: usize) -> &[u32] {
        LimitSurface::face_vertices(self.0, face)
    }
    fn domain(&self, face: usize) -> Domain {
        LimitSurface::domain(self.0, face)
    }
    fn is_hole(&self, face: usize) -> bool {
        LimitSurface::is_hole(self.0, face)
    }
    fn vertex_limit_position(&self, vertex: u32) -> Vec3 {
        LimitSurface::vertex_limit_position(self.0, vertex)
    }
    fn evaluate(&self, face: usize, subface: Option<u32>, uv: [f32; 2]) -> limn::tess::LimitSample {
        LimitSurface::evaluate(self.0, face, subface, uv)
    }
    fn evaluate_many(
        &self,
        face: usize,
        subface: Option<u32>,
        uvs: &[[f32; 2]],
        out: &mut Vec<limn::tess::LimitSample>,
    ) {
        LimitSurface::evaluate_many(self.0, face, subface, uvs, out)
    }
}

/// Evaluating smooth edges from one side only (the surface promises one normal there)
/// is exact: on every cage, Catmull-Clark and Loop give the same bits as evaluating
/// both sides and comparing normals.
#[test]
fn one_sided_smooth_edges_change_no_bit() {
    let mut compared = 0;
    for path in cage_paths() {
        for scheme in [Scheme::CatmullClark, Scheme::Loop] {
            let (cage, tags) = Cage::from_obj(&path).unwrap();
            let Ok(surface) = SubdivSurface::new(cage, &tags, Options::new(scheme)) else {
                continue;
            };
            let (lo, hi) = surface.cage().bounds();
            let opts = TessOptions {
                max_level: 4,
                ..TessOptions::object_space(Some((hi - lo).length() / 40.0), None)
            };
            let one = tessellate(&surface, &opts).unwrap().mesh;
            let both = tessellate(&BothSides(&surface), &opts).unwrap().mesh;
            let name = format!("{} / {scheme}", path.display());
            assert_eq!(one.positions, both.positions, "{name}");
            assert_eq!(one.normals, both.normals, "{name}");
            assert_eq!(one.triangles, both.triangles, "{name}");
            compared += 1;
        }
    }
    assert!(compared >= cage_paths().len());
}

/// A dicing sweep wider than `run`'s (rates 1.5 to 16, max level 8, `run`'s off-screen
/// factor 8, every view) over every cage and every scheme with exact evaluation there
/// (on the cage or on its decayed cage, `SubdivSurface::into_exact`),
/// checked for cracks, T-junctions and folded triangles. It found two kinds of fold:
/// - an edge off screen (diced 8× coarser) beside a face close to the camera (diced
///   finely inside) got chords far from its bulging limit curve, so the inner grid's row
///   next to it, on the limit surface, lay beyond the chords and the ring between them
///   folded over itself (Catmull-Clark and Doo-Sabin on the creased cubes, Loop on
///   fan_disk, fan_disk_crease and torus_tris; on cube_crease_sharp at rate 4.5 a vertex
///   of the fold also sat exactly on a chord: a T-junction), fixed by fold-free edge
///   rates (`rates::fold_free_rate`);
/// - flips convex in (u, v) but not on the surface, where a quad sub-face's map is far
///   from affine (Catmull-Clark and bilinear on grid_tris and grid_tris_edge_only close
///   up, bilinear on torus_tris), and Doo-Sabin's rate-1 sub-faces of grid_tris split
///   along the diagonal beside which the face centre's limit point nearly lies (seven
///   per tessellation off screen), fixed in `pattern` (`flip_faces_surface`,
///   `flip_one_quad`).
#[test]
fn wide_sweep_of_every_cage_and_scheme_has_no_folds() {
    let mut checked = 0;
    let mut failures = Vec::new();
    let schemes = [
        Scheme::CatmullClark,
        Scheme::Loop,
        Scheme::Bilinear,
        Scheme::DooSabin,
        Scheme::Butterfly,
    ];
    for path in cage_paths() {
        let cage_name = path.file_stem().unwrap().to_string_lossy().to_string();
        for scheme in schemes {
            let (cage, tags) = Cage::from_obj(&path).unwrap();
            // Triangle schemes refuse other cages (`run` checks the error).
            let Ok(surface) = SubdivSurface::new(cage, &tags, Options::new(scheme)) else {
                continue;
            };
            // Where evaluation is exact on the surface or on its decayed cage.
            let Ok(surface) = surface.into_exact() else {
                continue;
            };
            let curves = boundary_curves(&surface);
            let (lo, hi) = surface.cage().bounds();
            let scale = (hi - lo).length();
            for cam in cameras(lo, hi) {
                for dicing_rate in [1.5, 3.0, 4.5, 7.0, 16.0] {
                    let (name, t) = dice(&surface, &cage_name, scheme, &cam, dicing_rate, 8);
                    let (folded, first) = folded_triangles(&t.mesh);
                    eprintln!("{name}: {} triangles, {folded} folded", t.stats.triangles);
                    if folded > 0 {
                        let params = t.mesh.params.as_ref().unwrap();
                        let first = t.mesh.triangles[first.unwrap()].map(|k| params[k as usize]);
                        failures.push(format!("{name}: {folded} folded, the first {first:?}"));
                    } else if t_junctions(&t.mesh, 1e-5) > 0 {
                        failures.push(format!("{name}: T-junctions"));
                    } else {
                        assert_crack_free(&name, &surface, &t.mesh, &curves, scale);
                    }
                    checked += 1;
                }
            }
        }
    }
    eprintln!("{checked} tessellations");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // 2275 on the cages themselves (Doo-Sabin's grid_wavy_edge_only, grid_tris_edge_only,
    // cube_dart and torus_dart_chain among them since their faces are exact), 150 on six
    // decayed Doo-Sabin cages (cube_corner, cube_crease_semi, cube_crease_chaikin,
    // icosahedron_chaikin, icosahedron_creases, fan_disk_crease): five views each.
    assert!(checked >= 2425, "{checked} tessellations");
}

/// Doo-Sabin on grid_wavy_edge_only (and cube_corner's decayed cage) as `limn
/// tessellate` dices it for a 160×120 camera at (3, 4, 5) looking at the origin (up Z,
/// fov 40), dicing rates 1 and 4 (docs/tessellation.md, "Folds outside the sweeps'
/// views"): no folded triangle, T-junction or crack. At rate 1 grid_wavy_edge_only
/// folded 9 triangles (cube_corner 3) where the exact surface does not fold
/// (`doo_sabin_grid_wavy_edge_only_folds_only_where_its_limit_does`): grid cells and
/// ring triangles across a line where the chart shears, the flat part's quadrant
/// diagonal from C to the E-anchors in the corner faces 0, 3, 12 and 15. The cells now
/// split along the other diagonal where only that one keeps them from folding
/// (`pattern::split_cell_along_02`), and a ring fan whose triangle faces away slides its
/// apex along the outer edge (`pattern::unfold_by_sliding`).
#[test]
fn doo_sabin_edge_only_grid_seen_from_3_4_5_has_no_folds() {
    let camera = Camera::look_at(
        Vec3::new(3.0, 4.0, 5.0),
        Vec3::ZERO,
        Vec3::Z,
        40.0,
        160,
        120,
    );
    for cage_name in ["grid_wavy_edge_only", "cube_corner"] {
        let path = format!(
            "{}/scenes/cages/{cage_name}.obj",
            env!("CARGO_MANIFEST_DIR")
        );
        let (cage, tags) = Cage::from_obj(&path).unwrap();
        let surface = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin))
            .unwrap()
            .into_exact()
            .unwrap_or_else(|_| panic!("{cage_name}: not exact"));
        let curves = boundary_curves(&surface);
        let (lo, hi) = surface.cage().bounds();
        let scale = (hi - lo).length();
        for dicing_rate in [1.0, 4.0] {
            let mut opts = TessOptions::screen_space(camera.clone());
            opts.dicing_rate = dicing_rate;
            let name = format!("{cage_name} / doo-sabin / (3, 4, 5) / rate {dicing_rate}");
            let t = tessellate(&surface, &opts).unwrap();
            let (folded, first) = folded_triangles(&t.mesh);
            eprintln!("{name}: {} triangles, {folded} folded", t.stats.triangles);
            let params = t.mesh.params.as_ref().unwrap();
            let first = first.map(|i| t.mesh.triangles[i].map(|k| params[k as usize]));
            assert_eq!(folded, 0, "{name}: the first {first:?}");
            assert_eq!(t_junctions(&t.mesh, 1e-5), 0, "{name}");
            assert_crack_free(&name, &surface, &t.mesh, &curves, scale);
        }
    }
}

/// [`wide_sweep_of_every_cage_and_scheme_has_no_folds`] over more sharp chains ending in
/// darts (docs/tessellation.md, "A sharp chain ending in a dart"; the corpus has
/// torus_dart_chain): torus_quads with 0-6-12 and 0-6-12-18, grid_quads with 11-12-13.
#[test]
fn sweep_of_sharp_chains_ending_in_darts_has_no_folds() {
    let cages = [
        ("torus_quads", "t crease 3/1/0 0 6 12 inf\n"),
        ("torus_quads", "t crease 4/1/0 0 6 12 18 inf\n"),
        ("grid_quads", "t crease 3/1/0 11 12 13 inf\n"),
    ];
    let checked =
        assert_tagged_sweeps_have_no_folds(cages.map(|(name, chain)| (name, chain, None)));
    assert!(checked >= 30, "{checked}");
}

/// [`wide_sweep_of_every_cage_and_scheme_has_no_folds`] over sharp edges from an interior
/// dart to a boundary corner between quads (no corpus cage; docs/tessellation.md "A dart
/// to a corner between quads"): grid_quads and grid_wavy with 7-2, grid_quads with 10-11,
/// grid_wavy with 7-2 and the quad (6, 7, 12, 11) split at the dart (valence 5); with 7-2
/// and the quad (3, 4, 9, 8) split at 3 (the vertex beside the corner of three faces:
/// grid_quads and grid_wavy, grid_wavy without the crease too: its ring beside the
/// boundary vertex 9 folded before the fold-rescue flip of the ring's chains,
/// docs/tessellation.md "boundary vertex 9") or the quad (1, 2, 7, 6) split at 1 (a triangle
/// beside a quad: grid_quads and grid_wavy) or both faces of 7-2 split into triangles
/// (grid_quads and grid_wavy), the pair's crease sectors; grid_wavy with 7-2 and the dart
/// of valence 7 and 8, grid_quads with the dart of valence 8 (quads at the dart split
/// into triangles there).
#[test]
fn sweep_of_dart_to_corner_edges_between_quads_has_no_folds() {
    // The quad (6, 7, 12, 11) split at the dart 7: valence 5.
    let split = Some(("f 7 8 13 12\n", "f 7 8 12\nf 8 13 12\n"));
    let sector = Some(("f 4 5 10 9\n", "f 4 5 10\nf 4 10 9\n"));
    let mixed = Some(("f 2 3 8 7\n", "f 2 3 8\nf 2 8 7\n"));
    let triangles = Some((
        "f 2 3 8 7\nf 3 4 9 8\n",
        "f 2 3 8\nf 2 8 7\nf 3 4 8\nf 4 9 8\n",
    ));
    // The quads (6, 7, 12, 11) and (7, 8, 13, 12) split into three and two triangles at
    // the dart 7 (valence 7), or three and three (valence 8), through added vertices at
    // (∓0.4, −0.4), (∓0.7, −0.7) (their heights on grid_wavy bilinear in the quad's
    // corners, as the lib's `dart_survey::grid_dart_of_valence` computes them).
    let quads = "f 7 8 13 12\nf 8 9 14 13\n";
    let seven_wavy = Some((
        quads,
        concat!(
            "v -0.4 -0.4 -0.008883555920000022\nv -0.7 -0.7 0.06550708762\n",
            "f 8 13 26\nf 8 26 27\nf 8 27 7\nf 13 12 26\nf 26 12 27\nf 27 12 7\n",
            "f 8 9 14\nf 8 14 13\n"
        ),
    ));
    let eight_wavy = Some((
        quads,
        concat!(
            "v -0.4 -0.4 -0.008883555920000022\nv -0.7 -0.7 0.06550708762\n",
            "v 0.4 -0.4 -0.0060624989680000095\nv 0.7 -0.7 0.028243381447999986\n",
            "f 8 13 26\nf 8 26 27\nf 8 27 7\nf 13 12 26\nf 26 12 27\nf 27 12 7\n",
            "f 8 9 29\nf 8 29 28\nf 8 28 13\nf 9 14 29\nf 29 14 28\nf 28 14 13\n"
        ),
    ));
    let eight_flat = Some((
        quads,
        concat!(
            "v -0.4 -0.4 0\nv -0.7 -0.7 0\nv 0.4 -0.4 0\nv 0.7 -0.7 0\n",
            "f 8 13 26\nf 8 26 27\nf 8 27 7\nf 13 12 26\nf 26 12 27\nf 27 12 7\n",
            "f 8 9 29\nf 8 29 28\nf 8 28 13\nf 9 14 29\nf 29 14 28\nf 28 14 13\n"
        ),
    ));
    let checked = assert_tagged_sweeps_have_no_folds([
        ("grid_quads", "t crease 2/1/0 7 2 inf\n", None),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n", None),
        ("grid_quads", "t crease 2/1/0 10 11 inf\n", None),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n", seven_wavy),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n", eight_wavy),
        ("grid_quads", "t crease 2/1/0 7 2 inf\n", eight_flat),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n", split),
        ("grid_quads", "t crease 2/1/0 7 2 inf\n", sector),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n", sector),
        ("grid_wavy", "", sector),
        ("grid_quads", "t crease 2/1/0 7 2 inf\n", mixed),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n", mixed),
        ("grid_quads", "t crease 2/1/0 7 2 inf\n", triangles),
        ("grid_wavy", "t crease 2/1/0 7 2 inf\n", triangles),
    ]);
    assert!(checked >= 30, "{checked}");
}

/// [`wide_sweep_of_every_cage_and_scheme_has_no_folds`] over two short creases meeting at
/// an interior corner vertex (no corpus cage; docs/tessellation.md, "Two short creases
/// meeting at an interior corner vertex"): grid_quads and grid_wavy with 7-12 and 12-13,
/// 12 a corner vertex. The three faces between and beside the creases collapse onto 12
/// along one ray (the two sharp edges tangent there), in the cone reparameterization of
/// all four faces at 12; also with the fourth face at 12 split into two triangles there
/// (valence 5). No folds, T-junctions or cracks.
#[test]
fn sweep_of_two_creases_at_a_corner_vertex_has_no_folds() {
    let tags = "t crease 2/1/0 7 12 inf\nt crease 2/1/0 12 13 inf\nt corner 1/1/0 12 inf\n";
    // The fourth face at 12, (11, 12, 17, 16), split into two triangles at 12: valence 5.
    let split = Some(("f 12 13 18 17\n", "f 12 13 17\nf 13 18 17\n"));
    let cages = [
        ("grid_quads", tags, None),
        ("grid_wavy", tags, None),
        ("grid_quads", tags, split),
        ("grid_wavy", tags, split),
    ];
    let checked = assert_tagged_sweeps_have_no_folds(cages);
    assert!(checked >= 60, "{checked}");
    // And at the corpus outputs' dicing rates 1 and 4, from every camera.
    for (cage_name, tags, replace) in cages {
        let (surface, _) = tagged_surface(cage_name, tags, replace);
        assert!(surface.has_exact_evaluation(), "{cage_name}");
        let curves = boundary_curves(&surface);
        let (lo, hi) = surface.cage().bounds();
        let scale = (hi - lo).length();
        for cam in cameras(lo, hi) {
            for dicing_rate in [1.0, 4.0] {
                let (name, t) = dice(&surface, cage_name, Scheme::DooSabin, &cam, dicing_rate, 8);
                assert_eq!(folded_triangles(&t.mesh).0, 0, "{name}: folded");
                assert!(
                    t.mesh
                        .normals
                        .as_ref()
                        .unwrap()
                        .iter()
                        .all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-3),
                    "{name}: normals"
                );
                assert_crack_free(&name, &surface, &t.mesh, &curves, scale);
            }
        }
    }
}

/// The wide sweep's cameras and rates over a T-junction of creases on torus_quads (its
/// sharp outer equator with the spur 6-7 to the dart 7; docs/tessellation.md, "A dart
/// to a corner between quads"): the crease vertex 0 beside the corner 6 with two faces
/// on the spur's side, and with three (the quad (42, 0, 1, 43) split at 0, or the spur's
/// face (0, 6, 7, 1) itself). No folds, T-junctions or cracks.
#[test]
fn sweep_of_crease_t_junctions_has_no_folds() {
    let tags = "t crease 9/1/0 0 6 12 18 24 30 36 42 0 inf\nt crease 2/1/0 6 7 inf\n";
    let sector = Some(("f 43 1 2 44\n", "f 43 1 44\nf 1 2 44\n"));
    let mixed = Some(("f 1 7 8 2\n", "f 1 7 8\nf 1 8 2\n"));
    let checked = assert_tagged_sweeps_have_no_folds([
        ("torus_quads", tags, None),
        ("torus_quads", tags, sector),
        ("torus_quads", tags, mixed),
    ]);
    assert!(checked >= 60, "{checked}");
}

/// The one-face strip between a crease and the boundary on grid_quads and grid_wavy
/// (docs/tessellation.md, "The strip between two sharp lines"): the crease along the
/// second row and along the second column, boundary to boundary. No folds, T-junctions or
/// cracks.
#[test]
fn sweep_of_crease_strips_has_no_folds() {
    let row = "t crease 5/1/0 5 6 7 8 9 inf\n";
    let column = "t crease 5/1/0 1 6 11 16 21 inf\n";
    let checked = assert_tagged_sweeps_have_no_folds([
        ("grid_quads", row, None),
        ("grid_quads", column, None),
        ("grid_wavy", row, None),
        ("grid_wavy", column, None),
    ]);
    assert!(checked >= 80, "{checked}");
}

/// A corpus cage's name, OBJ tag lines to append, and a face line to replace by others.
type TaggedCage = (
    &'static str,
    &'static str,
    Option<(&'static str, &'static str)>,
);

/// The Doo-Sabin surface of corpus cage `cage_name` with `tags` appended (and one face
/// line replaced by others first, where given), and its last tag line (for messages).
fn tagged_surface(
    cage_name: &str,
    tags: &str,
    replace: Option<(&str, &str)>,
) -> (SubdivSurface, String) {
    let path = format!(
        "{}/scenes/cages/{cage_name}.obj",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut text = std::fs::read_to_string(path).unwrap();
    if let Some((face, faces)) = replace {
        assert!(text.contains(face));
        text = text.replace(face, faces);
    }
    let text = text + tags;
    let (cage, tags) = limn::mesh::obj::parse_obj(cage_name, &text).unwrap();
    let tags_line = text.lines().last().unwrap().trim().to_string();
    let surface = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
    (surface, tags_line)
}

/// The wide sweep's cameras and dicing rates over Doo-Sabin surfaces of corpus cages with
/// `tags` appended (and one face line replaced by others first, where given), each
/// asserted exact: no folds, no T-junctions, no cracks. Returns the tessellations checked.
fn assert_tagged_sweeps_have_no_folds<const N: usize>(cages: [TaggedCage; N]) -> usize {
    let mut checked = 0;
    let mut failures = Vec::new();
    for (cage_name, tags, replace) in cages {
        let (surface, tags_line) = tagged_surface(cage_name, tags, replace);
        assert!(surface.has_exact_evaluation(), "{cage_name} {tags_line}");
        let curves = boundary_curves(&surface);
        let (lo, hi) = surface.cage().bounds();
        let scale = (hi - lo).length();
        for cam in cameras(lo, hi) {
            for dicing_rate in [1.5, 3.0, 4.5, 7.0, 16.0] {
                let (name, t) = dice(&surface, cage_name, Scheme::DooSabin, &cam, dicing_rate, 8);
                let (folded, first) = folded_triangles(&t.mesh);
                if folded > 0 {
                    let params = t.mesh.params.as_ref().unwrap();
                    let first = t.mesh.triangles[first.unwrap()].map(|k| params[k as usize]);
                    failures.push(format!(
                        "{name} {tags_line}: {folded} folded, the first {first:?}"
                    ));
                } else if t_junctions(&t.mesh, 1e-5) > 0 {
                    failures.push(format!("{name} {tags_line}: T-junctions"));
                } else {
                    assert_crack_free(&name, &surface, &t.mesh, &curves, scale);
                }
                checked += 1;
            }
        }
    }
    eprintln!("{checked} tessellations");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    checked
}

/// [`wide_sweep_of_every_cage_and_scheme_has_no_folds`] over an isolated dart edge whose
/// one face has the boundary edge opposite it (docs/tessellation.md, "A dart edge whose
/// face touches the boundary"): grid_quads and grid_wavy with `t crease 2/1/0 6 7 inf`.
/// That face's limit is pinched at the pair's limit B (the boundary edge's midpoint),
/// onto which its chart's segment u = ½ collapses. The surface reports that face as
/// pinched along u = ½ (`LimitSurface::pinched_mid_lines`), so the tessellator makes
/// u = ½ a grid line and B a vertex of both edges through it: no triangle of that face
/// has corners on both sides of u = ½, and the zero-area triangles with two corners at B
/// (on the collapsed segment) are left out by the tessellator. The chart's columns next
/// to u = ½ turn monotonically around B, so the triangles from B to them face the right
/// way: no folds, no cracks, no T-junctions.
#[test]
fn sweep_of_dart_edges_at_the_boundary_has_no_folds() {
    let (mut checked, mut folding, mut folds, mut pinched) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    for cage_name in ["grid_quads", "grid_wavy"] {
        let tag = "t crease 2/1/0 6 7 inf\n";
        let path = format!(
            "{}/scenes/cages/{cage_name}.obj",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(path).unwrap() + tag;
        let (cage, tags) = limn::mesh::obj::parse_obj(cage_name, &text).unwrap();
        let surface = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
        assert!(surface.has_exact_evaluation(), "{cage_name}");
        assert!(surface.has_pinched_faces(), "{cage_name}");
        let pinches: Vec<(usize, [bool; 2])> = (0..surface.face_count())
            .map(|f| (f, surface.pinched_mid_lines(f)))
            .filter(|(_, lines)| lines.contains(&true))
            .collect();
        assert_eq!(surface.face_vertices(1), &[1, 2, 7, 6], "{cage_name}");
        assert_eq!(
            pinches,
            [(1, [true, false])],
            "{cage_name}: face a, along u = ½"
        );
        let p = surface.cage().positions.clone();
        let limit = ((p[1].as_dvec3() + p[2].as_dvec3()) * 0.5).as_vec3();
        let curves = boundary_curves(&surface);
        let (lo, hi) = surface.cage().bounds();
        let scale = (hi - lo).length();
        for cam in cameras(lo, hi) {
            for dicing_rate in [1.5, 3.0, 4.5, 7.0, 16.0] {
                let (name, t) = dice(&surface, cage_name, Scheme::DooSabin, &cam, dicing_rate, 8);
                checked += 1;
                if t_junctions(&t.mesh, 1e-5) > 0 {
                    failures.push(format!("{name}: T-junctions"));
                    continue;
                }
                // No triangle spans the pinch: none has corners of face a on both sides
                // of u = ½ (vertices on a's edges may carry a neighbour's parameter).
                let params = t.mesh.params.as_ref().unwrap();
                let side = |k: u32| {
                    let q = params[k as usize];
                    (q.face == 1)
                        .then(|| (q.uv[0] - 0.5).signum() as i32 * i32::from(q.uv[0] != 0.5))
                };
                let spanning = t
                    .mesh
                    .triangles
                    .iter()
                    .filter(|tri| {
                        let sides: Vec<i32> = tri.iter().filter_map(|&k| side(k)).collect();
                        sides.contains(&-1) && sides.contains(&1)
                    })
                    .count();
                if spanning > 0 {
                    failures.push(format!("{name}: {spanning} triangles span the pinch"));
                }
                let mut mesh = t.mesh.clone();
                let at = |k: u32| mesh.positions[k as usize];
                let at_pinch = |tri: &[u32; 3]| tri.iter().any(|&k| at(k) == limit);
                let twice = |tri: &[u32; 3]| (0..3).any(|k| at(tri[k]) == at(tri[(k + 1) % 3]));
                let keep: Vec<[u32; 3]> = mesh
                    .triangles
                    .iter()
                    .copied()
                    .filter(|tri| !(twice(tri) && at_pinch(tri)))
                    .collect();
                pinched += mesh.triangles.len() - keep.len();
                mesh.triangles = keep;
                let normals = mesh.normals.as_ref().unwrap();
                let folded: Vec<[u32; 3]> = mesh
                    .triangles
                    .iter()
                    .copied()
                    .filter(|tri| {
                        let [a, b, c] = tri.map(at);
                        let mean: Vec3 = tri.iter().map(|&k| normals[k as usize]).sum();
                        (b - a).cross(c - a).dot(mean) < 0.0
                    })
                    .collect();
                if !folded.is_empty() {
                    let at_b = folded.iter().filter(|tri| at_pinch(tri)).count();
                    failures.push(format!(
                        "{name}: {} folded ({at_b} with a corner at B)",
                        folded.len()
                    ));
                }
                folding += usize::from(!folded.is_empty());
                folds += folded.len();
                assert_crack_free(&name, &surface, &mesh, &curves, scale);
            }
        }
    }
    eprintln!(
        "{checked} tessellations: {folding} with folds ({folds} triangles), \
         {pinched} triangles with two corners at the pinch"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(
        pinched, 0,
        "the tessellator leaves out triangles with two corners at B"
    );
    assert!(checked >= 20, "{checked}");
}
