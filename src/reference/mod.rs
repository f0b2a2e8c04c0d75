//! Scalar f64 CPU renderer following docs/RULES.md: the accuracy oracle.
//!
//! The pipeline, one module per stage:
//! - [`geometry`]: vertex transform, trivial reject, clipping, viewport and snapping;
//! - [`coverage`]: integer setup, edge functions, top-left rule, depth plane;
//! - [`interpolation`]: barycentric weights of the original triangle at a pixel;
//! - [`shading`]: the illumination model, depth cue and quantization.
//!
//! [`render`] prepares every piece serially in triangle order, bins the pieces into
//! 16×16-pixel tiles and then resolves and shades the rows in parallel.

pub mod coverage;
pub mod geometry;
pub mod interpolation;
pub mod polygon;
pub mod shading;

pub use shading::{shade_point, shade_point_coloured};

use crate::frame::{Frame, RenderOptions, NO_TRIANGLE};
use crate::scene::{Mesh, MeshInstance, PolygonMode, Scene, ShadingModel};
use crate::{Error, Result};
use coverage::Setup;
use geometry::{Vertex, View};
use glam::{DVec2, DVec3, DVec4};
use rayon::prelude::*;
use std::collections::HashMap;

/// Edge length of the square tiles the pieces are binned into, in pixels.
const TILE: u32 = 16;

/// Renders `scene` at the options' size, following docs/RULES.md.
///
/// `rgba8` is always filled; `linear_rgb`, `visibility` and `coverage` when the options
/// ask. Errors: a width or height of 0, a mesh whose material index, triangle indices,
/// normal or vertex-colour count is out of range, or more triangles than 32-bit ids can count.
pub fn render(scene: &Scene, options: &RenderOptions) -> Result<Frame> {
    render_tiled(scene, options, TILE)
}

/// How a triangle's colour is found at a pixel.
#[derive(Clone, Copy, Debug)]
enum Lighting {
    /// Lit once at the centroid with the face normal.
    Flat(DVec3),
    /// Lit at each vertex; interpolated.
    Gouraud([DVec3; 3]),
    /// Lit per pixel.
    Phong,
}

/// An original triangle that has at least one piece to draw.
#[derive(Clone, Debug)]
struct Triangle {
    /// Index in scene order over all instances.
    id: u32,
    /// Clip coordinates of the original vertices, for the weights `b`.
    clip: [DVec4; 3],
    p_world_rel: [DVec3; 3],
    n_world: [DVec3; 3],
    view_depth: [f64; 3],
    face_normal: DVec3,
    material: usize,
    /// The vertex colours, when the mesh has them (Phong interpolates them).
    colours: Option<[DVec3; 3]>,
    /// The texture coordinates, when the mesh has them.
    uvs: Option<[DVec2; 3]>,
    lighting: Lighting,
    /// Index into [`Prepared::polygons`] when the triangle is part of a polygon of a
    /// scanline-mode mesh (RULES.md §8).
    scanline_polygon: Option<usize>,
}

impl Triangle {
    fn new(
        scene: &Scene,
        id: u32,
        (material, shading): (usize, ShadingModel),
        v: [Vertex; 3],
        (colours, uvs): (Option<[DVec3; 3]>, Option<[DVec2; 3]>),
    ) -> Self {
        let p_world_rel = v.map(|v| v.p_world_rel);
        let n_world = v.map(|v| v.n_world);
        let face_normal = shading::face_normal(&p_world_rel, &n_world);
        let m = &scene.materials[material];
        let colour_at = |i: usize| colours.map_or(DVec3::ONE, |c| c[i]);
        let lighting =
            match shading {
                ShadingModel::Flat => {
                    let centroid = (p_world_rel[0] + p_world_rel[1] + p_world_rel[2]) / 3.0;
                    let colour = colours.map_or(DVec3::ONE, |c| (c[0] + c[1] + c[2]) / 3.0);
                    Lighting::Flat(shade_point_coloured(
                        scene,
                        m,
                        colour,
                        centroid,
                        face_normal,
                    ))
                }
                ShadingModel::Gouraud => Lighting::Gouraud([0, 1, 2].map(|i| {
                    shade_point_coloured(scene, m, colour_at(i), p_world_rel[i], n_world[i])
                })),
                ShadingModel::Phong => Lighting::Phong,
            };
        Triangle {
            id,
            clip: v.map(|v| v.clip),
            p_world_rel,
            n_world,
            view_depth: v.map(|v| v.view_depth),
            face_normal,
            material,
            colours,
            uvs,
            lighting,
            scanline_polygon: None,
        }
    }

