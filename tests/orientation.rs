//! Rotating a scene about the view axis by 90° rotates the image. On a square image with
//! the camera on the world Z axis, turning every instance and every light by exactly +90°
//! about Z (counter-clockwise as the camera sees it) moves the content of pixel `(x, y)`
//! to pixel `(y, W − 1 − x)` (checked with a marker). Barycentric weights are invariant
//! under that rotation, so away from edges the rotated image must equal the rotated first
//! image within 1/255 for Flat, Gouraud and Phong triangle meshes. Every image also
//! matches the f64 reference.

mod common;

use common::*;
use glam::{Mat4, Vec3, Vec4};
use tileshade::{Frame, LightKind, MeshInstance, RenderOptions, Scene, ShadingModel, NO_TRIANGLE};

const W: u32 = 96;

/// Exactly +90° about Z (X → Y, Y → −X), without the rounding of `from_rotation_z`.
fn quarter_turn() -> Mat4 {
    Mat4::from_cols(Vec4::Y, Vec4::NEG_X, Vec4::Z, Vec4::W)
}

/// Where the content of pixel `(x, y)` goes when the scene turns by [`quarter_turn`].
fn turned(x: u32, y: u32) -> (u32, u32) {
    (y, W - 1 - x)
}

fn options() -> RenderOptions {
    RenderOptions {
        keep_linear: true,
        keep_visibility: true,
        ..RenderOptions::new(W, W)
    }
}

/// The scene turned about the view axis (the world Z axis through the eye).
fn turn(s: &Scene) -> Scene {
    assert_eq!((s.camera.eye_world.x, s.camera.eye_world.y), (0.0, 0.0));
    assert_eq!(
        (s.camera.target_world.x, s.camera.target_world.y),
        (0.0, 0.0)
    );
    let r = quarter_turn();
    let mut t = s.clone();
    for i in &mut t.instances {
        i.object_to_world = r * i.object_to_world;
    }
    for l in &mut t.lights {
        l.kind = match l.kind {
            LightKind::Point { position_world } => LightKind::Point {
                position_world: r.transform_point3(position_world),
            },
            LightKind::Directional { direction_world } => LightKind::Directional {
                direction_world: r.transform_vector3(direction_world),
            },
        };
    }
    t
}

fn base_scene(instances: Vec<MeshInstance>) -> Scene {
    let mut s = scene(
        instances,
        vec![material(
            Vec3::new(0.2, 0.15, 0.1),
            Vec3::new(0.7, 0.5, 0.3),
            Vec3::new(0.5, 0.5, 0.5),
            20.0,
        )],
        vec![
            point_light(
                Vec3::new(2.0, 2.5, 3.0),
                Vec3::new(1.0, 0.9, 0.8),
                [1.0, 0.05, 0.01],
            ),
            directional_light(Vec3::new(-0.5, -0.3, -1.0), Vec3::new(0.3, 0.4, 0.6)),
        ],
        camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, 40.0),
    );
    s.ambient = Vec3::splat(0.3);
    s.background = Vec3::new(0.1, 0.1, 0.2);
    s
}

/// A tilted UV sphere (so its triangulation has no symmetry under the turn).
fn sphere(shading: ShadingModel) -> Scene {
    base_scene(vec![MeshInstance {
        mesh: tileshade::scene::shapes::uv_sphere(1.1, 32, 16),
        object_to_world: Mat4::from_rotation_x(0.4) * Mat4::from_rotation_z(0.3),
        shading,
    }])
}

/// The Utah teapot, about 2 units across, tilted.
fn teapot(shading: ShadingModel) -> Scene {
    let loaded = tileshade::scene::load_obj(&data_path("teapot.obj"), None)
        .unwrap_or_else(|e| panic!("teapot.obj: {e}"));
    let mut mesh = loaded.meshes.into_iter().next().expect("a mesh");
    mesh.material = 0;
    let (lo, hi) = mesh.positions_object.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let scale = 2.2 / (hi - lo).max_element();
    base_scene(vec![MeshInstance {
        mesh,
        object_to_world: Mat4::from_rotation_x(0.5)
            * Mat4::from_rotation_y(0.6)
            * Mat4::from_scale(Vec3::splat(scale))
            * Mat4::from_translation(-(lo + hi) / 2.0),
        shading,
    }])
}

fn ids(f: &Frame) -> &[u32] {
    f.visibility.as_deref().expect("keep_visibility")
}

/// The triangles visible in the 3 × 3 neighbourhood of `(x, y)`, or `None` when it reaches
/// outside the image or sees the background (a silhouette).
fn neighbourhood(f: &Frame, x: u32, y: u32) -> Option<Vec<u32>> {
    if x == 0 || y == 0 || x + 1 >= f.width || y + 1 >= f.height {
        return None;
    }
    let mut seen = Vec::new();
    for j in y - 1..=y + 1 {
        for i in x - 1..=x + 1 {
            let id = ids(f)[idx(f, i, j)];
            if id == NO_TRIANGLE {
                return None;
            }
            if !seen.contains(&id) {
                seen.push(id);
            }
        }
    }
    Some(seen)
}

/// The positions of every triangle of a one-instance scene (object space).
fn corners(s: &Scene) -> Vec<[Vec3; 3]> {
    let m = &s.instances[0].mesh;
    m.triangles
        .iter()
        .map(|t| t.map(|i| m.positions_object[i as usize]))
        .collect()
}

