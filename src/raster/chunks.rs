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
    /// The chunk's `TEXEL_POLYGONS` words (indices into `vertices`) when the scene has
    /// them, otherwise empty.
    pub polygons: Vec<u32>,
}

/// One chunk while it fills, with the map from scene vertices to its own.
struct Filling {
    chunk: Chunk,
    local: HashMap<u32, u32>,
    /// The polygon pairs and corner lists (local indices) so far.
    pairs: Vec<u32>,
    corners: Vec<u32>,
    /// Scene corner-list start → this chunk's.
    polygon_start: HashMap<u32, u32>,
}

impl Filling {
    fn new(triangle_base: u32) -> Self {
        Filling {
            chunk: Chunk {
                triangle_base,
                vertices: Vec::new(),
                indices: Vec::new(),
                vertex_colors: Vec::new(),
                uvs: Vec::new(),
                polygons: Vec::new(),
            },
            local: HashMap::new(),
            pairs: Vec::new(),
            corners: Vec::new(),
            polygon_start: HashMap::new(),
        }
    }

    fn local_vertex(
        &mut self,
        v: u32,
        vertices: &[GpuVertexIn],
        (vertex_colors, uvs): (&[[f32; 4]], &[[f32; 2]]),
    ) -> u32 {
        let chunk = &mut self.chunk;
        *self.local.entry(v).or_insert_with(|| {
            chunk.vertices.push(vertices[v as usize]);
            if let Some(c) = vertex_colors.get(v as usize) {
                chunk.vertex_colors.push(*c);
            }
            if let Some(t) = uvs.get(v as usize) {
                chunk.uvs.push(*t);
            }
            (chunk.vertices.len() - 1) as u32
        })
    }

    fn finish(mut self, with_polygons: bool) -> Chunk {
        if with_polygons {
            self.pairs.append(&mut self.corners);
            self.chunk.polygons = self.pairs;
        }
        self.chunk
    }
}

/// Splits `indices` (three per triangle into `vertices`) into chunks of at most
/// `max_triangles` triangles and `max_vertices` distinct vertices, in triangle order.
/// `vertex_colors` and `uvs` are empty or one per vertex; each chunk gets those of its
/// vertices.
/// `polygons` is empty or the scene's `TEXEL_POLYGONS` words; a chunk then holds every
/// corner of its triangles' polygons and its own words.
pub fn split(
    vertices: &[GpuVertexIn],
    (vertex_colors, uvs): (&[[f32; 4]], &[[f32; 2]]),
    indices: &[u32],
    polygons: &[u32],
    max_triangles: u32,
    max_vertices: u32,
) -> Vec<Chunk> {
    let max_triangles = max_triangles.max(1) as usize;
    let max_vertices = max_vertices.max(3) as usize;
    let with_polygons = !polygons.is_empty();
    let corner_base = indices.len() / 3 * 2;
    // The polygon of triangle `tri`: (its corner-list start, its corners).
    let polygon_of = |tri: usize| -> (u32, &[u32]) {
        if !with_polygons || polygons[2 * tri + 1] == 0 {
            return (0, &[]);
        }
        let (start, count) = (polygons[2 * tri], polygons[2 * tri + 1]);
        let from = corner_base + start as usize;
        (start, &polygons[from..from + count as usize])
    };
    let mut chunks = Vec::new();
    let mut current = Filling::new(0);
    for (tri, corners) in indices.chunks_exact(3).enumerate() {
        let (start, polygon) = polygon_of(tri);
        let mut wanted: Vec<u32> = corners.iter().chain(polygon).copied().collect();
        wanted.sort_unstable();
        wanted.dedup();
        let new_vertices = wanted
            .iter()
            .filter(|v| !current.local.contains_key(v))
            .count();
        let full = current.chunk.indices.len() / 3 >= max_triangles
            || current.chunk.vertices.len() + new_vertices > max_vertices;
        if full && !current.chunk.indices.is_empty() {
            let next = std::mem::replace(&mut current, Filling::new(tri as u32));
            chunks.push(next.finish(with_polygons));
        }
        for &v in corners {
            let index = current.local_vertex(v, vertices, (vertex_colors, uvs));
            current.chunk.indices.push(index);
        }
        if !with_polygons {
            continue;
        }
        if polygon.is_empty() {
            current.pairs.extend([0, 0]);
            continue;
        }
        let local_start = match current.polygon_start.get(&start) {
            Some(&s) => s,
            None => {
                let s = current.corners.len() as u32;
                for &v in polygon {
                    let index = current.local_vertex(v, vertices, (vertex_colors, uvs));
                    current.corners.push(index);
                }
                current.polygon_start.insert(start, s);
                s
            }
        };
        current.pairs.extend([local_start, polygon.len() as u32]);
    }
    if !current.chunk.indices.is_empty() || chunks.is_empty() {
        chunks.push(current.finish(with_polygons));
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
            let chunks = split(&vertices, (&colours, &uvs), &indices, &[], max_t, max_v);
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
        assert_eq!(
            split(&vertices, (&[], &[]), &indices, &[], 1000, 1000).len(),
            1
        );
        let uncoloured = split(&vertices, (&[], &[]), &indices, &[], 7, 1000);
        assert_eq!(uncoloured.len(), 7);
        assert!(uncoloured
            .iter()
            .all(|c| c.vertex_colors.is_empty() && c.uvs.is_empty()));
    }

    #[test]
    fn polygon_corners_travel_with_every_chunk_that_needs_them() {
        let vertices: Vec<GpuVertexIn> = (0..7).map(vertex).collect();
        // A pentagon 0..5 (fan triangles 0–2) and a plain triangle (4, 5, 6).
        let indices = vec![0, 1, 2, 0, 2, 3, 0, 3, 4, 4, 5, 6];
        let mut polygons = vec![0, 5, 0, 5, 0, 5, 0, 0];
        polygons.extend([0, 1, 2, 3, 4]);
        for max_t in [1, 2, 3, 4] {
            let chunks = split(&vertices, (&[], &[]), &indices, &polygons, max_t, 100);
            for c in &chunks {
                let n = c.indices.len() / 3;
                // The pentagon's corners once per chunk that has one of its triangles.
                let with_pentagon = c.triangle_base < 3;
                assert_eq!(c.polygons.len(), 2 * n + if with_pentagon { 5 } else { 0 });
                for k in 0..n {
                    let global = c.triangle_base as usize + k;
                    let (start, count) = (c.polygons[2 * k] as usize, c.polygons[2 * k + 1]);
                    if global < 3 {
                        assert_eq!(count, 5);
                        let corners: Vec<GpuVertexIn> = c.polygons
                            [2 * n + start..2 * n + start + 5]
                            .iter()
                            .map(|&v| c.vertices[v as usize])
                            .collect();
                        assert_eq!(corners, vertices[0..5].to_vec(), "max {max_t}");
                    } else {
                        assert_eq!(count, 0);
                    }
                }
            }
        }
    }

    #[test]
    fn an_empty_scene_is_one_empty_chunk() {
        let chunks = split(&[], (&[], &[]), &[], &[], 10, 10);
        assert_eq!(chunks.len(), 1);
        assert!(chunks[0].indices.is_empty());
    }
}
