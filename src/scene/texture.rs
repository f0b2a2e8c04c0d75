//! Colour maps of a material: image textures (`map_Kd`, `map_Ka`, glTF `baseColorTexture`)
//! and the procedural checker, with the sampling rules of docs/RULES.md §7a in f64 (the
//! compute kernels do the same in f32, `shaders/compute/surface.glsl`).
//!
//! Texture space: `u` to the right, `v` up (OBJ's convention; glTF's `v` points down and
//! its loader flips it), the image's first row at `v = 1`.

use crate::error::{Error, Result};
use glam::{DVec2, DVec3, Vec3};
use std::path::Path;
use std::sync::Arc;

/// Largest texture edge accepted, in texels.
pub const MAX_TEXTURE_EDGE: u32 = 16384;

/// An RGBA8 image, rows from the top. Texel values are used as linear colours (no sRGB
/// decoding, docs/RULES.md §7a); alpha is ignored.
#[derive(Clone, PartialEq, Eq)]
pub struct Texture {
    /// Where it came from (a file name or "embedded image N"), for messages.
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// `width * height` texels, row-major from the top row; `[r, g, b, a]`.
    pub texels: Vec<[u8; 4]>,
}

impl std::fmt::Debug for Texture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Texture({:?}, {}x{})",
            self.name, self.width, self.height
        )
    }
}

impl Texture {
    /// A texture from its texels; errors when the count does not match or an edge is 0 or
    /// larger than [`MAX_TEXTURE_EDGE`].
    pub fn new(name: &str, width: u32, height: u32, texels: Vec<[u8; 4]>) -> Result<Self> {
        if width == 0 || height == 0 || width > MAX_TEXTURE_EDGE || height > MAX_TEXTURE_EDGE {
            return Err(Error::invalid(format!(
                "texture '{name}': {width}x{height} texels (each edge must be 1..={MAX_TEXTURE_EDGE})"
            )));
        }
        if texels.len() as u64 != u64::from(width) * u64::from(height) {
            return Err(Error::invalid(format!(
                "texture '{name}': {} texels for {width}x{height}",
                texels.len()
            )));
        }
        Ok(Texture {
            name: name.to_string(),
            width,
            height,
            texels,
        })
    }

    /// Decodes a PNG or JPEG image held in memory (`name` is used in messages).
    pub fn decode(name: &str, bytes: &[u8]) -> Result<Self> {
        let image = image::load_from_memory(bytes)
            .map_err(|e| Error::load(name, None, format!("cannot decode the image: {e}")))?;
        let (width, height) = (image.width(), image.height());
        if width > MAX_TEXTURE_EDGE || height > MAX_TEXTURE_EDGE {
            return Err(Error::load(
                name,
                None,
                format!("{width}x{height} texels: larger than {MAX_TEXTURE_EDGE} on an edge"),
            ));
        }
        let rgba = image.into_rgba8();
        let texels = rgba.pixels().map(|p| p.0).collect();
        Texture::new(name, width, height, texels)
    }

    /// Reads and decodes a PNG or JPEG file.
    pub fn load(path: &Path) -> Result<Self> {
        let shown = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            path: shown.clone(),
            source,
        })?;
        Texture::decode(&shown, &bytes)
    }

    /// Bytes the texels take (4 a texel), as uploaded for the kernels.
    pub fn bytes(&self) -> u64 {
        self.texels.len() as u64 * 4
    }

    fn texel(&self, x: i64, y: i64) -> DVec3 {
        let t = self.texels[(y as usize) * self.width as usize + x as usize];
        DVec3::new(f64::from(t[0]), f64::from(t[1]), f64::from(t[2])) / 255.0
    }

    /// The bilinear, repeat-wrapped colour at texture coordinates `uv` (docs/RULES.md §7a):
    ///
    /// ```text
    /// u' = u − ⌊u⌋, v' = v − ⌊v⌋;  x = u' W − ½, y = (1 − v') H − ½
    /// x0 = ⌊x⌋, fx = x − x0 (y likewise); columns x0, x0+1 and rows y0, y0+1 taken mod W, H
    /// T = (1−fx)(1−fy) t00 + fx (1−fy) t10 + (1−fx) fy t01 + fx fy t11,  t = texel / 255
    /// ```
    pub fn sample_bilinear(&self, uv: DVec2) -> DVec3 {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        let u = uv.x - uv.x.floor();
        let v = uv.y - uv.y.floor();
        let x = u * w as f64 - 0.5;
        let y = (1.0 - v) * h as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let (xa, xb) = (x0.rem_euclid(w), (x0 + 1).rem_euclid(w));
        let (ya, yb) = (y0.rem_euclid(h), (y0 + 1).rem_euclid(h));
        (1.0 - fx) * (1.0 - fy) * self.texel(xa, ya)
            + fx * (1.0 - fy) * self.texel(xb, ya)
            + (1.0 - fx) * fy * self.texel(xa, yb)
            + fx * fy * self.texel(xb, yb)
    }
}