    /// The colour `I'` (depth cue applied, not clamped) at weights `b`.
    fn shade(&self, scene: &Scene, b: DVec3) -> DVec3 {
        let mix3 = |a: [DVec3; 3]| b.x * a[0] + b.y * a[1] + b.z * a[2];
        let material = &scene.materials[self.material];
        // The texture or checker factors (T_a, T_d) at the point (docs/RULES.md §7a).
        let maps = (!material.maps.is_empty()).then(|| {
            let uv = self.uvs.map(|t| b.x * t[0] + b.y * t[1] + b.z * t[2]);
            let p_world = mix3(self.p_world_rel) + scene.camera.eye_world.as_dvec3();
            material.maps.factors(uv, p_world)
        });
        let t_d = maps.map_or(DVec3::ONE, |m| m.1);
        let i = match self.lighting {
            // Flat and Gouraud: the texel modulates the lit colour.
            Lighting::Flat(colour) => colour * t_d,
            Lighting::Gouraud(colours) => mix3(colours) * t_d,
            Lighting::Phong => {
                let p = mix3(self.p_world_rel);
                let n = mix3(self.n_world);
                let n = if n.length_squared() == 0.0 {
                    self.face_normal
                } else {
                    n.normalize()
                };
                let colour = self.colours.map_or(DVec3::ONE, mix3);
                let (t_a, t_d) = maps.unwrap_or((DVec3::ONE, DVec3::ONE));
                shading::shade_point_terms(scene, material, (colour * t_a, colour * t_d), p, n)
            }
        };
        shading::apply_depth_cue(scene.depth_cue.as_ref(), i, self.view_depth_at(b))
    }

    /// The interpolated view depth `d_v = Σ b_i d_i` at weights `b` (RULES.md §9).
    fn view_depth_at(&self, b: DVec3) -> f64 {
        b.dot(DVec3::from(self.view_depth))
    }

    /// The world-space shading normal at weights `b` (RULES.md §9): the face normal for
    /// flat, else the normalised interpolated vertex normal (the face normal where that
    /// has zero length).
    fn shading_normal(&self, b: DVec3) -> DVec3 {
        if matches!(self.lighting, Lighting::Flat(_)) {
            return self.face_normal;
        }
        let n = b.x * self.n_world[0] + b.y * self.n_world[1] + b.z * self.n_world[2];
        if n.length_squared() == 0.0 {
            self.face_normal
        } else {
            n.normalize()
        }
    }
}

/// One clipped, snapped and set-up piece of a triangle.
#[derive(Clone, Copy, Debug)]
struct Piece {
    /// Index into [`Prepared::triangles`].
    triangle: usize,
    setup: Setup,
}

/// Everything the per-pixel stage needs.
struct Prepared {
    triangles: Vec<Triangle>,
    /// In triangle order; the pieces of one triangle are consecutive.
    pieces: Vec<Piece>,
    /// The polygons of scanline-mode meshes that some triangle refers to.
    polygons: Vec<polygon::ScanlinePolygon>,
}

fn validate_options(options: &RenderOptions) -> Result<()> {
    options.check_size(u32::MAX)
}

