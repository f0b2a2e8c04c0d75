//! Whole-pipeline tests of the reference renderer against hand-derived values.
//!
//! The camera sits at `EYE` looking down −Z with a 90° vertical field of view, and every
//! mesh is placed with a translation by `EYE`, so object coordinates are camera-relative
//! world coordinates. The ray through the centre of pixel `(px, py)` then has the
//! direction `(ndc_x · aspect, −ndc_y, −1)`.

use super::*;
use crate::scene::{
    Camera, DepthCue, Interpolation, Light, LightKind, Material, Mesh, MeshInstance,
};
use glam::{Mat4, Vec3};

const EYE: Vec3 = Vec3::new(1.0, 2.0, 3.0);

fn camera() -> Camera {
    Camera {
        eye_world: EYE,
        target_world: EYE + Vec3::NEG_Z,
        up_world: Vec3::Y,
        fov_y_degrees: 90.0,
        near: 0.5,
        far: 100.0,
        ortho_height: None,
    }
}

fn material(ambient: Vec3, diffuse: Vec3, specular: Vec3, shininess: f32) -> Material {
    Material {
        name: "test".into(),
        ambient,
        diffuse,
        specular,
        shininess,
        maps: Default::default(),
    }
}

fn mesh(
    positions: &[[f32; 3]],
    normals: &[[f32; 3]],
    triangles: &[[u32; 3]],
    material: u32,
) -> Mesh {
    Mesh {
        name: "test".into(),
        positions_object: positions.iter().map(|&p| Vec3::from(p)).collect(),
        normals_object: normals.iter().map(|&n| Vec3::from(n)).collect(),
        triangles: triangles.to_vec(),
        material,
        colors_object: None,
        polygons: None,
        uvs_object: None,
    }
}

fn instance(mesh: Mesh, shading: ShadingModel) -> MeshInstance {
    MeshInstance {
        mesh,
        object_to_world: Mat4::from_translation(EYE),
        shading,
    }
}

/// The rectangle `[x0, x1] × [y0, y1]` at camera-relative `z`, facing the camera
/// (counter-clockwise seen from it), normals +Z.
fn rect(x0: f32, y0: f32, x1: f32, y1: f32, z: f32, material: u32) -> Mesh {
    mesh(
        &[[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]],
        &[[0.0, 0.0, 1.0]; 4],
        &[[0, 1, 2], [0, 2, 3]],
        material,
    )
}

fn scene(instances: Vec<MeshInstance>, materials: Vec<Material>, lights: Vec<Light>) -> Scene {
    Scene {
        instances,
        materials,
        lights,
        ambient: Vec3::ZERO,
        camera: camera(),
        depth_cue: None,
        background: Vec3::new(0.2, 0.4, 0.6),
        cull_back_faces: false,
        interpolation: Interpolation::Perspective,
    }
}

fn all_outputs(width: u32, height: u32) -> RenderOptions {
    RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        count_coverage: true,
        ..RenderOptions::new(width, height)
    }
}

fn point_light_at_eye(attenuation: [f32; 3]) -> Light {
    Light {
        kind: LightKind::Point {
            position_world: EYE,
        },
        intensity: Vec3::ONE,
        attenuation,
    }
}

/// Camera-relative direction of the ray through the centre of pixel `(px, py)`.
fn ray(px: u32, py: u32, width: u32, height: u32) -> DVec3 {
    let ndc = interpolation::pixel_ndc(px, py, width, height);
    let aspect = f64::from(width) / f64::from(height);
    DVec3::new(ndc.x * aspect, -ndc.y, -1.0)
}

/// Where the pixel ray meets the plane through `p0` with normal `n`.
fn ray_hit(px: u32, py: u32, (width, height): (u32, u32), p0: DVec3, n: DVec3) -> DVec3 {
    let d = ray(px, py, width, height);
    d * (n.dot(p0) / n.dot(d))
}

fn linear(frame: &Frame, px: u32, py: u32) -> DVec3 {
    let i = (py * frame.width + px) as usize;
    let c = frame.linear_rgb.as_ref().expect("linear output")[i];
    DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2]))
}

