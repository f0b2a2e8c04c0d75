//! Helpers shared by the GPU integration tests: opening the renderer (skipping cleanly
//! where there is no Vulkan device, never under `CI=true`), rendering with the
//! validation layer checked after every frame, scene building blocks, the pixel-centre
//! ray of a camera, and an f64 transcription of the illumination model of
//! docs/RULES.md §7 written independently of `src/reference`.

#![allow(dead_code)]

pub mod cli;

use glam::{DVec3, Mat4, Vec3};
use std::path::PathBuf;
use tileshade::{
    Backend, BackendConfig, Camera, ComputeBackend, Error, Frame, Interpolation, Light, LightKind,
    Material, Mesh, MeshInstance, RenderOptions, Scene, ShadingModel, NO_TRIANGLE,
};

/// Barycentric coordinates of `p` in the triangle `a b c` (any dimension via dot products).
pub fn barycentric(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (v0, v1, v2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (v0.dot(v0), v0.dot(v1), v1.dot(v1));
    let (d20, d21) = (v2.dot(v0), v2.dot(v1));
    let denom = d00 * d11 - d01 * d01;
    let v = (d11 * d20 - d01 * d21) / denom;
    let w = (d00 * d21 - d01 * d20) / denom;
    DVec3::new(1.0 - v - w, v, w)
}

/// True when the environment says we are on CI (`CI=true`), where GPU tests never skip.
pub fn on_ci() -> bool {
    std::env::var("CI").map(|v| v == "true").unwrap_or(false)
}

/// A renderer on the default device (lavapipe when present) with validation on.
///
/// Returns `None` (after printing why) when there is no Vulkan device, except under
/// `CI=true`, where that is a failure. Any other error is a failure everywhere.
pub fn gpu() -> Option<ComputeBackend> {
    let config = BackendConfig {
        validation: true,
        ..Default::default()
    };
    match ComputeBackend::new(&config) {
        Ok(renderer) => {
            if on_ci() {
                assert!(
                    renderer.validation_enabled(),
                    "CI=true but VK_LAYER_KHRONOS_validation is not active \
                     (install vulkan-validationlayers)"
                );
            }
            Some(renderer)
        }
        Err(Error::NoDevice(message)) if !on_ci() => {
            eprintln!("skipping: no Vulkan device (install mesa-vulkan-drivers): {message}");
            None
        }
        Err(e) => panic!(
            "cannot create the renderer{}: {e}",
            if on_ci() {
                " (CI=true: GPU tests never skip)"
            } else {
                ""
            }
        ),
    }
}

/// Opens the renderer or returns from the calling test (see [`gpu`]).
#[macro_export]
macro_rules! gpu_or_skip {
    () => {
        match common::gpu() {
            Some(r) => r,
            None => return,
        }
    };
}

/// Asserts that the validation layer reported nothing so far.
pub fn assert_no_validation_messages(renderer: &impl Backend) {
    let messages = renderer.validation_messages();
    assert!(
        messages.is_empty(),
        "validation layer reported {} message(s):\n{}",
        messages.len(),
        messages.join("\n")
    );
    if on_ci() {
        assert!(renderer.validation_enabled());
    }
}

/// Renders on the GPU and checks the validation layer afterwards.
pub fn render(renderer: &mut ComputeBackend, scene: &Scene, options: &RenderOptions) -> Frame {
    render_with_stats(renderer, scene, options).0
}

/// [`render`], with the frame's statistics.
pub fn render_with_stats(
    renderer: &mut ComputeBackend,
    scene: &Scene,
    options: &RenderOptions,
) -> (Frame, tileshade::FrameStats) {
    let (frame, stats) = renderer
        .render(scene, options)
        .unwrap_or_else(|e| panic!("GPU render failed: {e}"));
    assert_no_validation_messages(renderer);
    assert_eq!((frame.width, frame.height), (options.width, options.height));
    assert_eq!(
        frame.rgba8.len(),
        (options.width * options.height * 4) as usize
    );
    (frame, stats)
}

/// Renders with the f64 reference renderer.
pub fn reference(scene: &Scene, options: &RenderOptions) -> Frame {
    tileshade::reference::render(scene, options)
        .unwrap_or_else(|e| panic!("reference render failed: {e}"))
}

/// The three shading models, in `ShadingModel::index()` order.
pub const MODELS: [ShadingModel; 3] = [
    ShadingModel::Flat,
    ShadingModel::Gouraud,
    ShadingModel::Phong,
];

/// Options that also return the visible ids and the float colour (what comparisons with
/// the reference and closed forms read).
pub fn ids_and_linear(width: u32, height: u32) -> RenderOptions {
    RenderOptions {
        keep_visibility: true,
        keep_linear: true,
        ..RenderOptions::new(width, height)
    }
}

/// Options with every extra output on.
pub fn all_outputs(width: u32, height: u32) -> RenderOptions {
    RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        count_coverage: true,
        ..RenderOptions::new(width, height)
    }
}

