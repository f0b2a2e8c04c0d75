//! One finished image from a backend: supersampling (k × k samples a pixel, box-filtered)
//! and screen tiles for images larger than one frame (docs/RULES.md §9).

use super::image::Image;
use super::kind::{OutputKind, OutputSet};
use crate::backend::{Backend, RenderStats};
use crate::error::{Error, Result};
use crate::frame::{Frame, Region, RenderOptions, NO_DEPTH, NO_TRIANGLE};
use crate::raster::constants::TILE_SIZE;
use crate::scene::Scene;

/// Largest supersampling factor `--ssaa` accepts.
pub const MAX_SSAA: u32 = 4;

/// What one image is asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageRequest {
    pub width: u32,
    pub height: u32,
    /// Samples a pixel along each axis (1 to [`MAX_SSAA`]).
    pub ssaa: u32,
    pub outputs: OutputSet,
    /// Uncovered samples do not count in the colour; the colour image gets alpha.
    pub transparent: bool,
    /// Also keep the colour in [0, 1] before quantization (for 16-bit colour files).
    pub keep_linear: bool,
    /// Split the image into screen tiles of at most this many (final) pixels a side even
    /// when one frame could hold it (rounded up to a multiple of the raster tile, 8);
    /// `None`: only as the backend's frame limit demands. Tests use it.
    pub tile_side: Option<u32>,
    /// Time every GPU pass ([`RenderOptions::time_passes`]; `--stats`, `--stats-json`).
    pub time_passes: bool,
    /// Rasterize back faces even where none can be seen
    /// (`!`[`RenderOptions::cull_hidden_back_faces`]; `--keep-back-faces`).
    pub keep_back_faces: bool,
}

impl ImageRequest {
    /// A `width × height` colour image, one sample a pixel.
    pub fn new(width: u32, height: u32) -> Self {
        ImageRequest {
            width,
            height,
            ssaa: 1,
            outputs: OutputSet::color(),
            transparent: false,
            keep_linear: false,
            tile_side: None,
            time_passes: false,
            keep_back_faces: false,
        }
    }

    fn wants(&self, kind: OutputKind) -> bool {
        self.outputs.contains(kind)
    }

    /// Per-pixel triangle ids are needed (coverage, ids, or to pick the depth sample).
    fn needs_ids(&self) -> bool {
        self.transparent
            || [
                OutputKind::Alpha,
                OutputKind::Mask,
                OutputKind::Id,
                OutputKind::Depth,
                OutputKind::Normal,
            ]
            .into_iter()
            .any(|k| self.wants(k))
    }

    fn needs_geometry(&self) -> bool {
        self.wants(OutputKind::Depth) || self.wants(OutputKind::Normal)
    }

    /// The options of the frame (or, with `region`, the screen tile in samples) that
    /// [`render_image`] renders for this request.
    fn frame_options(&self, region: Option<Region>) -> RenderOptions {
        RenderOptions {
            keep_linear: self.keep_linear || self.ssaa > 1,
            keep_visibility: self.needs_ids(),
            keep_geometry: self.needs_geometry(),
            region,
            time_passes: self.time_passes,
            cull_hidden_back_faces: !self.keep_back_faces,
            ..RenderOptions::new(self.width * self.ssaa, self.height * self.ssaa)
        }
    }

    /// The options of the one frame [`render_image`] renders this request in when one
    /// frame of `backend` holds it (no screen tiles); `None` when it needs tiles or the
    /// request is invalid for `backend` (then [`render_image`] says why). A backend that
    /// renders these options for a camera gives the frame `render_image` would render.
    pub fn whole_frame_options(&self, backend: &dyn Backend) -> Option<RenderOptions> {
        let side = |s: u32| u64::from(s) * u64::from(self.ssaa);
        let max_side = u64::from(backend.max_image_side());
        let fits =
            self.check().is_ok() && side(self.width) <= max_side && side(self.height) <= max_side;
        let tiles = plan_tiles(self, backend.max_frame_pixels(), backend.max_image_side());
        (fits && tiles.len() == 1).then(|| self.frame_options(None))
    }

    fn check(&self) -> Result<()> {
        if !(1..=MAX_SSAA).contains(&self.ssaa) {
            return Err(Error::invalid(format!(
                "--ssaa {}: the samples a pixel per axis must be 1, 2, 3 or 4",
                self.ssaa
            )));
        }
        if self.width == 0 || self.height == 0 {
            return Err(Error::invalid(format!(
                "--size {}x{}: width and height must be at least 1",
                self.width, self.height
            )));
        }
        Ok(())
    }
}