fn visible(frame: &Frame, px: u32, py: u32) -> u32 {
    frame.visibility.as_ref().expect("visibility output")[(py * frame.width + px) as usize]
}

fn hits(frame: &Frame, px: u32, py: u32) -> [u32; 2] {
    frame.coverage.as_ref().expect("coverage output")[(py * frame.width + px) as usize]
}

fn pixels(width: u32, height: u32) -> impl Iterator<Item = (u32, u32)> {
    (0..height).flat_map(move |py| (0..width).map(move |px| (px, py)))
}

/// Asserts the 8-bit value is the quantization of `want` (within rounding of its f32).
fn assert_rgb8_near(frame: &Frame, px: u32, py: u32, want: DVec3) {
    let got = frame.rgb8(px, py);
    for (g, w) in got.iter().zip(want.to_array()) {
        assert!(
            (f64::from(*g) - 255.0 * w).abs() <= 0.5 + 1e-3,
            "pixel ({px}, {py}): {got:?} vs {want}"
        );
    }
}

fn white() -> Material {
    material(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0)
}

#[test]
fn size_must_be_at_least_one() {
    let s = scene(vec![], vec![white()], vec![]);
    for (w, h) in [(0, 4), (4, 0)] {
        let err = render(&s, &RenderOptions::new(w, h)).expect_err("invalid size");
        assert!(err.to_string().contains("--size"), "{err}");
    }
    let frame = render(&s, &RenderOptions::new(1, 1)).expect("renders");
    assert_eq!(frame.rgba8, vec![51, 102, 153, 255]); // background 0.2, 0.4, 0.6
    assert!(frame.linear_rgb.is_none() && frame.visibility.is_none() && frame.coverage.is_none());
}

#[test]
fn broken_meshes_are_errors_not_panics() {
    let mut bad_material = rect(-1.0, -1.0, 1.0, 1.0, -2.0, 0);
    bad_material.material = 3;
    let mut bad_index = rect(-1.0, -1.0, 1.0, 1.0, -2.0, 0);
    bad_index.triangles.push([0, 1, 4]);
    let mut bad_normals = rect(-1.0, -1.0, 1.0, 1.0, -2.0, 0);
    bad_normals.normals_object.pop();
    for m in [bad_material, bad_index, bad_normals] {
        let s = scene(vec![instance(m, ShadingModel::Flat)], vec![white()], vec![]);
        assert!(matches!(
            render(&s, &RenderOptions::new(4, 4)),
            Err(Error::Invalid(_))
        ));
    }
}

#[test]
fn screen_filling_quads_cover_every_pixel_once() {
    // half = 10 at z = −2 stays in the guard band; half = 1e5 needs guard-band clipping.
    for half in [10.0, 1e5] {
        let quad = rect(-half, -half, half, half, -2.0, 0);
        let s = scene(
            vec![instance(quad, ShadingModel::Flat)],
            vec![white()],
            vec![],
        );
        let frame = render(&s, &all_outputs(37, 23)).expect("renders");
        for (px, py) in pixels(37, 23) {
            assert_eq!(
                hits(&frame, px, py),
                [1, 0],
                "half {half}, pixel ({px}, {py})"
            );
            assert!(visible(&frame, px, py) < 2);
        }
    }
}

#[test]
fn back_faces_count_as_back_and_are_culled_on_request() {
    let mut quad = rect(-10.0, -10.0, 10.0, 10.0, -2.0, 0);
    for t in &mut quad.triangles {
        t.swap(1, 2);
    }
    let mut s = scene(
        vec![instance(quad, ShadingModel::Flat)],
        vec![white()],
        vec![],
    );
    let frame = render(&s, &all_outputs(8, 8)).expect("renders");
    assert!(pixels(8, 8).all(|(x, y)| hits(&frame, x, y) == [0, 1] && visible(&frame, x, y) < 2));
    s.cull_back_faces = true;
    let frame = render(&s, &all_outputs(8, 8)).expect("renders");
    assert!(pixels(8, 8)
        .all(|(x, y)| hits(&frame, x, y) == [0, 0] && visible(&frame, x, y) == NO_TRIANGLE));
    assert!(pixels(8, 8).all(|(x, y)| frame.rgb8(x, y) == [51, 102, 153]));
}