/// Whether the colour is continuous over the neighbourhood: one triangle for Flat shading;
/// for Gouraud and Phong, triangles that pairwise share a vertex (no occlusion boundary;
/// interpolated normals and colours are continuous across shared vertices and edges).
fn smooth(ids: &[u32], corners: &[[Vec3; 3]], shading: ShadingModel) -> bool {
    if shading == ShadingModel::Flat {
        return ids.len() == 1;
    }
    ids.iter().all(|&a| {
        ids.iter().all(|&b| {
            let (ta, tb) = (corners[a as usize], corners[b as usize]);
            ta.iter().any(|p| tb.contains(p))
        })
    })
}

#[test]
fn the_pixel_mapping_of_a_quarter_turn_is_checked_with_a_marker() {
    let mut r = gpu_or_skip!();
    // A small asymmetric triangle up and to the right of the centre.
    let marker = mesh(
        &[
            Vec3::new(0.3, 0.2, 0.0),
            Vec3::new(0.9, 0.25, 0.0),
            Vec3::new(0.35, 0.5, 0.0),
        ],
        &[Vec3::Z; 3],
        &[[0, 1, 2]],
    );
    let s = base_scene(vec![instance(marker, ShadingModel::Flat)]);
    let a = render(&mut r, &s, &options());
    let b = render(&mut r, &turn(&s), &options());
    let (mut this_sense, mut other_sense, mut covered) = (0, 0, 0);
    for y in 0..W {
        for x in 0..W {
            let here = ids(&a)[idx(&a, x, y)] != NO_TRIANGLE;
            covered += here as usize;
            let (tx, ty) = turned(x, y);
            this_sense += (here != (ids(&b)[idx(&b, tx, ty)] != NO_TRIANGLE)) as usize;
            // The other sense: (x, y) → (W − 1 − y, x).
            let (ox, oy) = (W - 1 - y, x);
            other_sense += (here != (ids(&b)[idx(&b, ox, oy)] != NO_TRIANGLE)) as usize;
        }
    }
    eprintln!(
        "marker: {covered} pixels; mismatches with (x, y) → (y, W−1−x): {this_sense}, \
         with (x, y) → (W−1−y, x): {other_sense}"
    );
    assert!(covered > 50);
    assert_eq!(this_sense, 0, "the turned marker is not where expected");
    assert!(other_sense > 50);
}

fn check(name: &str, s: Scene) {
    let mut r = gpu_or_skip!();
    let t = turn(&s);
    let a = render(&mut r, &s, &options());
    let b = render(&mut r, &t, &options());
    for (scene, frame, what) in [(&s, &a, "upright"), (&t, &b, "turned")] {
        let reference = reference(scene, &options());
        assert_matches_reference(scene, frame, &reference, &format!("{name}, {what}"));
    }
    let shading = s.instances[0].shading;
    let tris = corners(&s);
    let (mut compared, mut skipped, mut silhouette_mismatch, mut same_triangle) = (0, 0, 0, 0);
    let (mut max_rgb, mut max_linear) = (0u8, 0.0f64);
    let mut bad = Vec::new();
    for y in 0..W {
        for x in 0..W {
            let (tx, ty) = turned(x, y);
            let (ia, ib) = (ids(&a)[idx(&a, x, y)], ids(&b)[idx(&b, tx, ty)]);
            silhouette_mismatch += ((ia == NO_TRIANGLE) != (ib == NO_TRIANGLE)) as usize;
            let (na, nb) = (neighbourhood(&a, x, y), neighbourhood(&b, tx, ty));
            let (Some(na), Some(nb)) = (na, nb) else {
                skipped += (ia != NO_TRIANGLE) as usize;
                continue;
            };
            if !smooth(&na, &tris, shading) || !smooth(&nb, &tris, shading) {
                skipped += 1;
                continue;
            }
            if na.len() == 1 && nb.len() == 1 {
                assert_eq!(
                    ia, ib,
                    "{name}: pixel ({x}, {y}) sees another triangle turned"
                );
                same_triangle += 1;
            }
            compared += 1;
            let (ca, cb) = (a.rgb8(x, y), b.rgb8(tx, ty));
            let d = (0..3).map(|c| ca[c].abs_diff(cb[c])).max().unwrap();
            max_rgb = max_rgb.max(d);
            max_linear =
                max_linear.max((linear(&a, x, y) - linear(&b, tx, ty)).abs().max_element());
            if d > 1 {
                bad.push((x, y, ca, cb));
            }
        }
    }
    eprintln!(
        "{name}: {compared} pixels away from edges compared ({same_triangle} inside one \
         triangle, the same one turned; {skipped} covered pixels next to an edge skipped): \
         max 8-bit difference {max_rgb}, max linear difference {max_linear:.2e}; {silhouette_mismatch} pixels covered in only one of the images"
    );
    // Flat shading compares only pixels inside one triangle, which are few on small ones.
    let enough = if shading == ShadingModel::Flat {
        50
    } else {
        500
    };
    assert!(compared > enough, "{name}: only {compared} pixels compared");
    assert!(
        bad.is_empty() && max_linear <= 1.0 / 255.0,
        "{name}: {} pixels differ by more than one level (max linear {max_linear}), first \
         (x, y, upright, turned): {:?}",
        bad.len(),
        &bad[..bad.len().min(10)]
    );
}

#[test]
fn a_quarter_turn_about_the_view_axis_turns_the_sphere_image() {
    check("flat sphere", sphere(ShadingModel::Flat));
    check("Gouraud sphere", sphere(ShadingModel::Gouraud));
    check("Phong sphere", sphere(ShadingModel::Phong));
}

#[test]
fn a_quarter_turn_about_the_view_axis_turns_the_teapot_image() {
    check("flat teapot", teapot(ShadingModel::Flat));
    check("Gouraud teapot", teapot(ShadingModel::Gouraud));
    check("Phong teapot", teapot(ShadingModel::Phong));
}
