//! Degenerate configurations for the adaptive tessellator on real subdivision surfaces:
//! a valence-3 vertex next to a valence-9 one, an infinitely sharp corner, darts, a face
//! seen exactly edge-on, a cage behind the camera. None may panic; closed surfaces stay
//! watertight and every vertex is finite with a unit normal.

use glam::Vec3;
use limn::geometry::{Camera, TriMesh};
use limn::mesh::Cage;
use limn::subdiv::{Options, Scheme, SubdivSurface};
use limn::tess::{check, tessellate, LimitSurface, TessOptions};

fn surface(path: &str, scheme: Scheme) -> SubdivSurface {
    let path = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    let (cage, tags) = Cage::from_obj(path).unwrap();
    SubdivSurface::new(cage, &tags, Options::new(scheme)).unwrap()
}

fn dice(s: &SubdivSurface, camera: Camera, dicing_rate: f32) -> TriMesh {
    let opts = TessOptions {
        dicing_rate,
        max_level: 6,
        offscreen: 8.0,
        ..TessOptions::screen_space(camera)
    };
    tessellate(s, &opts).unwrap().mesh
}

fn assert_sound(name: &str, mesh: &TriMesh, closed: bool) {
    let normals = mesh.normals.as_ref().unwrap();
    let params = mesh.params.as_ref().unwrap();
    for (i, (p, n)) in mesh.positions.iter().zip(normals).enumerate() {
        assert!(
            p.is_finite(),
            "{name}: vertex {i} at {:?}: {p:?}",
            params[i]
        );
        assert!(
            (n.length() - 1.0).abs() < 1e-4,
            "{name}: vertex {i} at {:?}: normal {n:?}",
            params[i]
        );
    }
    if closed {
        let r = check::watertight(mesh, &|_, _| false);
        assert!(r.is_watertight(), "{name}: {r:?}");
        assert_eq!(r.boundary_edges, 0, "{name}");
    }
}

fn looking_at(s: &SubdivSurface, from: Vec3) -> Camera {
    let (lo, hi) = s.cage().bounds();
    let c = (lo + hi) * 0.5;
    Camera::look_at(c + from, c, Vec3::Z, 40.0, 64, 48)
}

