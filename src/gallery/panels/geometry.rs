//! The geometry panels (14–17): the polygonal silhouette, the T-junction, unrepresentative
//! vertex normals, normals under a non-uniform scale.

use super::*;

pub(super) fn silhouette(st: &mut Studio) -> Result<Panel> {
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut files = Vec::new();
    let sz = size(st);
    for n in [8u32, 24, 96] {
        let file = path(&format!("14-silhouette-{n}"));
        let shot = st.shoot_file(&file, |_| {})?;
        let f = &shot.frame;
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let centroid = px.iter().fold(DVec2::ZERO, |c, &(x, y)| {
            c + DVec2::new(x as f64 + 0.5, y as f64 + 0.5)
        }) / px.len().max(1) as f64;
        // The outline's distance from the centroid towards the projected equator
        // vertices (outer radius) and towards the midpoints of the equator's edges (inner
        // radius), each walked in 1/20 pixel steps and averaged over the N directions.
        let s = &shot.scene;
        let ring: Vec<DVec3> = s.instances[0]
            .mesh
            .positions_object
            .iter()
            .filter(|p| p.y.abs() < 1e-4)
            .take(n as usize)
            .map(|p| p.as_dvec3())
            .collect();
        let reach = |target: DVec3| -> f64 {
            let u = (project(&s.camera, sz, target) - centroid).normalize();
            let mut t = 0.0;
            loop {
                let q = centroid + u * (t + 0.05);
                if q.x < 0.0
                    || q.y < 0.0
                    || q.x >= sz.0 as f64
                    || q.y >= sz.1 as f64
                    || !covered(f, q.x as u32, q.y as u32)
                {
                    return t + 0.025;
                }
                t += 0.05;
            }
        };
        let r_out = mean(ring.iter().map(|&v| reach(v)));
        let r_in =
            mean((0..ring.len()).map(|j| reach(0.5 * (ring[j] + ring[(j + 1) % ring.len()]))));
        let ratio = r_in / r_out;
        let expected = (std::f64::consts::PI / n as f64).cos();
        numbers.push(Number::closed(
            format!("inner/outer radius, {n} segments"),
            ratio,
            expected,
            1.5 / r_out,
            "cos(π/N)",
        ));
        images.push(labelled_frame(f, &format!("N = {n}: {ratio:.3}")));
        files.push(file);
    }
    Ok(panel("14-silhouette", "A sphere of 8, 24 and 96 segments seen along its axis: the outline is a regular N-gon whose inner and outer radii differ by the factor cos(π/N).", files, numbers, side_by_side(&images)))
}

