//! The common output of the hand-written readers, and its conversion into a [`Mesh`].

use crate::scene::normals;
use crate::scene::types::{Mesh, PolygonRecorder};
use glam::{Vec2, Vec3};

/// One mesh as a file stores it: indices are checked, coordinates are finite.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawMesh {
    pub name: String,
    pub positions: Vec<Vec3>,
    /// One per position when the file has them.
    pub normals: Option<Vec<Vec3>>,
    /// Per-vertex colour in [0, 1] when the file has one (rendered as the vertex colour).
    pub colors: Option<Vec<Vec3>>,
    /// Texture coordinates `(u, v)`, `v` up, one per position when the file has them.
    pub uvs: Option<Vec<Vec2>>,
    /// The image file the format names for the mesh (PLY `comment TextureFile`), relative
    /// to the mesh file.
    pub texture_file: Option<String>,
    pub triangles: Vec<[u32; 3]>,
    /// The faces as the file gives them (polygons kept beside `triangles`).
    pub faces: PolygonRecorder,
}

impl RawMesh {
    /// Appends one face (at least 3 corners): its fan triangles and, for the polygon
    /// structure, the face itself.
    pub fn push_face(&mut self, corners: &[u32]) {
        self.faces.push(corners, &mut self.triangles);
    }
}

/// Appends the fan triangulation `(p0, p_k, p_k+1)` of one polygon (at least 3 corners).
pub fn fan(polygon: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..polygon.len().saturating_sub(1) {
        out.push([polygon[0], polygon[k], polygon[k + 1]]);
    }
}

/// A mesh with its normals: the file's (normalized, bad ones replaced) or computed ones
/// (smooth, split along `crease_angle_degrees` when given; split vertices keep their
/// colour). Returns the mesh (with its vertex colours when the file has one per vertex)
/// and warnings (each starting with `shown`, the file's name).
pub fn into_mesh(
    raw: RawMesh,
    material: u32,
    crease_angle_degrees: Option<f32>,
    shown: &str,
) -> (Mesh, Vec<String>) {
    let mut warnings = Vec::new();
    let vertex_count = raw.positions.len();
    let mut mesh = Mesh {
        name: raw.name,
        positions_object: raw.positions,
        normals_object: Vec::new(),
        triangles: raw.triangles,
        polygons: raw.faces.finish(),
        material,
        // Colours are in [0, 1] (the readers scale integer ones); anything else is clamped.
        colors_object: raw.colors.filter(|c| c.len() == vertex_count).map(|c| {
            c.into_iter()
                .map(|v| {
                    let unit = |x: f32| {
                        if x.is_finite() {
                            x.clamp(0.0, 1.0)
                        } else {
                            1.0
                        }
                    };
                    Vec3::new(unit(v.x), unit(v.y), unit(v.z))
                })
                .collect()
        }),
        uvs_object: raw.uvs.filter(|t| t.len() == vertex_count),
    };
    match raw.normals {
        Some(n) if n.len() == mesh.positions_object.len() => {
            mesh.normals_object = n;
            let replaced = normals::repair_file_normals(&mut mesh);
            if replaced > 0 {
                warnings.push(format!(
                    "{shown}: {replaced} normal(s) of zero length or not finite were \
                     replaced by computed ones"
                ));
            }
            if crease_angle_degrees.is_some() {
                warnings.push(format!(
                    "{shown}: the crease angle is not applied: the normals come from the file"
                ));
            }
        }
        _ => normals::compute_normals(&mut mesh, crease_angle_degrees),
    }
    (mesh, warnings)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fan_of_a_pentagon() {
        let mut out = Vec::new();
        fan(&[4, 5, 6, 7, 8], &mut out);
        assert_eq!(out, vec![[4, 5, 6], [4, 6, 7], [4, 7, 8]]);
        fan(&[1, 2], &mut out);
        assert_eq!(out.len(), 3);
    }
}