/// Checks the mesh invariants the renderer relies on (instead of panicking on them).
fn validate_mesh(mesh: &Mesh, material_count: usize) -> Result<()> {
    if mesh.material as usize >= material_count {
        return Err(Error::invalid(format!(
            "mesh '{}': material index {} out of range ({material_count} materials)",
            mesh.name, mesh.material
        )));
    }
    if mesh.normals_object.len() != mesh.positions_object.len() {
        return Err(Error::invalid(format!(
            "mesh '{}': {} normals for {} positions",
            mesh.name,
            mesh.normals_object.len(),
            mesh.positions_object.len()
        )));
    }
    let vertex_count = mesh.positions_object.len();
    if let Some(colours) = &mesh.colors_object {
        if colours.len() != vertex_count {
            return Err(Error::invalid(format!(
                "mesh '{}': {} vertex colours for {vertex_count} positions",
                mesh.name,
                colours.len()
            )));
        }
    }
    if let Some(uvs) = &mesh.uvs_object {
        if uvs.len() != vertex_count {
            return Err(Error::invalid(format!(
                "mesh '{}': {} texture coordinates for {vertex_count} positions",
                mesh.name,
                uvs.len()
            )));
        }
    }
    if let Some(t) = mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&i| i as usize >= vertex_count))
    {
        return Err(Error::invalid(format!(
            "mesh '{}': triangle {t} indexes past its {vertex_count} vertices",
            mesh.name
        )));
    }
    if let Some(polygons) = &mesh.polygons {
        crate::scene::validate::check_polygons(polygons, &mesh.triangles, vertex_count as u64)
            .map_err(|m| Error::invalid(format!("mesh '{}': polygons: {m}", mesh.name)))?;
    }
    Ok(())
}

/// Transforms, culls, clips, snaps and sets up every triangle (RULES.md §1–§4), serially
/// in triangle order.
fn prepare(scene: &Scene, width: u32, height: u32) -> Result<Prepared> {
    crate::scene::validate::check_supported(scene)?;
    if scene.triangle_count() >= NO_TRIANGLE as usize {
        return Err(Error::invalid("scene: too many triangles for 32-bit ids"));
    }
    let view = View::new(&scene.camera, width, height);
    let mut prepared = Prepared {
        triangles: Vec::new(),
        pieces: Vec::new(),
        polygons: Vec::new(),
    };
    let mut id = 0u32;
    for instance in &scene.instances {
        let mesh = &instance.mesh;
        validate_mesh(mesh, scene.materials.len())?;
        let vertices = geometry::transform_vertices(instance, &view);
        let mut faces = PolygonFaces::new(scene, instance, &vertices);
        for (t, indices) in mesh.triangles.iter().enumerate() {
            let v = indices.map(|i| vertices[i as usize]);
            let setups: Vec<Setup> = geometry::clip_triangle(&v.map(|v| v.clip))
                .into_iter()
                .filter_map(|piece| {
                    coverage::setup(
                        piece.map(|c| geometry::snap(c, width, height)),
                        width,
                        height,
                    )
                })
                .filter(|s| s.front_facing || !scene.cull_back_faces)
                .collect();
            if !setups.is_empty() {
                let triangle = prepared.triangles.len();
                let colours = mesh
                    .colors_object
                    .as_ref()
                    .map(|c| indices.map(|i| c[i as usize].as_dvec3()));
                let uvs = mesh
                    .uvs_object
                    .as_ref()
                    .map(|t| indices.map(|i| t[i as usize].as_dvec2()));
                let mut tri = Triangle::new(
                    scene,
                    id,
                    (mesh.material as usize, instance.shading),
                    v,
                    (colours, uvs),
                );
                faces.apply(t, &mut tri, &mut prepared.polygons);
                prepared.triangles.push(tri);
                prepared
                    .pieces
                    .extend(setups.into_iter().map(|setup| Piece { triangle, setup }));
            }
            id += 1;
        }
    }
    Ok(prepared)
}