/// What rendering one image did, summed over its screen tiles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImageStats {
    pub width: u32,
    pub height: u32,
    pub ssaa: u32,
    /// The supersampled image the samples come from (`ssaa · width × ssaa · height`).
    pub samples_width: u32,
    pub samples_height: u32,
    /// Screen tiles (frames) the image was rendered in.
    pub tiles: u32,
    /// `(pass, GPU nanoseconds)` summed over the tiles, in pass order.
    pub passes: Vec<(String, f64)>,
    /// Wall time of the frames plus filtering.
    pub wall_seconds: f64,
    /// The backend's counters (`BackendStats::counts`) summed over the tiles.
    pub counts: Vec<(String, u64)>,
    /// Notes about the image a user may want to know (also for `--stats-json`).
    pub warnings: Vec<String>,
    /// The last tile's backend statistics (what `--stats` prints).
    pub last_frame: Option<RenderStats>,
}

impl ImageStats {
    fn add(&mut self, stats: RenderStats) {
        for (name, ns) in &stats.passes {
            match self.passes.iter_mut().find(|(n, _)| n == name) {
                Some((_, total)) => *total += ns,
                None => self.passes.push((name.clone(), *ns)),
            }
        }
        for (name, value) in stats.detail.counts() {
            match self.counts.iter_mut().find(|(n, _)| n == name) {
                Some((_, total)) => *total += value,
                None => self.counts.push((name.to_string(), value)),
            }
        }
        self.tiles += 1;
        self.last_frame = Some(stats);
    }
}

/// Screen tiles of the supersampled image, in final-image pixels: the whole image when
/// one frame holds it, else squares of a side that is a multiple of the raster tile.
fn plan_tiles(request: &ImageRequest, max_pixels: u64, max_side: u32) -> Vec<Region> {
    let k = u64::from(request.ssaa);
    let (w, h) = (request.width, request.height);
    let samples = u64::from(w) * k * u64::from(h) * k;
    let side = match request.tile_side {
        Some(side) => side.div_ceil(TILE_SIZE).max(1) * TILE_SIZE,
        None if samples <= max_pixels => return vec![whole(w, h)],
        None => {
            // The largest square of samples one frame holds, down to whole raster tiles.
            let most = ((max_pixels as f64).sqrt() as u64).min(u64::from(max_side)) / k;
            let most = u32::try_from(most).unwrap_or(u32::MAX);
            (most / TILE_SIZE).max(1) * TILE_SIZE
        }
    };
    let mut tiles = Vec::new();
    for y in (0..h).step_by(side as usize) {
        for x in (0..w).step_by(side as usize) {
            tiles.push(Region {
                x,
                y,
                width: side.min(w - x),
                height: side.min(h - y),
            });
        }
    }
    tiles
}

fn whole(width: u32, height: u32) -> Region {
    Region {
        x: 0,
        y: 0,
        width,
        height,
    }
}

/// The `k × k` sample offsets of a pixel ordered by distance from its centre, ties in
/// row-major order: the first covered one is the pixel's depth sample.
fn centre_order(k: u32) -> Vec<(u32, u32)> {
    let mut order: Vec<(u32, u32)> = (0..k).flat_map(|j| (0..k).map(move |i| (i, j))).collect();
    let distance = |&(i, j): &(u32, u32)| {
        let d = |v: u32| (2 * v + 1) as i64 - k as i64;
        d(i) * d(i) + d(j) * d(j)
    };
    order.sort_by_key(|s| (distance(s), s.1, s.0));
    order
}

/// The first triangle id after each instance: instance `i` owns the ids from the sum of
/// the triangle counts before it.
fn instance_ends(scene: &Scene) -> Vec<u64> {
    scene
        .instances
        .iter()
        .scan(0u64, |end, instance| {
            *end += instance.mesh.triangles.len() as u64;
            Some(*end)
        })
        .collect()
}

/// Object (mesh instance) id of triangle `triangle`, given [`instance_ends`].
fn object_of(ends: &[u64], triangle: u32) -> u32 {
    if triangle == NO_TRIANGLE {
        return NO_TRIANGLE;
    }
    let index = ends.partition_point(|&end| end <= u64::from(triangle));
    u32::try_from(index)
        .ok()
        .filter(|&i| (i as usize) < ends.len())
        .unwrap_or(NO_TRIANGLE)
}

