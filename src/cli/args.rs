//! Flags and their parsing. Every value error names the flag it came from.

use crate::scene::{Light, UpAxis, View};
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Offscreen renderer of triangle meshes with the classic illumination model (ambient,
/// Lambert diffuse, Phong specular, attenuation, depth cue) and flat / Gouraud / Phong
/// shading, rasterized by Vulkan compute kernels (lavapipe by default).
#[derive(Debug, Parser)]
#[command(
    name = "tileshade",
    version,
    about,
    long_about = None,
    after_help = "Environment: TILESHADE_DEVICE (as --device); LP_NUM_THREADS (lavapipe's \
thread count); TILESHADE_KEEP_CORES_AWAKE=0 stops the idle-priority threads that keep a CPU \
device's cores from halting between a frame's dispatches (README, \"Using it\")."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a mesh or a scene file to a PNG. With neither, renders the built-in demo
    /// (one sphere three times: flat, Gouraud, Phong, under two coloured lights).
    Render(RenderArgs),
    /// List the Vulkan devices and whether tileshade can use them.
    Devices,
    /// Benchmark the compute rasterizer against the vk-graphics baseline, the f64
    /// reference and analytic truth: a table on stdout, CSV, JSON and PNG charts.
    Bench(BenchArgs),
    /// Render the lecture's figures (scenes/gallery/) into DIR: one PNG per panel, a
    /// captioned contact sheet gallery.png and gallery.json with each panel's numbers.
    Gallery(GalleryArgs),
}

pub use super::bench::BenchArgs;
pub use super::gallery::GalleryArgs;

/// Which renderer produces the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Backend {
    /// The compute-kernel rasterizer on a Vulkan device (the product).
    Compute,
    /// The f64 CPU reference renderer (same rules; needs no Vulkan).
    Reference,
    /// Vulkan's own graphics pipeline (vertex + fragment shaders with the same model) on
    /// the same device: the conformance cross-check and performance baseline.
    VkGraphics,
}

/// `--shading`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

/// `--polygons`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PolygonsArg {
    /// Each polygon's fan triangles interpolate on their own (the default).
    Triangles,
    /// Along the polygon edges the scan line crosses, then along the scan line.
    Scanline,
}

/// `--interpolation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum InterpolationArg {
    /// Perspective-correct (what a conformant rasterizer does).
    Perspective,
    /// Affine in screen space (shows perspective distortion).
    Affine,
}

