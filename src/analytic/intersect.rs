//! Ray–surface intersections in f64.
//!
//! Rays start at a world point `o` with a unit direction `d`; a hit is at ray length `t`,
//! `p = o + t d`. The torus is a quartic in `t`: its real roots in the ray's range are
//! isolated between the roots of its derivatives (recursively, down to a line), found by
//! bisection on each bracket, and polished with Newton steps on the implicit function
//! evaluated directly at the point (not through the expanded polynomial).

use super::{plane_basis, AnalyticSurface};
use glam::DVec3;

/// One crossing of a ray with a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray length to the hit.
    pub t: f64,
    /// The outward unit normal at the hit.
    pub normal: DVec3,
    /// `dot(normal, d) < 0`: the ray arrives from the side the normal points to.
    pub front_facing: bool,
}

impl Hit {
    fn new(t: f64, normal: DVec3, d: DVec3) -> Self {
        Hit {
            t,
            normal,
            front_facing: normal.dot(d) < 0.0,
        }
    }
}

/// Every crossing of the ray `origin_world + t d` (`d` unit) with `surface` for `t` in
/// `[range.0, range.1]`, nearest first. Tangent (grazing) contacts are not reported.
pub fn ray_hits(
    surface: &AnalyticSurface,
    origin_world: DVec3,
    d: DVec3,
    range: (f64, f64),
) -> Vec<Hit> {
    let (t_min, t_max) = range;
    if t_min.is_nan() || t_max.is_nan() || t_min > t_max {
        return Vec::new();
    }
    match *surface {
        AnalyticSurface::Sphere { centre, radius } => {
            let o = origin_world - centre.as_dvec3();
            let r = f64::from(radius);
            sphere_roots(o, d, r)
                .into_iter()
                .filter(|t| (t_min..=t_max).contains(t))
                .map(|t| Hit::new(t, ((o + t * d) / r).normalize(), d))
                .collect()
        }
        AnalyticSurface::Torus {
            centre,
            major,
            minor,
        } => {
            let o = origin_world - centre.as_dvec3();
            let (big, small) = (f64::from(major), f64::from(minor));
            torus_roots(o, d, big, small, range)
                .into_iter()
                .map(|t| Hit::new(t, torus_gradient(o + t * d, big, small).normalize(), d))
                .collect()
        }
        AnalyticSurface::Plane {
            point,
            normal,
            half_size,
        } => {
            let (n, u, v) = plane_basis(normal);
            let o = origin_world - point.as_dvec3();
            let nd = n.dot(d);
            if nd == 0.0 {
                return Vec::new();
            }
            let t = -n.dot(o) / nd;
            let q = o + t * d;
            let h = f64::from(half_size);
            if (t_min..=t_max).contains(&t) && u.dot(q).abs() <= h && v.dot(q).abs() <= h {
                vec![Hit::new(t, n, d)]
            } else {
                Vec::new()
            }
        }
    }
}

/// The roots of `|o + t d|² = r²` (`d` unit), ascending; none for a miss or a tangent.
fn sphere_roots(o: DVec3, d: DVec3, r: f64) -> Vec<f64> {
    let b = o.dot(d);
    // |o|² − b² is the squared distance of the centre from the line: no cancellation in c.
    let closest = o - b * d;
    let disc = r * r - closest.length_squared();
    if disc <= 0.0 {
        return Vec::new();
    }
    let c = o.length_squared() - r * r;
    // Stable pair: q = −b − sign(b) √disc, roots q and c / q.
    let q = -b - b.signum() * disc.sqrt();
    let (t0, t1) = if q == 0.0 {
        (-disc.sqrt(), disc.sqrt())
    } else {
        (q, c / q)
    };
    let polish = |t: f64| {
        // One Newton step on g(t) = |o + t d|² − r², g' = 2 (o + t d)·d.
        let p = o + t * d;
        let slope = 2.0 * p.dot(d);
        if slope == 0.0 {
            t
        } else {
            t - (p.length_squared() - r * r) / slope
        }
    };
    let (t0, t1) = (polish(t0.min(t1)), polish(t0.max(t1)));
    vec![t0, t1]
}

