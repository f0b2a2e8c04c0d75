//! Each output plane of an [`Image`] as the bytes of one file (PNG, JPEG or `.npy`).

use super::false_colour::id_colour;
use super::image::Image;
use super::kind::{FileFormat, OutputFile, OutputKind};
use super::npy;
use crate::error::{Error, Result};
use crate::frame::NO_TRIANGLE;
use image::{ExtendedColorType, ImageEncoder};

/// Bits a channel of the colour, alpha and normal PNGs (depth PNGs are always 16-bit,
/// masks and id PNGs 8-bit).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PngBits {
    Eight,
    Sixteen,
}

fn missing(what: &str) -> Error {
    Error::internal(format!("the image was rendered without its {what} plane"))
}

/// `round(max · v)` of `v` clamped to [0, 1].
fn unit_to(v: f32, max: f32) -> f32 {
    (v.clamp(0.0, 1.0) * max).round()
}

/// Channels as PNG samples of `bits` (16-bit samples in native byte order, as the
/// encoder takes them).
fn samples(values: impl Iterator<Item = f32>, bits: PngBits) -> Vec<u8> {
    match bits {
        PngBits::Eight => values.map(|v| unit_to(v, 255.0) as u8).collect(),
        PngBits::Sixteen => values
            .flat_map(|v| (unit_to(v, 65535.0) as u16).to_ne_bytes())
            .collect(),
    }
}

fn png(image: &Image, data: &[u8], colour: ExtendedColorType) -> Result<Vec<u8>> {
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(data, image.width, image.height, colour)
        .map_err(|e| Error::internal(format!("PNG encoding failed: {e}")))?;
    Ok(encoded)
}

fn colour_type(
    bits: PngBits,
    eight: ExtendedColorType,
    sixteen: ExtendedColorType,
) -> ExtendedColorType {
    match bits {
        PngBits::Eight => eight,
        PngBits::Sixteen => sixteen,
    }
}

/// The alpha of pixel `i`: the covered share with `transparent`, else 1.
fn alpha_of(image: &Image, i: usize) -> f32 {
    match (&image.coverage, image.transparent) {
        (Some(c), true) => c[i],
        _ => 1.0,
    }
}

fn colour_png(image: &Image, bits: PngBits) -> Result<Vec<u8>> {
    let data = match bits {
        PngBits::Eight => {
            let mut data = Vec::with_capacity(4 * image.pixels());
            for (i, &[r, g, b]) in image.rgb8.iter().enumerate() {
                data.extend_from_slice(&[r, g, b, unit_to(alpha_of(image, i), 255.0) as u8]);
            }
            data
        }
        PngBits::Sixteen => {
            let linear = image
                .rgb_linear
                .as_ref()
                .ok_or_else(|| missing("linear colour"))?;
            samples(
                (0..image.pixels()).flat_map(|i| {
                    let [r, g, b] = linear[i];
                    [r, g, b, alpha_of(image, i)]
                }),
                bits,
            )
        }
    };
    png(
        image,
        &data,
        colour_type(bits, ExtendedColorType::Rgba8, ExtendedColorType::Rgba16),
    )
}

fn colour_jpeg(image: &Image) -> Result<Vec<u8>> {
    if image.transparent {
        return Err(Error::invalid(
            "--transparent: JPEG has no alpha channel (write the colour as .png)",
        ));
    }
    let data: Vec<u8> = image.rgb8.iter().flatten().copied().collect();
    let mut encoded = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut encoded, 95)
        .write_image(&data, image.width, image.height, ExtendedColorType::Rgb8)
        .map_err(|e| Error::internal(format!("JPEG encoding failed: {e}")))?;
    Ok(encoded)
}

fn alpha_png(image: &Image, bits: PngBits) -> Result<Vec<u8>> {
    let coverage = image.coverage.as_ref().ok_or_else(|| missing("coverage"))?;
    let data = samples(coverage.iter().copied(), bits);
    png(
        image,
        &data,
        colour_type(bits, ExtendedColorType::L8, ExtendedColorType::L16),
    )
}

