//! Limit triangles per second of `tess::tessellate` on the bench cage
//! (benches/common/cage.rs, Catmull-Clark) at a fixed uniform rate N on every edge and
//! every face interior, the same work as OpenSubdiv Bfr `Tessellation(param, N)` in
//! benches/osd/bfr_bench.cpp. The uniform rate comes from object-space dicing with a
//! vanishing edge length and `max_level = log2 N`, so every rate clamps to N (the rate
//! estimation, which evaluates a few samples per edge, is part of the measured time).
//! Also reports peak heap bytes per output triangle (a counting global allocator), and
//! the best of as many calls of `Tessellator::tessellate_into` (skeleton built once)
//! into one mesh whose buffers are reused.
//! Run:
//!
//!   cargo bench --bench tess [-- --level L] [-- --reps N] [-- --cage-out FILE]
//!
//! with RAYON_NUM_THREADS=1 for the single-thread comparison. Best of several repetitions
//! (the per-thread patch caches of the evaluator are warm after the first; the first
//! call's time is printed too).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use limn::geometry::TriMesh;
use limn::mesh::obj::parse_obj;
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::{tessellate, TessOptions, Tessellator};

#[path = "common/cage.rs"]
mod cage;

/// Counts live heap bytes and their high-water mark.
struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Default repetitions (best of), `--reps N` to change.
const REPETITIONS: usize = 3;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let level: u32 = args
        .iter()
        .position(|a| a == "--level")
        .and_then(|i| args.get(i + 1))
        .map_or(3, |s| s.parse().expect("--level takes an integer"));
    let repetitions: usize = args
        .iter()
        .position(|a| a == "--reps")
        .and_then(|i| args.get(i + 1))
        .map_or(REPETITIONS, |s| s.parse().expect("--reps takes an integer"));
    let obj = cage::cube_sphere_obj();
    if let Some(i) = args.iter().position(|a| a == "--cage-out") {
        let path = args.get(i + 1).expect("--cage-out needs a file");
        std::fs::write(path, &obj).expect("write cage");
    }
    let (cage, tags) = parse_obj("bench cage", &obj).expect("the bench cage parses");
    let faces = cage.face_count();
    let surface =
        SubdivSurface::new(cage, &tags, Options::new(Scheme::CatmullClark)).expect("valid cage");
    let opts = TessOptions {
        max_level: level,
        ..TessOptions::object_space(Some(1e-9), None)
    };
    let mut best = Duration::MAX;
    let mut triangles = 0;
    let mut peak_extra = 0;
    let mut checksum = 0;
    let live_before = LIVE.load(Ordering::Relaxed);
    let mut first = Duration::ZERO;
    for rep in 0..repetitions {
        let before = LIVE.load(Ordering::Relaxed);
        PEAK.store(before, Ordering::Relaxed);
        let start = Instant::now();
        let t = tessellate(&surface, &opts).expect("tessellation");
        let elapsed = start.elapsed();
        if rep == 0 {
            first = elapsed;
        }
        best = best.min(elapsed);
        peak_extra = PEAK.load(Ordering::Relaxed) - before;
        triangles = t.mesh.triangle_count();
        if checksum == 0 {
            checksum = fingerprint(&t.mesh);
        }
    }
    // What stays allocated between calls: the evaluator's per-thread patch caches.
    let cached = LIVE.load(Ordering::Relaxed).saturating_sub(live_before);
    // The same with one `Tessellator` (skeleton built once, outside the timing, as Bfr's
    // topology refiner is) into one mesh whose buffers are reused from call to call (as
    // Bfr's are): what a renderer tessellating again for a new camera or frame can do.
    let tessellator = Tessellator::new(&surface).expect("skeleton");
    let mut mesh = TriMesh::default();
    tessellator
        .tessellate_into(&opts, &mut mesh)
        .expect("tessellation");
    let mut best_reused = Duration::MAX;
    for _ in 0..repetitions {
        let start = Instant::now();
        tessellator
            .tessellate_into(&opts, &mut mesh)
            .expect("tessellation");
        best_reused = best_reused.min(start.elapsed());
    }
    assert_eq!(
        fingerprint(&mesh),
        checksum,
        "a reused mesh gets the same bits"
    );
    let rate = 1u32 << level;
    let per_s = triangles as f64 / best.as_secs_f64();
    println!(
        "limn tess bench: {faces} cage faces, rate {rate}: {triangles} triangles, {} threads",
        rayon::current_num_threads()
    );
    println!("  tessellate        {:9.1} ms", best.as_secs_f64() * 1e3);
    println!(
        "  first call        {:9.1} ms (cold evaluation caches)",
        first.as_secs_f64() * 1e3
    );
    println!("  triangles/s       {:9.3e}", per_s);
    let per_s_reused = triangles as f64 / best_reused.as_secs_f64();
    println!(
        "  reused skeleton and mesh {:.1} ms ({:.3e} triangles/s)",
        best_reused.as_secs_f64() * 1e3,
        per_s_reused
    );
    println!(
        "  peak heap         {:9.1} MB ({:.0} bytes/triangle)",
        peak_extra as f64 / 1e6,
        peak_extra as f64 / triangles as f64
    );
    println!(
        "  patch caches      {:9.1} MB kept between calls (not in the peak above)",
        cached as f64 / 1e6
    );
    println!("  output fingerprint {checksum:016x} (bits of positions, normals, triangles)");
    println!("RESULT limn_tess_tris_per_s {per_s:.1}");
    println!("RESULT limn_tess_reused_tris_per_s {per_s_reused:.1}");
    println!(
        "RESULT limn_tess_first_tris_per_s {:.1}",
        triangles as f64 / first.as_secs_f64()
    );
    println!(
        "RESULT limn_tess_bytes_per_tri {:.1}",
        peak_extra as f64 / triangles as f64
    );
}

/// FNV-1a over the output's bits, so a change that should not move the geometry can be
/// checked to leave it bit for bit alone.
fn fingerprint(mesh: &TriMesh) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u32| {
        for b in x.to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
    };
    let normals = mesh.normals.iter().flatten();
    for c in mesh
        .positions
        .iter()
        .chain(normals)
        .flat_map(|p| p.to_array())
    {
        eat(c.to_bits());
    }
    for &i in mesh.triangles.iter().flatten() {
        eat(i);
    }
    h
}