/// A procedural checkerboard: `colors[(⌊a/size⌋ + ⌊b/size⌋) mod 2]`, on the mesh's
/// texture coordinates `(a, b) = (u, v)` when it has them, else on world `(x, z)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker {
    /// Edge of one square (> 0), in texture or world units.
    pub size: f32,
    pub colors: [Vec3; 2],
}

impl Checker {
    /// The colour at plane coordinates `(a, b)`.
    pub fn colour_at(&self, a: f64, b: f64) -> DVec3 {
        let s = f64::from(self.size);
        let parity = ((a / s).floor() + (b / s).floor()).rem_euclid(2.0);
        self.colors[usize::from(parity >= 1.0)].as_dvec3()
    }
}

/// What replaces or scales a material's `O_d` across its surface (docs/RULES.md §7a).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MaterialMaps {
    /// Scales `k_d O_d` (`map_Kd`, glTF `baseColorTexture`).
    pub diffuse: Option<Arc<Texture>>,
    /// Scales `k_a O_d` (`map_Ka`).
    pub ambient: Option<Arc<Texture>>,
    /// Scales both `k_a O_d` and `k_d O_d`; when set, the textures are not used.
    pub checker: Option<Checker>,
}

impl MaterialMaps {
    /// True when nothing varies over the surface.
    pub fn is_empty(&self) -> bool {
        self.diffuse.is_none() && self.ambient.is_none() && self.checker.is_none()
    }

    /// True when a texture would be sampled (a mesh with UVs is needed for it to show).
    pub fn has_texture(&self) -> bool {
        self.checker.is_none() && (self.diffuse.is_some() || self.ambient.is_some())
    }

    /// The factors `(T_a, T_d)` that scale `k_a O_d` and `k_d O_d` at a point with texture
    /// coordinates `uv` (`None`: the mesh has none) and world position `p_world`.
    pub fn factors(&self, uv: Option<DVec2>, p_world: DVec3) -> (DVec3, DVec3) {
        if let Some(c) = &self.checker {
            let colour = match uv {
                Some(uv) => c.colour_at(uv.x, uv.y),
                None => c.colour_at(p_world.x, p_world.z),
            };
            return (colour, colour);
        }
        let Some(uv) = uv else {
            return (DVec3::ONE, DVec3::ONE);
        };
        let sample =
            |t: &Option<Arc<Texture>>| t.as_ref().map_or(DVec3::ONE, |t| t.sample_bilinear(uv));
        (sample(&self.ambient), sample(&self.diffuse))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_by_two() -> Texture {
        // Top row: red, green; bottom row: blue, white.
        Texture::new(
            "t",
            2,
            2,
            vec![
                [255, 0, 0, 255],
                [0, 255, 0, 255],
                [0, 0, 255, 255],
                [255, 255, 255, 255],
            ],
        )
        .expect("valid")
    }

    #[test]
    fn texel_centres_give_the_texels() {
        let t = two_by_two();
        // Texel (0, 0) (top-left) has its centre at u = 0.25, v = 0.75.
        assert_eq!(t.sample_bilinear(DVec2::new(0.25, 0.75)), DVec3::X);
        assert_eq!(t.sample_bilinear(DVec2::new(0.75, 0.75)), DVec3::Y);
        assert_eq!(t.sample_bilinear(DVec2::new(0.25, 0.25)), DVec3::Z);
        assert_eq!(t.sample_bilinear(DVec2::new(0.75, 0.25)), DVec3::ONE);
        // Repeat: one period further gives the same.
        assert_eq!(t.sample_bilinear(DVec2::new(-0.75, 2.75)), DVec3::X);
    }

    #[test]
    fn between_texels_is_bilinear_and_wraps() {
        let t = two_by_two();
        // The image centre: the mean of all four.
        let c = t.sample_bilinear(DVec2::new(0.5, 0.5));
        assert!((c - DVec3::new(0.5, 0.5, 0.5)).length() < 1e-12);
        // u = 0, v = 0.75: halfway between the top row's last and first texel (wrap).
        let c = t.sample_bilinear(DVec2::new(0.0, 0.75));
        assert!((c - DVec3::new(0.5, 0.5, 0.0)).length() < 1e-12);
        // u = 0.375: x = 0.25 → 3/4 red + 1/4 green.
        let c = t.sample_bilinear(DVec2::new(0.375, 0.75));
        assert!((c - DVec3::new(0.75, 0.25, 0.0)).length() < 1e-12);
    }

    #[test]
    fn checker_parity() {
        let c = Checker {
            size: 0.5,
            colors: [Vec3::ZERO, Vec3::ONE],
        };
        assert_eq!(c.colour_at(0.1, 0.1), DVec3::ZERO);
        assert_eq!(c.colour_at(0.6, 0.1), DVec3::ONE);
        assert_eq!(c.colour_at(0.6, 0.6), DVec3::ZERO);
        assert_eq!(c.colour_at(-0.1, 0.1), DVec3::ONE);
        assert_eq!(c.colour_at(-0.1, -0.1), DVec3::ZERO);
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(Texture::new("t", 0, 1, vec![]).is_err());
        assert!(Texture::new("t", 2, 1, vec![[0; 4]]).is_err());
        assert!(Texture::decode("x.png", b"not an image").is_err());
    }
}
