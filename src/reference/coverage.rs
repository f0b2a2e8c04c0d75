//! Integer triangle setup, edge functions, the top-left rule and the depth plane
//! (RULES.md §4–§5).

use super::geometry::SnappedVertex;

/// Subpixel steps per pixel, as an integer.
pub const SUBPIXELS: i64 = 256;

/// The centre of pixel row/column `p` in subpixel units: `256 p + 128`.
pub fn pixel_centre(p: u32) -> i64 {
    SUBPIXELS * i64::from(p) + SUBPIXELS / 2
}

/// `(X1−X0)(Y2−Y0) − (X2−X0)(Y1−Y0)`; negative means front-facing.
pub fn signed_area2(v: &[SnappedVertex; 3]) -> i64 {
    (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y)
}

/// The edge from `(x0, y0)` by `(dx, dy)` of a triangle with positive `area2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    pub x0: i64,
    pub y0: i64,
    pub dx: i64,
    pub dy: i64,
    /// `dy < 0 || (dy == 0 && dx > 0)`.
    pub top_left: bool,
}

impl Edge {
    /// The edge from `from` to `to`.
    pub fn new(from: &SnappedVertex, to: &SnappedVertex) -> Self {
        let dx = to.x - from.x;
        let dy = to.y - from.y;
        Edge {
            x0: from.x,
            y0: from.y,
            dx,
            dy,
            top_left: dy < 0 || (dy == 0 && dx > 0),
        }
    }

    /// `E(P) = dx · (P_y − Y_i) − dy · (P_x − X_i)`, positive inside.
    pub fn eval(&self, x: i64, y: i64) -> i64 {
        self.dx * (y - self.y0) - self.dy * (x - self.x0)
    }

    /// The top-left rule: `E > 0 || (E == 0 && top_left)`.
    pub fn includes(&self, x: i64, y: i64) -> bool {
        let e = self.eval(x, y);
        e > 0 || (e == 0 && self.top_left)
    }
}

/// An inclusive rectangle of pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl PixelRect {
    pub fn contains(&self, px: u32, py: u32) -> bool {
        (self.x0..=self.x1).contains(&px) && (self.y0..=self.y1).contains(&py)
    }
}

/// Pixel indices whose centres lie in `[lo, hi]` (subpixels), intersected with `[0, size)`:
/// `[ceil((lo − 128)/256), floor((hi − 128)/256)]`.
fn pixel_span(lo: i64, hi: i64, size: u32) -> Option<(u32, u32)> {
    let half = SUBPIXELS / 2;
    let first = (lo - half + SUBPIXELS - 1).div_euclid(SUBPIXELS).max(0);
    let last = (hi - half).div_euclid(SUBPIXELS).min(i64::from(size) - 1);
    if first > last {
        return None;
    }
    Some((u32::try_from(first).ok()?, u32::try_from(last).ok()?))
}

/// A triangle ready for rasterization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// The vertices with 1 and 2 swapped when needed, so that `area2 > 0`.
    pub vertices: [SnappedVertex; 3],
    /// Twice the area in subpixels², always `> 0`.
    pub area2: i64,
    /// `area2 < 0` before reordering.
    pub front_facing: bool,
    /// Edges `0→1`, `1→2`, `2→0` of the oriented triangle.
    pub edges: [Edge; 3],
    /// The pixels whose centres lie in the bounding box, inside the image.
    pub bbox: PixelRect,
}

/// Sets up a snapped triangle for a `width × height` image; `None` when it has zero area
/// or its bounding box holds no pixel centre of the image.
pub fn setup(vertices: [SnappedVertex; 3], width: u32, height: u32) -> Option<Setup> {
    let signed = signed_area2(&vertices);
    if signed == 0 {
        return None;
    }
    let front_facing = signed < 0;
    let v = if front_facing {
        [vertices[0], vertices[2], vertices[1]]
    } else {
        vertices
    };
    let min_x = v.iter().map(|v| v.x).min()?;
    let max_x = v.iter().map(|v| v.x).max()?;
    let min_y = v.iter().map(|v| v.y).min()?;
    let max_y = v.iter().map(|v| v.y).max()?;
    let (x0, x1) = pixel_span(min_x, max_x, width)?;
    let (y0, y1) = pixel_span(min_y, max_y, height)?;
    Some(Setup {
        vertices: v,
        area2: signed.abs(),
        front_facing,
        edges: [
            Edge::new(&v[0], &v[1]),
            Edge::new(&v[1], &v[2]),
            Edge::new(&v[2], &v[0]),
        ],
        bbox: PixelRect { x0, y0, x1, y1 },
    })
}

impl Setup {
    /// Whether the centre of pixel `(px, py)` is covered (inside the box and all edges).
    pub fn covers(&self, px: u32, py: u32) -> bool {
        let (x, y) = (pixel_centre(px), pixel_centre(py));
        self.bbox.contains(px, py) && self.edges.iter().all(|e| e.includes(x, y))
    }

