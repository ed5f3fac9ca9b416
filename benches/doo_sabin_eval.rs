//! Doo–Sabin evaluation cost, one thread: `evaluate` per sample over a grid of every
//! patch of a cage (best of four passes), and the uniform limit mesh that the renderer
//! tessellates instead where the evaluator is not exact (next to sharp features). Run:
//!
//!   cargo bench --bench doo_sabin_eval

use std::time::{Duration, Instant};

use limn::mesh::Cage;
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::{Domain, LimitSurface};

const CAGES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cages");

fn surface(name: &str) -> SubdivSurface {
    let (cage, tags) = Cage::from_obj(format!("{CAGES}/{name}.obj")).expect("cage");
    SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).expect("valid cage")
}

/// Nanoseconds per `evaluate` over a `grid`² lattice of every patch of the faces that
/// `keep` selects.
fn per_sample(s: &SubdivSurface, grid: usize, keep: &dyn Fn(usize) -> bool) -> (f64, usize) {
    let mut samples = Vec::new();
    for face in (0..s.face_count()).filter(|&f| !s.is_hole(f) && keep(f)) {
        let subs: Vec<Option<u32>> = match s.domain(face) {
            Domain::SplitNgon(n) => (0..n).map(Some).collect(),
            _ => vec![None],
        };
        for sub in subs {
            for k in 0..grid * grid {
                let uv = [
                    (k % grid) as f32 / (grid - 1) as f32,
                    (k / grid) as f32 / (grid - 1) as f32,
                ];
                samples.push((face, sub, uv));
            }
        }
    }
    let mut best = Duration::MAX;
    let mut sink = 0.0f32;
    for _ in 0..4 {
        let start = Instant::now();
        for &(face, sub, uv) in &samples {
            sink += s.evaluate(face, sub, uv).position.x;
        }
        best = best.min(start.elapsed());
    }
    std::hint::black_box(sink);
    (
        best.as_secs_f64() * 1e9 / samples.len() as f64,
        samples.len(),
    )
}

