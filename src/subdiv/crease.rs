//! Sharpness rules, independent of topology and scheme (OpenSubdiv's `Sdc::Crease`):
//! which vertex rule a sharpness pattern selects, how sharpness decays per level
//! (uniform, DeRose–Kass–Truong 1998; or Chaikin), and the fractional weight that blends
//! two rules in the level where a semi-sharp feature decays to smooth.

use crate::mesh::tags::SHARPNESS_INFINITE;
use crate::mesh::CreaseMethod;

/// The vertex rule a sharpness pattern selects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Rule {
    /// No sharp incident edge and no vertex sharpness.
    Smooth,
    /// Exactly one sharp incident edge: the vertex moves by the smooth rule.
    Dart,
    /// Exactly two sharp incident edges: the vertex follows the crease curve.
    Crease,
    /// Vertex sharpness, or three or more sharp incident edges: the vertex stays put.
    Corner,
}

pub fn is_sharp(s: f32) -> bool {
    s > 0.0
}

pub fn is_infinite(s: f32) -> bool {
    s >= SHARPNESS_INFINITE
}

pub fn is_semi_sharp(s: f32) -> bool {
    s > 0.0 && s < SHARPNESS_INFINITE
}

/// The rule at a vertex with sharpness `vertex` and incident edge sharpness `edges`.
pub fn vertex_rule(vertex: f32, edges: &[f32]) -> Rule {
    vertex_rule_of(vertex, edges.iter().copied())
}

/// [`vertex_rule`] over the incident edge sharpness as an iterator (no buffer needed).
pub fn vertex_rule_of(vertex: f32, edges: impl IntoIterator<Item = f32>) -> Rule {
    vertex_rule_by_count(vertex, edges.into_iter().filter(|&s| is_sharp(s)).count())
}

/// [`vertex_rule`] from the number of sharp incident edges.
pub fn vertex_rule_by_count(vertex: f32, sharp_edges: usize) -> Rule {
    if is_sharp(vertex) {
        return Rule::Corner;
    }
    match sharp_edges {
        0 => Rule::Smooth,
        1 => Rule::Dart,
        2 => Rule::Crease,
        _ => Rule::Corner,
    }
}

/// The indices (into the vertex's counter-clockwise edge ring) of the two sharp edges of
/// a crease vertex: the first and the last sharp edge, as OpenSubdiv picks them.
pub fn crease_pair(edges: &[f32]) -> [usize; 2] {
    let first = edges.iter().position(|&s| is_sharp(s)).unwrap_or(0);
    let last = edges.iter().rposition(|&s| is_sharp(s)).unwrap_or(0);
    [first, last]
}

/// One level of decay: infinite stays, > 1 loses 1, anything else becomes smooth.
pub fn decrement(s: f32) -> f32 {
    if is_infinite(s) {
        SHARPNESS_INFINITE
    } else if s > 1.0 {
        s - 1.0
    } else {
        0.0
    }
}

/// Child sharpness of the child edge at end vertex V of a parent edge with sharpness
/// `edge`; `around` is the sharpness of all edges incident to V (including this one).
pub fn child_edge_sharpness(method: CreaseMethod, edge: f32, around: &[f32]) -> f32 {
    if method == CreaseMethod::Uniform || around.len() < 2 || !is_semi_sharp(edge) {
        return decrement(edge);
    }
    let (sum, count) = around
        .iter()
        .filter(|&&s| is_semi_sharp(s))
        .fold((0.0f32, 0usize), |(sum, n), &s| (sum + s, n + 1));
    let blended = if count > 1 {
        // Chaikin: ¾ of the edge's own sharpness + ¼ of the mean of the other semi-sharp edges.
        let others = (sum - edge) / (count - 1) as f32;
        0.75 * edge + 0.25 * others
    } else {
        edge
    };
    let s = blended - 1.0;
    if s > 0.0 {
        s
    } else {
        0.0
    }
}

/// Sharpness of the chord a Doo-Sabin crease vertex spawns between the crease points of
/// its two sharp edges, from those edges' child sharpness at the vertex: the mean over
/// the finite sides only. Both infinite gives infinite; one infinite and one finite gives
/// the finite side's value (infinity is not a number to average, as OpenSubdiv's Chaikin
/// rule leaves infinitely sharp edges out of its neighbour mean in
/// `Sdc::Crease::SubdivideEdgeSharpnessesAroundVertex`); two finite sides their mean.
/// Where an infinitely sharp edge meets a semi-sharp one the chord so decays with the
/// semi-sharp side, and the infinitely sharp edge then ends in a dart, as in
/// Catmull-Clark and Loop.
pub fn chord_sharpness(side_a: f32, side_b: f32) -> f32 {
    match (is_infinite(side_a), is_infinite(side_b)) {
        (true, true) => SHARPNESS_INFINITE,
        (true, false) => side_b,
        (false, true) => side_a,
        (false, false) => 0.5 * (side_a + side_b),
    }
}

