//! PLY (Stanford polygon file), ASCII and binary little/big endian, read by hand: the
//! crates available either cannot read binary big-endian doubles, mixed polygon list
//! lengths and `tristrips` together, or allocate from the header's counts.
//!
//! Read: `vertex` `x y z` (any scalar type), `nx ny nz`, colours `red green blue`
//! (also `r g b`, `diffuse_red ...`; integers are scaled by their type's maximum);
//! `face` with a list `vertex_indices` or `vertex_index` (polygons fan-triangulated and also kept as polygons);
//! `tristrips` with a list `vertex_indices`, strips separated by −1, turned into
//! triangles with alternating winding (degenerate joins dropped). Other elements and
//! properties are read and skipped with a warning naming them; texture coordinates,
//! per-face colours and `TextureFile` comments are reported as read but not rendered.
//!
//! The vertex element must come before `face` / `tristrips` (as in every exporter),
//! so each index is checked where it is read.

use super::raw::RawMesh;
use super::text::Tokens;
use crate::error::{Error, Result};
use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// The factor that maps a colour of this type onto [0, 1].
    fn colour_scale(self) -> f64 {
        match self {
            Scalar::U8 | Scalar::I8 => 1.0 / 255.0,
            Scalar::U16 | Scalar::I16 => 1.0 / 65535.0,
            Scalar::U32 | Scalar::I32 => 1.0 / 4294967295.0,
            Scalar::F32 | Scalar::F64 => 1.0,
        }
    }
}

#[derive(Clone, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    line: usize,
    props: Vec<Property>,
}

impl Element {
    fn find(&self, names: &[&str]) -> Option<usize> {
        self.props
            .iter()
            .position(|p| names.contains(&p.name.as_str()))
    }

    /// Fewest bytes one element takes in a binary body (lists empty).
    fn min_binary_size(&self) -> usize {
        self.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => s.size(),
                Kind::List { count, .. } => count.size(),
            })
            .sum()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    texture_files: Vec<String>,
    /// Byte offset of the body and the 1-based line it starts on.
    body_offset: usize,
    body_line: usize,
}

fn parse_header(bytes: &[u8], shown: &str) -> Result<Header> {
    let err = |line: usize, msg: String| Error::load(shown, Some(line), msg);
    let mut pos = 0usize;
    let mut line_no = 0usize;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut texture_files = Vec::new();
    loop {
        let Some(len) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(Error::load(
                shown,
                None,
                "the PLY header has no 'end_header' line (truncated file?)",
            ));
        };
        let raw = &bytes[pos..pos + len];
        pos += len + 1;
        line_no += 1;
        let text = String::from_utf8_lossy(raw);
        let words: Vec<&str> = text.split_whitespace().collect();
        if line_no == 1 {
            if words != ["ply"] {
                return Err(err(1, "the first line is not 'ply'".into()));
            }
            continue;
        }
        match words.first().copied() {
            None => {}
            Some("end_header") => break,
            Some("comment") | Some("obj_info")
                if words
                    .get(1)
                    .is_some_and(|w| w.eq_ignore_ascii_case("TextureFile")) =>
            {
                let name = text.trim().splitn(3, char::is_whitespace).nth(2);
                texture_files.push(name.unwrap_or("").trim().to_string());
            }
            Some("comment") | Some("obj_info") => {}
            Some("format") => {
                encoding = Some(match words.get(1).copied() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::Little,
                    Some("binary_big_endian") => Encoding::Big,
                    other => {
                        return Err(err(
                            line_no,
                            format!("unknown PLY format '{}'", other.unwrap_or("")),
                        ))
                    }
                });
            }
            Some("element") => {
                let (Some(name), Some(count), None) = (words.get(1), words.get(2), words.get(3))
                else {
                    return Err(err(line_no, "expected 'element NAME COUNT'".into()));
                };
                let count: u64 = count.parse().map_err(|_| {
                    err(
                        line_no,
                        format!("element '{name}': count '{count}' is not a whole number"),
                    )
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    line: line_no,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let Some(element) = elements.last_mut() else {
                    return Err(err(line_no, "'property' before any 'element'".into()));
                };
                let bad_type = |t: &str| err(line_no, format!("unknown property type '{t}'"));
                let (kind, name) = match words.as_slice() {
                    [_, "list", count, item, name] => (
                        Kind::List {
                            count: Scalar::parse(count).ok_or_else(|| bad_type(count))?,
                            item: Scalar::parse(item).ok_or_else(|| bad_type(item))?,
                        },
                        name,
                    ),
                    [_, ty, name] => (
                        Kind::Scalar(Scalar::parse(ty).ok_or_else(|| bad_type(ty))?),
                        name,
                    ),
                    _ => {
                        return Err(err(
                            line_no,
                            "expected 'property TYPE NAME' or 'property list COUNT ITEM NAME'"
                                .into(),
                        ))
                    }
                };
                if let Kind::List { count, .. } = kind {
                    if !count.is_integer() {
                        return Err(err(line_no, "a list count must be an integer type".into()));
                    }
                }
                element.props.push(Property {
                    name: name.to_string(),
                    kind,
                });
            }
            Some(other) => {
                return Err(err(line_no, format!("unknown PLY header line '{other}'")));
            }
        }
    }
    let encoding =
        encoding.ok_or_else(|| Error::load(shown, None, "the PLY header has no 'format' line"))?;
    Ok(Header {
        encoding,
        elements,
        texture_files,
        body_offset: pos,
        body_line: line_no + 1,
    })
}

