//! The order the compute kernels read a mesh's vertices in: by first use in its triangle
//! list. Setup reads the three vertices of eight consecutive triangles at once and shade
//! the three of each pixel's triangle; in a scan's file order the three corners of one
//! triangle lie some hundreds of vertices apart (the bunny: 658 at the median), so each
//! corner is a cache line of its own, while in first-use order neighbouring triangles share
//! lines. Renumbering changes no value: every vertex is transformed and lit on its own, and
//! triangles keep their order (their ids).

/// The renumbering of `vertex_count` vertices by first use in `triangles`: `old_of_new[n]`
/// is the vertex that becomes vertex `n`, `new_of_old` the inverse. Vertices no triangle
/// uses follow in their own order. Corners outside `0..vertex_count` are left to the
/// caller's validation (they map to themselves here only if never seen, so callers check
/// first).
pub struct VertexOrder {
    pub old_of_new: Vec<u32>,
    pub new_of_old: Vec<u32>,
}

impl VertexOrder {
    pub fn by_first_use(triangles: &[[u32; 3]], vertex_count: usize) -> Self {
        const UNSEEN: u32 = u32::MAX;
        let mut new_of_old = vec![UNSEEN; vertex_count];
        let mut old_of_new = Vec::with_capacity(vertex_count);
        let corners = triangles.iter().flatten().copied();
        for old in corners.chain(0..vertex_count as u32) {
            if let Some(slot) = new_of_old.get_mut(old as usize) {
                if *slot == UNSEEN {
                    *slot = old_of_new.len() as u32;
                    old_of_new.push(old);
                }
            }
        }
        VertexOrder {
            old_of_new,
            new_of_old,
        }
    }

    /// The new index of vertex `old` (itself when out of range: validation reports it).
    pub fn new_index(&self, old: u32) -> u32 {
        self.new_of_old.get(old as usize).copied().unwrap_or(old)
    }

    /// `values` (one per vertex) in the new order.
    pub fn reorder<'a, T>(&'a self, values: &'a [T]) -> impl Iterator<Item = &'a T> + 'a {
        self.old_of_new
            .iter()
            .map(move |&old| &values[old as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_vertices_by_first_use_then_the_unused() {
        let order = VertexOrder::by_first_use(&[[4, 2, 0], [2, 5, 4]], 7);
        assert_eq!(order.old_of_new, vec![4, 2, 0, 5, 1, 3, 6]);
        for (new, &old) in order.old_of_new.iter().enumerate() {
            assert_eq!(order.new_of_old[old as usize], new as u32);
        }
        let names = ["a", "b", "c", "d", "e", "f", "g"];
        let reordered: Vec<&str> = order.reorder(&names).copied().collect();
        assert_eq!(reordered, vec!["e", "c", "a", "f", "b", "d", "g"]);
        // Each triangle names the same vertices after the renumbering.
        for tri in [[4u32, 2, 0], [2, 5, 4]] {
            for old in tri {
                assert_eq!(
                    reordered[order.new_index(old) as usize],
                    names[old as usize]
                );
            }
        }
    }

    #[test]
    fn keeps_an_already_ordered_mesh_as_it_is() {
        let order = VertexOrder::by_first_use(&[[0, 1, 2], [2, 1, 3]], 4);
        assert_eq!(order.old_of_new, vec![0, 1, 2, 3]);
        assert_eq!(order.new_index(9), 9);
    }
}
