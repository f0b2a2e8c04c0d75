//! The illumination-model panels (01–09): ambient, Lambert, coloured lights, clamping,
//! attenuation, depth cue, the specular exponent, highlight colour, several lights.

use super::*;

pub(super) fn ambient(st: &mut Studio) -> Result<Panel> {
    let file = path("01-ambient");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let ids = instance_triangles(&shot.scene);
    let f = &shot.frame;
    let mut numbers = Vec::new();
    for (k, name, ch) in [(0, "left sphere, red", 0), (1, "right sphere, blue", 2)] {
        let px = pixels_of(f, &ids[k]);
        let expected = (shot.scene.ambient[ch] * material(&shot.scene, k).ambient[ch]) as f64;
        let measured = mean(px.iter().map(|&(x, y)| rgb(f, x, y)[ch]));
        numbers.push(Number::closed(
            name,
            measured,
            expected,
            1e-4,
            "I_a k_a O_d",
        ));
    }
    let colours: BTreeSet<[u8; 3]> = pixels_where(f, |x, y| covered(f, x, y))
        .iter()
        .map(|&(x, y)| f.rgb8(x, y))
        .collect();
    numbers.push(Number::closed(
        "colours on the spheres",
        colours.len() as f64,
        2.0,
        0.0,
        "one per object",
    ));
    Ok(panel(
        "01-ambient",
        "No light sources: each sphere is one flat colour I_a k_a O_d, with no sign of its shape.",
        vec![file],
        numbers,
        labelled_frame(f, "ambient only"),
    ))
}

pub(super) fn lambert(st: &mut Studio) -> Result<Panel> {
    let file = path("02-lambert");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let f = &shot.frame;
    let px = pixels_where(f, |x, y| covered(f, x, y));
    let m = material(&shot.scene, 0);
    let ambient = (shot.scene.ambient.x * m.ambient.x) as f64;
    let peak = ambient + (shot.scene.lights[0].intensity.x * m.diffuse.x) as f64;
    let red = |x: u32, y: u32| rgb(f, x, y).x;
    let unlit = px
        .iter()
        .filter(|&&(x, y)| red(x, y) <= ambient + 1e-5)
        .count() as f64
        / px.len().max(1) as f64;
    let numbers = vec![
        Number::closed(
            "darkest red (the unlit half)",
            min_over(&px, red),
            ambient,
            1e-4,
            "I_a k_a O_d",
        ),
        Number::closed(
            "brightest red",
            max_over(&px, red),
            peak,
            0.006,
            "I_a k_a O_d + I_p k_d O_d (N·L = 1)",
        ),
        Number::versus_reference("unlit share of the disc", unlit, 0.01),
    ];
    Ok(panel("02-lambert", "One directional light: brightness follows N·L, and the half facing away keeps exactly the ambient value.", vec![file], numbers, labelled_frame(f, "Lambert")))
}

pub(super) fn three_lights(st: &mut Studio) -> Result<Panel> {
    let file = path("03-three-lights");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s, sz) = (
        &shot.frame,
        &shot.scene,
        (shot.frame.width, shot.frame.height),
    );
    let m = material(s, 0);
    let at = |p: (u32, u32)| -> (DVec3, DVec3) {
        let q = on_plane(s, sz, p, DVec3::ZERO, DVec3::Z);
        (rgb(f, p.0, p.1), colour(s, m, q, DVec3::Z))
    };
    let centre = (sz.0 / 2, sz.1 / 2);
    let (c_measured, c_expected) = at(centre);
    let mut numbers = Vec::new();
    for (ch, name) in [
        (0, "centre, red"),
        (1, "centre, green"),
        (2, "centre, blue"),
    ] {
        numbers.push(Number::closed(
            name,
            c_measured[ch],
            c_expected[ch],
            0.004,
            "Σ I_p k_d (N·L) at the wall point",
        ));
    }
    if let Some(p) = pixel_of(&s.camera, sz, DVec3::new(0.0, 0.9, 0.0)) {
        let (measured, expected) = at(p);
        numbers.push(Number::closed(
            "under the red light, red",
            measured.x,
            expected.x,
            0.004,
            "I_a k_a + k_d (N·L = 1)",
        ));
        numbers.push(Number::closed(
            "under the red light, green",
            measured.y,
            expected.y,
            0.004,
            "the green light at 1.85",
        ));
    }
    Ok(panel("03-three-lights", "A red, a green and a blue point light on a white wall: the terms add, red + green = yellow, all three = white.", vec![file], numbers, labelled_frame(f, "R + G + B")))
}

