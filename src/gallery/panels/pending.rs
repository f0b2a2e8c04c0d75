//! The panels that wait for renderer features (18, 19): perspective distortion (the
//! checker material) and orientation dependence (the scanline polygon mode).

use super::*;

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

pub(super) fn perspective(st: &mut Studio) -> Result<Panel> {
    use crate::scene::Interpolation;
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
        images.push(labelled_frame(&affine.frame, &format!("affine, {label}")));
        images.push(labelled_frame(
            &correct.frame,
            &format!("perspective, {label}"),
        ));
        files.push(format!("{file} with interpolation = perspective, affine"));
    }
    numbers.push(Number::closed(
        "subdividing reduces the difference (1 = yes)",
        (differences[1] < differences[0]) as u8 as f64,
        1.0,
        0.0,
        "affine error shrinks with the triangles",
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

pub(super) fn orientation(st: &mut Studio) -> Result<Panel> {
    let mut numbers = Vec::new();
    let mut rows = Vec::new();
    let mut files = Vec::new();
    for (name, mode) in [
        ("19-orientation", "scanline"),
        ("19-orientation-triangles", "triangles"),
    ] {
        let file = path(name);
        let upright = st.shoot_file(&file, turn(0.0))?;
        let mut images = vec![labelled_frame(&upright.frame, &format!("{mode}, 0°"))];
        for degrees in [30.0f32, 60.0, 90.0] {
            let shot = st.shoot_file(&file, turn(degrees))?;
            let difference = turned_back_difference(&upright, &shot, degrees as f64);
            let name = format!("{mode}: mean change when turned back, {degrees}°");
            numbers.push(if mode == "triangles" {
                Number::closed(
                    name,
                    difference,
                    0.0,
                    0.02,
                    "a triangle's interpolation turns with it",
                )
            } else {
                Number::versus_reference(name, difference, 0.01)
            });
            images.push(labelled_frame(&shot.frame, &format!("{degrees}°")));
        }
        rows.push(side_by_side(&images));
        files.push(format!(
            "{file} turned by 0°, 30°, 60°, 90° (and 0°…7° for the strip)"
        ));
    }
    // The animation strip: the scanline pentagon turned 1° per frame, at half size.
    let small = (st.width / 2, st.height / 2);
    let mut strip = Vec::new();
    let mut centre = Vec::new();
    for k in 0..8 {
        let shot = st.shoot_file_at(&path("19-orientation"), turn(k as f32), small)?;
        centre.push(rgb(&shot.frame, small.0 / 2, small.1 / 2).x);
        strip.push(labelled_frame(&shot.frame, &format!("{k}°")));
    }
    let jump = centre
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    numbers.push(Number::versus_reference(
        "scanline strip: largest frame-to-frame change at the centre",
        jump,
        0.004,
    ));
    rows.push(side_by_side(&strip[..4]));
    rows.push(side_by_side(&strip[4..]));
    Ok(panel("19-orientation", "A Gouraud pentagon turned about the view axis: interpolated along scan lines its shading changes with the orientation (top) and flickers from frame to frame (bottom strip, 1° apart); over fixed triangles it only turns (middle).", files, numbers, stacked(&rows)))
}