#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Mesh files to render: .obj (with its MTL), .ply, .stl, .off, .gltf or .glb; a
    /// folder stands for the mesh files directly in it, a quoted glob ('models/*.stl',
    /// '**' for subfolders) for the mesh files it matches; the list is sorted and
    /// deduplicated. Lit by two default lights, camera framed automatically. Conflicts
    /// with --scene.
    #[arg(value_name = "MESH", conflicts_with = "scene")]
    pub mesh: Vec<PathBuf>,

    /// TOML scene file (see scenes/example.toml for every key).
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,

    /// Colour image path (.png, or .jpg/.jpeg for JPEG), or a template for many images:
    /// {name} (the mesh file's stem), {ext} (its extension), {view} (the view's name),
    /// {index} (the view's index from 0, also written as n in braces), {output} (the
    /// output's name: color, depth, ...), {{ and }} for braces. Every file of --outputs is
    /// named from it: with {output}, the template with the output's name; without, the
    /// colour image is the path and the others get -NAME after its stem (out.png ->
    /// out-depth.png, out-depth.npy). Written only when the render succeeds (no partial
    /// files); two files with one path are an error before anything renders.
    #[arg(short, long, value_name = "OUT.png", default_value = "tileshade.png")]
    pub output: PathBuf,

    /// Leave out the images whose output files exist already (resume a batch).
    #[arg(long)]
    pub skip_existing: bool,

    /// Render only the K-th (1-based) of N slices of the sorted (mesh, view) list, e.g.
    /// --shard 2/4; the N shards together render every image once.
    #[arg(long, value_name = "K/N", value_parser = super::batch_args::parse_shard)]
    pub shard: Option<super::batch_args::Shard>,

    /// Image size in pixels, e.g. 1920x1080 [default: the scene file's [image] size,
    /// 960x400 for the demo, 800x600 otherwise].
    #[arg(long, value_name = "WxH", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: Option<(u32, u32)>,

    /// Shading model for every mesh (overrides the scene file).
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,

    /// How faces with more than three corners are interpolated, for every mesh
    /// (overrides the scene file's polygon_mode).
    #[arg(long, value_enum, value_name = "triangles|scanline")]
    pub polygons: Option<PolygonsArg>,

    /// Attribute interpolation (overrides the scene file).
    #[arg(long, value_enum)]
    pub interpolation: Option<InterpolationArg>,

    /// Cull back-facing (clockwise on the image) triangles.
    #[arg(long)]
    pub cull_back_faces: bool,

    /// Set up and rasterize back faces even where none can be seen. By default the compute
    /// backend drops them when every mesh closes a solid (each edge shared by two triangles
    /// wound alike, positive volume) lying wholly beyond the near plane: the same image,
    /// sooner. For a closed mesh that passes through itself turned inside out, where a back
    /// face can be the nearest surface.
    #[arg(long, conflicts_with = "cull_back_faces")]
    pub keep_back_faces: bool,

    /// Crease angle in degrees for computed normals of MESH: edges sharper than this
    /// keep separate normals (hard edges). Without it normals are smooth everywhere.
    #[arg(long, value_name = "DEG", value_parser = parse_crease, allow_hyphen_values = true)]
    pub crease_angle: Option<f32>,

    /// Camera position, e.g. --eye 0,1,5 (with --target; replaces the automatic framing).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, requires = "target", allow_hyphen_values = true)]
    pub eye: Option<[f32; 3]>,

    /// Point the camera looks at (with --eye).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, requires = "eye", allow_hyphen_values = true)]
    pub target: Option<[f32; 3]>,

    /// Vertical field of view in degrees, in (0, 180).
    #[arg(long, value_name = "DEG", value_parser = parse_fov, allow_hyphen_values = true)]
    pub fov: Option<f32>,

    /// Orthographic projection. For MESH the view-volume height is solved so that the
    /// model's projected box fills --fill; for a scene file or --eye/--target it is what
    /// the perspective camera sees at the target's distance, 2 |target − eye| tan(fov/2).
    #[arg(long)]
    pub ortho: bool,

    /// Ambient intensity I_a, e.g. 0.2,0.2,0.2.
    #[arg(long, value_name = "R,G,B", value_parser = parse_colour, allow_hyphen_values = true)]
    pub ambient: Option<[f32; 3]>,

    /// Background colour, e.g. 0,0,0.
    #[arg(long, value_name = "R,G,B", value_parser = parse_colour, allow_hyphen_values = true)]
    pub background: Option<[f32; 3]>,

    /// Share of the image (width or height, whichever limits) that the model's
    /// projected bounding box fills, in (0, 1] [default: 0.9].
    #[arg(long, value_name = "SHARE", value_parser = parse_fill, requires = "mesh", conflicts_with_all = ["eye", "scene"])]
    pub fill: Option<f32>,

    /// Model axis that points up [default: +z for STL, +y otherwise].
    #[arg(long, value_name = "+x|-x|+y|-y|+z|-z", value_parser = UpAxis::parse, requires = "mesh", conflicts_with = "scene", allow_hyphen_values = true)]
    pub up: Option<UpAxis>,

    /// Named view of the automatic camera [default: a little right of and above the front].
    #[arg(long, value_name = "front|back|left|right|top|bottom|iso", value_parser = View::parse, requires = "mesh", conflicts_with_all = ["eye", "scene"])]
    pub view: Option<View>,

    /// Camera azimuth around the up axis, degrees from the front towards the right
    /// (replaces the --view's).
    #[arg(long, value_name = "DEG", value_parser = parse_azimuth, requires = "mesh", conflicts_with_all = ["eye", "scene"], allow_hyphen_values = true)]
    pub azimuth: Option<f32>,

    /// Camera elevation above the horizon, degrees in [-90, 90] (replaces the --view's).
    #[arg(long, value_name = "DEG", value_parser = parse_elevation, requires = "mesh", conflicts_with_all = ["eye", "scene"], allow_hyphen_values = true)]
    pub elevation: Option<f32>,

    /// Several named views of each mesh, e.g. iso,front,top ({view} is the name).
    #[arg(long, value_name = "VIEW,…", value_parser = super::batch_args::parse_views, requires = "mesh", conflicts_with_all = ["scene", "eye", "view", "azimuth", "elevation", "turntable"])]
    pub views: Option<super::batch_args::ViewList>,

    /// N views of each mesh at azimuths evenly around it, starting at --azimuth
    /// [default: 0, the front], at --elevation [default: 18.5]; {view} is az<DEG>.
    #[arg(long, value_name = "N", value_parser = super::batch_args::parse_turntable, requires = "mesh", conflicts_with_all = ["scene", "eye", "view"])]
    pub turntable: Option<u32>,

    /// Surface colour k_d O_d (and k_a O_d) of every material, e.g. 0.8,0.3,0.2.
    #[arg(long, value_name = "R,G,B", value_parser = parse_colour, allow_hyphen_values = true)]
    pub color: Option<[f32; 3]>,

    /// Highlight colour k_s O_s of every material.
    #[arg(long, value_name = "R,G,B", value_parser = parse_colour, allow_hyphen_values = true)]
    pub specular: Option<[f32; 3]>,

    /// Phong exponent n of every material (>= 0).
    #[arg(long, value_name = "N", value_parser = parse_shininess, allow_hyphen_values = true)]
    pub shininess: Option<f32>,

    /// A light replacing the default ones (repeat for several):
    /// point:X,Y,Z[:I[:C1,C2,C3]] or dir:X,Y,Z[:I], I = one intensity or R,G,B
    /// (may exceed 1), C1,C2,C3 = attenuation, position in world space (after --up).
    #[arg(long, value_name = "SPEC", value_parser = crate::scene::parse_light, allow_hyphen_values = true)]
    pub light: Vec<Light>,

    /// Which renderer produces the image.
    #[arg(long, value_enum, default_value = "compute")]
    pub backend: Backend,

    /// Vulkan device: an index or part of a name from `tileshade devices`
    /// [default: lavapipe when present, else the first usable device].
    #[arg(long, value_name = "NAME|INDEX", env = "TILESHADE_DEVICE")]
    pub device: Option<String>,

    /// Print GPU time per pass and the counts of each pass (triangles in, clipped,
    /// culled; tiles touched; pixels shaded). Timing each pass adds a timestamp after it
    /// (on lavapipe about 0.1 ms each).
    #[arg(long)]
    pub stats: bool,

    /// Turn on the Khronos validation layer (when installed) and fail on any message.
    #[arg(long)]
    pub validation: bool,

    /// Outputs to write, comma-separated: color, alpha, depth (16-bit PNG over near..far
    /// and f32 .npy), normal (PNG of n/2+1/2 and f32 .npy), id (false-colour PNG and u32
    /// .npy of triangle and object ids), mask. File names: `{output}` in -o, or a suffix
    /// (out.png -> out-depth.png, out-depth.npy).
    #[arg(long, value_name = "LIST", value_parser = parse_outputs, default_value = "color")]
    pub outputs: crate::outputs::OutputSet,

    /// Alpha 0 where no triangle covers the pixel (fractional at edges with --ssaa).
    #[arg(long)]
    pub transparent: bool,

    /// Supersampling: K x K samples a pixel, box-filtered (1 to 4).
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=4))]
    pub ssaa: u32,

    /// Bits a channel of the colour, alpha and normal PNGs.
    #[arg(long, value_name = "8|16", default_value_t = 8, value_parser = parse_png_bits)]
    pub png_bits: u32,

    /// Write per-image statistics (passes, counts, timings, warnings) as JSON to FILE.
    #[arg(long, value_name = "FILE")]
    pub stats_json: Option<PathBuf>,
}

