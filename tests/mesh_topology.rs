//! Cage reading, tags and topology validation.

use limn::mesh::{BoundaryMode, Cage, CreaseMethod, Tags, Topology};
use limn::Error;

fn cage(name: &str) -> (Cage, Tags) {
    Cage::from_obj(format!(
        "{}/scenes/cages/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn cube_topology_is_closed_and_regular_valence_three() {
    let (c, tags) = cage("cube.obj");
    assert_eq!(tags, Tags::default());
    let t = Topology::new(&c).unwrap();
    assert_eq!(
        (t.vertex_count(), t.edge_count(), t.face_count()),
        (8, 12, 6)
    );
    for v in 0..8 {
        assert_eq!(t.valence(v), 3);
        assert!(!t.is_boundary_vertex(v));
        assert_eq!(t.vertex_faces(v).count(), 3);
    }
    for e in 0..12 {
        assert_eq!(t.edge_faces(e).count(), 2);
    }
}

#[test]
fn vertex_rings_are_counter_clockwise() {
    // Around each vertex, face i lies between edges i and i+1: the outgoing half-edge of
    // face i runs along edge i, its incoming half-edge along edge i+1.
    for name in [
        "cube.obj",
        "icosahedron.obj",
        "grid_quads.obj",
        "fan_disk.obj",
        "mixed_polygons.obj",
    ] {
        let (c, _) = cage(name);
        let t = Topology::new(&c).unwrap();
        for v in 0..t.vertex_count() as u32 {
            let ring = t.vertex_ring(v);
            let edges = t.vertex_edges(v);
            let boundary = t.is_boundary_vertex(v);
            assert_eq!(
                edges.len(),
                ring.len() + boundary as usize,
                "{name} vertex {v}"
            );
            for (i, &h) in ring.iter().enumerate() {
                assert_eq!(t.half_edge(h).origin, v);
                assert_eq!(t.half_edge(h).edge, edges[i]);
                let incoming = t.prev(h);
                assert_eq!(
                    t.half_edge(incoming).edge,
                    edges[(i + 1) % edges.len()],
                    "{name} v{v}"
                );
            }
            if boundary {
                assert!(t.is_boundary_edge(edges[0]) && t.is_boundary_edge(*edges.last().unwrap()));
            }
        }
    }
}

#[test]
fn grid_boundary_flags() {
    let (c, _) = cage("grid_quads.obj");
    let t = Topology::new(&c).unwrap();
    let boundary = (0..25).filter(|&v| t.is_boundary_vertex(v)).count();
    assert_eq!(boundary, 16);
    assert_eq!(t.valence(0), 2);
    assert_eq!(t.valence(12), 4);
    assert_eq!(
        (0..t.edge_count() as u32)
            .filter(|&e| t.is_boundary_edge(e))
            .count(),
        16
    );
}

#[test]
fn tags_are_read_by_meaning() {
    let (_, tags) = cage("cube_crease_semi.obj");
    assert_eq!(tags.creases.len(), 3);
    assert_eq!(tags.creases[2].vertices, vec![6, 7, 4]);
    assert_eq!(tags.creases[2].sharpness, 1.5);
    let (_, tags) = cage("grid_wavy_edge_only.obj");
    assert_eq!(tags.boundary, Some(BoundaryMode::EdgeOnly));
    let (_, tags) = cage("grid_wavy_none.obj");
    assert_eq!(tags.boundary, Some(BoundaryMode::None));
    let (_, tags) = cage("cube_crease_chaikin.obj");
    assert_eq!(tags.crease_method, Some(CreaseMethod::Chaikin));
    let (_, tags) = cage("cube_crease_sharp.obj");
    assert!(tags.creases[0].sharpness.is_infinite());
    let (c, tags) = cage("cube_hole.obj");
    let t = Topology::new(&c).unwrap();
    let features = t.feature_sharpness(&c.source, &tags).unwrap();
    assert_eq!(features.hole, vec![false, true, false, false, false, false]);
    assert_eq!(
        "edge-and-corner".parse::<BoundaryMode>(),
        Ok(BoundaryMode::EdgeAndCorner)
    );
    assert!("pin_corners".parse::<BoundaryMode>().is_err());
}

#[test]
fn inline_cage_matches_obj() {
    let (c, _) = cage("cube.obj");
    let positions: Vec<[f32; 3]> = c.positions.iter().map(|p| p.to_array()).collect();
    let faces: Vec<Vec<u32>> = c.faces().map(|f| f.to_vec()).collect();
    let inline = Cage::from_inline(c.source.clone(), &positions, &faces).unwrap();
    assert_eq!(inline, c);
    let err = Cage::from_inline("scene.toml", &positions, &[vec![0, 1, 9]]).unwrap_err();
    assert!(err.to_string().contains("face 0"), "{err}");
}

/// Every malformed cage gives a user error (exit code 2) naming the culprit.
#[test]
fn malformed_cages_are_rejected_with_context() {
    let cases = [
        ("nonmanifold_edge.obj", "non-manifold edge"),
        ("bowtie.obj", "vertex 0"),
        ("winding.obj", "inconsistent winding"),
        ("degenerate.obj", "line 4"),
        ("repeated_vertex.obj", "face 0: vertex 1 appears twice"),
        ("out_of_range.obj", "line 4"),
        ("nan.obj", "line 2"),
        ("crease_not_edge.obj", "crease (0, 2)"),
        ("negative_sharpness.obj", "negative sharpness"),
        ("nan_sharpness.obj", "NaN"),
        ("bad_boundary.obj", "interpolateboundary 7"),
        ("hole_out_of_range.obj", "hole 3"),
        ("bad_crease_method.obj", "fancy"),
    ];
    for (name, expected) in cases {
        let path = format!("{}/scenes/cages/bad/{name}", env!("CARGO_MANIFEST_DIR"));
        let result = Cage::from_obj(&path).and_then(|(c, tags)| {
            let t = Topology::new(&c)?;
            t.feature_sharpness(&c.source, &tags)?;
            Ok(())
        });
        let err = result.expect_err(name);
        assert!(matches!(err, Error::Cage { .. }), "{name}: {err:?}");
        assert_eq!(err.exit_code(), 2);
        let msg = err.to_string();
        assert!(msg.contains(name), "{name}: {msg}");
        assert!(msg.contains(expected), "{name}: `{msg}` lacks `{expected}`");
    }
}

#[test]
fn whole_corpus_is_valid() {
    let dir = format!("{}/scenes/cages", env!("CARGO_MANIFEST_DIR"));
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "obj") {
            let (c, tags) = Cage::from_obj(&path).unwrap();
            let t = Topology::new(&c).unwrap_or_else(|e| panic!("{e}"));
            t.feature_sharpness(&c.source, &tags).unwrap();
            count += 1;
        }
    }
    assert!(count >= 15);
}

#[test]
fn scene_tags_extend_obj_tags() {
    let (_, mut tags) = cage("cube_crease_chaikin.obj");
    let mut scene = Tags::default();
    scene.add_corner(3, 2.0, "scene corners[0]");
    scene.boundary = Some(BoundaryMode::EdgeOnly);
    tags.extend(scene);
    assert_eq!(tags.corners.len(), 1);
    assert_eq!(tags.creases.len(), 3);
    assert_eq!(tags.boundary, Some(BoundaryMode::EdgeOnly));
    assert_eq!(tags.crease_method, Some(CreaseMethod::Chaikin));
}