pub(super) fn bright_light(st: &mut Studio) -> Result<Panel> {
    let file = path("04-bright-light");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s) = (&shot.frame, &shot.scene);
    let ids = instance_triangles(s);
    let red = |x: u32, y: u32| rgb(f, x, y).x;
    let i_p = s.lights[0].intensity.x as f64;
    let mut numbers = Vec::new();
    for (k, triangles) in ids.iter().enumerate() {
        let px = pixels_of(f, triangles);
        let m = material(s, k);
        let k_d = m.diffuse.x as f64;
        let peak = ((s.ambient.x * m.ambient.x) as f64 + i_p * k_d).min(1.0);
        let k_d = m.diffuse.x;
        numbers.push(Number::closed(
            format!("peak, k_d = {k_d}"),
            max_over(&px, red),
            peak,
            0.006,
            "min(1, I_a k_a + I_p k_d)",
        ));
        if k > 0 {
            let saturated = px.iter().filter(|&&(x, y)| red(x, y) >= 1.0).count() as f64
                / px.len().max(1) as f64;
            numbers.push(Number::versus_reference(
                format!("saturated share, k_d = {k_d}"),
                saturated,
                0.01,
            ));
        }
    }
    Ok(panel("04-bright-light", "I_p = 3 from the camera's direction on k_d = 0.2, 0.45, 0.8: only the final sum is clamped, so the dark sphere reaches 3 k_d and the others saturate over a growing cap.", vec![file], numbers, labelled_frame(f, "I_p = 3")))
}

pub(super) fn attenuation(st: &mut Studio) -> Result<Panel> {
    let sz = size(st);
    let mut numbers = Vec::new();
    let mut images = Vec::new();
    let mut files = Vec::new();
    for name in ["none", "inverse-square", "mixed"] {
        let file = path(&format!("05-attenuation-{name}"));
        let shot = st.shoot_file(&file, |_| {})?;
        let (f, s) = (&shot.frame, &shot.scene);
        let m = material(s, 0);
        let px = pixels_where(f, |x, y| covered(f, x, y));
        let red = |x: u32, y: u32| rgb(f, x, y).x;
        let [c1, c2, c3] = s.lights[0].attenuation;
        let label = format!("c = ({c1}, {c2}, {c3})");
        if let Some(((x, y), peak)) = argmax(&px, red) {
            let q = on_plane(s, sz, (x, y), DVec3::ZERO, DVec3::Z);
            numbers.push(Number::closed(
                format!("peak, {label}"),
                peak,
                colour(s, m, q, DVec3::Z).x,
                0.003,
                "I_a k_a + k_d min(1, 1/(c1 + c2 d + c3 d²))",
            ));
        }
        if name == "inverse-square" {
            // Where d = 2 from the light: f_att = 1/4, N·L = 1/4.
            let foot = DVec3::new((4.0f64 - 0.25).sqrt(), 0.0, 0.0);
            if let Some(p) = pixel_of(&s.camera, sz, foot) {
                let q = on_plane(s, sz, p, DVec3::ZERO, DVec3::Z);
                numbers.push(Number::closed(
                    format!("at d = 2, {label}"),
                    red(p.0, p.1),
                    colour(s, m, q, DVec3::Z).x,
                    0.003,
                    "I_a k_a + k_d (N·L) / d²",
                ));
            }
        }
        images.push(labelled_frame(f, &label));
        files.push(file);
    }
    Ok(panel("05-attenuation", "A point light 0.5 in front of a wall, f_att = min(1, 1/(c1 + c2 d + c3 d²)): none; 1/d², where min(1, ·) cuts a flat plateau out to d = 1; 1/(1 + 2d²).", files, numbers, side_by_side(&images)))
}

pub(super) fn depth_cue(st: &mut Studio) -> Result<Panel> {
    let file = path("06-depth-cue");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s, sz) = (
        &shot.frame,
        &shot.scene,
        (shot.frame.width, shot.frame.height),
    );
    let mut numbers = Vec::new();
    for k in 0..s.instances.len() {
        let centre = s.instances[k].object_to_world.w_axis.truncate().as_dvec3();
        let Some(p) = pixel_of(&s.camera, sz, centre) else {
            continue;
        };
        let Some((q, n)) = on_sphere(&shot, sz, k, p) else {
            continue;
        };
        let depth =
            (centre - s.camera.eye_world.as_dvec3()).dot(s.camera.forward_world().as_dvec3());
        numbers.push(Number::closed(
            format!("sphere at depth {depth:.0}, red"),
            rgb(f, p.0, p.1).x,
            colour(s, material(s, k), q, n).x,
            0.006,
            "s_o I + (1 − s_o) I_dc, s_o linear from d_f to d_b",
        ));
    }
    Ok(panel("06-depth-cue", "Depth cue: I' = s_o I + (1 − s_o) I_dc with s_o falling from 1 at d_f = 6 to 0.1 at d_b = 22 — the spheres fade into the haze.", vec![file], numbers, labelled_frame(f, "depth cue")))
}

