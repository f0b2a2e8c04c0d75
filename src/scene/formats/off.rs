//! OFF (Object File Format, Geomview) and its variants `COFF`, `NOFF`, `CNOFF`,
//! `STOFF`, `4OFF`, read by hand, line by line: `#` starts a comment, blank lines are
//! skipped, the keyword may be preceded by comments and followed by the counts.
//!
//! A vertex line is `x y z [w (4OFF)] [nx ny nz (N)] [r g b [a] (C)] [s t (ST)]`; a face
//! line is `n i_1 … i_n [colour]` (polygons are fan-triangulated and also kept as polygons). Per-vertex colours
//! (floats in [0, 1] or integers 0–255) are rendered as vertex colours; per-face
//! colours are read and not rendered, with a warning. Binary OFF and `nOFF` (other
//! dimensions) are errors.

use super::raw::RawMesh;
use super::text::{content_lines, finite};
use crate::error::{Error, Result};
use glam::Vec3;

/// The prefixes a keyword may have, in order.
struct Keyword {
    texture: bool,
    colour: bool,
    normal: bool,
    homogeneous: bool,
}

fn parse_keyword(word: &str) -> Option<Keyword> {
    let mut rest = word.strip_suffix("OFF")?;
    let mut take = |p: &str| {
        let had = rest.starts_with(p);
        if had {
            rest = &rest[p.len()..];
        }
        had
    };
    let k = Keyword {
        texture: take("ST"),
        colour: take("C"),
        normal: take("N"),
        homogeneous: take("4"),
    };
    if take("n") {
        return None;
    }
    rest.is_empty().then_some(k)
}

/// True for `OFF` and its prefixed variants.
pub fn is_off_keyword(word: &str) -> bool {
    parse_keyword(word).is_some() || word.starts_with("nOFF") || word.ends_with("nOFF")
}

fn colour(values: &[f64]) -> Vec3 {
    let integer = values.iter().any(|&v| v > 1.0) && values.iter().all(|v| v.fract() == 0.0);
    let scale = if integer { 1.0 / 255.0 } else { 1.0 };
    Vec3::new(values[0] as f32, values[1] as f32, values[2] as f32) * scale as f32
}

