//! The shading-model panels (10–13): flat / Gouraud / Phong, the smeared vertex highlight,
//! Mach bands, the missed highlight.

use super::*;

pub(super) fn close_up(st: &mut Studio) -> Result<Panel> {
    let file = path("10-close-up");
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut peaks = Vec::new();
    for (model, name) in [
        (ShadingModel::Flat, "flat"),
        (ShadingModel::Gouraud, "Gouraud"),
        (ShadingModel::Phong, "Phong"),
    ] {
        let shot = st.shoot_file(&file, with_shading(model))?;
        let f = &shot.frame;
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let peak = max_over(&px, |x, y| rgb(f, x, y).x);
        peaks.push(peak);
        numbers.push(Number::versus_reference(
            format!("peak red, {name}"),
            peak,
            0.004,
        ));
        images.push(labelled_frame(f, name));
    }
    numbers.push(Number::versus_reference(
        "Gouraud peak / Phong peak",
        peaks[1] / peaks[2],
        0.01,
    ));
    Ok(panel("10-close-up", "A 12 × 8 sphere close up: flat shows every facet, Gouraud's interpolated vertex colours give a dull, \"chalky\" highlight, Phong's is sharp.", vec![format!("{file} with shading = flat, gouraud, phong")], numbers, side_by_side(&images)))
}

pub(super) fn vertex_highlight(st: &mut Studio) -> Result<Panel> {
    let file = path("11-vertex-highlight");
    let sz = size(st);
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    for (model, name) in [
        (ShadingModel::Gouraud, "Gouraud"),
        (ShadingModel::Phong, "Phong"),
    ] {
        let shot = st.shoot_file(&file, with_shading(model))?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let mut matte = m.clone();
        matte.specular = Vec3::ZERO;
        // N, L are constant over the plane: so is everything but the specular term.
        let base = illumination(s, &matte, DVec3::ZERO, DVec3::Y).x;
        let half = 0.5 * (m.specular.x * s.lights[0].intensity.x) as f64;
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let area = px
            .iter()
            .filter(|&&(x, y)| rgb(f, x, y).x - base >= half)
            .count() as f64;
        if model == ShadingModel::Gouraud {
            // Gouraud interpolates the vertex colours linearly over each triangle (in world
            // space, perspective-correct): count the pixels whose plane point gets at least
            // half the specular peak that way.
            let mesh = &s.instances[0].mesh;
            let to_world = s.instances[0].object_to_world.as_dmat4();
            let corners: Vec<[DVec3; 3]> = mesh
                .triangles
                .iter()
                .map(|t| {
                    t.map(|i| {
                        to_world.transform_point3(mesh.positions_object[i as usize].as_dvec3())
                    })
                })
                .collect();
            let expected = pixels_where(f, |x, y| {
                let p = on_plane(s, sz, (x, y), DVec3::ZERO, DVec3::Y);
                corners
                    .iter()
                    .zip(&mesh.triangles)
                    .any(|(c, &t)| inside_triangle(p, c) && gouraud_at(s, t, p).x - base >= half)
            })
            .len() as f64;
            numbers.push(Number::closed(
                "highlight pixels, Gouraud",
                area,
                expected,
                (0.01 * expected).max(4.0),
                "pixels where the interpolated vertex colours reach k_s/2",
            ));
        } else {
            numbers.push(Number::versus_reference(
                "highlight pixels, Phong",
                area,
                (0.03 * area).max(3.0),
            ));
        }
        images.push(labelled_frame(f, name));
    }
    Ok(panel("11-vertex-highlight", "The highlight falls exactly on the centre vertex of a 4 × 4 plane: Gouraud smears it over the eight triangles around that vertex (a star), Phong keeps it round.", vec![format!("{file} with shading = gouraud, phong")], numbers, side_by_side(&images)))
}

