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
pub mod shading;

pub use shading::{shade_point, shade_point_coloured};

use crate::frame::{Frame, RenderOptions, NO_TRIANGLE};
use crate::scene::{Mesh, Scene, ShadingModel};
use crate::{Error, Result};
use coverage::Setup;
use geometry::{Vertex, View};
use glam::{DVec3, DVec4};
use rayon::prelude::*;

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
    lighting: Lighting,
}

impl Triangle {
    fn new(
        scene: &Scene,
        id: u32,
        (material, shading): (usize, ShadingModel),
        v: [Vertex; 3],
        colours: Option<[DVec3; 3]>,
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
            lighting,
        }
    }

    /// The colour `I'` (depth cue applied, not clamped) at weights `b`.
    fn shade(&self, scene: &Scene, b: DVec3) -> DVec3 {
        let mix3 = |a: [DVec3; 3]| b.x * a[0] + b.y * a[1] + b.z * a[2];
        let i = match self.lighting {
            Lighting::Flat(colour) => colour,
            Lighting::Gouraud(colours) => mix3(colours),
            Lighting::Phong => {
                let p = mix3(self.p_world_rel);
                let n = mix3(self.n_world);
                let n = if n.length_squared() == 0.0 {
                    self.face_normal
                } else {
                    n.normalize()
                };
                let colour = self.colours.map_or(DVec3::ONE, mix3);
                shade_point_coloured(scene, &scene.materials[self.material], colour, p, n)
            }
        };
        shading::apply_depth_cue(scene.depth_cue.as_ref(), i, self.view_depth_at(b))
    }

    /// The interpolated view depth `d_v = Σ b_i d_i` at weights `b` (RULES.md §8).
    fn view_depth_at(&self, b: DVec3) -> f64 {
        b.dot(DVec3::from(self.view_depth))
    }

    /// The world-space shading normal at weights `b` (RULES.md §8): the face normal for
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
    Ok(())
}

/// Transforms, culls, clips, snaps and sets up every triangle (RULES.md §1–§4), serially
/// in triangle order.
fn prepare(scene: &Scene, width: u32, height: u32) -> Result<Prepared> {
    if scene.triangle_count() >= NO_TRIANGLE as usize {
        return Err(Error::invalid("scene: too many triangles for 32-bit ids"));
    }
    let view = View::new(&scene.camera, width, height);
    let mut prepared = Prepared {
        triangles: Vec::new(),
        pieces: Vec::new(),
    };
    let mut id = 0u32;
    for instance in &scene.instances {
        let mesh = &instance.mesh;
        validate_mesh(mesh, scene.materials.len())?;
        let vertices = geometry::transform_vertices(instance, &view);
        for indices in &mesh.triangles {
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
                prepared.triangles.push(Triangle::new(
                    scene,
                    id,
                    (mesh.material as usize, instance.shading),
                    v,
                    colours,
                ));
                prepared
                    .pieces
                    .extend(setups.into_iter().map(|setup| Piece { triangle, setup }));
            }
            id += 1;
        }
    }
    Ok(prepared)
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
    let b = interpolation::barycentrics(&triangle.clip, ndc, scene.interpolation);
    let colour = shading::final_colour(triangle.shade(scene, b));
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