pub fn material(ambient: Vec3, diffuse: Vec3, specular: Vec3, shininess: f32) -> Material {
    Material {
        name: "test".into(),
        ambient,
        diffuse,
        specular,
        shininess,
        maps: Default::default(),
    }
}

pub fn point_light(position: Vec3, intensity: Vec3, attenuation: [f32; 3]) -> Light {
    Light {
        kind: LightKind::Point {
            position_world: position,
        },
        intensity,
        attenuation,
    }
}

pub fn directional_light(direction: Vec3, intensity: Vec3) -> Light {
    Light {
        kind: LightKind::Directional {
            direction_world: direction,
        },
        intensity,
        attenuation: [1.0, 0.0, 0.0],
    }
}

pub fn camera(eye: Vec3, target: Vec3, fov_y_degrees: f32) -> Camera {
    Camera {
        eye_world: eye,
        target_world: target,
        up_world: Vec3::Y,
        fov_y_degrees,
        near: 0.1,
        far: 100.0,
        ortho_height: None,
    }
}

/// A camera at `(0, 0, 1)` looking at the origin, 90° field of view: the plane `z = 0`
/// (view depth 1) fills the image with world `[-1, 1]²` (for a square image).
pub fn front_camera() -> Camera {
    Camera {
        near: 0.01,
        far: 10.0,
        ortho_height: None,
        ..camera(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO, 90.0)
    }
}

pub fn instance(mesh: Mesh, shading: ShadingModel) -> MeshInstance {
    MeshInstance {
        mesh,
        object_to_world: Mat4::IDENTITY,
        shading,
    }
}

/// A scene with no ambient light, a black background, no depth cue, no culling and
/// perspective-correct interpolation.
pub fn scene(
    instances: Vec<MeshInstance>,
    materials: Vec<Material>,
    lights: Vec<Light>,
    camera: Camera,
) -> Scene {
    Scene {
        instances,
        materials,
        lights,
        ambient: Vec3::ZERO,
        camera,
        depth_cue: None,
        background: Vec3::ZERO,
        cull_back_faces: false,
        interpolation: Interpolation::Perspective,
    }
}

