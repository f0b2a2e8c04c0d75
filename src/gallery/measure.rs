//! Measuring rendered frames: pixel colours and coverage, which instance a pixel shows,
//! where a world point lands on the image, and the ray through a pixel centre.

use crate::frame::{Frame, NO_TRIANGLE};
use crate::scene::{Camera, Scene};
use glam::{DVec2, DVec3, DVec4};
use std::ops::Range;

/// Linear colour of pixel `(x, y)` (the frame must keep it; black otherwise).
pub fn rgb(frame: &Frame, x: u32, y: u32) -> DVec3 {
    let i = (y * frame.width + x) as usize;
    frame
        .linear_rgb
        .as_ref()
        .and_then(|c| c.get(i))
        .map_or(DVec3::ZERO, |c| {
            DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)
        })
}

/// Visible triangle id at `(x, y)`, [`NO_TRIANGLE`] where uncovered or unknown.
pub fn triangle_at(frame: &Frame, x: u32, y: u32) -> u32 {
    let i = (y * frame.width + x) as usize;
    frame
        .visibility
        .as_ref()
        .and_then(|v| v.get(i))
        .copied()
        .unwrap_or(NO_TRIANGLE)
}

/// True when a triangle covers `(x, y)`.
pub fn covered(frame: &Frame, x: u32, y: u32) -> bool {
    triangle_at(frame, x, y) != NO_TRIANGLE
}

/// The triangle ids of each instance (ids count over the instances in order).
pub fn instance_triangles(scene: &Scene) -> Vec<Range<u32>> {
    let mut start = 0u32;
    scene
        .instances
        .iter()
        .map(|i| {
            let end = start + i.mesh.triangles.len() as u32;
            let range = start..end;
            start = end;
            range
        })
        .collect()
}

/// Every pixel `(x, y)` where `keep` holds, row by row.
pub fn pixels_where(frame: &Frame, keep: impl Fn(u32, u32) -> bool) -> Vec<(u32, u32)> {
    (0..frame.height)
        .flat_map(|y| (0..frame.width).map(move |x| (x, y)))
        .filter(|&(x, y)| keep(x, y))
        .collect()
}

/// The pixels showing a triangle of `ids`.
pub fn pixels_of(frame: &Frame, ids: &Range<u32>) -> Vec<(u32, u32)> {
    pixels_where(frame, |x, y| ids.contains(&triangle_at(frame, x, y)))
}

/// The pixel among `pixels` where `value` is largest (the first such), with the value.
pub fn argmax(pixels: &[(u32, u32)], value: impl Fn(u32, u32) -> f64) -> Option<((u32, u32), f64)> {
    pixels.iter().fold(None, |best, &(x, y)| {
        let v = value(x, y);
        match best {
            Some((_, b)) if b >= v => best,
            _ => Some(((x, y), v)),
        }
    })
}

/// Smallest `value` over `pixels` (+∞ for none).
pub fn min_over(pixels: &[(u32, u32)], value: impl Fn(u32, u32) -> f64) -> f64 {
    pixels
        .iter()
        .map(|&(x, y)| value(x, y))
        .fold(f64::INFINITY, f64::min)
}