#[test]
fn ambient_only_is_the_product_of_ambient_terms() {
    let m = material(Vec3::new(0.8, 0.4, 0.8), Vec3::ONE, Vec3::ONE, 4.0);
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let quad = rect(-10.0, -10.0, 10.0, 10.0, -2.0, 0);
        let mut s = scene(vec![instance(quad, shading)], vec![m.clone()], vec![]);
        s.ambient = Vec3::new(0.5, 1.0, 0.25);
        let frame = render(&s, &all_outputs(16, 12)).expect("renders");
        for (px, py) in pixels(16, 12) {
            // (0.4, 0.4, 0.2) → floor(102 + 0.5), floor(102 + 0.5), floor(51 + 0.5).
            assert_eq!(frame.rgb8(px, py), [102, 102, 51]);
            assert!((linear(&frame, px, py) - DVec3::new(0.4, 0.4, 0.2)).length() < 1e-6);
        }
    }
}

#[test]
fn diffuse_only_under_a_head_on_directional_light() {
    let m = material(Vec3::ZERO, Vec3::new(0.8, 0.4, 0.2), Vec3::ZERO, 4.0);
    let light = Light {
        kind: LightKind::Directional {
            direction_world: Vec3::new(0.0, 0.0, -5.0),
        },
        intensity: Vec3::ONE,
        attenuation: [1.0, 0.0, 0.0],
    };
    for shading in [
        ShadingModel::Flat,
        ShadingModel::Gouraud,
        ShadingModel::Phong,
    ] {
        let quad = rect(-10.0, -10.0, 10.0, 10.0, -2.0, 0);
        let s = scene(vec![instance(quad, shading)], vec![m.clone()], vec![light]);
        let frame = render(&s, &all_outputs(16, 12)).expect("renders");
        // N·L = 1: I = k_d → floor(204 + 0.5), floor(102 + 0.5), floor(51 + 0.5).
        assert!(pixels(16, 12).all(|(x, y)| frame.rgb8(x, y) == [204, 102, 51]));
    }
}

/// Phong-shaded quad at z = −2 under a light at the eye: `P` is the ray hit, `N = +Z`,
/// `L = V = −P/|P|` and `N·L = 2/|P|`.
fn phong_quad_with_light_at_eye(m: Material, attenuation: [f32; 3]) -> (Frame, (u32, u32)) {
    let size = (24, 16);
    let quad = rect(-10.0, -10.0, 10.0, 10.0, -2.0, 0);
    let s = scene(
        vec![instance(quad, ShadingModel::Phong)],
        vec![m],
        vec![point_light_at_eye(attenuation)],
    );
    (
        render(&s, &all_outputs(size.0, size.1)).expect("renders"),
        size,
    )
}

#[test]
fn diffuse_only_point_light_per_pixel() {
    let (frame, size) = phong_quad_with_light_at_eye(white(), [1.0, 0.0, 0.0]);
    for (px, py) in pixels(size.0, size.1) {
        let p = ray_hit(px, py, size, DVec3::new(0.0, 0.0, -2.0), DVec3::Z);
        let want = DVec3::splat(2.0 / p.length());
        assert!(
            (linear(&frame, px, py) - want).length() < 1e-5,
            "({px}, {py})"
        );
        assert_rgb8_near(&frame, px, py, want);
    }
}

#[test]
fn specular_only_point_light_per_pixel() {
    // R·V = 2 (N·L)(N·V) − L·V = 2 NL² − 1 since L = V.
    let m = material(Vec3::ZERO, Vec3::ZERO, Vec3::new(1.0, 0.5, 0.25), 10.0);
    let (frame, size) = phong_quad_with_light_at_eye(m, [1.0, 0.0, 0.0]);
    for (px, py) in pixels(size.0, size.1) {
        let p = ray_hit(px, py, size, DVec3::new(0.0, 0.0, -2.0), DVec3::Z);
        let nl = 2.0 / p.length();
        let spec = (2.0 * nl * nl - 1.0).max(0.0).powi(10);
        let want = DVec3::new(1.0, 0.5, 0.25) * spec;
        assert!(
            (linear(&frame, px, py) - want).length() < 1e-5,
            "({px}, {py})"
        );
        assert_rgb8_near(&frame, px, py, want);
    }
}

