use limn::subdiv::{Options, Scheme, SubdivSurface};
const CAGES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cages");
#[test]
fn probe() {
    let text = std::fs::read_to_string(format!("{CAGES}/icosahedron.obj")).unwrap()
        + "t crease 6/1/0 11 5 1 7 10 11 inf\n";
    let (cage, tags) = limn::mesh::obj::parse_obj("icosahedron_sharp_loop", &text).unwrap();
    let s = SubdivSurface::new(cage, &tags, Options::new(Scheme::DooSabin)).unwrap();
    eprintln!("exact {}", s.has_exact_evaluation());
}
