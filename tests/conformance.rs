//! Coverage conformance of the compute rasterizer (`ComputeBackend`) against Vulkan's own
//! graphics pipeline on the same device (`VkGraphicsBackend`; lavapipe: 8 subpixel bits,
//! top-left rule) on seeded random triangle soups: shared edges and fans, slivers,
//! sub-pixel triangles, vertices and edges exactly on pixel centres and tile borders,
//! very large triangles, both windings. Visibility (covered or not, and by which
//! triangle) must be identical at every pixel.
//!
//! Every vertex is chosen on the 1/256-pixel grid (integers `X`, `Y` in subpixel units) and
//! its world position is computed in f64 by inverting the camera, so that both renderers'
//! f32 transforms land within ~0.01 subpixel of the grid point and snap to it exactly
//! (docs/RULES.md §3): the comparison tests the rasterization rules, not f32 rounding.
//! Every triangle has a constant view depth, distinct per triangle, so depth ties cannot
//! happen either.

mod common;

use common::*;
use glam::Vec3;
use tileshade::{
    Camera, ComputeBackend, Frame, Mesh, RenderOptions, Scene, ShadingModel, VkGraphicsBackend,
    NO_TRIANGLE,
};

/// Subpixels per pixel (8 subpixel bits).
const SUB: i64 = 256;
/// Side of the grid the cases put tile-corner vertices on, in subpixels: 16 pixels, a
/// multiple of the rasterizer's 8-pixel tile (`TILE_SIZE`), so every grid corner is a
/// tile corner.
const TILE: i64 = 16 * SUB;
/// Range of the triangles' view depths (near plane 1, far plane 100).
const DEPTH_RANGE: (f64, f64) = (2.0, 40.0);

/// A triangle by its snapped framebuffer vertices `(X, Y)` in subpixels.
type Tri = [[i64; 2]; 3];

#[derive(Clone, Copy, Debug)]
enum DepthOrder {
    LowerIdsNearer,
    LowerIdsFarther,
    Shuffled(u64),
}

struct Case {
    name: String,
    width: u32,
    height: u32,
    triangles: Vec<Tri>,
    order: DepthOrder,
}

/// Eye at the origin looking down −Z, +Y up, 60° vertical field of view.
fn fixed_camera() -> Camera {
    Camera {
        eye_world: Vec3::ZERO,
        target_world: Vec3::NEG_Z,
        up_world: Vec3::Y,
        fov_y_degrees: 60.0,
        near: 1.0,
        far: 100.0,
        ortho_height: None,
    }
}

/// The view depth of each triangle: evenly spread over [`DEPTH_RANGE`] in the case's order.
fn depths(n: usize, order: DepthOrder) -> Vec<f32> {
    let mut rank: Vec<usize> = (0..n).collect();
    match order {
        DepthOrder::LowerIdsNearer => {}
        DepthOrder::LowerIdsFarther => rank.reverse(),
        DepthOrder::Shuffled(seed) => {
            let mut rng = SplitMix64(seed);
            for i in (1..n).rev() {
                let j = rng.range(0, i as i64) as usize;
                rank.swap(i, j);
            }
        }
    }
    let (lo, hi) = DEPTH_RANGE;
    rank.iter()
        .map(|&r| (lo + (hi - lo) * (r as f64 + 0.5) / n as f64) as f32)
        .collect()
}

/// Inverts the fixed camera: the camera-relative world position at view depth `d` whose
/// framebuffer position is `(X, Y) / 256`, and checks that an f32 evaluation of the forward
/// transform (as the shaders do it) lands within 0.02 subpixel of the grid point (a little
/// more far outside the image).
struct Unproject {
    width: u32,
    height: u32,
    /// `clip.x = a x`, `clip.y = b y`, `clip.w = −z`.
    a: f32,
    b: f32,
}