#[test]
fn attenuation_per_pixel() {
    // f_att = min(1, 1/d²) with d = |P| ≥ 2: I = (2/d) / d².
    let (frame, size) = phong_quad_with_light_at_eye(white(), [0.0, 0.0, 1.0]);
    for (px, py) in pixels(size.0, size.1) {
        let d = ray_hit(px, py, size, DVec3::new(0.0, 0.0, -2.0), DVec3::Z).length();
        let want = DVec3::splat(2.0 / (d * d * d));
        assert!(
            (linear(&frame, px, py) - want).length() < 1e-5,
            "({px}, {py})"
        );
    }
    // 1/(c1) = 1/0.25 = 4 is capped at 1: same as no attenuation.
    let (capped, _) = phong_quad_with_light_at_eye(white(), [0.25, 0.0, 0.0]);
    let (plain, _) = phong_quad_with_light_at_eye(white(), [1.0, 0.0, 0.0]);
    assert_eq!(capped, plain);
}

#[test]
fn flat_lights_the_centroid_with_the_face_normal() {
    // Triangle 0 of the quad has its vertex order reversed: its geometric normal points
    // away from the camera, but the vertex normals (+Z) flip it back.
    let mut quad = rect(-1.5, -1.0, 1.5, 1.0, -2.0, 0);
    quad.triangles[0].swap(1, 2);
    let corners: Vec<DVec3> = quad.positions_object.iter().map(|p| p.as_dvec3()).collect();
    let s = scene(
        vec![instance(quad.clone(), ShadingModel::Flat)],
        vec![white()],
        vec![point_light_at_eye([1.0, 0.0, 0.0])],
    );
    let frame = render(&s, &all_outputs(20, 20)).expect("renders");
    let centroid = |t: usize| {
        quad.triangles[t]
            .iter()
            .map(|&i| corners[i as usize])
            .sum::<DVec3>()
            / 3.0
    };
    let mut seen = [0; 2];
    for (px, py) in pixels(20, 20) {
        let id = visible(&frame, px, py);
        if id == NO_TRIANGLE {
            continue;
        }
        seen[id as usize] += 1;
        let want = DVec3::splat(2.0 / centroid(id as usize).length());
        assert!(
            (linear(&frame, px, py) - want).length() < 1e-6,
            "({px}, {py})"
        );
    }
    assert!(seen[0] > 20 && seen[1] > 20, "{seen:?}");

    // Normals pointing away from the camera turn the face normal away: unlit.
    let mut away = quad;
    away.normals_object = vec![Vec3::NEG_Z; 4];
    let s = scene(
        vec![instance(away, ShadingModel::Flat)],
        vec![white()],
        vec![point_light_at_eye([1.0, 0.0, 0.0])],
    );
    let frame = render(&s, &all_outputs(20, 20)).expect("renders");
    assert_eq!(frame.rgb8(10, 10), [0, 0, 0]);
}

#[test]
fn gouraud_interpolates_vertex_colours_with_true_barycentrics() {
    // Triangle (−1.5,−1), (1.5,−1), (1.5,1) at z = −2; vertex colours 2/|P_i|.
    let quad = rect(-1.5, -1.0, 1.5, 1.0, -2.0, 0);
    let p: Vec<DVec3> = quad.positions_object.iter().map(|p| p.as_dvec3()).collect();
    let s = scene(
        vec![instance(quad, ShadingModel::Gouraud)],
        vec![white()],
        vec![point_light_at_eye([1.0, 0.0, 0.0])],
    );
    let size = (20, 20);
    let frame = render(&s, &all_outputs(size.0, size.1)).expect("renders");
    let mut checked = 0;
    for (px, py) in pixels(size.0, size.1) {
        if visible(&frame, px, py) != 0 {
            continue;
        }
        let q = ray_hit(px, py, size, p[0], DVec3::Z);
        // Barycentrics of q in the right triangle (p0, p1, p2) of the rectangle.
        let b2 = (q.y - p[0].y) / (p[2].y - p[0].y);
        let b0 = (p[1].x - q.x) / (p[1].x - p[0].x);
        let b1 = 1.0 - b0 - b2;
        let want = b0 * 2.0 / p[0].length() + b1 * 2.0 / p[1].length() + b2 * 2.0 / p[2].length();
        assert!(
            (linear(&frame, px, py) - DVec3::splat(want)).length() < 1e-5,
            "({px}, {py})"
        );
        checked += 1;
    }
    assert!(checked > 20);
}