/// Parses an OFF file. `shown` names it in messages.
pub fn parse_off(bytes: &[u8], shown: &str) -> Result<(RawMesh, Vec<String>)> {
    let text = String::from_utf8_lossy(bytes);
    let err = |line: usize, msg: String| Error::load(shown, Some(line), msg);
    let mut lines = content_lines(&text);
    let Some((kline, first)) = lines.next() else {
        return Err(Error::load(shown, None, "file is empty"));
    };
    let mut words: Vec<&str> = first.split_whitespace().collect();
    let keyword = if words[0].ends_with("OFF") {
        let k = parse_keyword(words[0]).ok_or_else(|| {
            err(
                kline,
                format!(
                    "'{}': only 3-D OFF variants ([ST][C][N][4]OFF) are supported",
                    words[0]
                ),
            )
        })?;
        words.remove(0);
        if words.first() == Some(&"BINARY") {
            return Err(err(kline, "binary OFF is not supported".into()));
        }
        k
    } else {
        Keyword {
            texture: false,
            colour: false,
            normal: false,
            homogeneous: false,
        }
    };
    let (cline, counts) = if words.is_empty() {
        lines
            .next()
            .map(|(n, l)| (n, l.split_whitespace().collect::<Vec<_>>()))
            .ok_or_else(|| err(kline, "no vertex/face counts after the keyword".into()))?
    } else {
        (kline, words)
    };
    if counts.len() < 2 || counts.len() > 3 {
        return Err(err(
            cline,
            "expected the counts 'vertices faces [edges]'".into(),
        ));
    }
    let count = |s: &str, what: &str| {
        s.parse::<u32>().map_err(|_| {
            err(
                cline,
                format!("{what} count '{s}' is not a whole number below 2^32"),
            )
        })
    };
    let nv = count(counts[0], "vertex")?;
    let nf = count(counts[1], "face")?;

    // Vectors grow as lines are read: nothing is allocated from the declared counts.
    let mut mesh = RawMesh {
        name: "off".to_string(),
        ..RawMesh::default()
    };
    let mut normals = Vec::new();
    let mut colours = Vec::new();
    let mut last = cline;
    let per_vertex = 3
        + keyword.homogeneous as usize
        + 3 * keyword.normal as usize
        + 2 * keyword.texture as usize;
    for v in 0..nv {
        let (n, line) = lines.next().ok_or_else(|| {
            err(
                last,
                format!("file ends after {v} of {nv} vertices (truncated?)"),
            )
        })?;
        last = n;
        let what = format!("vertex {v}");
        let values = line
            .split_whitespace()
            .map(|t| finite(t, &what))
            .collect::<std::result::Result<Vec<f64>, String>>()
            .map_err(|m| err(n, m))?;
        let expected_colour = if keyword.colour { 3 } else { 0 };
        if values.len() < per_vertex + expected_colour {
            return Err(err(
                n,
                format!(
                    "{what} has {} numbers, expected at least {}",
                    values.len(),
                    per_vertex + expected_colour
                ),
            ));
        }
        let mut p = Vec3::new(values[0] as f32, values[1] as f32, values[2] as f32);
        let mut k = 3;
        if keyword.homogeneous {
            if values[3] == 0.0 {
                return Err(err(n, format!("{what}: w is zero")));
            }
            p /= values[3] as f32;
            k += 1;
        }
        if !p.is_finite() {
            return Err(err(n, format!("{what}: position is not finite in f32")));
        }
        mesh.positions.push(p);
        if keyword.normal {
            normals.push(Vec3::new(
                values[k] as f32,
                values[k + 1] as f32,
                values[k + 2] as f32,
            ));
            k += 3;
        }
        if keyword.colour {
            colours.push(colour(&values[k..k + 3]).clamp(Vec3::ZERO, Vec3::ONE));
        }
    }
    let mut polygon = Vec::new();
    let mut face_colours = 0usize;
    for f in 0..nf {
        let (n, line) = lines.next().ok_or_else(|| {
            err(
                last,
                format!("file ends after {f} of {nf} faces (truncated?)"),
            )
        })?;
        last = n;
        let what = format!("face {f}");
        let tokens: Vec<&str> = line.split_whitespace().collect();
        let corners: usize = tokens[0].parse().map_err(|_| {
            err(
                n,
                format!("{what}: vertex count '{}' is not a whole number", tokens[0]),
            )
        })?;
        if corners < 3 {
            return Err(err(
                n,
                format!("{what} has {corners} vertices (at least 3 needed)"),
            ));
        }
        if tokens.len() < 1 + corners {
            return Err(err(
                n,
                format!(
                    "{what} declares {corners} vertices but lists {}",
                    tokens.len() - 1
                ),
            ));
        }
        polygon.clear();
        for t in &tokens[1..=corners] {
            let i: u32 = t.parse().ok().filter(|&i| i < nv).ok_or_else(|| {
                err(
                    n,
                    format!("{what}: vertex index '{t}' is out of range (there are {nv} vertices)"),
                )
            })?;
            polygon.push(i);
        }
        let extra = tokens.len() - 1 - corners;
        if !matches!(extra, 0 | 1 | 3 | 4) {
            return Err(err(
                n,
                format!("{what}: {extra} numbers after the indices (a colour is 1, 3 or 4)"),
            ));
        }
        if extra > 0 {
            face_colours += 1;
        }
        mesh.push_face(&polygon);
    }
    if let Some((n, _)) = lines.next() {
        return Err(err(
            n,
            format!("unexpected data after the {nf} declared faces"),
        ));
    }
    if mesh.triangles.is_empty() {
        return Err(Error::load(
            shown,
            None,
            format!("no faces (the file has {nv} vertices)"),
        ));
    }
    let mut warnings = Vec::new();
    if keyword.normal {
        mesh.normals = Some(normals);
    }
    if keyword.colour {
        mesh.colors = Some(colours);
    }
    if face_colours > 0 {
        warnings.push(format!(
            "{shown}: per-face colours ({face_colours} faces) are read but not yet rendered; \
             the material colour is used"
        ));
    }
    if keyword.texture {
        warnings.push(format!(
            "{shown}: texture coordinates (ST) are read but not rendered"
        ));
    }
    Ok((mesh, warnings))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> String {
        parse_off(text.as_bytes(), "t.off")
            .expect_err("bad")
            .to_string()
    }

    #[test]
    fn coff_with_comments_and_polygons() {
        let text = "# lead\nCOFF # inline\n\n4 2 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n1 1 0 0 0 1 1\n0 1 0 255 255 255 255\n3 0 1 2\n3 0 2 3 1 0 0\n";
        let (mesh, warnings) = parse_off(text.as_bytes(), "t.off").expect("coff");
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        let colours = mesh.colors.expect("colours");
        assert_eq!(colours[0], Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(colours[3], Vec3::ONE);
        // Vertex colours are rendered: the one warning is about the per-face colour.
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("per-face colours"), "{warnings:?}");
        let (mesh, _) = parse_off(
            b"OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n5 0 1 2 3 0\n",
            "t.off",
        )
        .expect("same-line counts");
        assert_eq!(mesh.triangles.len(), 3);
    }

    #[test]
    fn bad_files_name_the_line() {
        let msg = error("OFF\n3 1 0\n0 0 0\n1 0 0\n");
        assert!(
            msg.contains("t.off:4") && msg.contains("after 2 of 3 vertices"),
            "{msg}"
        );
        let msg = error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
        assert!(
            msg.contains("t.off:6") && msg.contains("'3' is out of range"),
            "{msg}"
        );
        let msg = error("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
        assert!(
            msg.contains("t.off:4") && msg.contains("not finite"),
            "{msg}"
        );
        let msg = error("OFF\n4000000000 4000000000 0\n0 0 0\n");
        assert!(msg.contains("after 1 of 4000000000"), "{msg}");
        let msg = error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
        assert!(msg.contains("at least 3"), "{msg}");
        let msg = error("OFF BINARY\n");
        assert!(msg.contains("binary OFF"), "{msg}");
        let msg = error("OFF\n3 x 0\n");
        assert!(
            msg.contains("t.off:2") && msg.contains("face count 'x'"),
            "{msg}"
        );
    }
}
