//! The wide BVH node: eight child boxes in structure-of-arrays form so one slab test
//! covers all eight lanes (one AVX2 instruction per step; the layout of Embree's BVH8
//! and of Wald et al. 2008,
//! "Getting rid of packets").

/// Children per node.
pub const WIDTH: usize = 8;

/// A child reference: an inner node index, or a leaf (high bit set) holding `count`
/// triangles in consecutive packs of four starting at pack `first`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChildRef(pub u32);

const LEAF_BIT: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
/// Largest triangle count of one leaf (4 bits of count).
pub const MAX_LEAF_TRIANGLES: u32 = 16;
/// Pack indices in a leaf reference have 27 bits.
pub const MAX_PACKS: u32 = 1 << COUNT_SHIFT;

impl ChildRef {
    pub fn inner(node: u32) -> Self {
        debug_assert!(node < LEAF_BIT);
        ChildRef(node)
    }

    pub fn leaf(first_pack: u32, count: u32) -> Self {
        debug_assert!((1..=MAX_LEAF_TRIANGLES).contains(&count) && first_pack < MAX_PACKS);
        ChildRef(LEAF_BIT | ((count - 1) << COUNT_SHIFT) | first_pack)
    }

    /// A slot with no child; its box is empty so it is never entered.
    pub const EMPTY: ChildRef = ChildRef(0);

    #[inline(always)]
    pub fn is_leaf(self) -> bool {
        self.0 & LEAF_BIT != 0
    }

    #[inline(always)]
    pub fn node_index(self) -> usize {
        self.0 as usize
    }

    /// A leaf's first pack and triangle count.
    #[inline(always)]
    pub fn leaf_triangles(self) -> (usize, usize) {
        let first = (self.0 & (MAX_PACKS - 1)) as usize;
        let count = (((self.0 >> COUNT_SHIFT) & 0xf) + 1) as usize;
        (first, count)
    }
}

/// Eight child boxes, `bounds[axis]` = lower corners, `bounds[3 + axis]` = upper corners,
/// and the eight child references. 256 bytes, four cache lines.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct WideNode {
    pub bounds: [[f32; WIDTH]; 6],
    pub children: [ChildRef; WIDTH],
}

const _: () = assert!(std::mem::size_of::<WideNode>() == 256);

impl WideNode {
    /// A node whose slots are all empty (inverted boxes: lower = +∞, upper = −∞).
    pub fn empty() -> Self {
        let mut bounds = [[f32::INFINITY; WIDTH]; 6];
        for upper in &mut bounds[3..] {
            *upper = [f32::NEG_INFINITY; WIDTH];
        }
        WideNode {
            bounds,
            children: [ChildRef::EMPTY; WIDTH],
        }
    }

    pub fn set_child(&mut self, lane: usize, lower: [f32; 3], upper: [f32; 3], child: ChildRef) {
        for axis in 0..3 {
            self.bounds[axis][lane] = lower[axis];
            self.bounds[3 + axis][lane] = upper[axis];
        }
        self.children[lane] = child;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaf_refs_round_trip() {
        for (first, count) in [(0, 1), (5, 16), (MAX_PACKS - 1, 16), (123_456, 7)] {
            let r = ChildRef::leaf(first, count);
            assert!(r.is_leaf());
            assert_eq!(r.leaf_triangles(), (first as usize, count as usize));
        }
        let r = ChildRef::inner(99);
        assert!(!r.is_leaf());
        assert_eq!(r.node_index(), 99);
    }
}