#[test]
fn valence_3_next_to_valence_9() {
    for scheme in [Scheme::CatmullClark, Scheme::Bilinear] {
        let s = surface("scenes/tess/valence3_next_to_9.obj", scheme);
        // Looking at the apex (valence 9) and down one of its valence-3 neighbours.
        for (from, rate) in [
            (Vec3::new(0.3, -2.5, 2.5), 2.0),
            (Vec3::new(3.0, 0.2, 0.8), 6.0),
        ] {
            let mesh = dice(&s, looking_at(&s, from), rate);
            assert!(mesh.triangle_count() > 50);
            assert_sound(&format!("valence 3/9 {scheme} from {from}"), &mesh, true);
        }
        // Every corner of every sub-face of the side triangles (split 3-gons for both
        // schemes), the apex among them, and points just next to the corners.
        for f in 0..9 {
            for sub in 0..3 {
                for uv in [
                    [0.0, 0.0],
                    [1e-3, 1e-3],
                    [0.0, 1e-3],
                    [0.5, 0.5],
                    [1.0, 1.0],
                ] {
                    let e = s.evaluate(f, Some(sub), uv);
                    assert!(
                        e.position.is_finite() && (e.normal.length() - 1.0).abs() < 1e-4,
                        "{scheme} face {f} sub-face {sub} {uv:?}: {e:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn sharp_corner_and_darts() {
    for (cage, scheme) in [
        ("scenes/cages/cube_corner.obj", Scheme::CatmullClark),
        ("scenes/cages/cube_dart.obj", Scheme::CatmullClark),
        ("scenes/cages/fan_disk_crease.obj", Scheme::CatmullClark),
        ("scenes/cages/fan_disk_crease.obj", Scheme::Loop),
        ("scenes/cages/icosahedron_creases.obj", Scheme::Loop),
    ] {
        let s = surface(cage, scheme);
        let closed = !cage.contains("fan_disk");
        for (from, rate) in [
            (Vec3::new(1.5, -2.0, 2.2), 2.0),
            (Vec3::new(0.4, 0.3, 3.5), 5.0),
        ] {
            let mesh = dice(&s, looking_at(&s, from), rate);
            assert!(mesh.triangle_count() > 50);
            assert_sound(&format!("{cage} {scheme} from {from}"), &mesh, closed);
        }
    }
}

/// A point on an infinitely sharp Loop crease at a parameter that is not dyadic never
/// becomes a regular patch: refinement runs to the depth limit and ends exactly at a
/// child corner (f32 bits run out). It used to return zero derivatives there, hence a
/// NaN normal once crease corners took their normals from the derivatives.
#[test]
fn loop_crease_point_at_the_depth_limit_has_a_one_sided_normal() {
    let s = surface("scenes/cages/fan_disk_crease.obj", Scheme::Loop);
    let e = s.evaluate(0, None, [0.181_818_19, 0.0]);
    assert!((e.normal.length() - 1.0).abs() < 1e-5, "{e:?}");
    assert!(e.du.length() > 0.0 && e.dv.length() > 0.0, "{e:?}");
    // Close to a regular evaluation just inside the face.
    let inside = s.evaluate(0, None, [0.181_818_19, 1e-3]);
    assert!(e.normal.dot(inside.normal) > 0.999, "{e:?} vs {inside:?}");
}

#[test]
fn face_seen_edge_on() {
    // grid_quads lies in z = 0: the camera sits in that plane.
    let s = surface("scenes/cages/grid_quads.obj", Scheme::CatmullClark);
    let camera = Camera::look_at(
        Vec3::new(-6.0, 0.3, 0.0),
        Vec3::new(0.0, 0.3, 0.0),
        Vec3::Z,
        40.0,
        64,
        48,
    );
    for rate in [1.0, 4.0] {
        let mesh = dice(&s, camera.clone(), rate);
        assert!(mesh.triangle_count() > 0);
        assert_sound(&format!("edge-on grid, rate {rate}"), &mesh, false);
        // The cage is flat with straight sides, so its limit boundary is the square's
        // outline: open edges may only run along it.
        let r = check::watertight(&mesh, &|a, b| {
            let on = |p: Vec3| (p.x.abs().max(p.y.abs()) - 2.0).abs() < 1e-5;
            on(a) && on(b) && ((a.x - b.x).abs() < 1e-5 || (a.y - b.y).abs() < 1e-5)
        });
        assert!(r.open_edges.is_empty() && r.overfull_edges == 0, "{r:?}");
    }
}

#[test]
fn cage_behind_the_camera_gets_the_offscreen_rate() {
    for (cage, scheme) in [
        ("scenes/cages/torus_quads.obj", Scheme::CatmullClark),
        ("scenes/cages/icosahedron.obj", Scheme::Loop),
        ("scenes/tess/valence3_next_to_9.obj", Scheme::CatmullClark),
    ] {
        let s = surface(cage, scheme);
        let (lo, hi) = s.cage().bounds();
        let c = (lo + hi) * 0.5;
        let r = (hi - lo).length();
        let eye = c + Vec3::new(0.0, -1.5 * r, 0.0);
        let facing = Camera::look_at(eye, c, Vec3::Z, 40.0, 64, 48);
        let away = Camera::look_at(eye, eye - (c - eye), Vec3::Z, 40.0, 64, 48);
        let front = dice(&s, facing, 2.0);
        let behind = dice(&s, away, 2.0);
        assert_sound(&format!("{cage} behind"), &behind, true);
        // At the offscreen factor 8 the object gets far fewer triangles, never more.
        assert!(
            behind.triangle_count() * 4 < front.triangle_count(),
            "{cage}: {} behind vs {} in front",
            behind.triangle_count(),
            front.triangle_count()
        );
    }
}
