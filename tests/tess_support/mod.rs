//! Helpers shared by the evaluation and tessellation tests: points on the sides of a
//! face's parameter domain.

use limn::tess::Domain;

/// (u, v) on the domain side of cage edge `edge` (vertex i → i+1) at t ∈ [0, 1], as
/// (sub-face, uv).
pub fn edge_param(domain: Domain, edge: usize, t: f32) -> (Option<u32>, [f32; 2]) {
    match domain {
        Domain::Quad => (
            None,
            match edge {
                0 => [t, 0.0],
                1 => [1.0, t],
                2 => [1.0 - t, 1.0],
                _ => [0.0, 1.0 - t],
            },
        ),
        Domain::Triangle => (
            None,
            match edge {
                0 => [t, 0.0],
                1 => [1.0 - t, t],
                _ => [0.0, 1.0 - t],
            },
        ),
        Domain::SplitNgon(n) => {
            // First half on sub-face i's side (0,0)→(1,0); second on sub-face i+1's
            // side (0,1)→(0,0).
            if t <= 0.5 {
                (Some(edge as u32), [2.0 * t, 0.0])
            } else {
                (Some((edge as u32 + 1) % n), [0.0, 2.0 - 2.0 * t])
            }
        }
    }
}