#[test]
fn depth_cue_is_linear_between_the_planes() {
    let cue = DepthCue {
        front: 2.0,
        back: 6.0,
        scale_front: 1.0,
        scale_back: 0.2,
        color: Vec3::new(0.0, 0.0, 1.0),
    };
    let colour_at = |d: f32| {
        // A quad filling the middle of the image at view depth d (the background shows
        // around it).
        let quad = rect(-0.5 * d, -0.5 * d, 0.5 * d, 0.5 * d, -d, 0);
        let m = material(Vec3::new(0.8, 0.4, 0.2), Vec3::ZERO, Vec3::ZERO, 1.0);
        let mut s = scene(vec![instance(quad, ShadingModel::Phong)], vec![m], vec![]);
        s.ambient = Vec3::ONE;
        s.depth_cue = Some(cue);
        let frame = render(&s, &all_outputs(16, 16)).expect("renders");
        // Background is not depth-cued.
        assert_eq!(frame.rgb8(0, 0), [51, 102, 153]);
        assert_eq!(visible(&frame, 0, 0), NO_TRIANGLE);
        linear(&frame, 8, 8)
    };
    let i = DVec3::new(0.8, 0.4, 0.2);
    let i_dc = DVec3::new(0.0, 0.0, 1.0);
    for (d, s_o) in [
        (1.0, 1.0),
        (2.0, 1.0),
        (3.0, 0.8),
        (4.0, 0.6),
        (5.0, 0.4),
        (6.0, 0.2),
        (9.0, 0.2),
    ] {
        let want = s_o * i + (1.0 - s_o) * i_dc;
        assert!(
            (colour_at(d) - want).length() < 1e-6,
            "d = {d}: {} vs {want}",
            colour_at(d)
        );
    }
    let (c3, c4, c5) = (colour_at(3.0), colour_at(4.0), colour_at(5.0));
    assert!(((c4 - c3) - (c5 - c4)).length() < 1e-6);
}

/// A triangle on a plane tilted away from the camera (depth 2 at the bottom, 8 at the top).
fn tilted_triangle() -> [DVec3; 3] {
    [
        DVec3::new(-3.0, -1.0, -2.0),
        DVec3::new(3.0, -1.0, -2.0),
        DVec3::new(0.0, 2.0, -8.0),
    ]
}

#[test]
fn perspective_correct_weights_find_the_ray_plane_intersection() {
    let p = tilted_triangle();
    let m = mesh(
        &p.map(|v| v.as_vec3().to_array()),
        &[[0.0, 0.0, 1.0]; 3],
        &[[0, 1, 2]],
        0,
    );
    let size = (32, 24);
    let view = View::new(&camera(), size.0, size.1);
    let v = geometry::transform_vertices(&instance(m, ShadingModel::Phong), &view);
    let clip = [v[0].clip, v[1].clip, v[2].clip];
    let normal = (p[1] - p[0]).cross(p[2] - p[0]);
    let (mut inside, mut max_affine_error) = (0, 0.0f64);
    for (px, py) in pixels(size.0, size.1) {
        let ndc = interpolation::pixel_ndc(px, py, size.0, size.1);
        let b = interpolation::barycentrics(&clip, ndc, Interpolation::Perspective);
        if b.min_element() < 0.02 {
            continue;
        }
        inside += 1;
        let q = ray_hit(px, py, size, p[0], normal);
        let interpolated = b.x * p[0] + b.y * p[1] + b.z * p[2];
        assert!(
            (interpolated - q).length() < 1e-5 * q.length(),
            "({px}, {py})"
        );
        let view_depth = b.dot(DVec3::new(
            v[0].view_depth,
            v[1].view_depth,
            v[2].view_depth,
        ));
        assert!((view_depth + q.z).abs() < 1e-5 * q.length());

        let a = interpolation::barycentrics(&clip, ndc, Interpolation::Affine);
        let affine = a.x * p[0] + a.y * p[1] + a.z * p[2];
        max_affine_error = max_affine_error.max((affine - q).length());
    }
    assert!(inside > 50, "{inside}");
    // Affine weights are screen-space ones: they miss the 3D point by a lot.
    assert!(max_affine_error > 0.2, "{max_affine_error}");
}