/// Largest `value` over `pixels` (−∞ for none).
pub fn max_over(pixels: &[(u32, u32)], value: impl Fn(u32, u32) -> f64) -> f64 {
    pixels
        .iter()
        .map(|&(x, y)| value(x, y))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Where `p_world` lands on a `width × height` image of `camera`, in pixel units (x
/// right, y down; pixel `(i, j)` spans `[i, i + 1) × [j, j + 1)`).
pub fn project(camera: &Camera, (width, height): (u32, u32), p_world: DVec3) -> DVec2 {
    let clip = camera
        .world_rel_to_clip(width as f32 / height as f32)
        .as_dmat4()
        * DVec4::from((p_world - camera.eye_world.as_dvec3(), 1.0));
    let ndc = DVec2::new(clip.x / clip.w, clip.y / clip.w);
    DVec2::new(
        (ndc.x + 1.0) * 0.5 * width as f64,
        (ndc.y + 1.0) * 0.5 * height as f64,
    )
}

/// The pixel containing the projection of `p_world`, when it is on the image.
pub fn pixel_of(camera: &Camera, size: (u32, u32), p_world: DVec3) -> Option<(u32, u32)> {
    let p = project(camera, size, p_world);
    (p.x >= 0.0 && p.y >= 0.0 && p.x < size.0 as f64 && p.y < size.1 as f64)
        .then_some((p.x as u32, p.y as u32))
}

/// Unit direction (world space) of the ray from the eye through the centre of pixel
/// `(x, y)`.
pub fn pixel_ray(camera: &Camera, (width, height): (u32, u32), x: u32, y: u32) -> DVec3 {
    let f = camera.forward_world().as_dvec3();
    let right = f.cross(camera.up_world.as_dvec3()).normalize();
    let up = right.cross(f);
    let tan_half = ((camera.fov_y_degrees as f64).to_radians() * 0.5).tan();
    let aspect = width as f64 / height as f64;
    let ndc_x = 2.0 * (x as f64 + 0.5) / width as f64 - 1.0;
    let ndc_y = 2.0 * (y as f64 + 0.5) / height as f64 - 1.0;
    (f + right * (ndc_x * tan_half * aspect) - up * (ndc_y * tan_half)).normalize()
}

/// Nearest hit `(point, unit outward normal)` of the ray `origin + t dir` (t > 0) with
/// the sphere of `centre` and `radius`.
pub fn ray_sphere(origin: DVec3, dir: DVec3, centre: DVec3, radius: f64) -> Option<(DVec3, DVec3)> {
    let oc = origin - centre;
    let b = oc.dot(dir);
    let c = oc.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > 0.0).then(|| {
        let p = origin + dir * t;
        (p, (p - centre) / radius)
    })
}

/// Number of 4-connected groups of the pixels where `inside` holds.
pub fn components(width: u32, height: u32, inside: impl Fn(u32, u32) -> bool) -> usize {
    let mut seen = vec![false; (width * height) as usize];
    let mut count = 0;
    for y0 in 0..height {
        for x0 in 0..width {
            if seen[(y0 * width + x0) as usize] || !inside(x0, y0) {
                continue;
            }
            count += 1;
            let mut stack = vec![(x0, y0)];
            seen[(y0 * width + x0) as usize] = true;
            while let Some((x, y)) = stack.pop() {
                let neighbours = [
                    (x.wrapping_sub(1), y),
                    (x + 1, y),
                    (x, y.wrapping_sub(1)),
                    (x, y + 1),
                ];
                for (nx, ny) in neighbours {
                    if nx < width
                        && ny < height
                        && !seen[(ny * width + nx) as usize]
                        && inside(nx, ny)
                    {
                        seen[(ny * width + nx) as usize] = true;
                        stack.push((nx, ny));
                    }
                }
            }
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn projection_and_pixel_ray_agree() {
        let camera = Camera {
            eye_world: Vec3::new(0.5, 1.0, 6.0),
            target_world: Vec3::ZERO,
            up_world: Vec3::Y,
            fov_y_degrees: 30.0,
            near: 0.5,
            far: 20.0,
            ortho_height: None,
        };
        let size = (320, 240);
        for (x, y) in [(0, 0), (160, 120), (319, 17)] {
            let dir = pixel_ray(&camera, size, x, y);
            let p = camera.eye_world.as_dvec3() + dir * 5.0;
            let back = project(&camera, size, p);
            assert!(
                (back - DVec2::new(x as f64 + 0.5, y as f64 + 0.5)).length() < 1e-4,
                "{back}"
            );
        }
        let hit = ray_sphere(DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z, DVec3::ZERO, 1.0);
        assert_eq!(hit, Some((DVec3::new(0.0, 0.0, 1.0), DVec3::Z)));
        assert_eq!(components(4, 1, |x, _| x != 1), 2);
    }
}