/// The image of `request`'s size and planes, empty planes allocated.
fn empty_image(request: &ImageRequest, scene: &Scene) -> Image {
    let n = request.width as usize * request.height as usize;
    Image {
        width: request.width,
        height: request.height,
        rgb8: vec![[0; 3]; n],
        rgb_linear: (request.keep_linear || request.ssaa > 1).then(|| vec![[0.0; 3]; n]),
        coverage: request.needs_ids().then(|| vec![0.0; n]),
        depth_view: request.needs_geometry().then(|| vec![NO_DEPTH; n]),
        normal_world: request.needs_geometry().then(|| vec![[0.0; 3]; n]),
        triangle_id: request.needs_ids().then(|| vec![NO_TRIANGLE; n]),
        object_id: request.wants(OutputKind::Id).then(|| vec![NO_TRIANGLE; n]),
        near_far: (scene.camera.near, scene.camera.far),
        transparent: request.transparent,
    }
}

/// Box-filters the `k × k` samples of every pixel of `tile` (whose samples are `frame`)
/// into `image`: colour averaged in linear f32 over all samples (over the covered ones
/// when transparent), coverage the covered share, depth, normal and ids those of the
/// first covered sample in [`centre_order`].
fn resolve_tile(image: &mut Image, frame: &Frame, tile: Region, k: u32, order: &[(u32, u32)]) {
    let fw = frame.width as usize;
    if k == 1 && frame.visibility.is_none() {
        copy_colour_rows(image, frame, tile);
        return;
    }
    let samples = (k * k) as f32;
    let transparent = image.transparent;
    for ty in 0..tile.height {
        for tx in 0..tile.width {
            let out = (tile.y + ty) as usize * image.width as usize + (tile.x + tx) as usize;
            let at = |i: u32, j: u32| (ty * k + j) as usize * fw + (tx * k + i) as usize;
            let covered = |s: usize| {
                frame
                    .visibility
                    .as_ref()
                    .is_none_or(|ids| ids[s] != NO_TRIANGLE)
            };
            if let (1, Some(linear)) = (k, &frame.linear_rgb) {
                if let Some(dst) = image.rgb_linear.as_mut() {
                    dst[out] = linear[at(0, 0)];
                }
            }
            if k == 1 {
                let s = 4 * at(0, 0);
                image.rgb8[out] = [frame.rgba8[s], frame.rgba8[s + 1], frame.rgba8[s + 2]];
            } else if let Some(linear) = &frame.linear_rgb {
                let mut sum = [0.0f64; 3];
                let mut count = 0u32;
                for j in 0..k {
                    for i in 0..k {
                        let s = at(i, j);
                        if transparent && !covered(s) {
                            continue;
                        }
                        for (total, c) in sum.iter_mut().zip(linear[s]) {
                            *total += f64::from(c);
                        }
                        count += 1;
                    }
                }
                // A pixel no sample covers keeps the background.
                let c: [f32; 3] = if count == 0 {
                    linear[at(0, 0)]
                } else {
                    sum.map(|t| (t / f64::from(count)) as f32)
                };
                image.rgb8[out] = c.map(quantize8);
                if let Some(dst) = image.rgb_linear.as_mut() {
                    dst[out] = c;
                }
            }
            let Some(ids) = &frame.visibility else {
                continue;
            };
            let covered_count = (0..k)
                .flat_map(|j| (0..k).map(move |i| (i, j)))
                .filter(|&(i, j)| ids[at(i, j)] != NO_TRIANGLE)
                .count();
            if let Some(c) = image.coverage.as_mut() {
                c[out] = covered_count as f32 / samples;
            }
            let Some(&(i, j)) = order.iter().find(|&&(i, j)| ids[at(i, j)] != NO_TRIANGLE) else {
                continue;
            };
            let s = at(i, j);
            if let Some(t) = image.triangle_id.as_mut() {
                t[out] = ids[s];
            }
            if let (Some(d), Some(src)) = (image.depth_view.as_mut(), &frame.depth_view) {
                d[out] = src[s];
            }
            if let (Some(n), Some(src)) = (image.normal_world.as_mut(), &frame.normal_world) {
                n[out] = src[s];
            }
        }
    }
}

/// [`resolve_tile`] of one sample a pixel and colour only (what a plain render asks
/// for): the tile's rows of colour (and linear colour) copied as they are.
fn copy_colour_rows(image: &mut Image, frame: &Frame, tile: Region) {
    let (fw, w) = (frame.width as usize, tile.width as usize);
    for ty in 0..tile.height as usize {
        let src = ty * fw;
        let dst = (tile.y as usize + ty) * image.width as usize + tile.x as usize;
        let rgba = frame.rgba8[4 * src..4 * (src + w)].chunks_exact(4);
        for (out, px) in image.rgb8[dst..dst + w].iter_mut().zip(rgba) {
            *out = [px[0], px[1], px[2]];
        }
        if let (Some(linear), Some(out)) = (&frame.linear_rgb, image.rgb_linear.as_mut()) {
            out[dst..dst + w].copy_from_slice(&linear[src..src + w]);
        }
    }
}