/// `(|q|² + R² − r²)² − 4R²(q_x² + q_z²)` for `q` relative to the torus centre.
pub(crate) fn torus_implicit(q: DVec3, major: f64, minor: f64) -> f64 {
    let k = q.length_squared() + major * major - minor * minor;
    k * k - 4.0 * major * major * (q.x * q.x + q.z * q.z)
}

/// The gradient of [`torus_implicit`]: `4 k q − 8 R² (q_x, 0, q_z)`.
pub(crate) fn torus_gradient(q: DVec3, major: f64, minor: f64) -> DVec3 {
    let k = q.length_squared() + major * major - minor * minor;
    4.0 * k * q - 8.0 * major * major * DVec3::new(q.x, 0.0, q.z)
}

/// The roots of the torus quartic along `o + t d` within `range`, ascending.
fn torus_roots(o: DVec3, d: DVec3, major: f64, minor: f64, range: (f64, f64)) -> Vec<f64> {
    // Restrict to the bounding sphere, and expand the quartic about its entry point so
    // that the coefficients stay of the torus's own size however far the eye is.
    let bound = major + minor;
    let entry = sphere_roots(o, d, bound * (1.0 + 1e-9));
    let (Some(&t_in), Some(&t_out)) = (entry.first(), entry.last()) else {
        return Vec::new();
    };
    let (lo, hi) = (t_in.max(range.0), t_out.min(range.1));
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return Vec::new();
    }
    let o_shift = o + lo * d;
    let coefficients = torus_quartic(o_shift, d, major, minor);
    let g = |t: f64| torus_implicit(o + t * d, major, minor);
    let dg = |t: f64| torus_gradient(o + t * d, major, minor).dot(d);
    poly_roots_in(&coefficients, 0.0, hi - lo)
        .into_iter()
        .map(|s| polish_newton(lo + s, &g, &dg))
        .filter(|t| (range.0..=range.1).contains(t))
        .collect()
}

/// Ascending coefficients of `torus_implicit(o + t d)` for a unit `d`.
///
/// With `b = o·d`, `k = |o|² + R² − r²`: `(t² + 2bt + k)² − 4R²((o_x + t d_x)² + (o_z + t d_z)²)`.
fn torus_quartic(o: DVec3, d: DVec3, major: f64, minor: f64) -> [f64; 5] {
    let b = o.dot(d);
    let k = o.length_squared() + major * major - minor * minor;
    let r2 = 4.0 * major * major;
    [
        k * k - r2 * (o.x * o.x + o.z * o.z),
        4.0 * b * k - 2.0 * r2 * (o.x * d.x + o.z * d.z),
        4.0 * b * b + 2.0 * k - r2 * (d.x * d.x + d.z * d.z),
        4.0 * b,
        1.0,
    ]
}

/// Up to four Newton steps on `g`, each kept only if it shrinks `|g|`.
fn polish_newton(mut t: f64, g: &impl Fn(f64) -> f64, dg: &impl Fn(f64) -> f64) -> f64 {
    let mut value = g(t);
    for _ in 0..4 {
        let slope = dg(t);
        if value == 0.0 || slope == 0.0 || !slope.is_finite() {
            break;
        }
        let next = t - value / slope;
        let next_value = g(next);
        if next_value.is_nan() || next_value.abs() >= value.abs() {
            break;
        }
        t = next;
        value = next_value;
    }
    t
}