impl Unproject {
    fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let m = camera.world_rel_to_clip(width as f32 / height as f32);
        let c = m.to_cols_array_2d();
        // The matrix must have the expected shape for the inversion below.
        let zero = [
            c[0][1], c[0][2], c[0][3], c[1][0], c[1][2], c[1][3], c[2][0], c[2][1], c[3][0],
            c[3][1], c[3][3],
        ];
        assert!(
            zero.iter().all(|&v| v == 0.0),
            "unexpected projection {m:?}"
        );
        assert_eq!(c[2][3], -1.0, "unexpected projection {m:?}");
        Unproject {
            width,
            height,
            a: c[0][0],
            b: c[1][1],
        }
    }

    fn world(&self, [x, y]: [i64; 2], depth: f32) -> Vec3 {
        let (hw, hh) = (self.width as f64 / 2.0, self.height as f64 / 2.0);
        let d = depth as f64;
        let x_ndc = (x as f64 / SUB as f64 - hw) / hw;
        let y_ndc = (y as f64 / SUB as f64 - hh) / hh;
        let p = Vec3::new(
            (x_ndc * d / self.a as f64) as f32,
            (y_ndc * d / self.b as f64) as f32,
            -depth,
        );
        // Forward, in f32 as setup.comp does it.
        let (hwf, hhf) = (self.width as f32 / 2.0, self.height as f32 / 2.0);
        let w = -p.z;
        let fx = ((self.a * p.x) / w * hwf + hwf) as f64 * SUB as f64;
        let fy = ((self.b * p.y) / w * hhf + hhf) as f64 * SUB as f64;
        // And in f64 from the f32 inputs, as the reference does it.
        let gx = ((self.a as f64 * p.x as f64) / d * hw + hw) * SUB as f64;
        let gy = ((self.b as f64 * p.y as f64) / d * hh + hh) * SUB as f64;
        // 0.02 subpixel, plus a few f32 ulps for the far guard-band vertices.
        for (f, want) in [(fx, x), (fy, y), (gx, x), (gy, y)] {
            let tolerance = 0.02 + 2e-7 * (want as f64).abs();
            assert!(
                (f - want as f64).abs() < tolerance,
                "vertex ({x}, {y}) at depth {depth}: forward transform gives {f}"
            );
        }
        p
    }
}

fn build_scene(case: &Case) -> Scene {
    let un = Unproject::new(&fixed_camera(), case.width, case.height);
    let depth = depths(case.triangles.len(), case.order);
    let mut positions = Vec::with_capacity(3 * case.triangles.len());
    for (t, d) in case.triangles.iter().zip(&depth) {
        for v in t {
            positions.push(un.world(*v, *d));
        }
    }
    let n = case.triangles.len() as u32;
    let mesh = Mesh {
        name: case.name.clone(),
        normals_object: vec![Vec3::Z; positions.len()],
        positions_object: positions,
        triangles: (0..n).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        material: 0,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    };
    let mut s = scene(
        vec![instance(mesh, ShadingModel::Flat)],
        vec![material(
            Vec3::splat(0.2),
            Vec3::new(0.7, 0.6, 0.5),
            Vec3::ZERO,
            1.0,
        )],
        vec![directional_light(Vec3::new(0.3, -0.2, -1.0), Vec3::ONE)],
        fixed_camera(),
    );
    s.ambient = Vec3::splat(0.3);
    s
}