    /// The depth plane through `(X/256, Y/256, z_fb)` of the three vertices at the centre of
    /// pixel `(px, py)`, clamped to `[0, 1]`.
    ///
    /// Written as `z0 + (E₂₀(P)(z1 − z0) + E₀₁(P)(z2 − z0)) / area2`: the edge function of
    /// the edge opposite a vertex is its (unnormalised) barycentric weight, computed exactly
    /// in integers, so a plane of constant depth gives exactly that depth.
    pub fn depth_at(&self, px: u32, py: u32) -> f64 {
        let (x, y) = (pixel_centre(px), pixel_centre(py));
        let [v0, v1, v2] = self.vertices;
        let weight1 = self.edges[2].eval(x, y) as f64;
        let weight2 = self.edges[0].eval(x, y) as f64;
        let z = v0.z + (weight1 * (v1.z - v0.z) + weight2 * (v2.z - v0.z)) / self.area2 as f64;
        z.clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vertex at pixel coordinates `(x, y)` (multiples of 1/256).
    fn at(x: f64, y: f64) -> SnappedVertex {
        at_z(x, y, 0.5)
    }

    fn at_z(x: f64, y: f64, z: f64) -> SnappedVertex {
        SnappedVertex {
            x: (x * 256.0) as i64,
            y: (y * 256.0) as i64,
            z,
        }
    }

    /// How many of `triangles` cover each pixel of a `w × h` image, and which one (the last).
    fn coverage(triangles: &[[SnappedVertex; 3]], w: u32, h: u32) -> (Vec<u32>, Vec<usize>) {
        let mut count = vec![0; (w * h) as usize];
        let mut owner = vec![usize::MAX; (w * h) as usize];
        for (t, tri) in triangles.iter().enumerate() {
            let Some(s) = setup(*tri, w, h) else { continue };
            for py in 0..h {
                for px in 0..w {
                    if s.covers(px, py) {
                        count[(py * w + px) as usize] += 1;
                        owner[(py * w + px) as usize] = t;
                    }
                }
            }
        }
        (count, owner)
    }

    /// The two triangles of the rectangle `[x0, x1] × [y0, y1]`, counter-clockwise on screen.
    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> [[SnappedVertex; 3]; 2] {
        [
            [at(x0, y0), at(x0, y1), at(x1, y1)],
            [at(x0, y0), at(x1, y1), at(x1, y0)],
        ]
    }

    #[test]
    fn orientation_and_facing() {
        // (0,0) → (0,8) → (8,8) turns counter-clockwise on the image (y down): front.
        let ccw = [at(0.0, 0.0), at(0.0, 8.0), at(8.0, 8.0)];
        assert!(signed_area2(&ccw) < 0);
        let s = setup(ccw, 8, 8).expect("visible");
        assert!(s.front_facing);
        assert_eq!(s.area2, 64 * 256 * 256);
        assert_eq!(s.vertices, [ccw[0], ccw[2], ccw[1]]);
        let cw = [ccw[0], ccw[2], ccw[1]];
        let s = setup(cw, 8, 8).expect("visible");
        assert!(!s.front_facing);
        // Same pixels either way.
        assert_eq!(coverage(&[ccw], 8, 8), coverage(&[cw], 8, 8));
        // Collinear: culled.
        assert!(setup([at(0.0, 0.0), at(1.0, 1.0), at(3.0, 3.0)], 8, 8).is_none());
    }

    #[test]
    fn edge_function_signs_and_top_left_flags() {
        // Oriented (area2 > 0): (0,0), (8,0), (8,8).
        let s = setup([at(0.0, 0.0), at(8.0, 0.0), at(8.0, 8.0)], 8, 8).expect("visible");
        assert!(!s.front_facing);
        // 0→1 horizontal going right: top. 1→2 going down: not. 2→0 going up: left.
        assert_eq!(s.edges.map(|e| e.top_left), [true, false, true]);
        // The opposite vertex is at E = area2.
        assert_eq!(s.edges[0].eval(8 * 256, 8 * 256), s.area2);
        assert_eq!(s.edges[1].eval(0, 0), s.area2);
        assert_eq!(s.edges[2].eval(8 * 256, 0), s.area2);
    }

    #[test]
    fn shared_diagonal_through_pixel_centres_is_covered_once() {
        // The diagonal (0,0)–(8,8) passes through the centres (k + 0.5, k + 0.5).
        let upper_right = [at(0.0, 0.0), at(8.0, 0.0), at(8.0, 8.0)];
        let lower_left = [at(0.0, 0.0), at(8.0, 8.0), at(0.0, 8.0)];
        let (count, owner) = coverage(&[upper_right, lower_left], 8, 8);
        assert!(count.iter().all(|&c| c == 1), "{count:?}");
        // The diagonal is the left edge of the upper-right triangle, so it owns those centres.
        for k in 0..8 {
            assert_eq!(owner[(k * 8 + k) as usize], 0);
        }
        assert_eq!(owner[8], 1); // (0, 1): below the diagonal.
        assert_eq!(owner[1], 0); // (1, 0): above it.
    }

    #[test]
    fn shared_vertical_edge_belongs_to_the_right_side() {
        // x = 3.5 passes through the centres of column 3.
        let mut tris = rect(0.0, 0.0, 3.5, 8.0).to_vec();
        tris.extend(rect(3.5, 0.0, 8.0, 8.0));
        let (count, owner) = coverage(&tris, 8, 8);
        assert!(count.iter().all(|&c| c == 1), "{count:?}");
        for py in 0..8 {
            for px in 0..8 {
                let right = owner[(py * 8 + px) as usize] >= 2;
                assert_eq!(right, px >= 3, "pixel ({px}, {py})");
            }
        }
    }

    #[test]
    fn shared_horizontal_edge_belongs_to_the_lower_side() {
        // y = 4.5 passes through the centres of row 4; it is the top edge of the lower part.
        let mut tris = rect(0.0, 0.0, 8.0, 4.5).to_vec();
        tris.extend(rect(0.0, 4.5, 8.0, 8.0));
        let (count, owner) = coverage(&tris, 8, 8);
        assert!(count.iter().all(|&c| c == 1), "{count:?}");
        for py in 0..8 {
            for px in 0..8 {
                let lower = owner[(py * 8 + px) as usize] >= 2;
                assert_eq!(lower, py >= 4, "pixel ({px}, {py})");
            }
        }
    }

    #[test]
    fn fan_around_a_pixel_centre_covers_it_once() {
        // Eight triangles meeting at the centre of pixel (4, 4), edges through centres.
        let c = (4.5, 4.5);
        let ring = [
            (0.5, 0.5),
            (4.5, 0.5),
            (8.5, 0.5),
            (8.5, 4.5),
            (8.5, 8.5),
            (4.5, 8.5),
            (0.5, 8.5),
            (0.5, 4.5),
        ];
        let tris: Vec<_> = (0..8)
            .map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % 8]);
                [at(c.0, c.1), at(a.0, a.1), at(b.0, b.1)]
            })
            .collect();
        let (count, _) = coverage(&tris, 10, 10);
        for py in 0..10 {
            for px in 0..10 {
                let inside = (0..=8).contains(&px) && (0..=8).contains(&py);
                // Centres on the outer boundary: only the top and left sides are included.
                let on_bottom_or_right = px == 8 || py == 8;
                let want = u32::from(inside && !on_bottom_or_right);
                assert_eq!(count[(py * 10 + px) as usize], want, "pixel ({px}, {py})");
            }
        }
    }

    #[test]
    fn full_screen_quad_covers_every_pixel_once() {
        for (w, h) in [(1, 1), (7, 5), (16, 9)] {
            let (count, _) = coverage(&rect(0.0, 0.0, w as f64, h as f64), w, h);
            assert!(count.iter().all(|&c| c == 1), "{w}x{h}: {count:?}");
        }
    }

    #[test]
    fn bounding_box_uses_pixel_centres_and_the_image() {
        // x ∈ [1.5, 3.49] → centres 1.5, 2.5 → px 1..=2; y ∈ [−5, 2.5] → py 0..=2.
        let s = setup([at(1.5, -5.0), at(3.49, 2.5), at(1.5, 2.5)], 8, 8).expect("visible");
        assert_eq!(
            s.bbox,
            PixelRect {
                x0: 1,
                y0: 0,
                x1: 2,
                y1: 2
            }
        );
        // Between two centres: no pixel.
        assert!(setup([at(1.6, 1.0), at(2.4, 1.0), at(2.0, 3.0)], 8, 8).is_none());
        // Entirely left of the image.
        assert!(setup([at(-9.0, 1.0), at(-1.0, 1.0), at(-2.0, 3.0)], 8, 8).is_none());
    }

    #[test]
    fn depth_plane_at_pixel_centres() {
        // z = 0.1 + 0.01 x + 0.02 y (pixel units) through three vertices.
        let z = |x: f64, y: f64| 0.1 + 0.01 * x + 0.02 * y;
        let tri = [
            at_z(0.0, 0.0, z(0.0, 0.0)),
            at_z(0.0, 16.0, z(0.0, 16.0)),
            at_z(16.0, 0.0, z(16.0, 0.0)),
        ];
        let s = setup(tri, 16, 16).expect("visible");
        for (px, py) in [(0, 0), (3, 7), (10, 2)] {
            let want = z(px as f64 + 0.5, py as f64 + 0.5);
            assert!((s.depth_at(px, py) - want).abs() < 1e-15);
        }
        // Constant depth is exact.
        let flat = [
            at_z(0.0, 0.0, 0.3),
            at_z(0.0, 16.0, 0.3),
            at_z(16.0, 0.0, 0.3),
        ];
        let s = setup(flat, 16, 16).expect("visible");
        assert_eq!(s.depth_at(5, 5), 0.3);
        // Clamped to [0, 1].
        let steep = [
            at_z(0.0, 0.0, -1.0),
            at_z(0.0, 16.0, -1.0),
            at_z(16.0, 0.0, 3.0),
        ];
        let s = setup(steep, 16, 16).expect("visible");
        assert_eq!(s.depth_at(0, 0), 0.0);
        assert_eq!(s.depth_at(15, 0), 1.0);
    }
}