fn main() {
    println!("limn Doo-Sabin evaluation bench (1 thread)");
    for name in ["cube", "torus_quads", "mixed_polygons", "high_valence"] {
        let s = surface(name);
        let (ns, n) = per_sample(&s, 17, &|_| true);
        println!("  evaluate, {name:<22} {ns:7.0} ns/sample ({n} samples)");
    }
    // Faces next to the hole: their stars contain the hole face, which refines as usual.
    let s = surface("cube_hole");
    let t = &s.base_level().topo;
    let next_to_hole = |f: usize| {
        t.face(f)
            .iter()
            .any(|&v| t.vertex_faces(v).any(|g| s.is_hole(g as usize)))
    };
    let (ns, n) = per_sample(&s, 17, &next_to_hole);
    println!("  evaluate, cube_hole next to the hole {ns:5.0} ns/sample ({n} samples)");
    // Next to boundaries and corner vertices (exact): the faces touching the boundary,
    // and samples exactly on it (each refines to the depth limit along the curve).
    let s = surface("grid_quads");
    let t = &s.base_level().topo;
    let on_boundary = |f: usize| t.face(f).iter().any(|&v| t.is_boundary_vertex(v));
    let (ns, n) = per_sample(&s, 17, &on_boundary);
    println!("  evaluate, grid_quads boundary faces  {ns:5.0} ns/sample ({n} samples)");
    let mut best = Duration::MAX;
    let mut sink = 0.0f32;
    let boundary_face = (0..s.face_count()).find(|&f| on_boundary(f)).unwrap();
    for _ in 0..4 {
        let start = Instant::now();
        for k in 0..=64 {
            sink += s
                .evaluate(boundary_face, None, [k as f32 / 64.0, 0.0])
                .position
                .x;
        }
        best = best.min(start.elapsed());
    }
    std::hint::black_box(sink);
    println!(
        "  evaluate, on the grid_quads boundary  {:5.0} ns/sample (65 samples along v = 0)",
        best.as_secs_f64() * 1e9 / 65.0
    );
    // Next to boundary vertices of three faces (crease sectors, refined towards the point
    // through nodes of every level): the faces touching grid_tris's boundary.
    let s = surface("grid_tris");
    let t = &s.base_level().topo;
    let on_boundary = |f: usize| t.face(f).iter().any(|&v| t.is_boundary_vertex(v));
    let (ns, n) = per_sample(&s, 17, &on_boundary);
    println!("  evaluate, grid_tris boundary faces   {ns:5.0} ns/sample ({n} samples)");
    // A one-face sector (the flat top of cube_crease_sharp, a closed form) and the faces
    // next to its crease.
    let s = surface("cube_crease_sharp");
    let (ns, n) = per_sample(&s, 17, &|f| f == 1);
    println!("  evaluate, cube_crease_sharp top      {ns:5.0} ns/sample ({n} samples)");
    let (ns, n) = per_sample(&s, 17, &|f| (2..6).contains(&f));
    println!("  evaluate, cube_crease_sharp sides    {ns:5.0} ns/sample ({n} samples)");
    // One-face sectors next to other faces (grid_wavy_edge_only's corner quads: the
    // chain node and the flat part); the covers (the chain's F-ward descendants) are
    // built by the exactness check, timed on a fresh surface.
    let s = surface("grid_wavy_edge_only");
    let start = Instant::now();
    assert!(s.has_exact_evaluation());
    println!(
        "  exactness check, grid_wavy_edge_only  {:5.1} ms (covers of 16 faces built)",
        start.elapsed().as_secs_f64() * 1e3
    );
    let corners = |f: usize| [0, 3, 12, 15].contains(&f);
    let (ns, n) = per_sample(&s, 17, &corners);
    println!("  evaluate, grid_wavy_edge_only corners {ns:4.0} ns/sample ({n} samples)");
    let s = surface("grid_tris_edge_only");
    let start = Instant::now();
    assert!(s.has_exact_evaluation());
    println!(
        "  exactness check, grid_tris_edge_only  {:5.1} ms (covers of 32 faces built)",
        start.elapsed().as_secs_f64() * 1e3
    );
    let (ns, n) = per_sample(&s, 17, &|f| f == 6 || f == 25);
    println!("  evaluate, grid_tris_edge_only corners {ns:4.0} ns/sample ({n} samples)");
    // Next to darts: every face of cube_dart touches its sharp edge's ends or faces.
    let s = surface("cube_dart");
    let (ns, n) = per_sample(&s, 17, &|_| true);
    println!("  evaluate, cube_dart (every face)     {ns:5.0} ns/sample ({n} samples)");
    // A dart whose sharp edge ends at a corner vertex: fan_disk_crease's decayed cage
    // (every face touches the dart or the boundary), and fan_disk for scale.
    let s = surface("fan_disk_crease")
        .into_exact()
        .unwrap_or_else(|_| panic!("fan_disk_crease: no exact evaluation"));
    let (ns, n) = per_sample(&s, 17, &|_| true);
    println!("  evaluate, fan_disk_crease (level 1)  {ns:5.0} ns/sample ({n} samples)");
    let s = surface("fan_disk");
    let (ns, n) = per_sample(&s, 17, &|_| true);
    println!("  evaluate, fan_disk (every face)      {ns:5.0} ns/sample ({n} samples)");
    // Sharp features without exact evaluation: the uniform limit mesh instead.
    for name in ["cube_corner"] {
        let s = surface(name);
        assert!(!s.has_exact_evaluation());
        for level in [3, 5] {
            let mut best = Duration::MAX;
            let mut vertices = 0;
            for _ in 0..3 {
                let start = Instant::now();
                let mesh = s.uniform_limit_mesh(level);
                best = best.min(start.elapsed());
                vertices = mesh.positions.len();
            }
            println!(
                "  uniform limit mesh, {name:<18} level {level}: {:8.2} ms, {vertices} vertices, {:6.0} ns/vertex",
                best.as_secs_f64() * 1e3,
                best.as_secs_f64() * 1e9 / vertices as f64
            );
        }
    }
}
