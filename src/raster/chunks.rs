//! Splitting a scene that is too large for one storage buffer into chunks: contiguous
//! ranges of triangles, each with the vertices it uses, re-indexed. The frame then
//! rasterizes chunk after chunk into one visibility buffer and shades each chunk's pixels.

use super::layout::GpuVertexIn;
use std::collections::HashMap;

/// The triangles `triangle_base ..` of the scene, with their own vertex array.
#[derive(Clone, Debug, PartialEq)]
pub struct Chunk {
    pub triangle_base: u32,
    pub vertices: Vec<GpuVertexIn>,
    /// Three indices into `vertices` per triangle.
    pub indices: Vec<u32>,
    /// The colours of `vertices` when the scene has vertex colours, otherwise empty.
    pub vertex_colors: Vec<[f32; 4]>,
    /// The texture coordinates of `vertices` when the scene needs them, otherwise empty.
    pub uvs: Vec<[f32; 2]>,
}

/// Splits `indices` (three per triangle into `vertices`) into chunks of at most
/// `max_triangles` triangles and `max_vertices` distinct vertices, in triangle order.
/// `vertex_colors` and `uvs` are empty or one per vertex; each chunk gets those of its
/// vertices.
pub fn split(
    vertices: &[GpuVertexIn],
    (vertex_colors, uvs): (&[[f32; 4]], &[[f32; 2]]),
    indices: &[u32],
    max_triangles: u32,
    max_vertices: u32,
) -> Vec<Chunk> {
    let max_triangles = max_triangles.max(1) as usize;
    let max_vertices = max_vertices.max(3) as usize;
    let mut chunks = Vec::new();
    let mut current = Chunk {
        triangle_base: 0,
        vertices: Vec::new(),
        indices: Vec::new(),
        vertex_colors: Vec::new(),
        uvs: Vec::new(),
    };
    let mut local: HashMap<u32, u32> = HashMap::new();
    for (tri, corners) in indices.chunks_exact(3).enumerate() {
        let new_vertices = corners.iter().filter(|v| !local.contains_key(v)).count();
        let full = current.indices.len() / 3 >= max_triangles
            || current.vertices.len() + new_vertices > max_vertices;
        if full && !current.indices.is_empty() {
            let next_base = tri as u32;
            chunks.push(std::mem::replace(
                &mut current,
                Chunk {
                    triangle_base: next_base,
                    vertices: Vec::new(),
                    indices: Vec::new(),
                    vertex_colors: Vec::new(),
                    uvs: Vec::new(),
                },
            ));
            local.clear();
        }
        for &v in corners {
            let index = *local.entry(v).or_insert_with(|| {
                current.vertices.push(vertices[v as usize]);
                if let Some(c) = vertex_colors.get(v as usize) {
                    current.vertex_colors.push(*c);
                }
                if let Some(t) = uvs.get(v as usize) {
                    current.uvs.push(*t);
                }
                (current.vertices.len() - 1) as u32
            });
            current.indices.push(index);
        }
    }
    if !current.indices.is_empty() || chunks.is_empty() {
        chunks.push(current);
    }
    chunks
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(i: u32) -> GpuVertexIn {
        GpuVertexIn {
            position_object: [i as f32, 0.0, 0.0],
            instance: i % 3,
            normal_object: [0.0, 0.0, 1.0],
            material: i % 2,
        }
    }

    #[test]
    fn chunks_cover_every_triangle_in_order_within_limits() {
        let vertices: Vec<GpuVertexIn> = (0..50).map(vertex).collect();
        // A strip: triangle t uses vertices t, t+1, t+2 (shared between neighbours).
        let indices: Vec<u32> = (0..48u32).flat_map(|t| [t, t + 1, t + 2]).collect();
        let colours: Vec<[f32; 4]> = (0..50).map(|i| [i as f32, 0.5, 0.25, 1.0]).collect();
        let uvs: Vec<[f32; 2]> = (0..50).map(|i| [i as f32 * 0.1, 1.0 - i as f32]).collect();
        for (max_t, max_v) in [(7, 1000), (1000, 10), (5, 6), (1, 3), (1000, 1000)] {
            let chunks = split(&vertices, (&colours, &uvs), &indices, max_t, max_v);
            let mut next = 0u32;
            for c in &chunks {
                assert_eq!(c.triangle_base, next);
                assert!(c.indices.len() / 3 <= max_t as usize);
                assert!(c.vertices.len() <= max_v as usize);
                for (k, corners) in c.indices.chunks_exact(3).enumerate() {
                    let global = (c.triangle_base as usize + k) * 3;
                    for j in 0..3 {
                        assert_eq!(
                            c.vertices[corners[j] as usize],
                            vertices[indices[global + j] as usize]
                        );
                        assert_eq!(
                            c.vertex_colors[corners[j] as usize],
                            colours[indices[global + j] as usize]
                        );
                        assert_eq!(
                            c.uvs[corners[j] as usize],
                            uvs[indices[global + j] as usize]
                        );
                    }
                }
                next += (c.indices.len() / 3) as u32;
            }
            assert_eq!(next, 48);
        }
        assert_eq!(split(&vertices, (&[], &[]), &indices, 1000, 1000).len(), 1);
        let uncoloured = split(&vertices, (&[], &[]), &indices, 7, 1000);
        assert_eq!(uncoloured.len(), 7);
        assert!(uncoloured
            .iter()
            .all(|c| c.vertex_colors.is_empty() && c.uvs.is_empty()));
    }

    #[test]
    fn an_empty_scene_is_one_empty_chunk() {
        let chunks = split(&[], (&[], &[]), &[], 10, 10);
        assert_eq!(chunks.len(), 1);
        assert!(chunks[0].indices.is_empty());
    }
}