pub(super) fn specular_exponent(st: &mut Studio) -> Result<Panel> {
    let file = path("07-specular-exponent");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let (f, s, sz) = (
        &shot.frame,
        &shot.scene,
        (shot.frame.width, shot.frame.height),
    );
    let ids = instance_triangles(s);
    let green = |x: u32, y: u32| rgb(f, x, y).y;
    let mut numbers = Vec::new();
    let mut areas = Vec::new();
    for (k, triangles) in ids.iter().enumerate() {
        let m = material(s, k);
        let px = pixels_of(f, triangles);
        let half = 0.5 * (m.specular.y * s.lights[0].intensity.y) as f64;
        let area = px.iter().filter(|&&(x, y)| green(x, y) > half).count() as f64;
        areas.push(area);
        numbers.push(Number::versus_reference(
            format!("highlight pixels, n = {}", m.shininess),
            area,
            (0.03 * area).max(3.0),
        ));
        if let Some((p, peak)) = argmax(&px, green) {
            if let Some((q, n)) = on_sphere(&shot, sz, k, p) {
                numbers.push(Number::closed(
                    format!("peak green, n = {}", m.shininess),
                    peak,
                    colour(s, m, q, n).y,
                    0.015,
                    "k_s I_p (R·V)^n at that pixel",
                ));
            }
        }
    }
    let decreasing = areas.windows(2).all(|w| w[1] < w[0]);
    numbers.push(Number::closed(
        "highlight area falls as n grows (1 = yes)",
        decreasing as u8 as f64,
        1.0,
        0.0,
        "(R·V)^n falls with n where R·V < 1",
    ));
    Ok(panel("07-specular-exponent", "k_s (R·V)^n for n = 1, 5, 20, 80, 300: the highlight shrinks and sharpens (highlight = green channel above half its peak).", vec![file], numbers, labelled_frame(f, "n = 1, 5, 20, 80, 300")))
}

/// The specular term per pixel: the render minus the same render without specular.
fn specular_term(with: &Shot, without: &Shot, x: u32, y: u32) -> DVec3 {
    rgb(&with.frame, x, y) - rgb(&without.frame, x, y)
}

pub(super) fn plastic_metal(st: &mut Studio) -> Result<Panel> {
    let file = path("08-plastic-metal");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let matte = st.shoot_file_wide(&file, without_specular)?;
    let ids = instance_triangles(&shot.scene);
    let mut numbers = Vec::new();
    for (k, name) in [(0, "plastic"), (1, "metal")] {
        let px = pixels_of(&shot.frame, &ids[k]);
        let ks = material(&shot.scene, k).specular.as_dvec3();
        if let Some(((x, y), _)) = argmax(&px, |x, y| specular_term(&shot, &matte, x, y).x) {
            let spec = specular_term(&shot, &matte, x, y);
            numbers.push(Number::closed(
                format!("{name} highlight G/R"),
                spec.y / spec.x,
                ks.y / ks.x,
                0.01,
                "k_s O_s green / red",
            ));
            numbers.push(Number::closed(
                format!("{name} highlight B/R"),
                spec.z / spec.x,
                ks.z / ks.x,
                0.01,
                "k_s O_s blue / red",
            ));
        }
    }
    Ok(panel("08-plastic-metal", "Plastic (k_s O_s white) reflects the light's colour; metal (k_s O_s gold) tints its highlight (specular term = render − render without specular).", vec![format!("{file} (and again with specular = 0)")], numbers, labelled_frame(&shot.frame, "plastic | metal")))
}

pub(super) fn several_lights(st: &mut Studio) -> Result<Panel> {
    let file = path("09-several-lights");
    let shot = st.shoot_file_wide(&file, |_| {})?;
    let matte = st.shoot_file_wide(&file, without_specular)?;
    let sz = (shot.frame.width, shot.frame.height);
    let f = &shot.frame;
    let highlights = components(f.width, f.height, |x, y| {
        specular_term(&shot, &matte, x, y).max_element() > 0.1
    });
    let mut numbers = vec![Number::closed(
        "separate highlights",
        highlights as f64,
        shot.scene.lights.len() as f64,
        0.0,
        "one per light",
    )];
    let centre = (sz.0 / 2, sz.1 / 2);
    if let Some((q, n)) = on_sphere(&shot, sz, 0, centre) {
        let expected = colour(&shot.scene, material(&shot.scene, 0), q, n);
        let measured = rgb(f, centre.0, centre.1);
        numbers.push(Number::closed(
            "centre, red",
            measured.x,
            expected.x,
            0.006,
            "the sum over the four lights",
        ));
        numbers.push(Number::closed(
            "centre, blue",
            measured.z,
            expected.z,
            0.006,
            "the sum over the four lights",
        ));
    }
    Ok(panel("09-several-lights", "Four coloured directional lights: the model sums their diffuse and specular terms; each makes its own highlight.", vec![format!("{file} (and again with specular = 0)")], numbers, labelled_frame(f, "four lights")))
}
