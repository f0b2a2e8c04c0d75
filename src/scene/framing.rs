//! Automatic framing: world-space bounds of a scene and a camera that shows all of it.
//!
//! - [`auto_camera`]: the bounding sphere fits the view (what scene files without a
//!   `[camera]` get).
//! - [`frame_camera`]: a camera on a chosen view direction ([`Framing`]: azimuth and
//!   elevation around the model, or a named [`View`]) whose image of the model's
//!   vertices has a bounding box centred in the image and filling [`Framing::fill`] of
//!   the image's width or height, whichever is reached first. This is what a mesh
//!   given on the command line gets.
//! - [`UpAxis`]: which model axis points up; the model is turned so that it becomes +Y.

use super::camera::clip_planes;
use super::types::{Camera, MeshInstance};
use glam::{Mat4, Vec3, Vec4};

/// Vertical field of view of [`auto_camera`], degrees.
pub const AUTO_FOV_Y_DEGREES: f32 = 40.0;
/// Direction from the target towards the eye of [`auto_camera`] (before normalizing):
/// in front (+Z), a little to the right and above.
pub const AUTO_VIEW_DIRECTION: Vec3 = Vec3::new(0.3, 0.35, 1.0);
/// Extra room around the bounding sphere (1.05 = 5 % margin).
const MARGIN: f32 = 1.05;

/// The eight corners of the axis-aligned box `lo ..= hi`.
pub fn box_corners(lo: Vec3, hi: Vec3) -> impl Iterator<Item = Vec3> {
    (0..8u32).map(move |k| {
        let pick = |bit: u32, a: f32, b: f32| if k & bit == 0 { a } else { b };
        Vec3::new(
            pick(1, lo.x, hi.x),
            pick(2, lo.y, hi.y),
            pick(4, lo.z, hi.z),
        )
    })
}

/// Axis-aligned world-space bounds `(min, max)` of every vertex of every instance, or
/// `None` when there are no vertices. Non-finite transformed positions are skipped.
pub fn world_bounds(instances: &[MeshInstance]) -> Option<(Vec3, Vec3)> {
    let mut bounds: Option<(Vec3, Vec3)> = None;
    for instance in instances {
        for &p in &instance.mesh.positions_object {
            let w = instance.object_to_world.transform_point3(p);
            if !w.is_finite() {
                continue;
            }
            bounds = Some(match bounds {
                None => (w, w),
                Some((lo, hi)) => (lo.min(w), hi.max(w)),
            });
        }
    }
    bounds
}

/// A camera looking at the centre of the bounds from [`AUTO_VIEW_DIRECTION`], with a
/// [`AUTO_FOV_Y_DEGREES`] vertical field of view, far enough away that the bounding
/// sphere fits both vertically and horizontally (for `aspect = width / height`), with
/// near and far planes bracketing the sphere. Degenerate bounds (a point) are treated as
/// a sphere of radius 1; a non-positive or non-finite aspect as 1.
pub fn auto_camera(scene_bounds_min: Vec3, scene_bounds_max: Vec3, aspect: f32) -> Camera {
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let centre = (scene_bounds_min + scene_bounds_max) * 0.5;
    let mut radius = (scene_bounds_max - scene_bounds_min).length() * 0.5;
    if !(radius.is_finite() && radius > 0.0) {
        radius = 1.0;
    }
    let half_y = (AUTO_FOV_Y_DEGREES * 0.5).to_radians();
    let half_x = (half_y.tan() * aspect).atan();
    // The sphere's tangent cone must fit in the narrower of the two half-angles.
    let distance = radius * MARGIN / half_y.min(half_x).sin();
    let eye = centre + AUTO_VIEW_DIRECTION.normalize() * distance;
    let (near, far) = clip_planes(distance - radius, distance + radius);
    Camera {
        eye_world: eye,
        target_world: centre,
        up_world: Vec3::Y,
        fov_y_degrees: AUTO_FOV_Y_DEGREES,
        near,
        far,
        ortho_height: None,
    }
}