/// 16-bit depth: `(d − near) / (far − near)` over 0 ..= 65535; uncovered pixels 65535.
fn depth_png(image: &Image) -> Result<Vec<u8>> {
    let depth = image.depth_view.as_ref().ok_or_else(|| missing("depth"))?;
    let (near, far) = image.near_far;
    let span = (far - near).max(f32::MIN_POSITIVE);
    let data = samples(
        depth.iter().map(|&d| {
            if d.is_finite() {
                (d - near) / span
            } else {
                1.0
            }
        }),
        PngBits::Sixteen,
    );
    png(image, &data, ExtendedColorType::L16)
}

/// Normals as `n · 0.5 + 0.5`; uncovered pixels black.
fn normal_png(image: &Image, bits: PngBits) -> Result<Vec<u8>> {
    let normals = image
        .normal_world
        .as_ref()
        .ok_or_else(|| missing("normal"))?;
    let data = samples(
        (0..image.pixels()).flat_map(|i| {
            let n = normals[i];
            if image.covered(i) {
                n.map(|c| c * 0.5 + 0.5)
            } else {
                [0.0; 3]
            }
        }),
        bits,
    );
    png(
        image,
        &data,
        colour_type(bits, ExtendedColorType::Rgb8, ExtendedColorType::Rgb16),
    )
}

/// The triangle ids in false colour ([`id_colour`]); uncovered pixels transparent black.
fn id_png(image: &Image) -> Result<Vec<u8>> {
    let ids = image
        .triangle_id
        .as_ref()
        .ok_or_else(|| missing("triangle id"))?;
    let data: Vec<u8> = ids
        .iter()
        .flat_map(|&id| {
            if id == NO_TRIANGLE {
                [0; 4]
            } else {
                let [r, g, b] = id_colour(id);
                [r, g, b, 255]
            }
        })
        .collect();
    png(image, &data, ExtendedColorType::Rgba8)
}

fn mask_png(image: &Image) -> Result<Vec<u8>> {
    let data: Vec<u8> = (0..image.pixels())
        .map(|i| if image.covered(i) { 255 } else { 0 })
        .collect();
    png(image, &data, ExtendedColorType::L8)
}

fn npy_of(image: &Image, kind: OutputKind) -> Result<Vec<u8>> {
    let (h, w) = (image.height as usize, image.width as usize);
    match kind {
        OutputKind::Depth => {
            let depth = image.depth_view.as_ref().ok_or_else(|| missing("depth"))?;
            Ok(npy::encode_f32(&[h, w], depth.iter().copied()))
        }
        OutputKind::Normal => {
            let normals = image
                .normal_world
                .as_ref()
                .ok_or_else(|| missing("normal"))?;
            Ok(npy::encode_f32(
                &[h, w, 3],
                normals.iter().flatten().copied(),
            ))
        }
        OutputKind::Id => {
            let triangles = image
                .triangle_id
                .as_ref()
                .ok_or_else(|| missing("triangle id"))?;
            let objects = image
                .object_id
                .as_ref()
                .ok_or_else(|| missing("object id"))?;
            Ok(npy::encode_u32(
                &[h, w, 2],
                triangles.iter().zip(objects).flat_map(|(&t, &o)| [t, o]),
            ))
        }
        _ => Err(Error::internal(format!(
            "no .npy encoding of the {} output",
            kind.name()
        ))),
    }
}

/// The bytes of `file` for `image`.
pub fn encode(image: &Image, file: OutputFile, bits: PngBits) -> Result<Vec<u8>> {
    match (file.kind, file.format) {
        (_, FileFormat::Npy) => npy_of(image, file.kind),
        (OutputKind::Color, FileFormat::Jpeg) => colour_jpeg(image),
        (OutputKind::Color, FileFormat::Png) => colour_png(image, bits),
        (OutputKind::Alpha, FileFormat::Png) => alpha_png(image, bits),
        (OutputKind::Depth, FileFormat::Png) => depth_png(image),
        (OutputKind::Normal, FileFormat::Png) => normal_png(image, bits),
        (OutputKind::Id, FileFormat::Png) => id_png(image),
        (OutputKind::Mask, FileFormat::Png) => mask_png(image),
        (kind, FileFormat::Jpeg) => Err(Error::invalid(format!(
            "the {} output has no JPEG encoding",
            kind.name()
        ))),
    }
}
