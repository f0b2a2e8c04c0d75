//! What a render is asked for and what it gives back.

/// Per-render options that are not part of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    /// Also return the final colour as f32 (clamped, before 8-bit quantization).
    pub keep_linear: bool,
    /// Also return the visible triangle id of each pixel.
    pub keep_visibility: bool,
    /// Also count, per pixel, how many front- and back-facing triangles cover it
    /// (every covering triangle, not only the visible one).
    pub count_coverage: bool,
    /// Also return, per covered pixel, the view depth and the world-space shading normal
    /// of the visible surface ([`Frame::depth_view`], [`Frame::normal_world`]).
    pub keep_geometry: bool,
    /// Render only this window of the `width × height` image (screen tiles of an image
    /// too large for one frame); the frame is the region's size and its pixels are
    /// those of the whole image's render at the same place (docs/RULES.md §9).
    pub region: Option<Region>,
    /// Time every pass of the frame on the GPU (a timestamp after each; on lavapipe each one
    /// costs about 0.1 ms). Without it the statistics hold one timing, the whole frame's.
    pub time_passes: bool,
    /// Whether shade reads a pixel's triangle once for the rows below it that lie on it
    /// too (the same image either way). `None`: the renderer decides, on where the image
    /// has at least 64 pixels per triangle (a tile's worth).
    pub reuse_row_triangles: Option<bool>,
    /// Whether the compute rasterizer drops the back faces of a frame in which none can be
    /// seen: every mesh closes a solid facing outward and lies beyond the near plane (the
    /// same image; off, they are set up, binned and passed over as in any frame). Never with
    /// `count_coverage`, which counts them.
    pub cull_hidden_back_faces: bool,
    /// Whether raster's workgroups take their batches of tiles from a shared counter, as
    /// many as their loop budget allows, instead of one batch each (the same image either
    /// way). `None`: on a CPU device, whose threads each run a fixed share of the workgroups.
    pub grab_raster_batches: Option<bool>,
}

/// A rectangle of pixels of an image: columns `x .. x + width`, rows `y .. y + height`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Region {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl RenderOptions {
    /// Errors naming `--size` unless both sides are at least 1 and at most `max_side`
    /// (the device's largest viewport; `u32::MAX` for the CPU renderers).
    pub fn check_size(&self, max_side: u32) -> crate::Result<()> {
        let (w, h) = (self.width, self.height);
        if w == 0 || h == 0 {
            return Err(crate::Error::invalid(format!(
                "--size {w}x{h}: width and height must be at least 1"
            )));
        }
        if w > max_side || h > max_side {
            return Err(crate::Error::invalid(format!(
                "--size {w}x{h}: this device renders at most {max_side} pixels on a side"
            )));
        }
        Ok(())
    }

    /// Options for an image of `width × height` with no extra outputs.
    pub fn new(width: u32, height: u32) -> Self {
        RenderOptions {
            width,
            height,
            keep_linear: false,
            keep_visibility: false,
            count_coverage: false,
            keep_geometry: false,
            region: None,
            time_passes: false,
            reuse_row_triangles: None,
            grab_raster_batches: None,
            cull_hidden_back_faces: true,
        }
    }

    /// The window of the image this render produces: the region, or the whole image.
    pub fn frame_region(&self) -> Region {
        self.region.unwrap_or(Region {
            x: 0,
            y: 0,
            width: self.width,
            height: self.height,
        })
    }

    /// Errors naming the region unless it is non-empty and lies inside the image.
    pub fn check_region(&self) -> crate::Result<()> {
        let r = self.frame_region();
        let inside = u64::from(r.x) + u64::from(r.width) <= u64::from(self.width)
            && u64::from(r.y) + u64::from(r.height) <= u64::from(self.height);
        if r.width == 0 || r.height == 0 || !inside {
            return Err(crate::Error::invalid(format!(
                "region {}x{} at ({}, {}) is empty or leaves the {}x{} image",
                r.width, r.height, r.x, r.y, self.width, self.height
            )));
        }
        Ok(())
    }
}

/// Marks a pixel that no triangle covers in [`Frame::visibility`].
pub const NO_TRIANGLE: u32 = u32::MAX;

/// One rendered image. Pixel `(x, y)` is at index `y * width + x`; row 0 is the top.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// 8-bit RGBA, alpha 255.
    pub rgba8: Vec<u8>,
    /// Final colour in [0, 1] before quantization (when asked).
    pub linear_rgb: Option<Vec<[f32; 3]>>,
    /// Original id of the visible triangle, [`NO_TRIANGLE`] where uncovered (when asked).
    pub visibility: Option<Vec<u32>>,
    /// `[front_hits, back_hits]` per pixel (when asked).
    pub coverage: Option<Vec<[u32; 2]>>,
    /// View depth (distance along the view axis) of the visible surface, `+∞` where
    /// uncovered (with `keep_geometry`).
    pub depth_view: Option<Vec<f32>>,
    /// Unit world-space shading normal of the visible surface, `[0, 0, 0]` where
    /// uncovered (with `keep_geometry`).
    pub normal_world: Option<Vec<[f32; 3]>>,
}

/// The view depth [`Frame::depth_view`] holds where no triangle covers a pixel.
pub const NO_DEPTH: f32 = f32::INFINITY;

/// What a CPU renderer (the f64 reference, the analytic ray caster) found at one pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSample {
    /// Final colour, clamped to [0, 1].
    pub colour: [f32; 3],
    pub rgb8: [u8; 3],
    /// Visible triangle id, or [`NO_TRIANGLE`].
    pub id: u32,
    /// Front- and back-facing triangles covering the pixel.
    pub hits: [u32; 2],
    /// View depth of the visible surface ([`NO_DEPTH`] where uncovered).
    pub depth_view: f32,
    /// World-space shading normal of the visible surface (zero where uncovered).
    pub normal_world: [f32; 3],
}

impl Frame {
    /// Assembles a frame from per-pixel samples (row-major, row 0 at the top), keeping the
    /// extra outputs `options` asks for.
    pub fn from_samples(
        width: u32,
        height: u32,
        samples: &[PixelSample],
        options: &RenderOptions,
    ) -> Frame {
        Frame {
            width,
            height,
            rgba8: samples
                .iter()
                .flat_map(|p| [p.rgb8[0], p.rgb8[1], p.rgb8[2], 255])
                .collect(),
            linear_rgb: options
                .keep_linear
                .then(|| samples.iter().map(|p| p.colour).collect()),
            visibility: options
                .keep_visibility
                .then(|| samples.iter().map(|p| p.id).collect()),
            coverage: options
                .count_coverage
                .then(|| samples.iter().map(|p| p.hits).collect()),
            depth_view: options
                .keep_geometry
                .then(|| samples.iter().map(|p| p.depth_view).collect()),
            normal_world: options
                .keep_geometry
                .then(|| samples.iter().map(|p| p.normal_world).collect()),
        }
    }

    /// The 8-bit RGB of pixel `(x, y)`.
    pub fn rgb8(&self, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * self.width + x) * 4) as usize;
        [self.rgba8[i], self.rgba8[i + 1], self.rgba8[i + 2]]
    }
}