pub(super) fn t_junction(st: &mut Studio) -> Result<Panel> {
    let file = path("15-t-junction");
    let sz = size(st);
    let shot = st.shoot_file(&file, |_| {})?;
    let (f, s) = (&shot.frame, &shot.scene);
    let mesh = &s.instances[0].mesh;
    let to_world = s.instances[0].object_to_world.as_dmat4();
    let world = |i: usize| to_world.transform_point3(mesh.positions_object[i].as_dvec3());
    let mut numbers = Vec::new();
    let t_vertex = world(7);
    let t_pixel = pixel_of(&s.camera, sz, t_vertex).unwrap_or((sz.0 / 2, sz.1 / 2));
    let (tx, ty) = t_pixel;
    // The two triangles of the large quad are ids 0 and 1 (the first face's fan).
    let left = (0..tx)
        .rev()
        .find(|&x| matches!(triangle_at(f, x, ty), 0 | 1));
    let right = (tx..sz.0).find(|&x| !matches!(triangle_at(f, x, ty), 0 | 1 | NO_TRIANGLE));
    if let (Some(lx), Some(rx)) = (left, right) {
        let value = |x: u32| {
            let t = triangle_at(f, x, ty);
            let p = on_plane(s, sz, (x, ty), DVec3::ZERO, DVec3::Z);
            (
                rgb(f, x, ty).x,
                gouraud_at(s, mesh.triangles[t as usize], p).x,
            )
        };
        let ((ml, el), (mr, er)) = (value(lx), value(rx));
        numbers.push(Number::closed(
            "colour jump across the edge at the T (red)",
            mr - ml,
            er - el,
            0.004,
            "Gouraud of the T vertex's normal vs of the edge's ends",
        ));
    }
    // Crack pixels: uncovered pixels inside the projected outline of the mesh.
    let corners: Vec<DVec2> = [0usize, 4, 6, 3]
        .iter()
        .map(|&i| project(&s.camera, sz, world(i)))
        .collect();
    let (x0, x1) = (
        corners[0].x.ceil() as u32 + 1,
        (corners[1].x.floor() as u32).saturating_sub(1),
    );
    let (y0, y1) = (
        corners[2].y.ceil() as u32 + 1,
        (corners[0].y.floor() as u32).saturating_sub(1),
    );
    let crack = pixels_where(f, |x, y| {
        (x0..=x1).contains(&x) && (y0..=y1).contains(&y) && !covered(f, x, y)
    })
    .len() as f64;
    let [a, b, c] = [1usize, 7, 2].map(|i| project(&s.camera, sz, world(i)));
    let sliver = 0.5 * (b - a).perp_dot(c - a).abs();
    numbers.push(Number::closed(
        "crack pixels",
        crack,
        sliver,
        (0.1 * sliver).max(6.0),
        "projected area of the sliver 1–7–2",
    ));
    let (marked, zoom) = zoomed(
        &crate::gallery::sheet::image_of(f),
        t_pixel,
        4,
        [255, 220, 0],
    );
    let image = side_by_side(&[
        labelled(marked, "T-junction"),
        labelled(zoom, "× 4 around the T"),
    ]);
    Ok(panel("15-t-junction", "Vertex 7 of the right quads lies (0.06 off) on the edge of the large quad but is not its vertex: the colour jumps across that edge, and the sliver between them is a crack of background pixels.", vec![file], numbers, image))
}

pub(super) fn corrugated(st: &mut Studio) -> Result<Panel> {
    let smooth_file = path("16-corrugated");
    let crease_file = path("16-corrugated-crease");
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let renders = [
        (&smooth_file, ShadingModel::Flat, "flat"),
        (&smooth_file, ShadingModel::Gouraud, "Gouraud"),
        (&smooth_file, ShadingModel::Phong, "Phong"),
        (&crease_file, ShadingModel::Gouraud, "Gouraud, crease 30°"),
    ];
    for (file, model, name) in renders {
        let shot = st.shoot_file(file, with_shading(model))?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let last = s.instances[0].mesh.triangles.len() as u32 - 2;
        // Leave out the end facets (their outer vertices have one facet each).
        let px = pixels_where(f, |x, y| (2..last).contains(&triangle_at(f, x, y)));
        let red = |x: u32, y: u32| rgb(f, x, y).x;
        let contrast = max_over(&px, red) - min_over(&px, red);
        let flat_contrast = {
            let l = match s.lights[0].kind {
                LightKind::Directional { direction_world } => {
                    -direction_world.as_dvec3().normalize()
                }
                LightKind::Point { .. } => DVec3::Y,
            };
            let slope = 0.35f64 / 0.5;
            let n1 = DVec3::new(-slope, 1.0, 0.0).normalize();
            let n2 = DVec3::new(slope, 1.0, 0.0).normalize();
            (s.lights[0].intensity.x * m.diffuse.x) as f64 * (n1.dot(l) - n2.dot(l)).abs()
        };
        let (expected, oracle) = match (model, name) {
            (ShadingModel::Gouraud, "Gouraud") | (ShadingModel::Phong, _) => {
                (0.0, "every vertex normal is vertical")
            }
            _ => (
                flat_contrast,
                "I_p k_d |N₁·L − N₂·L| of the two facet slopes",
            ),
        };
        numbers.push(Number::closed(
            format!("ridge contrast, {name}"),
            contrast,
            expected,
            0.003,
            oracle,
        ));
        images.push(labelled_frame(f, name));
    }
    let bottom = images.split_off(2);
    let image = stacked(&[side_by_side(&images), side_by_side(&bottom)]);
    Ok(panel("16-corrugated", "Vertices only on the ridges and valleys: every averaged normal is vertical, so Gouraud and Phong render the corrugation flat while flat shading shows it; a 30° crease angle restores it.", vec![format!("{smooth_file} with shading = flat, gouraud, phong"), crease_file.clone()], numbers, image))
}