/// The body: ASCII tokens or binary bytes.
enum Body<'a> {
    Ascii(Tokens<'a>),
    Binary {
        bytes: &'a [u8],
        pos: usize,
        big: bool,
    },
}

impl Body<'_> {
    fn read(&mut self, s: Scalar) -> std::result::Result<f64, String> {
        match self {
            Body::Ascii(tokens) => {
                let (token, _) = tokens
                    .next_token()
                    .ok_or_else(|| "unexpected end of file".to_string())?;
                let v: f64 = token
                    .parse()
                    .map_err(|_| format!("'{token}' is not a number"))?;
                if s.is_integer() && v.fract() != 0.0 {
                    return Err(format!("'{token}' is not a whole number"));
                }
                Ok(v)
            }
            Body::Binary { bytes, pos, big } => {
                let n = s.size();
                let Some(chunk) = bytes.get(*pos..*pos + n) else {
                    return Err(format!(
                        "unexpected end of file ({} byte(s) left, {n} needed)",
                        bytes.len() - *pos
                    ));
                };
                *pos += n;
                let mut b = [0u8; 8];
                b[..n].copy_from_slice(chunk);
                if *big {
                    b[..n].reverse();
                }
                Ok(match s {
                    Scalar::I8 => b[0] as i8 as f64,
                    Scalar::U8 => b[0] as f64,
                    Scalar::I16 => i16::from_le_bytes([b[0], b[1]]) as f64,
                    Scalar::U16 => u16::from_le_bytes([b[0], b[1]]) as f64,
                    Scalar::I32 => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
                    Scalar::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
                    Scalar::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
                    Scalar::F64 => f64::from_le_bytes(b),
                })
            }
        }
    }

    /// Bytes not read yet (ASCII: an upper bound).
    fn remaining(&self, total: usize) -> usize {
        match self {
            Body::Ascii(_) => total,
            Body::Binary { bytes, pos, .. } => bytes.len() - pos,
        }
    }

    fn error(&self, shown: &str, what: &str, msg: String) -> Error {
        match self {
            Body::Ascii(tokens) => {
                Error::load(shown, Some(tokens.line()), format!("{what}: {msg}"))
            }
            Body::Binary { pos, .. } => {
                Error::load(shown, None, format!("byte {pos}: {what}: {msg}"))
            }
        }
    }

    fn read_list(
        &mut self,
        count: Scalar,
        item: Scalar,
        out: &mut Vec<f64>,
    ) -> std::result::Result<(), String> {
        out.clear();
        let n = self.read(count)?;
        if n < 0.0 {
            return Err(format!("list length {n} is negative"));
        }
        if let Body::Binary { bytes, pos, .. } = self {
            let need = n * item.size() as f64;
            if need > (bytes.len() - *pos) as f64 {
                return Err(format!(
                    "list of {n} items needs {need} bytes but only {} are left",
                    bytes.len() - *pos
                ));
            }
        }
        for _ in 0..n as u64 {
            out.push(self.read(item)?);
        }
        Ok(())
    }
}