fn parse_outputs(text: &str) -> Result<crate::outputs::OutputSet, String> {
    crate::outputs::OutputSet::parse(text).map_err(|e| e.to_string())
}

fn parse_png_bits(text: &str) -> Result<u32, String> {
    match text.trim() {
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("expected 8 or 16, got '{text}'")),
    }
}

fn parse_numbers<const N: usize>(text: &str, what: &str) -> Result<[f32; N], String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!(
            "expected {N} comma-separated numbers ({what}), got '{text}'"
        ));
    }
    let mut out = [0.0f32; N];
    for (slot, part) in out.iter_mut().zip(&parts) {
        let v: f32 = part
            .parse()
            .map_err(|_| format!("'{part}' is not a number"))?;
        if !v.is_finite() {
            return Err(format!("'{part}' is not finite"));
        }
        *slot = v;
    }
    Ok(out)
}

/// `WxH` with both at least 1.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT such as 1920x1080, got '{text}'"))?;
    let w: u32 = w
        .trim()
        .parse()
        .map_err(|_| format!("width '{w}' is not a whole number"))?;
    let h: u32 = h
        .trim()
        .parse()
        .map_err(|_| format!("height '{h}' is not a whole number"))?;
    if w == 0 || h == 0 {
        return Err(format!("{w}x{h}: width and height must be at least 1"));
    }
    Ok((w, h))
}