/// A mesh from literal positions, normals and triangles (material 0).
pub fn mesh(positions: &[Vec3], normals: &[Vec3], triangles: &[[u32; 3]]) -> Mesh {
    Mesh {
        name: "test".into(),
        positions_object: positions.to_vec(),
        normals_object: normals.to_vec(),
        triangles: triangles.to_vec(),
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}

/// The pixel centre of `(px, py)` in NDC (x right, y down).
pub fn pixel_ndc(px: u32, py: u32, width: u32, height: u32) -> (f64, f64) {
    (
        2.0 * (px as f64 + 0.5) / width as f64 - 1.0,
        2.0 * (py as f64 + 0.5) / height as f64 - 1.0,
    )
}

/// Direction (camera-relative world space, not normalized; its component along the
/// view axis is 1) of the ray from the eye through the centre of pixel `(px, py)`.
pub fn pixel_ray(camera: &Camera, width: u32, height: u32, px: u32, py: u32) -> DVec3 {
    let f = (camera.target_world.as_dvec3() - camera.eye_world.as_dvec3()).normalize();
    let right = f.cross(camera.up_world.as_dvec3()).normalize();
    let up = right.cross(f);
    let tan_half = ((camera.fov_y_degrees as f64).to_radians() * 0.5).tan();
    let aspect = width as f64 / height as f64;
    let (nx, ny) = pixel_ndc(px, py, width, height);
    f + right * (nx * tan_half * aspect) - up * (ny * tan_half)
}

/// Where the pixel-centre ray meets the plane through `point_world` with normal
/// `normal` (camera-relative world coordinates), or `None` when it does not (in front).
pub fn pixel_on_plane(
    camera: &Camera,
    (width, height): (u32, u32),
    (px, py): (u32, u32),
    point_world: DVec3,
    normal: DVec3,
) -> Option<DVec3> {
    let dir = pixel_ray(camera, width, height, px, py);
    let q = point_world - camera.eye_world.as_dvec3();
    let denom = dir.dot(normal);
    if denom == 0.0 {
        return None;
    }
    let t = q.dot(normal) / denom;
    (t > 0.0).then_some(dir * t)
}

/// View depth (distance along the view axis) of a camera-relative point.
pub fn view_depth(camera: &Camera, p_rel: DVec3) -> f64 {
    let f = (camera.target_world.as_dvec3() - camera.eye_world.as_dvec3()).normalize();
    p_rel.dot(f)
}

/// The illumination model of RULES.md §7, transcribed in f64 for the tests: the
/// unclamped `I` at camera-relative `p` with unit normal `n`.
pub fn oracle_shade(scene: &Scene, m: &Material, p: DVec3, n: DVec3) -> DVec3 {
    let eye = scene.camera.eye_world.as_dvec3();
    let v = (-p).normalize();
    let mut i = scene.ambient.as_dvec3() * m.ambient.as_dvec3();
    for light in &scene.lights {
        let (l, f_att) = match light.kind {
            LightKind::Point { position_world } => {
                let to_light = position_world.as_dvec3() - eye - p;
                let d = to_light.length();
                let [c1, c2, c3] = light.attenuation.map(f64::from);
                (to_light / d, (1.0 / (c1 + c2 * d + c3 * d * d)).min(1.0))
            }
            LightKind::Directional { direction_world } => {
                (-direction_world.as_dvec3().normalize(), 1.0)
            }
        };
        let nl = n.dot(l);
        if nl <= 0.0 {
            continue;
        }
        let r = 2.0 * nl * n - l;
        let rv = r.dot(v).max(0.0);
        let spec = if m.shininess == 0.0 {
            1.0
        } else {
            rv.powf(m.shininess as f64)
        };
        i += f_att
            * light.intensity.as_dvec3()
            * (m.diffuse.as_dvec3() * nl + m.specular.as_dvec3() * spec);
    }
    i
}

/// `floor(255 c + 0.5)` of `clamp(c, 0, 1)`.
pub fn quantize(c: f64) -> u8 {
    (255.0 * c.clamp(0.0, 1.0) + 0.5).floor() as u8
}

/// Index of pixel `(x, y)`.
pub fn idx(frame: &Frame, x: u32, y: u32) -> usize {
    (y * frame.width + x) as usize
}

/// The linear colour of a pixel (the frame must have been rendered with `keep_linear`).
pub fn linear(frame: &Frame, x: u32, y: u32) -> DVec3 {
    let c = frame.linear_rgb.as_ref().expect("keep_linear")[idx(frame, x, y)];
    DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)
}

/// Asserts that a pixel's linear and 8-bit colours match an expected (unclamped) `I'`.
pub fn assert_pixel(frame: &Frame, (x, y): (u32, u32), expected: DVec3, what: &str) {
    let want = expected.clamp(DVec3::ZERO, DVec3::ONE);
    let got = linear(frame, x, y);
    assert!(
        (got - want).abs().max_element() <= 1e-4,
        "{what}: pixel ({x}, {y}) linear {got:?}, expected {want:?}"
    );
    let rgb = frame.rgb8(x, y);
    for c in 0..3 {
        let q = quantize(want[c]);
        assert!(
            (rgb[c] as i32 - q as i32).abs() <= 1,
            "{what}: pixel ({x}, {y}) rgb8 {rgb:?}, expected {:?}",
            want.to_array().map(quantize)
        );
    }
}

/// Differences between a GPU frame and a reference frame.
#[derive(Debug, Default)]
pub struct Comparison {
    pub pixels: usize,
    /// Pixels whose visible triangle differs (both frames need `keep_visibility`).
    pub visibility_mismatches: Vec<(u32, u32, u32, u32)>,
    /// Largest difference of one 8-bit channel.
    pub max_channel_diff: u8,
    /// Pixels with a channel differing by more than 1.
    pub colour_mismatches: Vec<(u32, u32, [u8; 3], [u8; 3])>,
    pub covered: usize,
    /// Pixels both frames cover with the same triangle (both need `keep_visibility`).
    pub same_triangle: usize,
    /// Largest channel difference over the `same_triangle` pixels.
    pub max_same_triangle_diff: u8,
    /// `same_triangle` pixels whose largest channel difference is exactly 1.
    pub same_triangle_off_by_one: usize,
    /// `same_triangle` pixels whose largest channel difference exceeds 1.
    pub same_triangle_over_one: usize,
}