pub(super) fn ellipsoid(st: &mut Studio) -> Result<Panel> {
    let file = path("17-ellipsoid");
    let sz = size(st);
    let correct = st.shoot_file(&file, |_| {})?;
    let naive = st.shoot_file(&file, naive_normals)?;
    let s = &correct.scene;
    let m = material(s, 0);
    let to_world = s.instances[0].object_to_world.as_dmat4();
    let mut numbers = Vec::new();
    let centre = (sz.0 / 2 + sz.0 / 8, sz.1 / 2 - sz.1 / 10);
    let eye = s.camera.eye_world.as_dvec3();
    let dir = pixel_ray(&s.camera, sz, centre.0, centre.1);
    // The ray in object space meets the unit sphere.
    let inverse = to_world.inverse();
    let (o, d) = (
        inverse.transform_point3(eye),
        inverse.transform_vector3(dir),
    );
    let (b, c) = (o.dot(d), o.length_squared() - 1.0);
    let disc = b * b - d.length_squared() * c;
    if disc >= 0.0 {
        let t = (-b - disc.sqrt()) / d.length_squared();
        let p_object = o + d * t;
        let p_world = eye + dir * t;
        let linear = DMat3::from_mat4(to_world);
        let n_correct = (linear.inverse().transpose() * p_object).normalize();
        let n_naive = (linear * p_object).normalize();
        for (shot, n, name, oracle) in [
            (
                &correct,
                n_correct,
                "marked pixel, correct normals (red)",
                "the model with N = (M⁻¹)ᵀ n",
            ),
            (
                &naive,
                n_naive,
                "marked pixel, naive normals (red)",
                "the model with N = M n",
            ),
        ] {
            numbers.push(Number::closed(
                name,
                rgb(&shot.frame, centre.0, centre.1).x,
                colour(s, m, p_world, n).x,
                0.006,
                oracle,
            ));
        }
    }
    let both = pixels_where(&correct.frame, |x, y| {
        covered(&correct.frame, x, y) && covered(&naive.frame, x, y)
    });
    let differ = both
        .iter()
        .filter(|&&(x, y)| {
            let (a, b) = (correct.frame.rgb8(x, y), naive.frame.rgb8(x, y));
            (0..3).any(|k| a[k].abs_diff(b[k]) > 8)
        })
        .count() as f64
        / both.len().max(1) as f64;
    numbers.push(Number::versus_reference(
        "share of pixels more than 8 levels apart",
        differ,
        0.01,
    ));
    let mark = |shot: &Shot, label: &str| {
        let mut image = labelled_frame(&shot.frame, label);
        let (x, y) = (centre.0 as i64, centre.1 as i64);
        crate::text::fill_rect(&mut image, x - 6, y, 4, 1, [255, 220, 0]);
        crate::text::fill_rect(&mut image, x + 3, y, 4, 1, [255, 220, 0]);
        image
    };
    let image = side_by_side(&[
        mark(&correct, "(M⁻¹)ᵀ n: correct"),
        mark(&naive, "M n: naive"),
    ]);
    Ok(panel("17-ellipsoid", "A sphere scaled (1.7, 0.75, 1): normals transformed by the inverse transpose (left) and, wrongly, by the model matrix itself (right) — the light lands in the wrong places.", vec![format!("{file} (and again with naive normals: positions and normals multiplied by the model matrix, normals renormalized)")], numbers, image))
}

/// Bakes each instance's transform into its mesh, multiplying the normals by the model
/// matrix itself instead of its inverse transpose — the naive, wrong transformation.
pub fn naive_normals(scene: &mut Scene) {
    for inst in &mut scene.instances {
        let m = inst.object_to_world;
        let linear = glam::Mat3::from_mat4(m);
        for p in &mut inst.mesh.positions_object {
            *p = m.transform_point3(*p);
        }
        for n in &mut inst.mesh.normals_object {
            *n = (linear * *n).normalize();
        }
        inst.object_to_world = glam::Mat4::IDENTITY;
    }
}