#[test]
fn affine_interpolation_changes_the_image() {
    let p = tilted_triangle();
    let m = mesh(
        &p.map(|v| v.as_vec3().to_array()),
        &[[0.0, 0.0, 1.0]; 3],
        &[[0, 1, 2]],
        0,
    );
    let mut s = scene(
        vec![instance(m, ShadingModel::Phong)],
        vec![white()],
        vec![point_light_at_eye([1.0, 0.0, 0.0])],
    );
    let perspective = render(&s, &all_outputs(32, 24)).expect("renders");
    s.interpolation = Interpolation::Affine;
    let affine = render(&s, &all_outputs(32, 24)).expect("renders");
    assert_eq!(perspective.visibility, affine.visibility);
    assert_eq!(perspective.coverage, affine.coverage);
    assert_ne!(perspective.rgba8, affine.rgba8);
}

#[test]
fn coplanar_overlap_goes_to_the_lower_id() {
    let red = material(Vec3::X, Vec3::ZERO, Vec3::ZERO, 1.0);
    let green = material(Vec3::Y, Vec3::ZERO, Vec3::ZERO, 1.0);
    let left = || instance(rect(-3.0, -3.0, 0.5, 3.0, -2.0, 0), ShadingModel::Flat);
    let right = |z| instance(rect(-0.5, -3.0, 3.0, 3.0, z, 1), ShadingModel::Flat);
    let size = (32, 16);
    let render_with = |instances| {
        let mut s = scene(instances, vec![red.clone(), green.clone()], vec![]);
        s.ambient = Vec3::ONE;
        render(&s, &all_outputs(size.0, size.1)).expect("renders")
    };
    // Aspect 2: x at z = −2 maps to x_fb = (x/4 + 1) · 16, so the overlap x ∈ [−0.5, 0.5]
    // is the pixel centres in [14, 18].
    let overlap = [(14, 8), (16, 3), (17, 12)];

    let frame = render_with(vec![left(), right(-2.0)]);
    for (px, py) in overlap {
        assert_eq!(hits(&frame, px, py), [2, 0]);
        assert!(visible(&frame, px, py) < 2, "({px}, {py})");
        assert_eq!(frame.rgb8(px, py), [255, 0, 0]);
    }
    // Ids count over instances: the right quad's triangles are 2 and 3.
    assert!((2..4).contains(&visible(&frame, 24, 8)));
    assert_eq!(frame.rgb8(24, 8), [0, 255, 0]);

    // Swapping the instances swaps the ids, and so the winner.
    let frame = render_with(vec![right(-2.0), left()]);
    for (px, py) in overlap {
        assert!(visible(&frame, px, py) < 2);
        assert_eq!(frame.rgb8(px, py), [0, 255, 0]);
    }

    // A nearer surface wins whatever its id.
    let frame = render_with(vec![left(), right(-1.9)]);
    let overlap_near = [(15, 8), (16, 3)];
    for (px, py) in overlap_near {
        assert!(visible(&frame, px, py) >= 2);
        assert_eq!(frame.rgb8(px, py), [0, 255, 0]);
    }
}

