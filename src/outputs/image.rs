//! The planes of one finished image (after supersampling and screen tiles), which the
//! writers encode.

use crate::frame::NO_TRIANGLE;

/// One finished image. Pixel `(x, y)` is at index `y * width + x`; row 0 is the top.
/// Every plane but `rgb8` is present only when the request needed it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    /// The colour, 8 bits a channel (`floor(255 c + 0.5)`); with `transparent` the average
    /// of the covered samples only (straight alpha).
    pub rgb8: Vec<[u8; 3]>,
    /// The same colour in [0, 1] before quantization (16-bit colour, supersampling).
    pub rgb_linear: Option<Vec<[f32; 3]>>,
    /// Share of the pixel's samples that a triangle covers, in [0, 1] (exact: a count
    /// over `ssaa²`).
    pub coverage: Option<Vec<f32>>,
    /// View depth of the pixel's depth sample ([`crate::frame::NO_DEPTH`] where uncovered).
    pub depth_view: Option<Vec<f32>>,
    /// World-space shading normal of the pixel's depth sample (zero where uncovered).
    pub normal_world: Option<Vec<[f32; 3]>>,
    /// Visible triangle id of the pixel's depth sample ([`NO_TRIANGLE`] where uncovered).
    pub triangle_id: Option<Vec<u32>>,
    /// Index of the mesh instance (object) of that triangle ([`NO_TRIANGLE`] where uncovered).
    pub object_id: Option<Vec<u32>>,
    /// The camera's near and far planes (what the 16-bit depth PNG is normalised to).
    pub near_far: (f32, f32),
    /// Uncovered pixels are transparent in the colour image.
    pub transparent: bool,
}

impl Image {
    /// Pixels of the image.
    pub fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// True where some sample of the pixel is covered (needs `coverage` or `triangle_id`).
    pub fn covered(&self, index: usize) -> bool {
        match (&self.coverage, &self.triangle_id) {
            (Some(c), _) => c[index] > 0.0,
            (None, Some(ids)) => ids[index] != NO_TRIANGLE,
            (None, None) => true,
        }
    }
}
