//! Bilinear subdivision: face centroids, edge midpoints, vertices stay. The limit
//! surface is the cage's faces as bilinear patches (quad split of every n-gon).

use super::level::Level;
use super::rules::{Rules, Split};
use super::stencil::Mask;

pub struct Bilinear;

impl Rules for Bilinear {
    fn split(&self) -> Split {
        Split::Quads
    }
    fn smooth_edge_point(&self, level: &Level, e: u32, mask: &mut Mask) {
        let [a, b] = level.topo.edge_vertices(e);
        mask.extend([(a, 0.5), (b, 0.5)]);
    }
    fn smooth_vertex_point(&self, _level: &Level, v: u32, mask: &mut Mask) {
        mask.push((v, 1.0));
    }
    fn crease_vertex_point(&self, _level: &Level, v: u32, _pair: [usize; 2], mask: &mut Mask) {
        mask.push((v, 1.0));
    }
    fn smooth_limit(&self, _level: &Level, v: u32, mask: &mut Mask) {
        mask.push((v, 1.0));
    }
    fn crease_limit(&self, _level: &Level, v: u32, _pair: [usize; 2], mask: &mut Mask) {
        mask.push((v, 1.0));
    }
    fn smooth_tangents(&self, _level: &Level, _v: u32, _t1: &mut Mask, _t2: &mut Mask) {}
    fn crease_cross_tangent(
        &self,
        _level: &Level,
        _v: u32,
        _lead: usize,
        _trail: usize,
        _t: &mut Mask,
    ) {
    }
    fn is_interpolating(&self) -> bool {
        true
    }
}
