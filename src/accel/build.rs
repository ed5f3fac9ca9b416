//! Construction: obvhs builds a binary BVH with PLOC (Meister and Bittner 2018) plus
//! reinsertion and SAH leaf collapsing; we collapse it into 8-wide nodes (open the child
//! of largest surface area until eight children, as in Wald et al. 2008) and copy the
//! triangles into leaf order so a leaf's corners sit in one contiguous run of memory.

use std::time::{Duration, Instant};

use glam::{Vec3, Vec3A};
use obvhs::bvh2::{builder::build_bvh2_from_tris, Bvh2};
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;

use super::leaf::{TrianglePack, PACK};
use super::node::{ChildRef, WideNode, MAX_LEAF_TRIANGLES, MAX_PACKS, WIDTH};
use crate::geometry::TriMesh;

/// The closest hit of a ray: its parameter, the mesh (index into the slice given to
/// `Bvh::build`), the triangle in that mesh, and the barycentric weights of the
/// triangle's three corners (`p = b[0] p0 + b[1] p1 + b[2] p2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub mesh: u32,
    pub triangle: u32,
    pub b: [f32; 3],
}

/// Figures about a built BVH.
#[derive(Clone, Copy, Debug)]
pub struct BvhStats {
    pub triangles: usize,
    pub nodes: usize,
    /// Leaves and their four-triangle packs (a leaf of n triangles takes ⌈n/4⌉ packs).
    pub leaves: usize,
    pub packs: usize,
    /// Levels of wide nodes on the longest root-to-leaf path.
    pub depth: usize,
    pub build_time: Duration,
}

/// A bounding volume hierarchy over every triangle of a scene's meshes (world space).
pub struct Bvh {
    /// Wide nodes, root first; the inner children of a node are adjacent.
    pub(super) nodes: Vec<WideNode>,
    /// Triangle corners in leaf order, four to a pack.
    pub(super) packs: Vec<TrianglePack>,
    /// (mesh, triangle) of lane `i % 4` of pack `i / 4`.
    pub(super) ids: Vec<(u32, u32)>,
    /// Deepest wide-node level, to size the traversal stack.
    pub(super) depth: usize,
    triangle_count: usize,
    build_time: Duration,
    /// The CPU has AVX2 (and BMI1, POPCNT): traversal runs the copy compiled for it.
    pub(super) avx2: bool,
}

/// obvhs parameters: PLOC with a medium search radius, reinsertion, SAH collapsing to at
/// most 4 triangles per leaf (`benches/trace.rs` measured these; see BENCHMARKS.md).
fn build_params() -> BvhBuildParams {
    BvhBuildParams {
        max_prims_per_leaf: 4,
        ..BvhBuildParams::medium_build()
    }
}

impl Bvh {
    /// Builds over all triangles of `meshes`. Triangles with a non-finite corner cannot be
    /// hit by any ray and are left out; degenerate (zero-area) ones are kept and never hit.
    pub fn build(meshes: &[TriMesh]) -> Bvh {
        let start = Instant::now();
        let mut tris = Vec::new();
        let mut ids = Vec::new();
        for (m, mesh) in meshes.iter().enumerate() {
            for (t, _) in mesh.triangles.iter().enumerate() {
                let c = mesh.corners(t);
                if c.iter().all(|p| p.is_finite()) {
                    tris.push(Triangle {
                        v0: Vec3A::from(c[0]),
                        v1: Vec3A::from(c[1]),
                        v2: Vec3A::from(c[2]),
                    });
                    ids.push((m as u32, t as u32));
                }
            }
        }
        assert!(
            tris.len() < MAX_PACKS as usize,
            "scene has {} triangles; the BVH's leaf references address at most {} packs",
            tris.len(),
            MAX_PACKS
        );
        let triangle_count = tris.len();
        let mut bvh = Bvh {
            nodes: Vec::new(),
            packs: Vec::with_capacity(triangle_count / PACK),
            ids: Vec::with_capacity(triangle_count),
            depth: 0,
            triangle_count,
            build_time: Duration::ZERO,
            avx2: cpu_has_avx2(),
        };
        if !tris.is_empty() {
            let mut core = Duration::ZERO;
            let bvh2 = build_bvh2_from_tris(&tris, build_params(), &mut core);
            let mut collapser = Collapser {
                bvh2: &bvh2,
                tris: &tris,
                ids: &ids,
                out: &mut bvh,
            };
            let root = &bvh2.nodes[0];
            if root.is_leaf() {
                // A tree of one leaf: wrap it in a root with one occupied slot.
                let mut node = WideNode::empty();
                let child = collapser.leaf(0);
                node.set_child(0, root.aabb.min.into(), root.aabb.max.into(), child);
                collapser.out.nodes.push(node);
                collapser.out.depth = 1;
            } else {
                collapser.out.nodes.push(WideNode::empty());
                collapser.inner(0, 0, 1);
            }
        }
        bvh.build_time = start.elapsed();
        bvh
    }

