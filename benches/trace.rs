//! Ray-tracing throughput of limn's BVH on a procedural ~1M-triangle mesh: a bumpy torus
//! knot (no downloaded data). 1024² primary rays from a pinhole camera, one shadow ray
//! per hit toward a directional light, all cores. Run:
//!
//!   cargo bench --bench trace [-- --mesh-out FILE] [-- --obvhs]
//!
//! `--mesh-out` also writes the mesh and camera to FILE for benches/embree/trace.c, so
//! Embree traces the identical geometry and rays (benches/embree/compare.sh does both).
//! `--obvhs` adds obvhs's own CwBvh traversal (with its Möller–Trumbore test) as a
//! baseline. Figures are the best of several repetitions.

use std::io::Write;
use std::time::{Duration, Instant};

use glam::{Vec3, Vec3A};
use limn::accel::Bvh;
use limn::geometry::offset::{spawn_ray, triangle_hit_point};
use limn::geometry::{Ray, TriMesh};
use rayon::prelude::*;

const WIDTH: u32 = 1024;
const HEIGHT: u32 = 1024;
/// Samples along the knot and around its tube: 2 · 2048 · 256 = 1 048 576 triangles.
const KNOT_SEGMENTS: u32 = 2048;
const TUBE_SEGMENTS: u32 = 256;
/// Timed repetitions of the trace (best wall time is reported); `TRACE_REPETITIONS`
/// overrides it.
fn repetitions() -> usize {
    std::env::var("TRACE_REPETITIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or(5)
}

/// A (2,3) torus knot tube with a sinusoidal bump displacement.
fn torus_knot() -> TriMesh {
    let (p, q) = (2.0f64, 3.0f64);
    let curve = |s: f64| {
        let r = 2.0 + (q * s).cos();
        [r * (p * s).cos(), r * (p * s).sin(), -(q * s).sin()]
    };
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let norm = |a: [f64; 3]| {
        let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        [a[0] / l, a[1] / l, a[2] / l]
    };
    let two_pi = std::f64::consts::TAU;
    let mut positions = Vec::with_capacity((KNOT_SEGMENTS * TUBE_SEGMENTS) as usize);
    for i in 0..KNOT_SEGMENTS {
        let s = two_pi * i as f64 / KNOT_SEGMENTS as f64;
        let h = 1e-4;
        let c = curve(s);
        let tangent = norm(sub(curve(s + h), curve(s - h)));
        // Frenet frame: the torus knot's curvature never vanishes.
        let accel = sub(sub(curve(s + h), c), sub(c, curve(s - h)));
        let binormal = norm(cross(tangent, accel));
        let normal = cross(binormal, tangent);
        for j in 0..TUBE_SEGMENTS {
            let a = two_pi * j as f64 / TUBE_SEGMENTS as f64;
            let radius = 0.45 * (1.0 + 0.12 * (7.0 * a).sin() * (40.0 * s).sin());
            let (ca, sa) = (a.cos() * radius, a.sin() * radius);
            positions.push(Vec3::new(
                (c[0] + ca * normal[0] + sa * binormal[0]) as f32,
                (c[1] + ca * normal[1] + sa * binormal[1]) as f32,
                (c[2] + ca * normal[2] + sa * binormal[2]) as f32,
            ));
        }
    }
    let mut triangles = Vec::with_capacity(2 * positions.len());
    let index = |i: u32, j: u32| (i % KNOT_SEGMENTS) * TUBE_SEGMENTS + (j % TUBE_SEGMENTS);
    for i in 0..KNOT_SEGMENTS {
        for j in 0..TUBE_SEGMENTS {
            let (a, b) = (index(i, j), index(i + 1, j));
            let (c, d) = (index(i + 1, j + 1), index(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    TriMesh {
        positions,
        triangles,
        ..TriMesh::default()
    }
}

/// Pinhole camera: ray direction of pixel (x, y) is `base + (x + ½) du + (y + ½) dv`.
struct View {
    eye: Vec3,
    base: Vec3,
    du: Vec3,
    dv: Vec3,
    /// Unit direction toward the directional light.
    to_light: Vec3,
}

fn view() -> View {
    let eye = Vec3::new(0.0, -4.0, 7.5);
    let target = Vec3::ZERO;
    let forward = (target - eye).normalize();
    let right = forward.cross(Vec3::Z).normalize();
    let up = right.cross(forward);
    let half = (40.0f32.to_radians() * 0.5).tan();
    let du = right * (2.0 * half / WIDTH as f32);
    let dv = -up * (2.0 * half / HEIGHT as f32);
    View {
        eye,
        base: forward - right * half + up * half,
        du,
        dv,
        to_light: Vec3::new(0.4, -0.3, 1.0).normalize(),
    }
}

fn primary_ray(v: &View, x: u32, y: u32) -> Ray {
    Ray::new(
        v.eye,
        v.base + (x as f32 + 0.5) * v.du + (y as f32 + 0.5) * v.dv,
    )
}

#[derive(Default, Clone, Copy)]
struct Counts {
    rays: u64,
    hits: u64,
    shadowed: u64,
}

impl std::ops::Add for Counts {
    type Output = Counts;
    fn add(self, o: Counts) -> Counts {
        Counts {
            rays: self.rays + o.rays,
            hits: self.hits + o.hits,
            shadowed: self.shadowed + o.shadowed,
        }
    }
}

fn trace_limn(bvh: &Bvh, mesh: &TriMesh, v: &View) -> Counts {
    (0..HEIGHT)
        .into_par_iter()
        .map(|y| {
            let mut c = Counts::default();
            for x in 0..WIDTH {
                let ray = primary_ray(v, x, y);
                c.rays += 1;
                if let Some(h) = bvh.intersect(&ray) {
                    c.hits += 1;
                    let corners = mesh.corners(h.triangle as usize);
                    let sp = triangle_hit_point(corners, h.b);
                    let n = (corners[1] - corners[0])
                        .cross(corners[2] - corners[0])
                        .normalize();
                    let shadow = spawn_ray(sp.p, sp.p_error, n, v.to_light);
                    c.rays += 1;
                    c.shadowed += bvh.occluded(&shadow) as u64;
                }
            }
            c
        })
        .reduce(Counts::default, |a, b| a + b)
}

fn trace_obvhs(bvh: &obvhs::cwbvh::CwBvh, tris: &[obvhs::triangle::Triangle], v: &View) -> Counts {
    use obvhs::ray::{Ray as ORay, RayHit};
    // obvhs's traversal misses rays with −0.0 components and clamps tmin: canonicalise.
    let canon = |d: Vec3| Vec3A::new(d.x + 0.0, d.y + 0.0, d.z + 0.0);
    (0..HEIGHT)
        .into_par_iter()
        .map(|y| {
            let mut c = Counts::default();
            for x in 0..WIDTH {
                let r = primary_ray(v, x, y);
                let ray = ORay::new_inf(r.origin.into(), canon(r.dir));
                let mut hit = RayHit::none();
                c.rays += 1;
                if bvh.ray_traverse(ray, &mut hit, |ray, id| {
                    tris[bvh.primitive_indices[id] as usize].intersect(ray)
                }) {
                    c.hits += 1;
                    let p = ray.origin + ray.direction * hit.t;
                    let shadow = ORay::new(p, canon(v.to_light), 1e-4, f32::INFINITY);
                    c.rays += 1;
                    let mut shit = RayHit::none();
                    c.shadowed += bvh.ray_traverse(shadow, &mut shit, |ray, id| {
                        tris[bvh.primitive_indices[id] as usize].intersect(ray)
                    }) as u64;
                }
            }
            c
        })
        .reduce(Counts::default, |a, b| a + b)
}

/// CPU time (user + system) of this process so far, from /proc/self/stat (Linux; zero
/// elsewhere). With other work on the machine, rays per CPU-second is the steadier figure.
fn process_cpu_time() -> Duration {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return Duration::ZERO;
    };
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<u64> = rest
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|v| v.parse().ok())
        .collect();
    // Linux reports these in USER_HZ = 100 ticks per second on every common platform.
    Duration::from_millis(f.iter().sum::<u64>() * 10)
}

struct Timing {
    best_wall: Duration,
    cpu_per_run: Duration,
}

/// Best wall time of `repetitions()` runs and their mean CPU time (counts are identical
/// every run).
fn best_of(mut run: impl FnMut() -> Counts) -> (Counts, Timing) {
    let mut best = Duration::MAX;
    let mut counts = Counts::default();
    let cpu_start = process_cpu_time();
    let reps = repetitions();
    for _ in 0..reps {
        let start = Instant::now();
        counts = run();
        best = best.min(start.elapsed());
    }
    let cpu = (process_cpu_time() - cpu_start) / reps as u32;
    (
        counts,
        Timing {
            best_wall: best,
            cpu_per_run: cpu,
        },
    )
}

fn report(name: &str, build: Duration, c: Counts, t: Timing) {
    println!(
        "{name:<8} build {:8.1} ms   trace {:8.1} ms   rays {}   hits {}   shadowed {}   cpu {:8.1} ms   {:6.2} Mrays/cpu-s   {:6.2} Mrays/s",
        build.as_secs_f64() * 1e3,
        t.best_wall.as_secs_f64() * 1e3,
        c.rays,
        c.hits,
        c.shadowed,
        t.cpu_per_run.as_secs_f64() * 1e3,
        c.rays as f64 / t.cpu_per_run.as_secs_f64().max(1e-9) / 1e6,
        c.rays as f64 / t.best_wall.as_secs_f64() / 1e6
    );
}

/// Little-endian: "LIMNTRC1", width, height, vertex count, triangle count (u32), eye,
/// base, du, dv, to_light (3 f32 each), positions (3 f32 each), triangles (3 u32 each).
fn write_scene(path: &str, mesh: &TriMesh, v: &View) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    out.write_all(b"LIMNTRC1")?;
    for n in [
        WIDTH,
        HEIGHT,
        mesh.positions.len() as u32,
        mesh.triangles.len() as u32,
    ] {
        out.write_all(&n.to_le_bytes())?;
    }
    let vecs = [v.eye, v.base, v.du, v.dv, v.to_light];
    for p in vecs.iter().chain(&mesh.positions) {
        for f in p.to_array() {
            out.write_all(&f.to_le_bytes())?;
        }
    }
    for t in &mesh.triangles {
        for i in t {
            out.write_all(&i.to_le_bytes())?;
        }
    }
    out.flush()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mesh_out = args
        .iter()
        .position(|a| a == "--mesh-out")
        .and_then(|i| args.get(i + 1));
    let mesh = torus_knot();
    let v = view();
    println!(
        "torus knot: {} triangles, {}x{} primary rays + 1 shadow ray per hit, {} threads",
        mesh.triangle_count(),
        WIDTH,
        HEIGHT,
        rayon::current_num_threads()
    );
    if let Some(path) = mesh_out {
        write_scene(path, &mesh, &v).expect("writing the benchmark scene");
        println!("scene written to {path}");
    }

    let meshes = vec![mesh];
    let bvh = Bvh::build(&meshes);
    let stats = bvh.stats();
    println!(
        "limn BVH: {} wide nodes, {} leaves, {} triangle packs, depth {}",
        stats.nodes, stats.leaves, stats.packs, stats.depth
    );
    let (counts, time) = best_of(|| trace_limn(&bvh, &meshes[0], &v));
    report("limn", bvh.build_time(), counts, time);

    if args.iter().any(|a| a == "--obvhs") {
        let tris: Vec<obvhs::triangle::Triangle> = (0..meshes[0].triangle_count())
            .map(|t| {
                let c = meshes[0].corners(t);
                obvhs::triangle::Triangle {
                    v0: c[0].into(),
                    v1: c[1].into(),
                    v2: c[2].into(),
                }
            })
            .collect();
        let start = Instant::now();
        let mut core_time = Duration::ZERO;
        let cw = obvhs::cwbvh::builder::build_cwbvh_from_tris(
            &tris,
            obvhs::BvhBuildParams::medium_build(),
            &mut core_time,
        );
        let build = start.elapsed();
        let (counts, time) = best_of(|| trace_obvhs(&cw, &tris, &v));
        report("obvhs", build, counts, time);
    }
}