/// The polygons (more than three corners) of one mesh instance while its triangles are
/// prepared: each polygon's flat colour and scanline data, made once when a first
/// triangle of it is kept.
struct PolygonFaces<'a> {
    scene: &'a Scene,
    instance: &'a MeshInstance,
    vertices: &'a [Vertex],
    /// Per polygon: its flat colour (flat meshes) or its index in
    /// [`Prepared::polygons`] (scanline meshes), once made.
    made: HashMap<usize, PolygonUse>,
}

#[derive(Clone, Copy)]
enum PolygonUse {
    Flat(DVec3),
    Scanline(usize),
    Neither,
}

impl<'a> PolygonFaces<'a> {
    fn new(scene: &'a Scene, instance: &'a MeshInstance, vertices: &'a [Vertex]) -> Self {
        PolygonFaces {
            scene,
            instance,
            vertices,
            made: HashMap::new(),
        }
    }

    /// Gives triangle `t`, when it is part of a polygon, the polygon's flat colour (flat
    /// shading) or its scanline polygon (scanline mode, Gouraud and Phong).
    fn apply(
        &mut self,
        t: usize,
        tri: &mut Triangle,
        polygons: &mut Vec<polygon::ScanlinePolygon>,
    ) {
        let mesh = &self.instance.mesh;
        let Some(faces) = &mesh.polygons else {
            return;
        };
        let Some(p) = faces.polygon_of_triangle(t) else {
            return;
        };
        let (scene, vertices, shading) = (self.scene, self.vertices, self.instance.shading);
        let made = *self.made.entry(p).or_insert_with(|| {
            let corners = faces.corners_of(p);
            let v: Vec<Vertex> = corners.iter().map(|&i| vertices[i as usize]).collect();
            let colours: Option<Vec<DVec3>> = mesh
                .colors_object
                .as_ref()
                .map(|c| corners.iter().map(|&i| c[i as usize].as_dvec3()).collect());
            let material = mesh.material as usize;
            match (shading, faces.mode) {
                (ShadingModel::Flat, _) => PolygonUse::Flat(polygon::flat_colour(
                    scene,
                    &scene.materials[material],
                    &v,
                    colours.as_deref(),
                )),
                (_, PolygonMode::Scanline) => {
                    polygons.push(polygon::ScanlinePolygon::new(
                        scene,
                        material,
                        &v,
                        colours,
                        shading == ShadingModel::Gouraud,
                    ));
                    PolygonUse::Scanline(polygons.len() - 1)
                }
                (_, PolygonMode::Triangles) => PolygonUse::Neither,
            }
        });
        match made {
            PolygonUse::Flat(colour) => tri.lighting = Lighting::Flat(colour),
            PolygonUse::Scanline(index) => tri.scanline_polygon = Some(index),
            PolygonUse::Neither => {}
        }
    }
}

/// Piece indices per `tile × tile` tile (row-major), each list in piece order.
struct Bins {
    tile: u32,
    tiles_x: u32,
    lists: Vec<Vec<u32>>,
}

impl Bins {
    fn new(pieces: &[Piece], width: u32, height: u32, tile: u32) -> Self {
        let tiles_x = width.div_ceil(tile);
        let tiles_y = height.div_ceil(tile);
        let mut lists = vec![Vec::new(); (tiles_x * tiles_y) as usize];
        for (index, piece) in pieces.iter().enumerate() {
            let b = piece.setup.bbox;
            for ty in b.y0 / tile..=b.y1 / tile {
                for tx in b.x0 / tile..=b.x1 / tile {
                    lists[(ty * tiles_x + tx) as usize].push(index as u32);
                }
            }
        }
        Bins {
            tile,
            tiles_x,
            lists,
        }
    }