fn parse_vec3(text: &str) -> Result<[f32; 3], String> {
    parse_numbers::<3>(text, "x,y,z")
}

fn parse_colour(text: &str) -> Result<[f32; 3], String> {
    let c = parse_numbers::<3>(text, "r,g,b")?;
    if c.iter().any(|v| *v < 0.0) {
        return Err(format!("'{text}': colour components must be >= 0"));
    }
    Ok(c)
}

fn parse_fov(text: &str) -> Result<f32, String> {
    let v: f32 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if !(v > 0.0 && v < 180.0) {
        return Err(format!(
            "{v}: the field of view must be in (0, 180) degrees"
        ));
    }
    Ok(v)
}

fn parse_number(text: &str) -> Result<f32, String> {
    let v: f32 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{text}' is not finite"))
    }
}

fn parse_fill(text: &str) -> Result<f32, String> {
    let v = parse_number(text)?;
    if !(v > 0.0 && v <= 1.0) {
        return Err(format!("{v}: the fill must be in (0, 1]"));
    }
    Ok(v)
}

fn parse_azimuth(text: &str) -> Result<f32, String> {
    parse_number(text)
}

fn parse_elevation(text: &str) -> Result<f32, String> {
    let v = parse_number(text)?;
    if !(-90.0..=90.0).contains(&v) {
        return Err(format!("{v}: the elevation must be in [-90, 90] degrees"));
    }
    Ok(v)
}

fn parse_shininess(text: &str) -> Result<f32, String> {
    let v = parse_number(text)?;
    if v < 0.0 {
        return Err(format!("{v}: the shininess must be >= 0"));
    }
    Ok(v)
}

fn parse_crease(text: &str) -> Result<f32, String> {
    let v: f32 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if !(0.0..=180.0).contains(&v) {
        return Err(format!("{v}: the crease angle must be in [0, 180] degrees"));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_reject() {
        assert_eq!(parse_size("1920x1080"), Ok((1920, 1080)));
        assert_eq!(parse_size("64X48"), Ok((64, 48)));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("10").is_err());
        assert!(parse_size("-5x10").is_err());
    }

    #[test]
    fn vectors_and_ranges() {
        assert_eq!(parse_vec3("1, 2,3"), Ok([1.0, 2.0, 3.0]));
        assert!(parse_vec3("1,2").is_err());
        assert!(parse_vec3("1,2,nan").is_err());
        assert!(parse_colour("-1,0,0").is_err());
        assert!(parse_fov("-10").is_err());
        assert!(parse_fov("180").is_err());
        assert_eq!(parse_fov("45"), Ok(45.0));
        assert!(parse_crease("200").is_err());
        assert!(parse_fill("0").is_err() && parse_fill("1.5").is_err());
        assert_eq!(parse_fill("0.75"), Ok(0.75));
        assert!(parse_elevation("91").is_err());
        assert!(parse_shininess("-1").is_err() && parse_shininess("inf").is_err());
    }

    #[test]
    fn clap_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