/// Share of the image the projected box fills by default: 0.9 leaves a 5 % margin on
/// each side of the limiting dimension, so silhouettes never touch the border while the
/// model is as large as it can be (a bounding sphere wastes about half of the height
/// on elongated models).
pub const DEFAULT_FILL: f32 = 0.9;
/// Default azimuth of [`frame_camera`], degrees: the direction [`AUTO_VIEW_DIRECTION`]
/// (a little to the right of the front).
pub const DEFAULT_AZIMUTH_DEGREES: f32 = 16.699244;
/// Default elevation of [`frame_camera`], degrees (a little above).
pub const DEFAULT_ELEVATION_DEGREES: f32 = 18.531158;

/// A model axis that is to point up on the screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpAxis {
    PosX,
    NegX,
    PosY,
    NegY,
    PosZ,
    NegZ,
}

impl UpAxis {
    /// Parses `+x`, `-x`, `+y`, `-y`, `+z`, `-z` (also `x`, `y`, `z`).
    pub fn parse(text: &str) -> Result<UpAxis, String> {
        Ok(match text.trim().to_ascii_lowercase().as_str() {
            "+x" | "x" => UpAxis::PosX,
            "-x" => UpAxis::NegX,
            "+y" | "y" => UpAxis::PosY,
            "-y" => UpAxis::NegY,
            "+z" | "z" => UpAxis::PosZ,
            "-z" => UpAxis::NegZ,
            _ => return Err(format!("'{text}': expected +x, -x, +y, -y, +z or -z")),
        })
    }

