//! STL, ASCII and binary, read by hand (the format is 30 lines of spec; a crate would
//! not weld with a tolerance nor report line numbers).
//!
//! Binary or ASCII is decided by size, not by the first word: a file of exactly
//! `84 + 50 n` bytes whose header declares `n` triangles is binary even when its
//! 80-byte header starts with `solid` (many CAD exporters write that). Facet normals
//! are ignored; corners are **welded** into shared vertices when their positions agree
//! within [`WELD_TOLERANCE`] of the bounding-box diagonal, so that smooth normals and
//! `--crease-angle` work. Triangles that welding makes degenerate are kept (the
//! rasterizer drops zero-area triangles), so the triangle count is the file's.

use super::raw::RawMesh;
use super::text::finite;
use crate::error::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;

/// Weld tolerance, relative to the bounding-box diagonal.
pub const WELD_TOLERANCE: f32 = 1e-5;

/// True when `bytes` has exactly the size a binary STL header declares.
pub fn is_binary(bytes: &[u8]) -> bool {
    declared_triangles(bytes).is_some_and(|n| 84 + 50 * n as u64 == bytes.len() as u64)
}

fn declared_triangles(bytes: &[u8]) -> Option<u32> {
    let b = bytes.get(80..84)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

fn looks_ascii(bytes: &[u8]) -> bool {
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(0);
    bytes[start..].starts_with(b"solid")
        && bytes[..bytes.len().min(1024)]
            .iter()
            .all(|&b| b.is_ascii_graphic() || b.is_ascii_whitespace())
}

/// Parses an STL file into a welded mesh. `shown` names it in messages.
pub fn parse_stl(bytes: &[u8], shown: &str) -> Result<(RawMesh, Vec<String>)> {
    let mut warnings = Vec::new();
    let corners = if !is_binary(bytes) && looks_ascii(bytes) {
        parse_ascii(bytes, shown)?
    } else {
        parse_binary(bytes, shown, &mut warnings)?
    };
    if corners.is_empty() {
        return Err(Error::load(shown, None, "no facets"));
    }
    let (positions, triangles) = weld(&corners);
    let mesh = RawMesh {
        name: "stl".to_string(),
        positions,
        normals: None,
        colors: None,
        uvs: None,
        texture_file: None,
        triangles,
        faces: Default::default(),
    };
    Ok((mesh, warnings))
}

fn parse_binary(bytes: &[u8], shown: &str, warnings: &mut Vec<String>) -> Result<Vec<[Vec3; 3]>> {
    let Some(n) = declared_triangles(bytes) else {
        return Err(Error::load(
            shown,
            None,
            format!(
                "{} bytes: too short for a binary STL (84-byte header) and not ASCII STL \
                 ('solid ...')",
                bytes.len()
            ),
        ));
    };
    let need = 84 + 50 * n as u64;
    let have = bytes.len() as u64;
    if have < need {
        return Err(Error::load(
            shown,
            None,
            format!(
                "byte 80: binary STL declares {n} triangles ({need} bytes) but the file has \
                 {have} bytes (truncated?)"
            ),
        ));
    }
    if have > need {
        warnings.push(format!(
            "{shown}: {} byte(s) after the {n} declared triangles ignored",
            have - need
        ));
    }
    let header = String::from_utf8_lossy(&bytes[..80]);
    let mut coloured = header.contains("COLOR=");
    let mut corners = Vec::with_capacity(n as usize);
    for t in 0..n as usize {
        let base = 84 + 50 * t;
        let f = |k: usize| {
            let o = base + 12 + 4 * k;
            f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]])
        };
        let tri = [
            Vec3::new(f(0), f(1), f(2)),
            Vec3::new(f(3), f(4), f(5)),
            Vec3::new(f(6), f(7), f(8)),
        ];
        if let Some(k) = tri.iter().position(|p| !p.is_finite()) {
            return Err(Error::load(
                shown,
                None,
                format!(
                    "byte {}: triangle {t} corner {k} is not finite ({})",
                    base + 12 + 12 * k,
                    tri[k]
                ),
            ));
        }
        let attribute = u16::from_le_bytes([bytes[base + 48], bytes[base + 49]]);
        coloured |= attribute & 0x8000 != 0;
        corners.push(tri);
    }
    if coloured {
        warnings.push(format!(
            "{shown}: per-facet colours (attribute bytes / COLOR= header) are not read; \
             the material colour is used"
        ));
    }
    Ok(corners)
}

fn parse_ascii(bytes: &[u8], shown: &str) -> Result<Vec<[Vec3; 3]>> {
    parse_ascii_lines(&String::from_utf8_lossy(bytes), shown)
}