pub fn compare(gpu: &Frame, reference: &Frame) -> Comparison {
    assert_eq!((gpu.width, gpu.height), (reference.width, reference.height));
    let mut out = Comparison {
        pixels: (gpu.width * gpu.height) as usize,
        ..Default::default()
    };
    let gv = gpu.visibility.as_ref();
    let rv = reference.visibility.as_ref();
    for y in 0..gpu.height {
        for x in 0..gpu.width {
            let i = idx(gpu, x, y);
            if let (Some(g), Some(r)) = (gv, rv) {
                if g[i] != r[i] {
                    out.visibility_mismatches.push((x, y, g[i], r[i]));
                }
                if r[i] != NO_TRIANGLE {
                    out.covered += 1;
                }
            }
            let (a, b) = (gpu.rgb8(x, y), reference.rgb8(x, y));
            let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
            out.max_channel_diff = out.max_channel_diff.max(d);
            if d > 1 {
                out.colour_mismatches.push((x, y, a, b));
            }
            if let (Some(g), Some(r)) = (gv, rv) {
                if g[i] == r[i] && r[i] != NO_TRIANGLE {
                    out.same_triangle += 1;
                    out.max_same_triangle_diff = out.max_same_triangle_diff.max(d);
                    match d {
                        0 => {}
                        1 => out.same_triangle_off_by_one += 1,
                        _ => out.same_triangle_over_one += 1,
                    }
                }
            }
        }
    }
    out
}

/// Largest difference of two f64 depths that the GPU's f32 depth plane (RULES.md §5:
/// evaluated in f32, from the tile origin) cannot be expected to order like the f64
/// reference: a few f32 ulps at depth 1 (2^-23 ≈ 1.2e-7).
pub const F32_DEPTH_TIE: f64 = 1e-6;

/// How close (in 1/256 pixel) a vertex's f64 `x_fb · 256` or `y_fb · 256` must be to a
/// rounding tie (a half-integer) for the GPU's f32 arithmetic to plausibly round it the
/// other way: at magnitudes up to 65536 an f32 ulp is at most 2^-7 subpixel, and the
/// transform adds a few ulps.
pub const SNAP_TIE: f64 = 0.03;

/// What the reference's stages (`reference::geometry`, `reference::coverage`) say about
/// one original triangle at one pixel.
#[derive(Clone, Debug, Default)]
pub struct TriangleAtPixel {
    pub id: u32,
    /// f64 depth of a piece covering the pixel.
    pub depth: Option<f64>,
    /// Some snapped coordinate of the triangle is within [`SNAP_TIE`] of a rounding tie.
    pub near_snap_tie: bool,
}

/// [`TriangleAtPixel`] for the triangles `ids` at pixel `(px, py)`.
pub fn triangles_at(
    scene: &Scene,
    (w, h): (u32, u32),
    (px, py): (u32, u32),
    ids: &[u32],
) -> Vec<TriangleAtPixel> {
    use tileshade::reference::{coverage, geometry};
    let view = geometry::View::new(&scene.camera, w, h);
    let mut out = Vec::new();
    let mut id = 0u32;
    for instance in &scene.instances {
        let vertices = geometry::transform_vertices(instance, &view);
        for t in &instance.mesh.triangles {
            if ids.contains(&id) {
                let mut info = TriangleAtPixel {
                    id,
                    ..Default::default()
                };
                let v = t.map(|i| vertices[i as usize].clip);
                for piece in geometry::clip_triangle(&v) {
                    for c in piece {
                        let fx = ((c.x / c.w) * w as f64 / 2.0 + w as f64 / 2.0) * 256.0;
                        let fy = ((c.y / c.w) * h as f64 / 2.0 + h as f64 / 2.0) * 256.0;
                        for f in [fx, fy] {
                            if ((f - f.floor()) - 0.5).abs() < SNAP_TIE {
                                info.near_snap_tie = true;
                            }
                        }
                    }
                    let snapped = piece.map(|c| geometry::snap(c, w, h));
                    let Some(setup) = coverage::setup(snapped, w, h) else {
                        continue;
                    };
                    if (setup.front_facing || !scene.cull_back_faces) && setup.covers(px, py) {
                        info.depth = Some(setup.depth_at(px, py));
                    }
                }
                out.push(info);
            }
            id += 1;
        }
    }
    out
}

/// Why a pixel may legitimately see a different triangle on the GPU than in the f64
/// reference (the rules are exact; the GPU computes in f32).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tie {
    /// Both triangles cover the pixel at f64 depths closer than [`F32_DEPTH_TIE`].
    Depth(f64),
    /// A vertex of one of them is within [`SNAP_TIE`] of a snapping tie, so f32 and
    /// f64 may round it to different subpixels (RULES.md §3), changing coverage.
    Snap,
}