    /// The exact rotation (a signed axis permutation, determinant +1) that turns this
    /// axis into +Y. `+z` keeps +X and sends −Y (a Z-up model's front) towards the
    /// default camera (+Z): `(x, y, z) → (x, z, −y)`.
    pub fn to_y_up(self) -> Mat4 {
        let m = |x: [f32; 3], y: [f32; 3], z: [f32; 3]| {
            Mat4::from_cols(
                Vec4::new(x[0], x[1], x[2], 0.0),
                Vec4::new(y[0], y[1], y[2], 0.0),
                Vec4::new(z[0], z[1], z[2], 0.0),
                Vec4::W,
            )
        };
        // Columns: the images of the model's x, y and z axes.
        match self {
            UpAxis::PosY => Mat4::IDENTITY,
            UpAxis::NegY => m([-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]),
            UpAxis::PosZ => m([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
            UpAxis::NegZ => m([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]),
            UpAxis::PosX => m([0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            UpAxis::NegX => m([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        }
    }
}

/// A named view direction (where the camera is, seen from the model).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    Front,
    Back,
    Left,
    Right,
    Top,
    Bottom,
    /// Isometric: azimuth 45°, elevation atan(1/√2) ≈ 35.26°.
    Iso,
}

impl View {
    /// Parses `front`, `back`, `left`, `right`, `top`, `bottom`, `iso`.
    pub fn parse(text: &str) -> Result<View, String> {
        Ok(match text.trim().to_ascii_lowercase().as_str() {
            "front" => View::Front,
            "back" => View::Back,
            "left" => View::Left,
            "right" => View::Right,
            "top" => View::Top,
            "bottom" => View::Bottom,
            "iso" => View::Iso,
            _ => {
                return Err(format!(
                    "'{text}': expected front, back, left, right, top, bottom or iso"
                ))
            }
        })
    }

    /// `(azimuth, elevation)` in degrees: azimuth 0 looks at the model's front (camera
    /// on +Z), 90 from its right (+X); elevation 90 from above (+Y).
    pub fn angles(self) -> (f32, f32) {
        match self {
            View::Front => (0.0, 0.0),
            View::Back => (180.0, 0.0),
            View::Left => (-90.0, 0.0),
            View::Right => (90.0, 0.0),
            View::Top => (0.0, 90.0),
            View::Bottom => (0.0, -90.0),
            View::Iso => (45.0, 35.264_39),
        }
    }
}

/// How [`frame_camera`] places the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// Share of the image (width or height, whichever is reached first) that the
    /// model's projected bounding box fills, in (0, 1].
    pub fill: f32,
    /// Degrees around +Y from the front (+Z) towards the right (+X).
    pub azimuth_degrees: f32,
    /// Degrees above the horizontal plane, in [−90, 90].
    pub elevation_degrees: f32,
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    /// An orthographic camera whose view-volume height makes the box fill `fill`.
    pub ortho: bool,
}

impl Default for Framing {
    fn default() -> Self {
        Framing {
            fill: DEFAULT_FILL,
            azimuth_degrees: DEFAULT_AZIMUTH_DEGREES,
            elevation_degrees: DEFAULT_ELEVATION_DEGREES,
            fov_y_degrees: AUTO_FOV_Y_DEGREES,
            ortho: false,
        }
    }
}

impl Framing {
    /// The framing of the command-line flags: a named view's angles, each replaced by
    /// `azimuth` / `elevation` when given; defaults for what is not given.
    pub fn from_flags(
        fill: Option<f32>,
        view: Option<View>,
        azimuth: Option<f32>,
        elevation: Option<f32>,
        fov_y_degrees: Option<f32>,
    ) -> Framing {
        let d = Framing::default();
        let (az, el) = view
            .map(View::angles)
            .unwrap_or((d.azimuth_degrees, d.elevation_degrees));
        Framing {
            fill: fill.unwrap_or(d.fill),
            azimuth_degrees: azimuth.unwrap_or(az),
            elevation_degrees: elevation.unwrap_or(el),
            fov_y_degrees: fov_y_degrees.unwrap_or(d.fov_y_degrees),
            ortho: d.ortho,
        }
    }
}

/// Azimuth in degrees of view `i` of an `n`-view turntable starting at `start_degrees`
/// (`tileshade render --turntable`): the `--azimuth` that renders the same view alone.
pub fn turntable_azimuth(start_degrees: f32, i: u32, n: u32) -> f32 {
    start_degrees + 360.0 * i as f32 / n.max(1) as f32
}

/// Unit direction from the model towards the eye, and the screen's up vector.
fn view_basis(azimuth_degrees: f32, elevation_degrees: f32) -> (Vec3, Vec3) {
    let (az, el) = (
        azimuth_degrees.to_radians(),
        elevation_degrees.clamp(-90.0, 90.0).to_radians(),
    );
    let to_eye = Vec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos());
    let up = if el.cos() > 1e-4 {
        Vec3::Y
    } else {
        // Straight above (below): the model's back (front) is at the top of the image.
        Vec3::new(-az.sin(), 0.0, -az.cos()) * el.sin().signum()
    };
    (to_eye.normalize(), up)
}

/// Coordinates of the points in the camera's frame around `centre`: `(u, v, w)` along
/// right, up and towards the eye.
fn frame_coordinates(
    points: &[Vec3],
    centre: Vec3,
    right: Vec3,
    up: Vec3,
    to_eye: Vec3,
) -> Vec<Vec3> {
    points
        .iter()
        .map(|&p| {
            let q = p - centre;
            Vec3::new(q.dot(right), q.dot(up), q.dot(to_eye))
        })
        .collect()
}

/// `[xmin, xmax, ymin, ymax]` in NDC of the points for an eye at distance `d` and a
/// target shifted by `(a, b)` in the image plane; `t = (tan half-x, tan half-y)`.
fn projected_box(uvw: &[Vec3], d: f32, a: f32, b: f32, t: (f32, f32)) -> [f32; 4] {
    let mut r = [f32::MAX, f32::MIN, f32::MAX, f32::MIN];
    for p in uvw {
        let depth = d - p.z;
        let x = (p.x - a) / (depth * t.0);
        let y = (p.y - b) / (depth * t.1);
        r = [r[0].min(x), r[1].max(x), r[2].min(y), r[3].max(y)];
    }
    r
}

/// The camera of [`Framing`] for the world-space vertices of `instances` and an image
/// of `aspect = width / height`; `None` without finite vertices. The distance is found
/// by bisection and the target is shifted in the image plane until the projected box
/// is centred, so the box fills `fill` of the limiting dimension to about 1e-4.
pub fn frame_camera(instances: &[MeshInstance], aspect: f32, framing: &Framing) -> Option<Camera> {
    let points: Vec<Vec3> = instances
        .iter()
        .flat_map(|i| {
            i.mesh
                .positions_object
                .iter()
                .map(|&p| i.object_to_world.transform_point3(p))
        })
        .filter(|p| p.is_finite())
        .collect();
    let (lo, hi) = world_bounds(instances)?;
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let fill = if framing.fill > 0.0 && framing.fill <= 1.0 {
        framing.fill
    } else {
        DEFAULT_FILL
    };
    let fov = framing.fov_y_degrees;
    let centre = (lo + hi) * 0.5;
    let mut radius = (hi - lo).length() * 0.5;
    if !(radius.is_finite() && radius > 0.0) {
        // A single point: fall back on the bounding-sphere camera.
        return Some(auto_camera(lo, hi, aspect));
    }
    let (to_eye, up_hint) = view_basis(framing.azimuth_degrees, framing.elevation_degrees);
    let forward = -to_eye;
    let right = forward.cross(up_hint).normalize();
    let up = right.cross(forward);
    let uvw = frame_coordinates(&points, centre, right, up, to_eye);
    if framing.ortho {
        return Some(ortho_camera(
            &uvw,
            (centre, right, up, to_eye),
            up_hint,
            radius,
            (aspect, fill),
            fov,
        ));
    }
    let t_y = (fov * 0.5).to_radians().tan();
    let t = (t_y * aspect, t_y);
    let w_max = uvw.iter().map(|p| p.z).fold(f32::MIN, f32::max);
    radius = radius.max(1e-30);
    // For an eye distance, the centring shift and the resulting half-extent.
    let centred = |d: f32| {
        let (mut a, mut b) = (0.0f32, 0.0f32);
        let mut bx = projected_box(&uvw, d, a, b, t);
        for _ in 0..12 {
            let (cx, cy) = ((bx[0] + bx[1]) * 0.5, (bx[2] + bx[3]) * 0.5);
            if cx.abs() < 1e-6 && cy.abs() < 1e-6 {
                break;
            }
            a += cx * d * t.0;
            b += cy * d * t.1;
            bx = projected_box(&uvw, d, a, b, t);
        }
        let extent = ((bx[1] - bx[0]) * 0.5).max((bx[3] - bx[2]) * 0.5);
        (a, b, extent)
    };
    // Bisection on the eye distance: nearest keeps every vertex in front of the eye.
    let mut near_d = w_max + radius * 1e-3;
    let mut far_d = w_max + radius;
    while centred(far_d).2 > fill && far_d < w_max + radius * 1e6 {
        near_d = far_d;
        far_d = w_max + (far_d - w_max) * 2.0;
    }
    if centred(near_d).2 <= fill {
        far_d = near_d;
    }
    for _ in 0..40 {
        let mid = 0.5 * (near_d + far_d);
        if centred(mid).2 > fill {
            near_d = mid;
        } else {
            far_d = mid;
        }
    }
    let d = far_d;
    let (a, b, _) = centred(d);
    let target = centre + right * a + up * b;
    let eye = target + to_eye * d;
    let (min_depth, max_depth) = uvw.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| {
        (lo.min(d - p.z), hi.max(d - p.z))
    });
    let (near, far) = clip_planes(min_depth, max_depth + radius * 1e-3);
    Some(Camera {
        eye_world: eye,
        target_world: target,
        up_world: up_hint,
        fov_y_degrees: fov,
        near,
        far,
        ortho_height: None,
    })
}

/// The orthographic camera of [`frame_camera`]: the target at the centre of the points'
/// box in the image plane, the view-volume height `2 max(h_y, h_x / aspect) / fill` for
/// the box's half-extents `h_x`, `h_y` (so it fills `fill` of the limiting dimension
/// exactly), the eye `radius` in front of the nearest point.
fn ortho_camera(
    uvw: &[Vec3],
    (centre, right, up, to_eye): (Vec3, Vec3, Vec3, Vec3),
    up_hint: Vec3,
    radius: f32,
    (aspect, fill): (f32, f32),
    fov_y_degrees: f32,
) -> Camera {
    let [u0, u1, v0, v1, w_max] = uvw.iter().fold(
        [f32::MAX, f32::MIN, f32::MAX, f32::MIN, f32::MIN],
        |[a, b, c, d, e], p| [a.min(p.x), b.max(p.x), c.min(p.y), d.max(p.y), e.max(p.z)],
    );
    let (half_x, half_y) = (0.5 * (u1 - u0), 0.5 * (v1 - v0));
    let mut height = 2.0 * half_y.max(half_x / aspect) / fill;
    if !(height.is_finite() && height > 0.0) {
        height = 2.0 * radius;
    }
    let d = w_max + radius;
    let target = centre + right * (0.5 * (u0 + u1)) + up * (0.5 * (v0 + v1));
    let eye = target + to_eye * d;
    let (min_depth, max_depth) = uvw.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| {
        (lo.min(d - p.z), hi.max(d - p.z))
    });
    let (near, far) = clip_planes(min_depth, max_depth + radius * 1e-3);
    Camera {
        eye_world: eye,
        target_world: target,
        up_world: up_hint,
        fov_y_degrees,
        near,
        far,
        ortho_height: Some(height),
    }
}

/// The orthographic height that shows the plane through `camera.target_world` (normal to
/// the view) as the perspective camera does: `2 |target − eye| tan(fov/2)`.
pub fn matching_ortho_height(camera: &Camera) -> f32 {
    2.0 * (camera.target_world - camera.eye_world).length()
        * (camera.fov_y_degrees.to_radians() * 0.5).tan()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::uv_sphere;
    use crate::scene::ShadingModel;
    use glam::{Mat4, Vec4Swizzles};

    #[test]
    fn bounds_follow_the_transform() {
        let sphere = uv_sphere(1.0, 16, 8);
        let instances = vec![
            MeshInstance {
                mesh: sphere.clone(),
                object_to_world: Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0)),
                shading: ShadingModel::Phong,
            },
            MeshInstance {
                mesh: sphere,
                object_to_world: Mat4::from_scale(Vec3::splat(2.0)),
                shading: ShadingModel::Flat,
            },
        ];
        let (lo, hi) = world_bounds(&instances).expect("bounds");
        assert!((lo - Vec3::new(-2.0, -2.0, -2.0)).length() < 1e-5, "{lo}");
        assert!((hi - Vec3::new(11.0, 2.0, 2.0)).length() < 1e-5, "{hi}");
        assert_eq!(world_bounds(&[]), None);
    }

    /// Every corner of the bounds projects inside the image, with near/far around it.
    fn assert_frames(lo: Vec3, hi: Vec3, aspect: f32) {
        let camera = auto_camera(lo, hi, aspect);
        assert!(camera.near > 0.0 && camera.far > camera.near);
        let to_clip = camera.world_rel_to_clip(aspect);
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            );
            let clip = to_clip * (corner - camera.eye_world).extend(1.0);
            let ndc = clip.xyz() / clip.w;
            assert!(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0, "{corner} → {ndc}");
            assert!(ndc.z > 0.0 && ndc.z < 1.0, "{corner} depth {}", ndc.z);
        }
    }

    #[test]
    fn auto_camera_frames_the_bounds() {
        let (lo, hi) = (Vec3::new(-1.0, -0.5, -3.0), Vec3::new(4.0, 2.0, 1.0));
        for aspect in [0.5, 1.0, 16.0 / 9.0, 3.0] {
            assert_frames(lo, hi, aspect);
        }
        let camera = auto_camera(lo, hi, 1.0);
        assert_eq!(camera.target_world, Vec3::new(1.5, 0.75, -1.0));
        assert_eq!(camera.fov_y_degrees, 40.0);
        let dir = (camera.eye_world - camera.target_world).normalize();
        assert!((dir - AUTO_VIEW_DIRECTION.normalize()).length() < 1e-5);
    }

    #[test]
    fn auto_camera_survives_degenerate_bounds() {
        let camera = auto_camera(Vec3::ONE, Vec3::ONE, 0.0);
        assert!(camera.eye_world.is_finite());
        assert!(camera.near > 0.0 && camera.far > camera.near);
        assert_frames(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0), 2.0);
    }
}