fn area2(t: &Tri) -> i64 {
    let [a, b, c] = t;
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// The integer edge values of docs/RULES.md §4 at the centre of `(px, py)` (after
/// orientation), whether each edge is top-left, and whether the rules say it is covered.
fn edge_values(t: &Tri, px: u32, py: u32) -> ([i64; 3], [bool; 3], bool) {
    let mut v = *t;
    if area2(&v) < 0 {
        v.swap(1, 2);
    }
    let (qx, qy) = (SUB * px as i64 + SUB / 2, SUB * py as i64 + SUB / 2);
    let mut e = [0; 3];
    let mut tl = [false; 3];
    for k in 0..3 {
        let (i, j) = (v[k], v[(k + 1) % 3]);
        let (dx, dy) = (j[0] - i[0], j[1] - i[1]);
        e[k] = dx * (qy - i[1]) - dy * (qx - i[0]);
        tl[k] = dy < 0 || (dy == 0 && dx > 0);
    }
    let covers = area2(&v) != 0 && (0..3).all(|k| e[k] > 0 || (e[k] == 0 && tl[k]));
    (e, tl, covers)
}

fn options(w: u32, h: u32) -> RenderOptions {
    RenderOptions {
        keep_visibility: true,
        ..RenderOptions::new(w, h)
    }
}

fn ids(frame: &Frame) -> &[u32] {
    frame.visibility.as_deref().expect("keep_visibility")
}

/// Pixels whose visible triangle differs between two frames: `(x, y, a, b)`.
fn differing(a: &Frame, b: &Frame) -> Vec<(u32, u32, u32, u32)> {
    let (va, vb) = (ids(a), ids(b));
    assert_eq!(va.len(), vb.len());
    (0..va.len())
        .filter(|&i| va[i] != vb[i])
        .map(|i| (i as u32 % a.width, i as u32 / a.width, va[i], vb[i]))
        .collect()
}

fn describe(case: &Case, depth: &[f32], (x, y, c, g): (u32, u32, u32, u32)) -> String {
    let mut s = format!(
        "  pixel ({x}, {y}): compute id {} graphics id {}",
        c as i64, g as i64
    );
    for id in [c, g] {
        if id == NO_TRIANGLE || (id as usize) >= case.triangles.len() {
            continue;
        }
        let t = &case.triangles[id as usize];
        let (e, tl, covers) = edge_values(t, x, y);
        s += &format!(
            "\n    triangle {id} {t:?} area2 {} depth {}: oriented edge values {e:?} \
             top-left {tl:?}, covered by the rules: {covers}",
            area2(t),
            depth[id as usize]
        );
    }
    s
}

struct Outcome {
    triangles: usize,
    covered: usize,
    visible_ids: usize,
    /// Differing pixels `(x, y, compute id, other id)`.
    graphics: Vec<(u32, u32, u32, u32)>,
    reference: Vec<(u32, u32, u32, u32)>,
}

/// Renders one case with both GPU backends (and the f64 reference) and prints where they
/// differ. Returns the counts.
fn run_case(
    compute: &mut ComputeBackend,
    graphics: &mut VkGraphicsBackend,
    case: &Case,
) -> Outcome {
    let s = build_scene(case);
    let o = options(case.width, case.height);
    let c = render(compute, &s, &o);
    let g = render_graphics(graphics, &s, &o);
    let r = reference(&s, &o);
    let depth = depths(case.triangles.len(), case.order);
    let diff = differing(&c, &g);
    let diff_ref = differing(&c, &r);
    let vis = ids(&c);
    let mut seen: Vec<u32> = vis.iter().copied().filter(|&i| i != NO_TRIANGLE).collect();
    seen.sort_unstable();
    seen.dedup();
    let out = Outcome {
        triangles: case.triangles.len(),
        covered: vis.iter().filter(|&&i| i != NO_TRIANGLE).count(),
        visible_ids: seen.len(),
        graphics: diff,
        reference: diff_ref,
    };
    eprintln!(
        "{} ({}x{}, {:?}): {} triangles, {} pixels covered by {} distinct triangles; \
         differing pixels: compute vs graphics {}, compute vs reference {}",
        case.name,
        case.width,
        case.height,
        case.order,
        out.triangles,
        out.covered,
        out.visible_ids,
        out.graphics.len(),
        out.reference.len()
    );
    for &d in out.graphics.iter().take(4) {
        eprintln!("{}", describe(case, &depth, d));
    }
    for &d in out.reference.iter().take(4) {
        eprintln!("  vs reference:{}", describe(case, &depth, d));
    }
    out
}

/// How far compute and the oracle may differ on triangles whose vertices leave the grid
/// when clipped: a share of all covered pixels of a test's cases, each differing pixel
/// centre within `subpixels` of an edge of one of the two triangles seen there (the edge
/// as the triangles' integer vertices give it).
#[derive(Clone, Copy, Debug)]
struct CrossingBound {
    share: f64,
    subpixels: f64,
}

/// Distance in subpixels from the centre of `(px, py)` to the nearest edge line of `t`.
fn edge_distance(t: &Tri, px: u32, py: u32) -> f64 {
    let (e, _, _) = edge_values(t, px, py);
    let mut v = *t;
    if area2(&v) < 0 {
        v.swap(1, 2);
    }
    (0..3)
        .map(|k| {
            let (i, j) = (v[k], v[(k + 1) % 3]);
            let len = (((j[0] - i[0]) as f64).powi(2) + ((j[1] - i[1]) as f64).powi(2)).sqrt();
            e[k].abs() as f64 / len
        })
        .fold(f64::INFINITY, f64::min)
}

/// Checks differing pixels against a bound; returns a failure message or the largest edge
/// distance seen.
fn within(
    case: &Case,
    diff: &[(u32, u32, u32, u32)],
    covered: usize,
    b: CrossingBound,
) -> Result<f64, String> {
    let mut worst = 0.0f64;
    for &(x, y, c, g) in diff {
        let d = [c, g]
            .into_iter()
            .filter(|&id| id != NO_TRIANGLE)
            .map(|id| edge_distance(&case.triangles[id as usize], x, y))
            .fold(f64::INFINITY, f64::min);
        if d > b.subpixels {
            return Err(format!(
                "{}: pixel ({x}, {y}) differs {} subpixels from the nearest edge",
                case.name, d
            ));
        }
        worst = worst.max(d);
    }
    let _ = covered;
    Ok(worst)
}

/// Runs every case: with no bound, asserts zero differing pixels against the graphics
/// pipeline and the f64 reference; with a bound, zero against the reference and the bound
/// against the graphics pipeline.
fn check_cases(cases: &[Case], graphics_bound: Option<CrossingBound>) {
    check_cases_with(cases, graphics_bound, None)
}

fn check_cases_with(
    cases: &[Case],
    graphics_bound: Option<CrossingBound>,
    reference_bound: Option<CrossingBound>,
) {
    let mut compute = gpu_or_skip!();
    let Some(mut graphics) = graphics_gpu() else {
        return;
    };
    let mut failures = Vec::new();
    let (mut total, mut diff_g, mut diff_r, mut covered) = (0, 0, 0, 0);
    let mut worst = 0.0f64;
    for case in cases {
        let o = run_case(&mut compute, &mut graphics, case);
        total += o.triangles;
        diff_g += o.graphics.len();
        diff_r += o.reference.len();
        covered += o.covered;
        assert!(o.covered > 0, "{}: nothing covered", case.name);
        for (what, diff, bound) in [
            ("graphics pipeline", &o.graphics, graphics_bound),
            ("reference", &o.reference, reference_bound),
        ] {
            match bound {
                None if !diff.is_empty() => failures.push(format!(
                    "{}: {} pixels differ from the {what}",
                    case.name,
                    diff.len()
                )),
                None => {}
                Some(b) => match within(case, diff, o.covered, b) {
                    Ok(d) => worst = worst.max(d),
                    Err(e) => failures.push(format!("vs the {what}: {e}")),
                },
            }
        }
    }
    for (what, n, bound) in [
        ("graphics pipeline", diff_g, graphics_bound),
        ("reference", diff_r, reference_bound),
    ] {
        if let Some(b) = bound {
            if n as f64 > b.share * covered as f64 {
                failures.push(format!(
                    "{n} of {covered} covered pixels differ from the {what} (bound {})",
                    b.share
                ));
            }
        }
    }
    eprintln!(
        "{} cases, {total} triangles, {covered} covered pixels: {diff_g} differ from the \
         graphics pipeline, {diff_r} from the reference; largest distance of a differing \
         pixel centre from an edge {worst:.3} subpixels",
        cases.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------
// Case generators. Every generator gives both windings (a random half swapped).

struct Gen {
    rng: SplitMix64,
    width: u32,
    height: u32,
    triangles: Vec<Tri>,
    /// Keep only triangles with every vertex inside the viewport (see [`Gen::inside`]).
    inside_only: bool,
}

impl Gen {
    fn new(seed: u64, (width, height): (u32, u32), inside_only: bool) -> Self {
        Gen {
            rng: SplitMix64(seed),
            width,
            height,
            triangles: Vec::new(),
            inside_only,
        }
    }

    /// Every vertex within the viewport `[0, W] × [0, H]` (borders included).
    fn inside(&self, t: &Tri) -> bool {
        t.iter()
            .all(|v| (0..=self.w()).contains(&v[0]) && (0..=self.h()).contains(&v[1]))
    }

    /// Moves a point into the viewport when only inside triangles are kept.
    fn clamp(&self, p: [i64; 2]) -> [i64; 2] {
        if self.inside_only {
            [p[0].clamp(0, self.w()), p[1].clamp(0, self.h())]
        } else {
            p
        }
    }

    fn w(&self) -> i64 {
        self.width as i64 * SUB
    }

    fn h(&self) -> i64 {
        self.height as i64 * SUB
    }

    /// Adds a triangle in a random winding; zero-area ones are left out.
    fn push(&mut self, mut t: Tri) {
        if area2(&t) == 0 {
            return;
        }
        if self.inside_only && !self.inside(&t) {
            return;
        }
        if self.rng.chance(0.5) {
            t.swap(1, 2);
        }
        self.triangles.push(t);
    }

    /// The centre of a random pixel of the image (or up to `margin` pixels outside).
    fn pixel_centre(&mut self, margin: i64) -> [i64; 2] {
        let px = self.rng.range(-margin, self.width as i64 - 1 + margin);
        let py = self.rng.range(-margin, self.height as i64 - 1 + margin);
        [SUB * px + SUB / 2, SUB * py + SUB / 2]
    }

    /// A random tile corner of the image (a point of the 16-pixel grid, [`TILE`]).
    fn tile_corner(&mut self) -> [i64; 2] {
        [
            TILE * self.rng.range(0, self.w() / TILE),
            TILE * self.rng.range(0, self.h() / TILE),
        ]
    }

    /// Any subpixel of the image, or up to `margin` pixels outside it.
    fn anywhere(&mut self, margin: i64) -> [i64; 2] {
        let m = margin * SUB;
        [
            self.rng.range(-m, self.w() + m),
            self.rng.range(-m, self.h() + m),
        ]
    }

    fn case(self, name: &str, order: DepthOrder) -> Case {
        let kind = if self.inside_only {
            "inside"
        } else {
            "crossing the border"
        };
        Case {
            name: format!("{name} ({kind}) {}x{}", self.width, self.height),
            width: self.width,
            height: self.height,
            triangles: self.triangles,
            order,
        }
    }
}

/// A triangulated grid of jittered points (random diagonals) covering the image and a cell
/// beyond it: every inner edge is shared by two triangles. A quarter of the coordinates are
/// moved to pixel centres and some onto tile borders, so shared edges run through centres.
fn grid(seed: u64, size: (u32, u32), inside: bool, cell_px: i64, order: DepthOrder) -> Case {
    let mut g = Gen::new(seed, size, inside);
    let cell = cell_px * SUB;
    let (cols, rows) = ((g.w() + cell - 1) / cell, (g.h() + cell - 1) / cell);
    let jitter = cell * 35 / 100;
    let mut points = Vec::new();
    for j in -1..=rows + 1 {
        for i in -1..=cols + 1 {
            let mut p = [i * cell, j * cell];
            for c in &mut p {
                *c += g.rng.range(-jitter, jitter);
                let r = g.rng.unit();
                if r < 0.25 {
                    *c = SUB * c.div_euclid(SUB) + SUB / 2;
                } else if r < 0.35 {
                    let t = TILE * ((*c + TILE / 2).div_euclid(TILE));
                    if (t - *c).abs() <= jitter {
                        *c = t;
                    }
                }
            }
            points.push(g.clamp(p));
        }
    }
    let stride = (cols + 3) as usize;
    let at = |i: usize, j: usize| points[j * stride + i];
    for j in 0..(rows + 2) as usize {
        for i in 0..(cols + 2) as usize {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if g.rng.chance(0.5) {
                g.push([a, b, c]);
                g.push([a, c, d]);
            } else {
                g.push([a, b, d]);
                g.push([b, c, d]);
            }
        }
    }
    g.case(&format!("grid of {cell_px}-pixel cells"), order)
}

/// Fans of triangles around a centre (a pixel centre, a tile corner or any subpixel).
/// Some spokes are axis-aligned or diagonal whole-pixel steps (through pixel centres when
/// the centre is one).
fn fans(seed: u64, size: (u32, u32), inside: bool, count: usize, order: DepthOrder) -> Case {
    let mut g = Gen::new(seed, size, inside);
    for f in 0..count {
        let centre = match f % 3 {
            0 => g.pixel_centre(0),
            1 => g.tile_corner(),
            _ => g.anywhere(0),
        };
        let spokes = g.rng.range(5, 24) as usize;
        let mut ring: Vec<(f64, [i64; 2])> = Vec::new();
        for k in 0..spokes {
            let p = if g.rng.chance(0.3) {
                // A whole-pixel step along an axis or a diagonal.
                let dir = [
                    (1, 0),
                    (1, 1),
                    (0, 1),
                    (-1, 1),
                    (-1, 0),
                    (-1, -1),
                    (0, -1),
                    (1, -1),
                ][k % 8];
                let r = g.rng.range(2, 30) * SUB;
                [centre[0] + dir.0 * r, centre[1] + dir.1 * r]
            } else {
                let a = std::f64::consts::TAU * (k as f64 + g.rng.unit() * 0.8) / spokes as f64;
                let r = (2.0 + 38.0 * g.rng.unit()) * SUB as f64;
                [
                    centre[0] + (r * a.cos()).round() as i64,
                    centre[1] + (r * a.sin()).round() as i64,
                ]
            };
            let p = g.clamp(p);
            if p != centre {
                let angle = ((p[1] - centre[1]) as f64).atan2((p[0] - centre[0]) as f64);
                ring.push((angle, p));
            }
        }
        ring.sort_by(|a, b| a.0.total_cmp(&b.0));
        ring.dedup_by(|a, b| a.0 == b.0);
        for k in 0..ring.len() {
            let next = ring[(k + 1) % ring.len()].1;
            g.push([centre, ring[k].1, next]);
        }
    }
    g.case("fans", order)
}

/// Long thin triangles: length at least half the image width, height a few subpixels
/// (aspect 10³ or more). A third of them lie along a row of pixel centres.
fn slivers(seed: u64, size: (u32, u32), inside: bool, count: usize, order: DepthOrder) -> Case {
    let mut g = Gen::new(seed, size, inside);
    while g.triangles.len() < count {
        let length = (0.5 + if inside { 0.5 } else { 1.0 } * g.rng.unit()) * g.w() as f64;
        let thickness = g.rng.range(1, 40);
        let t = if g.rng.chance(0.33) {
            let a = g.pixel_centre(0);
            let (x0, x1) = (a[0] - length as i64 / 2, a[0] + length as i64 / 2);
            let xm = g.rng.range(x0, x1);
            let s = if g.rng.chance(0.5) { 1 } else { -1 };
            [[x0, a[1]], [x1, a[1]], [xm, a[1] + s * thickness]]
        } else {
            let a = g.anywhere(0);
            let angle = std::f64::consts::TAU * g.rng.unit();
            let (c, s) = (angle.cos(), angle.sin());
            let b = [
                a[0] + (length * c).round() as i64,
                a[1] + (length * s).round() as i64,
            ];
            let m = g.rng.unit() * length;
            let h = thickness as f64;
            let p = [
                a[0] + (m * c - h * s).round() as i64,
                a[1] + (m * s + h * c).round() as i64,
            ];
            [a, b, p]
        };
        let (dx, dy) = ((t[1][0] - t[0][0]) as f64, (t[1][1] - t[0][1]) as f64);
        let base = (dx * dx + dy * dy).sqrt();
        let height = area2(&t).abs() as f64 / base;
        if height > 0.0 && base / height >= 1e3 {
            g.push(t);
        }
    }
    g.case("slivers", order)
}

/// Triangles within a box of 1/16 to 2 pixels, half of them around pixel centres.
fn subpixel(seed: u64, size: (u32, u32), inside: bool, count: usize, order: DepthOrder) -> Case {
    let mut g = Gen::new(seed, size, inside);
    while g.triangles.len() < count {
        let centre = if g.rng.chance(0.5) {
            g.pixel_centre(0)
        } else {
            g.anywhere(0)
        };
        let size = g.rng.range(16, 512);
        let mut t = [[0; 2]; 3];
        for v in &mut t {
            *v = [
                centre[0] + g.rng.range(-size / 2, size / 2),
                centre[1] + g.rng.range(-size / 2, size / 2),
            ];
        }
        g.push(t);
    }
    g.case("sub-pixel triangles", order)
}

/// Vertices on pixel centres or on tile-border lattice points, in whole-pixel steps from an
/// anchor: edges (many horizontal, vertical or diagonal) run exactly through pixel centres
/// and along tile borders.
fn lattice(seed: u64, size: (u32, u32), inside: bool, count: usize, order: DepthOrder) -> Case {
    let mut g = Gen::new(seed, size, inside);
    while g.triangles.len() < count {
        let a = match g.rng.range(0, 2) {
            0 => g.pixel_centre(2),
            1 => g.tile_corner(),
            _ => {
                // On a tile border in one coordinate, a pixel centre in the other.
                let (c, t) = (g.pixel_centre(0), g.tile_corner());
                if g.rng.chance(0.5) {
                    [t[0], c[1]]
                } else {
                    [c[0], t[1]]
                }
            }
        };
        let step = |g: &mut Gen| g.rng.range(-24, 24) * SUB;
        let t = if g.rng.chance(0.4) {
            // A right triangle with axis-aligned legs.
            let (dx, dy) = (step(&mut g), step(&mut g));
            [a, [a[0] + dx, a[1]], [a[0], a[1] + dy]]
        } else if g.rng.chance(0.3) {
            // Snapped to a tile-border lattice point.
            let b = g.tile_corner();
            let c = [a[0] + step(&mut g), a[1] + step(&mut g)];
            [a, b, c]
        } else {
            let b = [a[0] + step(&mut g), a[1] + step(&mut g)];
            let c = [a[0] + step(&mut g), a[1] + step(&mut g)];
            [a, b, c]
        };
        g.push(t);
    }
    g.case("pixel centres and tile borders", order)
}

/// Triangles several times the image, every vertex within `|x|, |y| < reach · w` in clip
/// space, and (when `beyond` is given) some vertex past `beyond · w` (the guard band is 4).
/// Some vertices are on pixel centres. They always cross the viewport border.
fn large(
    seed: u64,
    size: (u32, u32),
    count: usize,
    reach: f64,
    beyond: Option<f64>,
    order: DepthOrder,
) -> Case {
    let mut g = Gen::new(seed, size, false);
    // x_fb = (x_ndc + 1) W / 2.
    let span = |size: i64, r: f64| {
        let lo = ((1.0 - r) * size as f64 / 2.0).ceil() as i64;
        let hi = ((1.0 + r) * size as f64 / 2.0).floor() as i64;
        (lo, hi)
    };
    let (xs, ys) = (span(g.w(), reach), span(g.h(), reach));
    let past = beyond.map(|b| (span(g.w(), b), span(g.h(), b)));
    while g.triangles.len() < count {
        let mut t = [[0; 2]; 3];
        for v in &mut t {
            *v = [g.rng.range(xs.0, xs.1), g.rng.range(ys.0, ys.1)];
            if g.rng.chance(0.3) {
                *v = [
                    SUB * v[0].div_euclid(SUB) + SUB / 2,
                    SUB * v[1].div_euclid(SUB) + SUB / 2,
                ];
            }
        }
        if let Some((bx, by)) = past {
            let out = |v: &[i64; 2]| v[0] < bx.0 || v[0] > bx.1 || v[1] < by.0 || v[1] > by.1;
            if !t.iter().any(out) {
                continue;
            }
        }
        // Large: at least 1/50 of the box's area (several times the image).
        if (area2(&t).abs() as f64) > 0.04 * ((xs.1 - xs.0) as f64 * (ys.1 - ys.0) as f64) {
            g.push(t);
        }
    }
    let name = match beyond {
        Some(b) => format!("large triangles ({b} w < some |x| or |y| < {reach} w)"),
        None => format!("large triangles (|x|, |y| < {reach} w)"),
    };
    g.case(&name, order)
}

const SIZES: [(u32, u32); 3] = [(96, 64), (200, 120), (257, 131)];

fn order(k: usize, seed: u64) -> DepthOrder {
    match k % 3 {
        0 => DepthOrder::LowerIdsNearer,
        1 => DepthOrder::LowerIdsFarther,
        _ => DepthOrder::Shuffled(seed ^ 0xD1CE),
    }
}

fn edge_family(inside: bool, seed: u64) -> Vec<Case> {
    let mut cases = Vec::new();
    for (k, &size) in SIZES.iter().enumerate() {
        let seed = seed + k as u64;
        cases.push(grid(seed, size, inside, [6, 5, 9][k], order(k, seed)));
        cases.push(grid(
            seed + 10,
            size,
            inside,
            [3, 11, 4][k],
            order(k + 1, seed),
        ));
        cases.push(fans(
            seed + 20,
            size,
            inside,
            [12, 25, 35][k],
            order(k + 2, seed),
        ));
    }
    cases
}

fn thin_family(inside: bool, seed: u64) -> Vec<Case> {
    let mut cases = Vec::new();
    for (k, &size) in SIZES.iter().enumerate() {
        let seed = seed + k as u64;
        cases.push(slivers(seed, size, inside, 250, order(k, seed)));
        let n = [600, 1500, 1200][k];
        cases.push(subpixel(seed + 10, size, inside, n, order(k + 1, seed)));
    }
    cases
}

fn lattice_family(inside: bool, seed: u64) -> Vec<Case> {
    let mut cases = Vec::new();
    for (k, &size) in SIZES.iter().enumerate() {
        let seed = seed + k as u64;
        cases.push(lattice(seed, size, inside, 600, order(k, seed)));
    }
    cases
}

#[test]
fn shared_edges_and_fans_match_the_graphics_pipeline() {
    check_cases(&edge_family(true, 100), None);
}

#[test]
fn slivers_and_subpixel_triangles_match_the_graphics_pipeline() {
    check_cases(&thin_family(true, 200), None);
}

#[test]
fn pixel_centre_and_tile_border_vertices_match_the_graphics_pipeline() {
    check_cases(&lattice_family(true, 300), None);
}

/// Triangles that cross the viewport border (up to far past it, inside the guard band of
/// 4 w, where the compute path does not clip and its vertices stay on the subpixel grid):
/// the compute path equals the f64 reference exactly, but lavapipe clips such triangles
/// against the viewport in floating point, so its clipped vertices leave the subpixel grid
/// and its edges move by a fraction of a subpixel. Pixel centres within that distance of
/// an edge (up to half a subpixel) may then differ; at most 1 pixel in 2000 covered.
#[test]
fn triangles_crossing_the_viewport_border_match_up_to_lavapipe_clipping() {
    let mut cases = edge_family(false, 500);
    cases.extend(thin_family(false, 600));
    cases.extend(lattice_family(false, 700));
    for (k, &size) in SIZES.iter().enumerate() {
        let seed = 800 + k as u64;
        cases.push(large(seed, size, 40, 3.9, None, order(k, seed)));
        cases.push(large(seed + 10, size, 40, 1.8, None, order(k + 1, seed)));
    }
    check_cases(
        &cases,
        Some(CrossingBound {
            share: 5e-4,
            subpixels: 1.0,
        }),
    );
}

/// Triangles with a vertex past the guard band (4 w < |x| or |y| < 12 w): the compute path
/// clips them in f32 (docs/RULES.md §2), so its clipped vertices leave the grid too; both
/// comparisons get the same bound.
#[test]
fn triangles_past_the_guard_band_match_up_to_clipping() {
    let mut cases = Vec::new();
    for (k, &size) in SIZES.iter().enumerate() {
        let seed = 900 + k as u64;
        cases.push(large(seed, size, 30, 12.0, Some(4.0), order(k, seed)));
    }
    let bound = CrossingBound {
        share: 5e-4,
        subpixels: 1.0,
    };
    check_cases_with(&cases, Some(bound), Some(bound));
}