/// Weight of the parent rule when the parent and child vertex rules differ (a semi-sharp
/// feature decayed to smooth this level): the mean of the sharpness values that made the
/// transition, clamped to 1 (OpenSubdiv `ComputeFractionalWeightAtVertex`).
pub fn fractional_weight(
    method: CreaseMethod,
    parent_vertex: f32,
    child_vertex: f32,
    parent_edges: &[f32],
    child_edges: &[f32],
) -> f64 {
    let mut count = 0usize;
    let mut sum = 0.0f64;
    if is_sharp(parent_vertex) && !is_sharp(child_vertex) {
        count += 1;
        sum += parent_vertex as f64;
    }
    for (&p, &c) in parent_edges.iter().zip(child_edges) {
        let transitioned = match method {
            CreaseMethod::Uniform => is_sharp(p) && p <= 1.0,
            CreaseMethod::Chaikin => is_sharp(p) && !is_sharp(c),
        };
        if transitioned {
            count += 1;
            sum += p as f64;
        }
    }
    if count == 0 {
        0.0
    } else {
        (sum / count as f64).min(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_by_sharp_edge_count() {
        assert_eq!(vertex_rule(0.0, &[0.0, 0.0, 0.0]), Rule::Smooth);
        assert_eq!(vertex_rule(0.0, &[0.5, 0.0, 0.0]), Rule::Dart);
        assert_eq!(vertex_rule(0.0, &[0.5, 0.0, 10.0]), Rule::Crease);
        assert_eq!(vertex_rule(0.0, &[1.0, 1.0, 1.0]), Rule::Corner);
        assert_eq!(vertex_rule(0.1, &[0.0, 0.0, 0.0]), Rule::Corner);
        assert_eq!(crease_pair(&[0.0, 2.0, 0.0, 3.0, 0.0]), [1, 3]);
    }

    #[test]
    fn uniform_decay() {
        assert_eq!(decrement(2.5), 1.5);
        assert_eq!(decrement(1.0), 0.0);
        assert_eq!(decrement(0.5), 0.0);
        assert_eq!(decrement(10.0), 10.0);
        assert_eq!(decrement(f32::INFINITY), 10.0);
    }

    #[test]
    fn chaikin_decay_blends_neighbours_and_agrees_on_equal_chains() {
        let around = [2.0, 3.0, 0.0];
        let c = child_edge_sharpness(CreaseMethod::Chaikin, 2.0, &around);
        assert!((c - (0.75 * 2.0 + 0.25 * 3.0 - 1.0)).abs() < 1e-6);
        let equal = [2.5, 2.5, 0.0, 0.0];
        assert_eq!(
            child_edge_sharpness(CreaseMethod::Chaikin, 2.5, &equal),
            child_edge_sharpness(CreaseMethod::Uniform, 2.5, &equal)
        );
    }

    #[test]
    fn chord_sharpness_averages_the_finite_sides_only() {
        assert_eq!(chord_sharpness(10.0, 10.0), SHARPNESS_INFINITE);
        assert_eq!(chord_sharpness(f32::INFINITY, 10.0), SHARPNESS_INFINITE);
        // One side infinite: the finite side alone (the old mean gave 5, then 7, 8, ... -> 9).
        assert_eq!(chord_sharpness(10.0, 0.0), 0.0);
        assert_eq!(chord_sharpness(1.5, 10.0), 1.5);
        assert_eq!(chord_sharpness(10.0, 0.25), 0.25);
        // Both finite: the mean, as before.
        assert_eq!(chord_sharpness(2.0, 1.0), 1.5);
        assert_eq!(chord_sharpness(0.0, 0.0), 0.0);
        assert_eq!(chord_sharpness(3.0, 0.0), 1.5);
    }

    #[test]
    fn fractional_weight_is_the_decaying_sharpness() {
        let w = fractional_weight(
            CreaseMethod::Uniform,
            0.0,
            0.0,
            &[0.3, 0.3, 0.0],
            &[0.0, 0.0, 0.0],
        );
        assert!((w - 0.3).abs() < 1e-6);
        let w = fractional_weight(
            CreaseMethod::Uniform,
            0.0,
            0.0,
            &[10.0, 0.5, 0.0],
            &[10.0, 0.0, 0.0],
        );
        assert!((w - 0.5).abs() < 1e-6);
    }
}
