//! The interpolation panels (18, 19): perspective distortion of affine interpolation (a
//! checkered floor) and the orientation dependence of scan-line interpolation (a turned
//! Gouraud pentagon, docs/RULES.md §8).

use super::*;
use crate::scene::Interpolation;

/// Mean of `|a − b|` over the colour channels of the pixels both cover.
fn mean_difference(a: &Shot, b: &Shot) -> f64 {
    let both = pixels_where(&a.frame, |x, y| {
        covered(&a.frame, x, y) && covered(&b.frame, x, y)
    });
    mean(both.iter().map(|&(x, y)| {
        let d = rgb(&a.frame, x, y) - rgb(&b.frame, x, y);
        (d.x.abs() + d.y.abs() + d.z.abs()) / 3.0
    }))
}

/// The checker square colour index `(⌊a/S⌋ + ⌊b/S⌋) mod 2` at world `(x, z)`, and how far
/// the point lies from the nearest square edge, in units of `S`.
fn checker_square(size: f64, p_world: DVec3) -> (usize, f64) {
    let (a, b) = (p_world.x / size, p_world.z / size);
    let parity = (a.floor() + b.floor()).rem_euclid(2.0) as usize;
    let edge = |v: f64| (v - v.round()).abs();
    (parity, edge(a).min(edge(b)))
}

/// The pixel of row `y` (in the middle half of the image) whose ray meets a square of
/// colour `parity` farthest from a checker edge, as a share of the pixel's footprint there.
fn clear_pixel(s: &Scene, sz: (u32, u32), y: u32, size: f64, parity: usize) -> Option<(u32, u32)> {
    let margin = |x: u32| {
        let p = on_plane(s, sz, (x, y), DVec3::ZERO, DVec3::Y);
        let q = on_plane(s, sz, (x + 1, y + 1), DVec3::ZERO, DVec3::Y);
        let (square, edge) = checker_square(size, p);
        (square == parity).then(|| edge * size / (q - p).length())
    };
    (sz.0 / 4..3 * sz.0 / 4)
        .filter_map(|x| Some((x, margin(x)?)))
        .filter(|(_, m)| m.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(x, _)| (x, y))
}

pub(super) fn perspective(st: &mut Studio) -> Result<Panel> {
    let sz = size(st);
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut files = Vec::new();
    let mut differences = Vec::new();
    for (name, label) in [
        ("18-perspective", "1 quad"),
        ("18-perspective-subdivided", "8 × 8 quads"),
    ] {
        let file = path(name);
        let correct = st.shoot_file(&file, |s| s.interpolation = Interpolation::Perspective)?;
        let affine = st.shoot_file(&file, |s| s.interpolation = Interpolation::Affine)?;
        let difference = mean_difference(&correct, &affine);
        differences.push(difference);
        numbers.push(Number::versus_reference(
            format!("mean |affine − perspective|, {label}"),
            difference,
            0.002,
        ));
        if name == "18-perspective" {
            // The perspective-correct checker at three pixels (near, middle, far rows):
            // the square the pixel ray hits on the floor, lit with the floor's normal.
            let s = &correct.scene;
            let m = material(s, 0);
            if let Some(checker) = &m.maps.checker {
                let size_world = checker.size as f64;
                for (row, share, parity) in [("near", 0.9, 0), ("middle", 0.7, 1), ("far", 0.55, 0)]
                {
                    let y = (sz.1 as f64 * share) as u32;
                    let Some(px) = clear_pixel(s, sz, y, size_world, parity) else {
                        continue;
                    };
                    let p = on_plane(s, sz, px, DVec3::ZERO, DVec3::Y);
                    let c = checker.colors[checker_square(size_world, p).0].as_dvec3();
                    let mut lit = m.clone();
                    lit.ambient = (m.ambient.as_dvec3() * c).as_vec3();
                    lit.diffuse = (m.diffuse.as_dvec3() * c).as_vec3();
                    numbers.push(Number::closed(
                        format!("perspective checker red, {row} pixel"),
                        rgb(&correct.frame, px.0, px.1).x,
                        colour(s, &lit, p, DVec3::Y).x,
                        1.0 / 255.0,
                        "the square the pixel ray hits on the floor, lit",
                    ));
                }
            }
        }
        images.push(labelled_frame(&affine.frame, &format!("affine, {label}")));
        images.push(labelled_frame(
            &correct.frame,
            &format!("perspective, {label}"),
        ));
        files.push(format!("{file} with interpolation = perspective, affine"));
    }
    numbers.push(Number::versus_reference(
        "difference, 8 × 8 quads / 1 quad",
        differences[1] / differences[0],
        0.02,
    ));
    let bottom = images.split_off(2);
    let image = stacked(&[side_by_side(&images), side_by_side(&bottom)]);
    Ok(panel("18-perspective", "A checkered floor with affine interpolation (left) bends the checks inside each triangle; perspective-correct interpolation (right) keeps them straight; 8 × 8 quads reduce the affine error.", files, numbers, image))
}