/// `Σ c_i x^i` by Horner's rule.
fn poly_eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// The real roots of `Σ c_i x^i` in `[lo, hi]`, ascending, where the polynomial changes
/// sign or is exactly zero. Between consecutive roots of the derivative (found the same
/// way) the polynomial is monotone, so each such interval holds at most one root, found by
/// bisection. A root of even multiplicity (a tangent) is found only where the value there
/// is exactly zero.
pub(crate) fn poly_roots_in(c: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    // Drop zero leading coefficients.
    let degree = match c.iter().rposition(|&ci| ci != 0.0) {
        Some(deg) => deg,
        None => return Vec::new(),
    };
    let c = &c[..=degree];
    match degree {
        0 => return Vec::new(),
        1 => {
            let x = -c[0] / c[1];
            return if (lo..=hi).contains(&x) {
                vec![x]
            } else {
                Vec::new()
            };
        }
        _ => {}
    }
    let derivative: Vec<f64> = c
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, &ci)| i as f64 * ci)
        .collect();
    let mut knots = vec![lo];
    knots.extend(poly_roots_in(&derivative, lo, hi));
    knots.push(hi);
    let mut roots: Vec<f64> = Vec::new();
    let push = |x: f64, roots: &mut Vec<f64>| {
        if roots.last() != Some(&x) {
            roots.push(x);
        }
    };
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (fa, fb) = (poly_eval(c, a), poly_eval(c, b));
        if fa == 0.0 {
            push(a, &mut roots);
        } else if fb != 0.0 && (fa < 0.0) != (fb < 0.0) {
            push(bisect(c, a, b, fa), &mut roots);
        }
    }
    if let Some(&last) = knots.last() {
        if poly_eval(c, last) == 0.0 {
            push(last, &mut roots);
        }
    }
    roots
}

/// The sign change of `c` in `[a, b]` (`f(a) = fa`, `f(b)` of the other sign), bisected to
/// the resolution of f64.
fn bisect(c: &[f64], mut a: f64, mut b: f64, mut fa: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let fm = poly_eval(c, m);
        if fm == 0.0 {
            return m;
        }
        if (fm < 0.0) == (fa < 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_roots_are_isolated() {
        // (x − 1)(x − 2)(x − 3)(x − 4) = x⁴ − 10x³ + 35x² − 50x + 24.
        let c = [24.0, -50.0, 35.0, -10.0, 1.0];
        let roots = poly_roots_in(&c, 0.0, 10.0);
        assert_eq!(roots.len(), 4, "{roots:?}");
        for (r, want) in roots.iter().zip([1.0, 2.0, 3.0, 4.0]) {
            assert!((r - want).abs() < 1e-12, "{roots:?}");
        }
        assert_eq!(poly_roots_in(&c, 1.5, 3.5).len(), 2);
        // Close pair: (x − 1)(x − 1.000001)(x² + 1).
        let (p, q) = (1.0, 1.000001);
        let c = [p * q, -(p + q), 1.0 + p * q, -(p + q), 1.0];
        let roots = poly_roots_in(&c, -5.0, 5.0);
        assert_eq!(roots.len(), 2, "{roots:?}");
        // Close roots are ill-conditioned: about √ε of their gap.
        assert!(
            (roots[0] - p).abs() < 1e-9 && (roots[1] - q).abs() < 1e-9,
            "{roots:?}"
        );
        // No real roots.
        assert!(poly_roots_in(&[1.0, 0.0, 1.0, 0.0, 1.0], -9.0, 9.0).is_empty());
    }

    #[test]
    fn sphere_roots_are_stable_far_away() {
        let o = DVec3::new(0.0, 0.0, 1e6);
        let roots = sphere_roots(o, DVec3::NEG_Z, 1.0);
        assert_eq!(roots.len(), 2);
        assert!((roots[0] - (1e6 - 1.0)).abs() < 1e-9);
        assert!((roots[1] - (1e6 + 1.0)).abs() < 1e-9);
        assert!(sphere_roots(DVec3::new(2.0, 0.0, 5.0), DVec3::NEG_Z, 1.0).is_empty());
    }
}
