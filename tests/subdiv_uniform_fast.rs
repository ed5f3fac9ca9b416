//! The fast uniform paths are the slow ones, bit for bit: masks applied on the fly
//! (`Level::refine_values`) equal the stored stencil table (`Level::refine` +
//! `Stencils::apply`), and `limits_of_level` (which skips per-vertex checks where no rule
//! changes) equals `exact_limit_point` at every vertex. Cages with boundaries, holes,
//! n-gons, creases (semi-sharp, Chaikin), darts and corners; Catmull-Clark, Loop and
//! bilinear. The torus reaches levels large enough for the parallel paths.

use glam::DVec3;
use limn::mesh::Cage;
use limn::subdiv::{LimitPoint, Options, Scheme, SubdivSurface};

const QUAD_CAGES: &[&str] = &[
    "cube.obj",
    "cube_corner.obj",
    "cube_crease_chaikin.obj",
    "cube_crease_high.obj",
    "cube_crease_semi.obj",
    "cube_dart.obj",
    "cube_hole.obj",
    "fan_disk_crease.obj",
    "grid_wavy.obj",
    "grid_wavy_none.obj",
    "high_valence.obj",
    "mixed_polygons.obj",
    "torus_quads.obj",
];
const TRIANGLE_CAGES: &[&str] = &[
    "icosahedron_chaikin.obj",
    "icosahedron_creases.obj",
    "icosahedron_open.obj",
    "grid_tris_edge_only.obj",
    "torus_tris.obj",
];

fn surface(name: &str, scheme: Scheme) -> SubdivSurface {
    let path = format!("{}/scenes/cages/{name}", env!("CARGO_MANIFEST_DIR"));
    let (cage, tags) = Cage::from_obj(path).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

fn surfaces() -> Vec<(String, SubdivSurface)> {
    let mut out = Vec::new();
    for &name in QUAD_CAGES {
        out.push((
            format!("{name} catmull-clark"),
            surface(name, Scheme::CatmullClark),
        ));
    }
    for &name in &QUAD_CAGES[..4] {
        out.push((format!("{name} bilinear"), surface(name, Scheme::Bilinear)));
    }
    for &name in TRIANGLE_CAGES {
        out.push((format!("{name} loop"), surface(name, Scheme::Loop)));
    }
    out
}

fn bits(p: DVec3) -> [u64; 3] {
    p.to_array().map(f64::to_bits)
}

fn same_limit(a: &Option<LimitPoint>, b: &Option<LimitPoint>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            bits(a.position) == bits(b.position)
                && bits(a.normal) == bits(b.normal)
                && a.rule == b.rule
        }
        _ => false,
    }
}

#[test]
fn masks_applied_on_the_fly_equal_the_stencil_table() {
    for (name, s) in surfaces() {
        let levels = if name.starts_with("torus") { 4 } else { 3 };
        let mut level = s.base_level().clone();
        let mut positions = s.base_positions().to_vec();
        for l in 0..levels {
            let (by_table, stencils) = level.refine(s.rules(), s.crease_method(), &name).unwrap();
            let applied = stencils.apply(&positions);
            let (direct, values) = level.refine_values(s.rules(), s.crease_method(), &positions);
            assert_eq!(applied.len(), values.len(), "{name} level {l}");
            for (v, (a, b)) in applied.iter().zip(&values).enumerate() {
                assert_eq!(bits(*a), bits(*b), "{name} level {}: vertex {v}", l + 1);
            }
            assert_eq!(by_table.topo.face_indices(), direct.topo.face_indices());
            assert_eq!(by_table.edge_sharpness, direct.edge_sharpness, "{name}");
            assert_eq!(by_table.rule, direct.rule, "{name}");
            level = direct;
            positions = values;
        }
        // `SubdivSurface::refine` takes the direct path.
        let (_, refined) = s.refine(levels);
        assert!(refined
            .iter()
            .zip(&positions)
            .all(|(a, b)| bits(*a) == bits(*b)));
    }
}

#[test]
fn limits_of_level_equal_exact_limit_points() {
    for (name, s) in surfaces() {
        let deepest = if name.starts_with("torus") { 4 } else { 2 };
        for l in [0, s.stationary_level(), deepest] {
            let (level, limits) = s.limits_of_level(l);
            let (_, positions) = s.refine(l);
            assert_eq!(limits.len(), level.topo.vertex_count());
            for (v, limit) in limits.iter().enumerate() {
                let exact = s.exact_limit_point(&level, &positions, v as u32);
                assert!(
                    same_limit(limit, &exact),
                    "{name} level {l}: vertex {v}: {limit:?} vs {exact:?}"
                );
            }
        }
    }
}