/// What a `vertex` element's properties mean.
struct VertexLayout {
    position: [usize; 3],
    normal: Option<[usize; 3]>,
    colour: Option<([usize; 3], f64)>,
    /// Per-vertex texture coordinates (`s t`, `u v` or `texture_u texture_v`).
    uv: Option<[usize; 2]>,
}

fn vertex_layout(e: &Element, shown: &str) -> Result<VertexLayout> {
    let scalar = |names: &[&str]| -> Option<(usize, Scalar)> {
        let i = e.find(names)?;
        match e.props[i].kind {
            Kind::Scalar(s) => Some((i, s)),
            Kind::List { .. } => None,
        }
    };
    let three = |a: &[&str], b: &[&str], c: &[&str]| match (scalar(a), scalar(b), scalar(c)) {
        (Some(x), Some(y), Some(z)) => Some(([x.0, y.0, z.0], x.1)),
        _ => None,
    };
    let (position, _) = three(&["x"], &["y"], &["z"]).ok_or_else(|| {
        Error::load(
            shown,
            Some(e.line),
            "the vertex element has no scalar x, y and z properties",
        )
    })?;
    let normal = three(&["nx"], &["ny"], &["nz"]).map(|(i, _)| i);
    let colour = three(
        &["red", "r", "diffuse_red"],
        &["green", "g", "diffuse_green"],
        &["blue", "b", "diffuse_blue"],
    )
    .map(|(i, s)| (i, s.colour_scale()));
    let uv = match (
        scalar(&["s", "u", "texture_u"]),
        scalar(&["t", "v", "texture_v"]),
    ) {
        (Some(a), Some(b)) => Some([a.0, b.0]),
        _ => None,
    };
    Ok(VertexLayout {
        position,
        normal,
        colour,
        uv,
    })
}

/// Appends the triangles of one strip to `mesh`, each a face of its own.
fn push_strip(strip: &[u32], mesh: &mut RawMesh) {
    let mut triangles = Vec::new();
    strip_triangles(strip, &mut triangles);
    for t in triangles {
        mesh.push_face(&t);
    }
}

/// Appends the triangles of one strip (alternating winding, degenerate joins dropped).
fn strip_triangles(strip: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 0..strip.len().saturating_sub(2) {
        let (a, b, c) = (strip[k], strip[k + 1], strip[k + 2]);
        if a == b || b == c || a == c {
            continue;
        }
        out.push(if k % 2 == 0 { [a, b, c] } else { [b, a, c] });
    }
}