#[test]
fn identical_triangles_in_one_mesh_resolve_to_the_first() {
    let mut m = rect(-10.0, -10.0, 10.0, 10.0, -2.0, 0);
    m.triangles = vec![[0, 1, 2], [0, 1, 2], [0, 2, 3], [0, 2, 3]];
    let s = scene(vec![instance(m, ShadingModel::Flat)], vec![white()], vec![]);
    let frame = render(&s, &all_outputs(12, 12)).expect("renders");
    for (px, py) in pixels(12, 12) {
        assert!([0, 2].contains(&visible(&frame, px, py)));
        assert_eq!(hits(&frame, px, py), [2, 0]);
    }
}

/// Whether the ray through `(px + dx, py + dy)` (pixel units) hits the floor triangle
/// `floor` (on `y = floor_y`) at a view depth in `[near, far]`.
fn floor_hit(floor: &[DVec3; 3], floor_y: f64, size: (u32, u32), x: f64, y: f64) -> bool {
    let (w, h) = (f64::from(size.0), f64::from(size.1));
    let d = DVec3::new((2.0 * x / w - 1.0) * w / h, -(2.0 * y / h - 1.0), -1.0);
    if d.y >= 0.0 {
        return false;
    }
    let q = d * (floor_y / d.y);
    let depth = -q.z;
    // Inside the triangle in the xz-plane: same sign of all three 2D edge functions.
    let edge = |a: DVec3, b: DVec3| (b.x - a.x) * (q.z - a.z) - (b.z - a.z) * (q.x - a.x);
    let e = [
        edge(floor[0], floor[1]),
        edge(floor[1], floor[2]),
        edge(floor[2], floor[0]),
    ];
    let inside = e.iter().all(|&e| e > 0.0) || e.iter().all(|&e| e < 0.0);
    inside && (0.5..=100.0).contains(&depth)
}

#[test]
fn near_plane_clipping_covers_exactly_the_part_in_front() {
    // A floor triangle at y = −0.2 reaching behind the eye (z = +4); the near plane
    // (depth 0.5) cuts it along the image row at ndc y = 0.4.
    let floor_y = -0.2;
    let floor = [
        DVec3::new(-6.0, floor_y, -12.0),
        DVec3::new(6.0, floor_y, -12.0),
        DVec3::new(0.0, floor_y, 4.0),
    ];
    let m = mesh(
        &floor.map(|v| v.as_vec3().to_array()),
        &[[0.0, 1.0, 0.0]; 3],
        &[[0, 1, 2]],
        0,
    );
    let size = (40, 30);
    let inst = instance(m, ShadingModel::Flat);
    let view = View::new(&camera(), size.0, size.1);
    let v = geometry::transform_vertices(&inst, &view);
    assert!(
        v[2].clip.z < 0.0,
        "the third vertex is behind the near plane"
    );
    assert!(geometry::clip_polygon(&[v[0].clip, v[1].clip, v[2].clip]).len() >= 4);

    let s = scene(vec![inst], vec![white()], vec![]);
    let frame = render(&s, &all_outputs(size.0, size.1)).expect("renders");
    let (mut confident, mut covered, mut cut_by_near) = (0, 0, 0);
    for (px, py) in pixels(size.0, size.1) {
        let (x, y) = (f64::from(px) + 0.5, f64::from(py) + 0.5);
        let samples = [
            (0.0, 0.0),
            (0.05, 0.0),
            (-0.05, 0.0),
            (0.0, 0.05),
            (0.0, -0.05),
        ];
        let expect: Vec<bool> = samples
            .iter()
            .map(|(dx, dy)| floor_hit(&floor, floor_y, size, x + dx, y + dy))
            .collect();
        if expect.iter().any(|&e| e != expect[0]) {
            continue; // too close to a boundary to call
        }
        confident += 1;
        let got = hits(&frame, px, py)[0] + hits(&frame, px, py)[1];
        assert_eq!(got, u32::from(expect[0]), "pixel ({px}, {py})");
        covered += got;
        // Below the near-plane row (ndc y > 0.4 → py > 21) the floor is closer than near.
        cut_by_near += u32::from(py > 22 && (17..23).contains(&px) && !expect[0]);
    }
    assert!(confident > 1000, "{confident}");
    assert!(covered > 100, "{covered}");
    assert!(cut_by_near > 20, "{cut_by_near}");
}