/// The image `shot` turned back by `degrees` about the image centre, compared with
/// `upright`: the mean over the pixels (whose turned-back position `upright` covers,
/// away from the outline) of the largest channel difference.
pub fn turned_back_difference(upright: &Shot, shot: &Shot, degrees: f64) -> f64 {
    let f = &shot.frame;
    let (cx, cy) = (f.width as f64 / 2.0, f.height as f64 / 2.0);
    let (sin, cos) = (-degrees.to_radians()).sin_cos();
    let inside = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < f.width as i64
            && y < f.height as i64
            && covered(&upright.frame, x as u32, y as u32)
    };
    let px = pixels_where(f, |x, y| covered(f, x, y));
    mean(px.iter().filter_map(|&(x, y)| {
        // Image y points down: turning by +θ about the view axis is −θ on the image.
        let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
        let (ux, uy) = (cx + cos * dx + sin * dy, cy - sin * dx + cos * dy);
        let (ix, iy) = (ux.floor() as i64, uy.floor() as i64);
        let away = (-2..=2).all(|k| inside(ix + k, iy) && inside(ix, iy + k));
        away.then(|| {
            (rgb(f, x, y) - rgb(&upright.frame, ix as u32, iy as u32))
                .abs()
                .max_element()
        })
    }))
}

/// An edit turning every instance by `degrees` about the world Z axis (the view axis of
/// the orientation scenes).
pub fn turn(degrees: f32) -> impl Fn(&mut Scene) {
    move |s: &mut Scene| {
        for i in &mut s.instances {
            i.object_to_world =
                glam::Mat4::from_rotation_z(degrees.to_radians()) * i.object_to_world;
        }
    }
}

/// The corners of polygon 0 of instance 0 in world space, with their Gouraud intensities
/// (the closed form of the model at each corner with its own normal, not clamped).
fn corner_intensities(s: &Scene) -> Vec<(DVec3, DVec3)> {
    let inst = &s.instances[0];
    let m = material(s, 0);
    let to_world = inst.object_to_world.as_dmat4();
    let normal_matrix = DMat3::from_mat4(to_world).inverse().transpose();
    let corners: Vec<u32> = match &inst.mesh.polygons {
        Some(polygons) if polygons.count() > 0 => polygons.corners_of(0).to_vec(),
        _ => (0..inst.mesh.positions_object.len() as u32).collect(),
    };
    corners
        .iter()
        .map(|&i| {
            let p = to_world.transform_point3(inst.mesh.positions_object[i as usize].as_dvec3());
            let n = (normal_matrix * inst.mesh.normals_object[i as usize].as_dvec3()).normalize();
            (p, illumination(s, m, p, n))
        })
        .collect()
}

/// The scan-line Gouraud value (docs/RULES.md §8) at the world point `p` of a polygon
/// facing the eye in a plane `z = const` (every corner at the same `w`, so the image is a
/// scaled copy of world `(x, y)` and affine and perspective weights agree): interpolate
/// along the two edges the scan line `y = p.y` crosses, then along the span; clamped.
fn scanline_gouraud(corners: &[(DVec3, DVec3)], p: DVec3) -> Option<DVec3> {
    let n = corners.len();
    let mut crossings: Vec<(f64, DVec3)> = (0..n)
        .filter_map(|k| {
            let ((a, ia), (b, ib)) = (corners[k], corners[(k + 1) % n]);
            ((a.y <= p.y) != (b.y <= p.y)).then(|| {
                let t = (p.y - a.y) / (b.y - a.y);
                (a.x + t * (b.x - a.x), ia + t * (ib - ia))
            })
        })
        .collect();
    crossings.sort_by(|a, b| a.0.total_cmp(&b.0));
    let left = crossings.iter().rposition(|c| c.0 <= p.x)?;
    let ((xl, il), (xr, ir)) = (crossings[left], *crossings.get(left + 1)?);
    let s = (p.x - xl) / (xr - xl);
    Some((il + s * (ir - il)).clamp(DVec3::ZERO, DVec3::ONE))
}