/// ASCII STL, line by line (keywords start lines; `solid` names are free text).
fn parse_ascii_lines(text: &str, shown: &str) -> Result<Vec<[Vec3; 3]>> {
    let err = |line: usize, msg: String| Error::load(shown, Some(line), msg);
    let mut corners = Vec::new();
    let mut facet: Vec<Vec3> = Vec::new();
    let mut in_facet = false;
    let mut last_line = 0;
    for (i, line) in text.split('\n').enumerate() {
        let number = i + 1;
        last_line = number;
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        match keyword {
            "solid" | "endsolid" | "outer" | "endloop" => {}
            "facet" => {
                if in_facet {
                    return Err(err(
                        number,
                        "'facet' inside a facet (missing 'endfacet')".into(),
                    ));
                }
                in_facet = true;
                facet.clear();
            }
            "vertex" => {
                if !in_facet {
                    return Err(err(number, "'vertex' outside a facet".into()));
                }
                let values: Vec<&str> = words.collect();
                if values.len() != 3 {
                    return Err(err(
                        number,
                        format!("vertex has {} numbers (expected x y z)", values.len()),
                    ));
                }
                let mut p = [0.0f32; 3];
                for (slot, v) in p.iter_mut().zip(&values) {
                    let x = finite(v, "vertex").map_err(|m| err(number, m))? as f32;
                    if !x.is_finite() {
                        return Err(err(number, format!("vertex: '{v}' is not finite in f32")));
                    }
                    *slot = x;
                }
                facet.push(Vec3::from_array(p));
            }
            "endfacet" => {
                if !in_facet {
                    return Err(err(number, "'endfacet' without 'facet'".into()));
                }
                if facet.len() < 3 {
                    return Err(err(
                        number,
                        format!("facet has {} vertices (at least 3 needed)", facet.len()),
                    ));
                }
                for k in 1..facet.len() - 1 {
                    corners.push([facet[0], facet[k], facet[k + 1]]);
                }
                in_facet = false;
            }
            other => return Err(err(number, format!("unexpected '{other}' in ASCII STL"))),
        }
    }
    if in_facet {
        return Err(err(
            last_line,
            "file ends inside a facet (truncated?)".into(),
        ));
    }
    Ok(corners)
}

/// Welds corners into shared vertices (see the module documentation).
fn weld(corners: &[[Vec3; 3]]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for p in corners.iter().flatten() {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let tolerance = ((hi - lo).length() * WELD_TOLERANCE).max(f32::MIN_POSITIVE);
    let cell = |p: Vec3| {
        let q = ((p - lo) / tolerance).floor();
        [q.x as i64, q.y as i64, q.z as i64]
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut positions: Vec<Vec3> = Vec::new();
    let mut triangles = Vec::with_capacity(corners.len());
    for tri in corners {
        let mut out = [0u32; 3];
        for (slot, &p) in out.iter_mut().zip(tri) {
            let c = cell(p);
            let mut found = None;
            'search: for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                            if let Some(&v) = list
                                .iter()
                                .find(|&&v| positions[v as usize].distance(p) <= tolerance)
                            {
                                found = Some(v);
                                break 'search;
                            }
                        }
                    }
                }
            }
            *slot = found.unwrap_or_else(|| {
                let v = positions.len() as u32;
                positions.push(p);
                grid.entry(c).or_default().push(v);
                v
            });
        }
        triangles.push(out);
    }
    (positions, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary(tris: &[[[f32; 3]; 3]], header: &[u8]) -> Vec<u8> {
        let mut b = vec![0u8; 80];
        b[..header.len()].copy_from_slice(header);
        b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
        for t in tris {
            b.extend_from_slice(&[0u8; 12]);
            for c in t.iter().flatten() {
                b.extend_from_slice(&c.to_le_bytes());
            }
            b.extend_from_slice(&[0, 0]);
        }
        b
    }

    const QUAD: [[[f32; 3]; 3]; 2] = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.000001, 0.0]],
    ];

    #[test]
    fn binary_with_solid_header_is_binary_and_welds() {
        let (mesh, warnings) = parse_stl(&binary(&QUAD, b"solid trap"), "t.stl").expect("stl");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn ascii_with_crlf_and_tabs() {
        let text = "solid\tname here\r\n facet normal 0 0 1\r\n  outer loop\r\n   vertex 0 0 0\r\n   vertex 1 0 0\r\n   vertex 1 1 0\r\n  endloop\r\n endfacet\r\nendsolid name\r\n";
        let (mesh, _) = parse_stl(text.as_bytes(), "t.stl").expect("ascii");
        assert_eq!(mesh.triangles.len(), 1);
    }

    #[test]
    fn bad_files() {
        let b = binary(&QUAD, b"x");
        let msg = parse_stl(&b[..b.len() - 10], "t.stl")
            .expect_err("short")
            .to_string();
        assert!(
            msg.contains("t.stl: byte 80") && msg.contains("declares 2 triangles"),
            "{msg}"
        );
        let mut huge = binary(&QUAD, b"x");
        huge[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
        let msg = parse_stl(&huge, "t.stl").expect_err("huge").to_string();
        assert!(msg.contains("declares 4294967295"), "{msg}");
        let mut nan = QUAD;
        nan[1][2][1] = f32::NAN;
        let msg = parse_stl(&binary(&nan, b""), "t.stl")
            .expect_err("nan")
            .to_string();
        assert!(
            msg.contains("byte 170") && msg.contains("triangle 1 corner 2"),
            "{msg}"
        );
        let text = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 inf 0\n";
        let msg = parse_stl(text.as_bytes(), "t.stl")
            .expect_err("inf")
            .to_string();
        assert!(
            msg.contains("t.stl:5") && msg.contains("not finite"),
            "{msg}"
        );
        let text = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n";
        let msg = parse_stl(text.as_bytes(), "t.stl")
            .expect_err("cut")
            .to_string();
        assert!(msg.contains("truncated"), "{msg}");
        let msg = parse_stl(b"short", "t.stl").expect_err("tiny").to_string();
        assert!(msg.contains("too short"), "{msg}");
    }
}