pub(super) fn mach_bands(st: &mut Studio) -> Result<Panel> {
    let file = path("12-mach-bands");
    let sz = size(st);
    let flat = st.shoot_file(&file, with_shading(ShadingModel::Flat))?;
    let gouraud = st.shoot_file(&file, with_shading(ShadingModel::Gouraud))?;
    let s = &gouraud.scene;
    let row = sz.1 / 2;
    let profile = |shot: &Shot| -> Vec<f64> {
        (0..sz.0)
            .map(|x| {
                if covered(&shot.frame, x, row) {
                    rgb(&shot.frame, x, row).x
                } else {
                    f64::NAN
                }
            })
            .collect()
    };
    let (p_flat, p_gouraud) = (profile(&flat), profile(&gouraud));
    // The visible edges: vertex columns whose two facets both face the eye.
    let mesh = &s.instances[0].mesh;
    let segments = mesh.triangles.len() / 2;
    let eye = s.camera.eye_world.as_dvec3();
    let mut edges = Vec::new();
    for j in 0..segments {
        let phi = std::f64::consts::TAU * j as f64 / segments as f64;
        let p = DVec3::new(phi.sin(), 0.0, phi.cos());
        let half = std::f64::consts::PI / segments as f64;
        let faces_eye = |a: f64| DVec3::new(a.sin(), 0.0, a.cos()).dot(eye - p) > 0.0;
        if faces_eye(phi - half) && faces_eye(phi + half) {
            edges.push(project(&s.camera, sz, p).x);
        }
    }
    let interior = |v: &[f64], x: usize| {
        x >= 2 && x + 2 < v.len() && v[x - 2..=x + 2].iter().all(|c| c.is_finite())
    };
    // Gouraud: slope breaks. The second difference over two pixels on either side is the
    // full change of slope within two pixels of a break (wherever it falls between pixel
    // centres) and ~0 inside a facet; a run of flagged pixels is one break, at its largest. A
    // slope in intensity per pixel scales with 1 / image height, so does the threshold.
    let threshold = 0.2 / sz.1 as f64;
    let bend = |x: usize| (p_gouraud[x + 2] - 2.0 * p_gouraud[x] + p_gouraud[x - 2]).abs();
    let mut breaks: Vec<f64> = Vec::new();
    // The strongest pixel of the current cluster: (column, second difference).
    let mut strongest: Option<(usize, f64)> = None;
    for x in 0..p_gouraud.len() {
        if interior(&p_gouraud, x) && bend(x) > threshold {
            if strongest.is_none_or(|(_, b)| bend(x) > b) {
                strongest = Some((x, bend(x)));
            }
        } else if let Some((at, _)) = strongest.take() {
            breaks.push(at as f64 + 0.5);
        }
    }
    // Flat: steps between two covered neighbours.
    let steps: Vec<f64> = (0..p_flat.len().saturating_sub(1))
        .filter(|&x| {
            p_flat[x].is_finite()
                && p_flat[x + 1].is_finite()
                && (p_flat[x + 1] - p_flat[x]).abs() > 0.01
        })
        .map(|x| x as f64 + 1.0)
        .collect();
    let worst = |found: &[f64]| {
        found
            .iter()
            .map(|b| {
                edges
                    .iter()
                    .map(|e| (b - e).abs())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    let numbers = vec![
        Number::closed(
            "Gouraud slope breaks on the scan line",
            breaks.len() as f64,
            edges.len() as f64,
            0.0,
            "visible edges of the tube",
        ),
        Number::closed(
            "farthest break from its edge (px)",
            worst(&breaks),
            0.0,
            1.5,
            "the projected edge",
        ),
        Number::closed(
            "flat steps on the scan line",
            steps.len() as f64,
            edges.len() as f64,
            0.0,
            "visible edges of the tube",
        ),
        Number::closed(
            "farthest step from its edge (px)",
            worst(&steps),
            0.0,
            1.5,
            "the projected edge",
        ),
    ];
    let mark_row = |shot: &Shot, label: &str| {
        let mut image = labelled_frame(&shot.frame, label);
        crate::text::fill_rect(&mut image, 0, row as i64, 8, 1, [255, 220, 0]);
        crate::text::fill_rect(&mut image, sz.0 as i64 - 8, row as i64, 8, 1, [255, 220, 0]);
        image
    };
    let plot_height = (sz.1 / 2).max(60);
    let plot = |values: &[f64], label: &str, colour: [u8; 3]| {
        profile_plot(
            sz.0,
            plot_height,
            &[Series {
                label,
                colour,
                values,
            }],
            1.0,
            &edges,
            "edges",
        )
    };
    let image = side_by_side(&[
        stacked(&[
            mark_row(&flat, "flat"),
            plot(&p_flat, "flat profile", [200, 80, 20]),
        ]),
        stacked(&[
            mark_row(&gouraud, "Gouraud"),
            plot(&p_gouraud, "Gouraud profile", [20, 90, 200]),
        ]),
    ]);
    Ok(panel("12-mach-bands", "A 12-facet tube, flat and Gouraud, with the intensity along the marked scan line: flat steps at every edge; Gouraud is continuous but its slope breaks at every edge (dashed), where the eye sees Mach bands.", vec![format!("{file} with shading = flat, gouraud")], numbers, image))
}

pub(super) fn missed_highlight(st: &mut Studio) -> Result<Panel> {
    let file = path("13-missed-highlight");
    let sz = size(st);
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    for (model, name) in [
        (ShadingModel::Gouraud, "Gouraud"),
        (ShadingModel::Phong, "Phong"),
    ] {
        let shot = st.shoot_file(&file, with_shading(model))?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let Some(((x, y), peak)) = argmax(&px, |x, y| rgb(f, x, y).x) else {
            continue;
        };
        let expected = if model == ShadingModel::Gouraud {
            let mesh = &s.instances[0].mesh;
            let to_world = s.instances[0].object_to_world.as_dmat4();
            mesh.positions_object
                .iter()
                .map(|p| colour(s, m, to_world.transform_point3(p.as_dvec3()), DVec3::Y).x)
                .fold(0.0, f64::max)
        } else {
            colour(
                s,
                m,
                on_plane(s, sz, (x, y), DVec3::ZERO, DVec3::Y),
                DVec3::Y,
            )
            .x
        };
        let oracle = if model == ShadingModel::Gouraud {
            "the brightest corner (vertex) colour"
        } else {
            "the model at the brightest pixel's point"
        };
        numbers.push(Number::closed(
            format!("peak red, {name}"),
            peak,
            expected,
            0.004,
            oracle,
        ));
        images.push(labelled_frame(f, name));
    }
    Ok(panel("13-missed-highlight", "A point light 0.3 above the middle of one large quad: Phong shows the bright spot under it; Gouraud lights only the four far corners and misses it.", vec![format!("{file} with shading = gouraud, phong")], numbers, side_by_side(&images)))
}