/// The closed form at pixel `px` of `shot` (the orientation scenes: polygon 0 of instance
/// 0 in the plane z = 0): by the scan line in scanline mode, over the pixel's fan
/// triangle in triangles mode.
fn orientation_closed_form(shot: &Shot, sz: (u32, u32), px: (u32, u32), scanline: bool) -> f64 {
    let s = &shot.scene;
    let p = on_plane(s, sz, px, DVec3::ZERO, DVec3::Z);
    if scanline {
        scanline_gouraud(&corner_intensities(s), p).map_or(f64::NAN, |c| c.x)
    } else {
        let t = triangle_at(&shot.frame, px.0, px.1);
        s.instances[0]
            .mesh
            .triangles
            .get(t as usize)
            .map_or(f64::NAN, |&tri| gouraud_at(s, tri, p).x)
    }
}

pub(super) fn orientation(st: &mut Studio) -> Result<Panel> {
    let sz = size(st);
    let centre = (sz.0 / 2, sz.1 / 2);
    let mut numbers = Vec::new();
    // One column per mode, one row per angle.
    let mut columns = Vec::new();
    let mut files = Vec::new();
    for (name, mode) in [
        ("19-orientation", "scanline"),
        ("19-orientation-triangles", "triangles"),
    ] {
        let file = path(name);
        let scanline = mode == "scanline";
        let mut images = Vec::new();
        let mut upright = None;
        for degrees in [0.0f32, 30.0, 60.0, 90.0] {
            let shot = st.shoot_file(&file, turn(degrees))?;
            numbers.push(Number::closed(
                format!("{mode}: centre red, {degrees}°"),
                rgb(&shot.frame, centre.0, centre.1).x,
                orientation_closed_form(&shot, sz, centre, scanline),
                1.0 / 255.0,
                if scanline {
                    "Gouraud along the crossed edges, then along the scan line"
                } else {
                    "Gouraud over the centre's fan triangle"
                },
            ));
            images.push(labelled_frame(&shot.frame, &format!("{mode}, {degrees}°")));
            match &upright {
                None => upright = Some(shot),
                Some(up) => {
                    let difference = turned_back_difference(up, &shot, degrees as f64);
                    let name = format!("{mode}: mean change when turned back, {degrees}°");
                    numbers.push(if scanline {
                        Number::versus_reference(name, difference, 0.004)
                    } else {
                        Number::closed(
                            name,
                            difference,
                            0.0,
                            1.0 / 255.0,
                            "a triangle's interpolation turns with it",
                        )
                    });
                }
            }
        }
        columns.push(images);
        files.push(format!(
            "{file} turned by 0°, 30°, 60°, 90°{}",
            if scanline {
                " (and 0°, 4°, …, 28° at half size for the strip)"
            } else {
                ""
            }
        ));
    }
    // The animation strip: the scanline pentagon turned 4° per frame, at half size (a
    // corner crosses the centre's scan line at 18°).
    let small = (st.width / 2, st.height / 2);
    let small_centre = (small.0 / 2, small.1 / 2);
    let mut strip = Vec::new();
    let (mut measured, mut expected) = (Vec::new(), Vec::new());
    for k in 0..8 {
        let degrees = 4 * k;
        let shot = st.shoot_file_at(&path("19-orientation"), turn(degrees as f32), small)?;
        measured.push(rgb(&shot.frame, small_centre.0, small_centre.1).x);
        expected.push(orientation_closed_form(&shot, small, small_centre, true));
        strip.push(labelled_frame(&shot.frame, &format!("{degrees}°")));
    }
    let jump = |v: &[f64]| {
        v.windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    };
    numbers.push(Number::closed(
        "scanline strip: largest frame-to-frame change at the centre",
        jump(&measured),
        jump(&expected),
        2.0 / 255.0,
        "the scan-line closed form frame by frame",
    ));
    let mut rows: Vec<image::RgbaImage> = (0..columns[0].len())
        .map(|k| side_by_side(&[columns[0][k].clone(), columns[1][k].clone()]))
        .collect();
    rows.push(side_by_side(&strip[..4]));
    rows.push(side_by_side(&strip[4..]));
    Ok(panel("19-orientation", "A Gouraud pentagon turned about the view axis: interpolated along scan lines (left) its shading changes with the orientation, over fixed triangles (right) it only turns; the strip (bottom, 4° apart, scan lines) shows how a slow turn changes the shading from frame to frame.", files, numbers, stacked(&rows)))
}