/// `floor(255 c + 0.5)` of a channel in [0, 1] (docs/RULES.md §7).
pub fn quantize8(c: f32) -> u8 {
    (f64::from(c.clamp(0.0, 1.0)) * 255.0 + 0.5).floor() as u8
}

/// Renders the image `request` asks for with `backend`: `ssaa² ` samples a pixel (one
/// render of the `ssaa`-times larger image with the same camera), in screen tiles when
/// that exceeds one frame ([`Backend::max_frame_pixels`]) or `request.tile_side` asks.
pub fn render_image(
    backend: &mut dyn Backend,
    scene: &Scene,
    request: &ImageRequest,
) -> Result<(Image, ImageStats)> {
    let start = std::time::Instant::now();
    request.check()?;
    let k = request.ssaa;
    let too_big = |side: u32| u64::from(side) * u64::from(k) > u64::from(backend.max_image_side());
    if too_big(request.width) || too_big(request.height) {
        return Err(Error::invalid(format!(
            "--size {}x{} with --ssaa {k}: the supersampled image exceeds the {} pixels a side \
             this backend renders",
            request.width,
            request.height,
            backend.max_image_side()
        )));
    }
    let (sw, sh) = (request.width * k, request.height * k);
    let tiles = plan_tiles(
        request,
        backend.max_frame_pixels(),
        backend.max_image_side(),
    );
    let order = centre_order(k);
    let mut image = empty_image(request, scene);
    let mut stats = ImageStats {
        width: request.width,
        height: request.height,
        ssaa: k,
        samples_width: sw,
        samples_height: sh,
        ..ImageStats::default()
    };
    let single = tiles.len() == 1;
    for tile in &tiles {
        let options = request.frame_options((!single).then_some(Region {
            x: tile.x * k,
            y: tile.y * k,
            width: tile.width * k,
            height: tile.height * k,
        }));
        let (frame, frame_stats) = backend.render(scene, &options)?;
        resolve_tile(&mut image, &frame, *tile, k, &order);
        stats.add(frame_stats);
    }
    if let (Some(objects), Some(triangles)) = (image.object_id.as_mut(), &image.triangle_id) {
        let ends = instance_ends(scene);
        for (o, &t) in objects.iter_mut().zip(triangles) {
            *o = object_of(&ends, t);
        }
    }
    if request.outputs.contains(OutputKind::Depth) && scene.camera.far <= scene.camera.near {
        stats
            .warnings
            .push("depth PNG: the far plane is not beyond the near plane".into());
    }
    stats.wall_seconds = start.elapsed().as_secs_f64();
    Ok((image, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn object_ids_count_triangles_per_instance() {
        let ends = [3u64, 3, 10];
        let ids: Vec<u32> = [0, 2, 3, 9, 10, NO_TRIANGLE]
            .into_iter()
            .map(|t| object_of(&ends, t))
            .collect();
        assert_eq!(ids, [0, 0, 2, 2, NO_TRIANGLE, NO_TRIANGLE]);
    }

    #[test]
    fn centre_order_starts_at_the_centre() {
        assert_eq!(centre_order(1), [(0, 0)]);
        assert_eq!(centre_order(3)[0], (1, 1));
        let two = centre_order(2);
        assert_eq!(two, [(0, 0), (1, 0), (0, 1), (1, 1)]);
        assert_eq!(centre_order(4)[..4], [(1, 1), (2, 1), (1, 2), (2, 2)]);
    }

    #[test]
    fn tiles_cover_the_image_once() {
        let request = ImageRequest {
            tile_side: Some(20),
            ..ImageRequest::new(50, 30)
        };
        let tiles = plan_tiles(&request, u64::MAX, 16384);
        // Sides round up to 24 (a multiple of 8): 3 × 2 tiles.
        assert_eq!(tiles.len(), 6);
        let area: u32 = tiles.iter().map(|t| t.width * t.height).sum();
        assert_eq!(area, 50 * 30);
        let big = ImageRequest {
            ssaa: 4,
            ..ImageRequest::new(3840, 2160)
        };
        let tiles = plan_tiles(&big, 8 << 20, 16384);
        assert!(tiles
            .iter()
            .all(|t| u64::from(t.width * 4) * u64::from(t.height * 4) <= 8 << 20));
        assert!(tiles.iter().all(|t| t.x % 8 == 0 && t.y % 8 == 0));
    }
}