    fn at(&self, px: u32, py: u32) -> &[u32] {
        &self.lists[((py / self.tile) * self.tiles_x + px / self.tile) as usize]
    }
}

/// What the per-pixel stage produces.
type Pixel = crate::frame::PixelSample;

/// The visible piece at a pixel: smallest depth, then lowest id.
#[derive(Clone, Copy)]
struct Nearest {
    depth: f64,
    id: u32,
    piece: usize,
}

impl Nearest {
    fn beaten_by(&self, depth: f64, id: u32) -> bool {
        depth < self.depth || (depth == self.depth && id < self.id)
    }
}

fn resolve_pixel(
    scene: &Scene,
    prepared: &Prepared,
    bins: &Bins,
    (width, height): (u32, u32),
    (px, py): (u32, u32),
    background: &Pixel,
) -> Pixel {
    let mut nearest: Option<Nearest> = None;
    let mut hits = [0u32; 2];
    let mut last_counted: Option<u32> = None;
    for &index in bins.at(px, py) {
        let piece = &prepared.pieces[index as usize];
        if !piece.setup.covers(px, py) {
            continue;
        }
        let id = prepared.triangles[piece.triangle].id;
        // Pieces of one triangle are consecutive: count each triangle once.
        if last_counted != Some(id) {
            hits[usize::from(!piece.setup.front_facing)] += 1;
            last_counted = Some(id);
        }
        let depth = piece.setup.depth_at(px, py);
        if nearest.is_none_or(|n| n.beaten_by(depth, id)) {
            nearest = Some(Nearest {
                depth,
                id,
                piece: index as usize,
            });
        }
    }
    let Some(nearest) = nearest else {
        return Pixel {
            hits,
            ..*background
        };
    };
    let triangle = &prepared.triangles[prepared.pieces[nearest.piece].triangle];
    let ndc = interpolation::pixel_ndc(px, py, width, height);
    let scanline = triangle.scanline_polygon.and_then(|p| {
        let polygon = &prepared.polygons[p];
        polygon::scanline_weights(&polygon.clip, ndc, scene.interpolation)
            .map(|w| polygon.shade(scene, &w, triangle.face_normal))
    });
    // The depth and normal outputs are the triangle's, also in the scanline mode (RULES §9).
    let b = interpolation::barycentrics(&triangle.clip, ndc, scene.interpolation);
    let shaded = scanline.unwrap_or_else(|| triangle.shade(scene, b));
    let colour = shading::final_colour(shaded);
    Pixel {
        colour: colour.as_vec3().to_array(),
        rgb8: colour.to_array().map(shading::quantize),
        id: triangle.id,
        hits,
        depth_view: triangle.view_depth_at(b) as f32,
        normal_world: triangle.shading_normal(b).as_vec3().to_array(),
    }
}

/// [`render`] with a chosen tile size (a tile as large as the image tests every piece at
/// every pixel).
fn render_tiled(scene: &Scene, options: &RenderOptions, tile: u32) -> Result<Frame> {
    validate_options(options)?;
    options.check_region()?;
    let (width, height) = (options.width, options.height);
    let prepared = prepare(scene, width, height)?;
    let bins = Bins::new(&prepared.pieces, width, height, tile);

    // A region renders its window of the whole image's pixels.
    let region = options.frame_region();
    let background = shading::background_sample(scene.background);
    let mut pixels = vec![Pixel::default(); region.width as usize * region.height as usize];
    pixels
        .par_chunks_mut(region.width as usize)
        .enumerate()
        .for_each(|(row_index, row)| {
            let py = region.y + row_index as u32;
            for (column, pixel) in row.iter_mut().enumerate() {
                let at = (region.x + column as u32, py);
                *pixel = resolve_pixel(scene, &prepared, &bins, (width, height), at, &background);
            }
        });

    Ok(Frame::from_samples(
        region.width,
        region.height,
        &pixels,
        options,
    ))
}

#[cfg(test)]
mod tests;
