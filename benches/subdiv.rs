//! Uniform refinement + limit projection of a ~10k-face cage (benches/common/cage.rs):
//! four levels of Catmull-Clark refinement (2.46M faces) and the exact limit position and
//! normal of every level-4 vertex, all cores (rayon). Run:
//!
//!   cargo bench --bench subdiv [-- --cage-out FILE]
//!
//! `--cage-out` writes the cage as OBJ with `t crease` tags, so benches/osd/far_bench.cpp
//! refines the identical cage with OpenSubdiv Far (benches/osd/compare.sh runs both).
//! Figures are the best of several repetitions.

use std::time::{Duration, Instant};

use limn::mesh::obj::parse_obj;
use limn::subdiv::{Options, Scheme, SubdivSurface};

#[path = "common/cage.rs"]
mod cage;

const LEVEL: usize = 4;
const REPETITIONS: usize = 3;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let obj = cage::cube_sphere_obj();
    if let Some(i) = args.iter().position(|a| a == "--cage-out") {
        let path = args.get(i + 1).expect("--cage-out needs a file");
        std::fs::write(path, &obj).expect("write cage");
    }
    let (cage, tags) = parse_obj("bench cage", &obj).expect("the bench cage parses");
    let faces = cage.face_count();
    let surface =
        SubdivSurface::new(cage, &tags, Options::new(Scheme::CatmullClark)).expect("valid cage");

    let mut refine_best = Duration::MAX;
    let mut total_best = Duration::MAX;
    let mut counts = (0, 0);
    let mut digest = 0;
    for _ in 0..REPETITIONS {
        let start = Instant::now();
        let (level, positions) = surface.refine(LEVEL);
        let refined = start.elapsed();
        let refine_digest = fnv1a(
            level.topo.face_indices().iter().map(|&i| i as u64).chain(
                positions
                    .iter()
                    .flat_map(|p| p.to_array())
                    .map(f64::to_bits),
            ),
        );
        drop((level, positions));
        let start = Instant::now();
        let (level, limits) = surface.limits_of_level(LEVEL);
        let total = start.elapsed();
        counts = (
            level.topo.face_count(),
            limits.iter().filter(|l| l.is_some()).count(),
        );
        // Bit-exact fingerprint of the results: optimisations must not change it.
        digest = refine_digest
            ^ fnv1a(limits.iter().flatten().flat_map(|l| {
                let (p, n) = (l.position.to_array(), l.normal.to_array());
                p.into_iter().chain(n).map(f64::to_bits)
            }));
        refine_best = refine_best.min(refined);
        total_best = total_best.min(total);
    }
    let threads = rayon::current_num_threads();
    println!("limn subdiv bench: {faces} cage faces, level {LEVEL}: {} faces, {} limit points, {threads} threads",
        counts.0, counts.1);
    println!(
        "  refine only            {:9.1} ms",
        refine_best.as_secs_f64() * 1e3
    );
    println!(
        "  refine + limit points  {:9.1} ms",
        total_best.as_secs_f64() * 1e3
    );
    println!("  result digest          {digest:016x}");
    println!(
        "RESULT limn_refine_limit_ms {:.3}",
        total_best.as_secs_f64() * 1e3
    );

    // Per-sample `evaluate` cost on one thread, over a grid of the face (best of four
    // passes, so the per-face patch data is built, as a tessellation revisits its faces):
    // a regular face, a face with an extraordinary (valence-3) corner, and exactly that
    // corner.
    let per_sample = |face: usize, grid: usize, fixed: Option<[f32; 2]>| {
        let uvs: Vec<[f32; 2]> = (0..grid * grid)
            .map(|k| {
                fixed.unwrap_or([
                    (k % grid) as f32 / (grid - 1) as f32,
                    (k / grid) as f32 / (grid - 1) as f32,
                ])
            })
            .collect();
        let mut sink = 0.0f32;
        let mut best = Duration::MAX;
        for _ in 0..4 {
            let start = Instant::now();
            for uv in &uvs {
                sink += surface.evaluate_limit(face, None, *uv).position.x;
            }
            best = best.min(start.elapsed());
        }
        std::hint::black_box(sink);
        best.as_secs_f64() * 1e9 / uvs.len() as f64
    };
    // Face 0 has a cube corner (valence 3) at its corner 0; face 420 lies inside the
    // first cube face, away from the corners and creases.
    let regular = per_sample(420, 64, None);
    let near = per_sample(0, 64, None);
    let corner = per_sample(0, 8, Some([0.0, 0.0]));
    println!("  evaluate, regular face                {regular:9.0} ns/sample");
    println!("  evaluate, extraordinary face          {near:9.0} ns/sample");
    println!("  evaluate, at the extraordinary corner {corner:9.0} ns/sample");
}

/// FNV-1a over 64-bit words.
fn fnv1a(words: impl Iterator<Item = u64>) -> u64 {
    words.fold(0xcbf2_9ce4_8422_2325, |h, w| {
        (h ^ w).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