/// Parses a whole PLY file. `shown` names it in errors and warnings.
pub fn parse_ply(bytes: &[u8], shown: &str) -> Result<(RawMesh, Vec<String>)> {
    let header = parse_header(bytes, shown)?;
    let mut warnings = Vec::new();
    let body_bytes = &bytes[header.body_offset..];
    let body_text;
    let mut body = match header.encoding {
        Encoding::Ascii => {
            body_text = String::from_utf8_lossy(body_bytes);
            Body::Ascii(Tokens::new(&body_text, header.body_line, None))
        }
        e => Body::Binary {
            bytes,
            pos: header.body_offset,
            big: e == Encoding::Big,
        },
    };
    let total = body_bytes.len();
    let mut mesh = RawMesh::default();
    let mut vertices_read = false;
    let mut list = Vec::new();
    let mut polygon: Vec<u32> = Vec::new();
    let mut skipped = Vec::new();
    let mut unused = Vec::new();

    for e in &header.elements {
        // No allocation from the declared count before checking it against the data.
        let min = match header.encoding {
            Encoding::Ascii => e.props.len().max(1).saturating_mul(2) - 1,
            _ => e.min_binary_size(),
        } as u64;
        let remaining = body.remaining(total) as u64;
        if e.count.saturating_mul(min) > remaining.saturating_add(1) {
            return Err(Error::load(
                shown,
                Some(e.line),
                format!(
                    "element '{}' declares {} items (at least {} bytes) but only {remaining} \
                     bytes follow the header",
                    e.name,
                    e.count,
                    e.count.saturating_mul(min)
                ),
            ));
        }
        let count = e.count as usize;
        match e.name.as_str() {
            "vertex" => {
                if vertices_read {
                    return Err(Error::load(shown, Some(e.line), "a second vertex element"));
                }
                if e.count > u32::MAX as u64 {
                    return Err(Error::load(shown, Some(e.line), "more than 2^32 vertices"));
                }
                vertices_read = true;
                let layout = vertex_layout(e, shown)?;
                let used: Vec<usize> = layout
                    .position
                    .iter()
                    .chain(layout.normal.iter().flatten())
                    .chain(layout.colour.iter().flat_map(|(c, _)| c.iter()))
                    .chain(layout.uv.iter().flatten())
                    .copied()
                    .collect();
                for (i, p) in e.props.iter().enumerate() {
                    if !used.contains(&i)
                        && !["alpha", "a", "diffuse_alpha"].contains(&p.name.as_str())
                    {
                        unused.push(format!("vertex '{}'", p.name));
                    }
                }
                mesh.positions.reserve_exact(count);
                let mut normals = layout.normal.map(|_| Vec::with_capacity(count));
                let mut colours = layout.colour.map(|_| Vec::with_capacity(count));
                let mut uvs = layout.uv.map(|_| Vec::with_capacity(count));
                let mut values = vec![0.0f64; e.props.len()];
                for v in 0..count {
                    let what = format!("vertex {v}");
                    for (slot, p) in values.iter_mut().zip(&e.props) {
                        *slot = match p.kind {
                            Kind::Scalar(s) => body.read(s),
                            Kind::List { count, item } => {
                                body.read_list(count, item, &mut list).map(|_| 0.0)
                            }
                        }
                        .map_err(|m| body.error(shown, &what, m))?;
                    }
                    let get3 = |i: [usize; 3]| {
                        Vec3::new(
                            values[i[0]] as f32,
                            values[i[1]] as f32,
                            values[i[2]] as f32,
                        )
                    };
                    let p = get3(layout.position);
                    if !p.is_finite() {
                        return Err(body.error(
                            shown,
                            &what,
                            format!("position {p} is not finite"),
                        ));
                    }
                    mesh.positions.push(p);
                    if let (Some(n), Some(i)) = (normals.as_mut(), layout.normal) {
                        n.push(get3(i));
                    }
                    if let (Some(c), Some((i, scale))) = (colours.as_mut(), layout.colour) {
                        let rgb = Vec3::new(
                            (values[i[0]] * scale) as f32,
                            (values[i[1]] * scale) as f32,
                            (values[i[2]] * scale) as f32,
                        );
                        c.push(rgb.clamp(Vec3::ZERO, Vec3::ONE));
                    }
                    if let (Some(t), Some(i)) = (uvs.as_mut(), layout.uv) {
                        t.push(glam::Vec2::new(values[i[0]] as f32, values[i[1]] as f32));
                    }
                }
                mesh.normals = normals;
                mesh.colors = colours;
                mesh.uvs = uvs.filter(|t| t.iter().all(|t| t.is_finite()));
            }
            "face" | "tristrips" => {
                let strips = e.name == "tristrips";
                let Some(index_prop) = e.find(&["vertex_indices", "vertex_index"]) else {
                    return Err(Error::load(
                        shown,
                        Some(e.line),
                        format!("the {} element has no vertex_indices list", e.name),
                    ));
                };
                if !vertices_read {
                    return Err(Error::load(
                        shown,
                        Some(e.line),
                        format!("the {} element comes before the vertex element", e.name),
                    ));
                }
                for (i, p) in e.props.iter().enumerate() {
                    if i != index_prop {
                        unused.push(format!("{} '{}'", e.name, p.name));
                    }
                }
                let nv = mesh.positions.len();
                for f in 0..count {
                    let what = format!("{} {f}", if strips { "strip" } else { "face" });
                    for (i, p) in e.props.iter().enumerate() {
                        match p.kind {
                            Kind::Scalar(s) => body.read(s).map(|_| ()),
                            Kind::List { count, item } => body.read_list(count, item, &mut list),
                        }
                        .map_err(|m| body.error(shown, &what, m))?;
                        if i != index_prop {
                            continue;
                        }
                        if matches!(p.kind, Kind::Scalar(_)) {
                            return Err(body.error(
                                shown,
                                &what,
                                "vertex_indices is not a list".into(),
                            ));
                        }
                        polygon.clear();
                        for &index in &list {
                            if strips && index == -1.0 {
                                push_strip(&polygon, &mut mesh);
                                polygon.clear();
                                continue;
                            }
                            if !(index >= 0.0 && index < nv as f64) {
                                return Err(body.error(
                                    shown,
                                    &what,
                                    format!("vertex index {index} is out of range (there are {nv} vertices)"),
                                ));
                            }
                            polygon.push(index as u32);
                        }
                        if strips {
                            push_strip(&polygon, &mut mesh);
                        } else if polygon.len() < 3 {
                            return Err(body.error(
                                shown,
                                &what,
                                format!("has {} vertices (at least 3 needed)", polygon.len()),
                            ));
                        } else {
                            mesh.push_face(&polygon);
                        }
                    }
                }
            }
            other => {
                skipped.push(format!("'{other}' ({})", e.count));
                let what = format!("element '{other}'");
                for _ in 0..count {
                    for p in &e.props {
                        match p.kind {
                            Kind::Scalar(s) => body.read(s).map(|_| ()),
                            Kind::List { count, item } => body.read_list(count, item, &mut list),
                        }
                        .map_err(|m| body.error(shown, &what, m))?;
                    }
                }
            }
        }
    }
    if mesh.triangles.is_empty() {
        return Err(Error::load(
            shown,
            None,
            format!(
                "no faces (the file has {} vertices and no face or tristrips element with \
                 triangles)",
                mesh.positions.len()
            ),
        ));
    }
    if header.elements.iter().any(|e| e.name == "tristrips") {
        warnings.push(format!(
            "{shown}: triangle strips were converted into {} triangles",
            mesh.triangles.len()
        ));
    }
    if !skipped.is_empty() {
        warnings.push(format!(
            "{shown}: element(s) {} skipped",
            skipped.join(", ")
        ));
    }
    if !unused.is_empty() {
        warnings.push(format!(
            "{shown}: propert(ies) {} read but not used (per-face texture coordinates, \
             per-face colours and other extra properties are not rendered)",
            unused.join(", ")
        ));
    }
    // The first TextureFile is the mesh's texture (load.rs reads it); more are not used.
    mesh.texture_file = header.texture_files.first().cloned();
    for t in header.texture_files.iter().skip(1) {
        warnings.push(format!(
            "{shown}: texture '{t}' (a second TextureFile comment) is not used"
        ));
    }
    if let Body::Binary { bytes, pos, .. } = &body {
        if *pos < bytes.len() {
            warnings.push(format!(
                "{shown}: {} byte(s) after the last element ignored",
                bytes.len() - pos
            ));
        }
    }
    mesh.name = "ply".to_string();
    Ok((mesh, warnings))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(format: &str, body: &str) -> Vec<u8> {
        format!(
            "ply\nformat {format} 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n{body}"
        )
        .into_bytes()
    }

    fn error(bytes: &[u8]) -> String {
        parse_ply(bytes, "t.ply").expect_err("bad file").to_string()
    }

    #[test]
    fn ascii_quad() {
        let (mesh, warnings) = parse_ply(
            &header("ascii", "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"),
            "t.ply",
        )
        .expect("quad");
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn binary_big_endian_doubles_and_mixed_lists() {
        let mut b = b"ply\nformat binary_big_endian 1.0\nelement vertex 5\nproperty double x\n\
property double y\nproperty double z\nelement face 2\nproperty list uchar uint vertex_indices\nend_header\n"
            .to_vec();
        for p in [
            [0.0f64, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.5, 2.0, 0.0],
        ] {
            for c in p {
                b.extend_from_slice(&c.to_be_bytes());
            }
        }
        b.push(3);
        for i in [0u32, 1, 2] {
            b.extend_from_slice(&i.to_be_bytes());
        }
        b.push(4);
        for i in [0u32, 2, 4, 3] {
            b.extend_from_slice(&i.to_be_bytes());
        }
        let (mesh, _) = parse_ply(&b, "t.ply").expect("big endian");
        assert_eq!(mesh.positions[4], Vec3::new(0.5, 2.0, 0.0));
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 4], [0, 4, 3]]);
        // Truncated: an error with the byte offset, never a partial mesh.
        let msg = error(&b[..b.len() - 3]);
        assert!(
            msg.contains("t.ply: byte") && msg.contains("face 1"),
            "{msg}"
        );
    }

    #[test]
    fn strips_become_triangles() {
        let mut out = Vec::new();
        strip_triangles(&[0, 1, 2, 3, 3, 4, 4, 5, 6], &mut out);
        assert_eq!(out, vec![[0, 1, 2], [2, 1, 3], [4, 5, 6]]);
    }

    #[test]
    fn bad_files_name_line_or_byte() {
        let msg = error(&header("ascii", "0 0 0\n1 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"));
        assert!(
            msg.contains("t.ply:12: vertex 2") && msg.contains("not finite"),
            "{msg}"
        );
        let msg = error(&header("ascii", "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 9\n"));
        assert!(
            msg.contains("t.ply:14: face 0") && msg.contains("index 9 is out of range"),
            "{msg}"
        );
        let msg = error(&header("ascii", "0 0 0\n1 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"));
        assert!(
            msg.contains("t.ply:12") && msg.contains("'x' is not a number"),
            "{msg}"
        );
        let msg = error(&header("ascii", "0 0 0\n1 0 0\n"));
        assert!(
            msg.contains("t.ply:3") && msg.contains("declares 4 items"),
            "{msg}"
        );
        let msg = error(&header("ascii", "0 0 0\n1 0 0\n1 1 0\n0 1 0\n"));
        assert!(msg.contains("face 0: unexpected end of file"), "{msg}");
        let msg = error(
            b"ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n1\n",
        );
        assert!(
            msg.contains("t.ply:3") && msg.contains("declares 99999999999"),
            "{msg}"
        );
        let msg = error(b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
        assert!(msg.contains("declares 4000000000"), "{msg}");
        let msg = error(b"ply\nformat ascii 1.0\nelement vertex 1\n");
        assert!(msg.contains("no 'end_header'"), "{msg}");
        let msg =
            error(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n");
        assert!(
            msg.contains("t.ply:4") && msg.contains("unknown property type"),
            "{msg}"
        );
        let msg = error(&header("ascii", "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 1\n"));
        assert!(msg.contains("at least 3"), "{msg}");
        let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n".to_vec();
        b.extend_from_slice(&[0u8; 36]);
        b.extend_from_slice(&i32::MAX.to_le_bytes());
        let msg = error(&b);
        assert!(
            msg.contains("face 0") && msg.contains("only 0 are left"),
            "{msg}"
        );
    }
}