    /// Number of triangles the BVH holds (those of the meshes with finite corners).
    pub fn triangle_count(&self) -> usize {
        self.triangle_count
    }

    /// Wall time of `build`, including the copy into leaf order.
    pub fn build_time(&self) -> Duration {
        self.build_time
    }

    /// Use the portable traversal even on an AVX2 CPU (both paths are tested against
    /// each other and against brute force).
    #[doc(hidden)]
    pub fn force_portable_traversal(&mut self) {
        self.avx2 = false;
    }

    pub fn stats(&self) -> BvhStats {
        BvhStats {
            triangles: self.triangle_count,
            nodes: self.nodes.len(),
            leaves: self
                .nodes
                .iter()
                .flat_map(|n| n.children.iter())
                .filter(|c| c.is_leaf())
                .count(),
            packs: self.packs.len(),
            depth: self.depth,
            build_time: self.build_time,
        }
    }
}

fn cpu_has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
            && std::is_x86_feature_detected!("bmi1")
            && std::is_x86_feature_detected!("popcnt")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Walks the obvhs binary tree and emits wide nodes depth-first.
struct Collapser<'a> {
    bvh2: &'a Bvh2,
    tris: &'a [Triangle],
    ids: &'a [(u32, u32)],
    out: &'a mut Bvh,
}

impl Collapser<'_> {
    /// Copies the triangles of binary leaf `n` into packs in leaf order, returns its reference.
    fn leaf(&mut self, n: usize) -> ChildRef {
        let node = &self.bvh2.nodes[n];
        let count = node.prim_count;
        assert!(
            (1..=MAX_LEAF_TRIANGLES).contains(&count),
            "obvhs leaf of {count} triangles exceeds the wide node's {MAX_LEAF_TRIANGLES}"
        );
        let first = self.out.packs.len() as u32;
        let range = node.first_index as usize..(node.first_index + count) as usize;
        for prims in self.bvh2.primitive_indices[range].chunks(PACK) {
            let corners: Vec<[Vec3; 3]> = prims
                .iter()
                .map(|&p| {
                    let tri = &self.tris[p as usize];
                    [tri.v0.into(), tri.v1.into(), tri.v2.into()]
                })
                .collect();
            self.out.packs.push(TrianglePack::new(&corners));
            for lane in 0..PACK {
                let prim = prims.get(lane).unwrap_or(&prims[0]);
                self.out.ids.push(self.ids[*prim as usize]);
            }
        }
        assert!(
            self.out.packs.len() < MAX_PACKS as usize,
            "spatial splits pushed the triangle pack count past {MAX_PACKS}"
        );
        ChildRef::leaf(first, count)
    }

    /// Fills wide node `index` (already reserved) from binary inner node `n` at wide level
    /// `level`. The inner children of a node are reserved side by side before any of them
    /// is filled, so the nodes a ray enters together sit together in memory.
    fn inner(&mut self, index: usize, n: usize, level: usize) {
        self.out.depth = self.out.depth.max(level);
        let nodes = &self.bvh2.nodes;
        let first = nodes[n].first_index as usize;
        let mut children = vec![first, first + 1];
        // Open the inner child of largest surface area until the node is full.
        while children.len() < WIDTH {
            let widest = children
                .iter()
                .enumerate()
                .filter(|(_, &c)| !nodes[c].is_leaf())
                .max_by(|(_, &a), (_, &b)| {
                    nodes[a]
                        .aabb
                        .half_area()
                        .total_cmp(&nodes[b].aabb.half_area())
                })
                .map(|(i, _)| i);
            let Some(i) = widest else { break };
            let opened = children.swap_remove(i);
            let f = nodes[opened].first_index as usize;
            children.push(f);
            children.push(f + 1);
        }
        let mut node = WideNode::empty();
        let mut inner_children = Vec::new();
        for (lane, &c) in children.iter().enumerate() {
            let child = if nodes[c].is_leaf() {
                self.leaf(c)
            } else {
                let reserved = self.out.nodes.len();
                self.out.nodes.push(WideNode::empty());
                inner_children.push((reserved, c));
                ChildRef::inner(reserved as u32)
            };
            let aabb = &nodes[c].aabb;
            node.set_child(lane, aabb.min.into(), aabb.max.into(), child);
        }
        self.out.nodes[index] = node;
        for (reserved, c) in inner_children {
            self.inner(reserved, c, level + 1);
        }
    }
}