/// A deterministic scatter of overlapping triangles of both windings at various depths.
fn scatter(count: usize) -> Mesh {
    let mut state = 0x2545_f491_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 33) as f64 / (1u64 << 31) as f64) as f32
    };
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for t in 0..count as u32 {
        let (cx, cy, z) = (next() * 6.0 - 3.0, next() * 4.0 - 2.0, -1.0 - next() * 4.0);
        for _ in 0..3 {
            positions.push([
                cx * -z / 2.0 + next() - 0.5,
                cy * -z / 2.0 + next() - 0.5,
                z + next() - 0.5,
            ]);
        }
        triangles.push([3 * t, 3 * t + 1, 3 * t + 2]);
    }
    let normals = vec![[0.0, 0.0, 1.0]; positions.len()];
    mesh(&positions, &normals, &triangles, 0)
}

#[test]
fn tiling_does_not_change_the_image() {
    let light = point_light_at_eye([1.0, 0.0, 0.0]);
    let m = material(Vec3::splat(0.1), Vec3::splat(0.7), Vec3::splat(0.3), 8.0);
    let s = scene(
        vec![
            instance(scatter(150), ShadingModel::Phong),
            instance(scatter(50), ShadingModel::Gouraud),
        ],
        vec![m],
        vec![light],
    );
    let options = all_outputs(53, 41);
    let tiled = render(&s, &options).expect("renders");
    let untiled = render_tiled(&s, &options, 1024).expect("renders");
    assert_eq!(tiled, untiled);
    let covered = tiled
        .visibility
        .as_ref()
        .expect("visibility")
        .iter()
        .filter(|&&id| id != NO_TRIANGLE)
        .count();
    assert!(covered > 500, "{covered}");
    let stacked = tiled
        .coverage
        .as_ref()
        .expect("coverage")
        .iter()
        .filter(|h| h[0] + h[1] > 1)
        .count();
    assert!(stacked > 50, "{stacked}");
}

/// A wavy grid of `2 n²` triangles filling the view at depth about 3, plus a second
/// layer behind it (depth complexity about 2, like a closed mesh).
fn wavy_grid(n: u32) -> Mesh {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut triangles = Vec::new();
    for layer in 0..2u32 {
        let base = positions.len() as u32;
        let z0 = -3.0 - 2.0 * layer as f32;
        for j in 0..=n {
            for i in 0..=n {
                let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
                let (x, y) = ((u - 0.5) * 12.0, (v - 0.5) * 7.0);
                let z = z0 + 0.3 * (3.0 * x).sin() * (2.0 * y).cos();
                positions.push([x, y, z]);
                let n = Vec3::new(
                    -0.9 * (3.0 * x).cos() * (2.0 * y).cos(),
                    0.6 * (3.0 * x).sin() * (2.0 * y).sin(),
                    1.0,
                );
                normals.push(n.normalize().to_array());
            }
        }
        for j in 0..n {
            for i in 0..n {
                let a = base + j * (n + 1) + i;
                let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
    }
    mesh(&positions, &normals, &triangles, 0)
}

/// Timing at full HD with 200k triangles:
/// `cargo test --release --lib reference_speed -- --ignored --nocapture`.
#[test]
#[ignore]
fn reference_speed_full_hd() {
    let light = point_light_at_eye([1.0, 0.0, 0.0]);
    let m = material(Vec3::splat(0.1), Vec3::splat(0.7), Vec3::splat(0.3), 8.0);
    let grid = wavy_grid(224); // 2 · 2 · 224² ≈ 200k triangles
    let count = grid.triangles.len();
    let s = scene(
        vec![instance(grid, ShadingModel::Phong)],
        vec![m],
        vec![light],
    );
    let start = std::time::Instant::now();
    let frame = render(&s, &all_outputs(1920, 1080)).expect("renders");
    println!("1920x1080, {count} triangles: {:?}", start.elapsed());
    let covered = frame
        .visibility
        .as_ref()
        .expect("visibility")
        .iter()
        .filter(|&&id| id != NO_TRIANGLE)
        .count();
    assert!(covered > 1920 * 1080 / 2);
}