/// Asserts identical visibility and 8-bit colours within 1 per channel, except at pixels
/// explained by a [`Tie`] (listed on stderr and left out of the colour comparison).
/// Returns the comparison and the number of such tie pixels.
pub fn assert_matches_reference(
    scene: &Scene,
    gpu: &Frame,
    reference: &Frame,
    what: &str,
) -> (Comparison, usize) {
    let c = compare(gpu, reference);
    let size = (gpu.width, gpu.height);
    let mut ties = Vec::new();
    let mut unexplained = Vec::new();
    for &(x, y, g, r) in &c.visibility_mismatches {
        let ids: Vec<u32> = [g, r].into_iter().filter(|&i| i != NO_TRIANGLE).collect();
        let info = triangles_at(scene, size, (x, y), &ids);
        let find = |id: u32| info.iter().find(|t| t.id == id);
        let depth = |id: u32| find(id).and_then(|t| t.depth);
        match (depth(g), depth(r)) {
            (Some(dg), Some(dr)) if (dg - dr).abs() < F32_DEPTH_TIE => {
                ties.push((x, y, g, r, Tie::Depth(dg - dr)))
            }
            _ if info.iter().any(|t| t.near_snap_tie) => ties.push((x, y, g, r, Tie::Snap)),
            _ => unexplained.push((x, y, g, r, info)),
        }
    }
    if !ties.is_empty() {
        eprintln!(
            "{what}: {} pixel(s) where GPU (f32) and reference (f64) break a tie differently \
             (x, y, gpu id, reference id, tie): {:?}",
            ties.len(),
            &ties[..ties.len().min(10)]
        );
    }
    assert!(
        unexplained.is_empty(),
        "{what}: {} of {} pixels see a different triangle (x, y, gpu id, reference id, \
         what the reference says of them), first ones: {:?}",
        unexplained.len(),
        c.pixels,
        &unexplained[..unexplained.len().min(5)]
    );
    let colour: Vec<_> = c
        .colour_mismatches
        .iter()
        .filter(|m| !ties.iter().any(|t| (t.0, t.1) == (m.0, m.1)))
        .collect();
    assert!(
        colour.is_empty(),
        "{what}: {} pixels differ by more than 1/255 (max {}), first ones \
         (x, y, gpu, reference): {:?}",
        colour.len(),
        c.max_channel_diff,
        &colour[..colour.len().min(10)]
    );
    let n = ties.len();
    (c, n)
}

/// `tests/data/<name>`.
pub fn data_path(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data")).join(name)
}

/// `../shared/meshes` next to the crate, when it exists.
pub fn shared_meshes_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/meshes"));
    dir.is_dir().then_some(dir)
}

/// Loads a mesh file into the default scene ([`tileshade::scene::load_mesh_scene`]).
pub fn mesh_scene(path: &std::path::Path, shading: ShadingModel, width: u32, height: u32) -> Scene {
    let (scene, _warnings) =
        tileshade::scene::load_mesh_scene(path, shading, None, width as f32 / height as f32)
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
    scene
}

/// The Vulkan graphics-pipeline backend (the coverage oracle) on the default device with
/// validation on, or `None` when there is no Vulkan device (never under `CI=true`; see
/// [`gpu`]).
pub fn graphics_gpu() -> Option<tileshade::VkGraphicsBackend> {
    let config = BackendConfig {
        validation: true,
        ..Default::default()
    };
    match tileshade::VkGraphicsBackend::new(&config) {
        Ok(renderer) => {
            if on_ci() {
                assert!(
                    renderer.validation_enabled(),
                    "CI=true but VK_LAYER_KHRONOS_validation is not active"
                );
            }
            Some(renderer)
        }
        Err(Error::NoDevice(message)) if !on_ci() => {
            eprintln!("skipping: no Vulkan device (install mesa-vulkan-drivers): {message}");
            None
        }
        Err(e) => panic!("cannot create the graphics renderer: {e}"),
    }
}

/// Renders with the graphics backend and checks its validation layer afterwards.
pub fn render_graphics(
    renderer: &mut tileshade::VkGraphicsBackend,
    scene: &Scene,
    options: &RenderOptions,
) -> Frame {
    let (frame, _stats) = renderer
        .render(scene, options)
        .unwrap_or_else(|e| panic!("graphics render failed: {e}"));
    assert_no_validation_messages(renderer);
    assert_eq!((frame.width, frame.height), (options.width, options.height));
    frame
}

/// A tiny deterministic PRNG (splitmix64) for seeded test cases.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform integer in `[lo, hi]` (inclusive).
    pub fn range(&mut self, lo: i64, hi: i64) -> i64 {
        assert!(lo <= hi);
        lo + (self.next_u64() % ((hi - lo) as u64 + 1)) as i64
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}
