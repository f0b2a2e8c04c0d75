//! The one-pass check of an OBJ text that lets a valid file skip the line-numbered
//! pre-scan ([`prescan`](super::prescan)).
//!
//! [`quick_scan`] reads the bytes once, allocates nothing per line and parses only the
//! numbers whose spelling does not already prove them valid. It is conservative: it gives
//! `Some` only for a text the pre-scan accepts, with the same [`Prescan`] summary, and
//! gives `None` for every text the pre-scan rejects and for anything unusual it does not
//! decide itself (a `w` coordinate, `+5` as an index, a non-ASCII byte next to the
//! numbers, ...). On `None` the caller runs the pre-scan, which finds the line of an error
//! or accepts the file; so the errors, their line numbers and the loaded mesh stay what
//! the pre-scan alone gives.
//!
//! Face indices may refer to vertices defined further down, so positive indices are
//! checked against the totals at the end (as the largest index of each kind), and the
//! negative and zero ones, which the pre-scan checks only when the file has elements of
//! that kind, are recorded per kind and judged at the end the same way.

use super::Prescan;

/// What `quick_scan` has to remember about one kind of element (`v`, `vt`, `vn`).
#[derive(Clone, Copy, Default)]
struct IndexUse {
    /// Elements of this kind defined so far (the total, at the end).
    seen: usize,
    /// The largest positive face index of this kind.
    max_positive: u64,
    /// A face used index 0, or a negative index reaching before the first element.
    invalid: bool,
}

impl IndexUse {
    /// Whether the pre-scan accepts every index of this kind, given the final total.
    /// Texture and normal indices are checked only when the file has some (`checked`).
    fn valid(&self, checked: bool) -> bool {
        !checked || (!self.invalid && self.max_positive <= self.seen as u64)
    }
}

/// `Some(summary)` when the pre-scan accepts `text` (and would give that summary);
/// `None` when it rejects it or when this scan leaves the decision to it.
pub(super) fn quick_scan(text: &str) -> Option<Prescan> {
    let bytes = text.as_bytes();
    let mut scan = Prescan::default();
    // v, vt, vn
    let mut uses = [IndexUse::default(); 3];
    let mut start = 0usize;
    while start < bytes.len() {
        let mut words = Words::new(bytes, start);
        if let Some(keyword) = words.next() {
            if !keyword.is_ascii() {
                // Unicode whitespace may end the keyword earlier than this byte scan
                // sees; the text's own split decides, and only ignored keywords pass.
                let keyword = text[start..words.line_end()].split_whitespace().next();
                if matches!(
                    keyword,
                    Some("v" | "vt" | "vn" | "f" | "l" | "mtllib" | "usemtl")
                ) {
                    return None;
                }
            } else {
                match keyword {
                    b"v" => {
                        uses[0].seen += 1;
                        vertex(&mut words)?;
                        scan.positions += 1;
                    }
                    b"vt" => {
                        uses[1].seen += 1;
                        numbers(&mut words, 2)?;
                    }
                    b"vn" => {
                        uses[2].seen += 1;
                        numbers(&mut words, 3)?;
                    }
                    b"f" | b"l" => {
                        let corners = face(&mut words, &mut uses)?;
                        if keyword == b"f" {
                            if corners < 3 {
                                return None;
                            }
                            scan.faces += 1;
                        }
                    }
                    b"mtllib" => scan.mtllibs += 1,
                    b"usemtl" => {
                        // Rare: the pre-scan's own reading of the name.
                        let name = text[start..words.line_end()]
                            .trim()
                            .split_once(char::is_whitespace)
                            .map(|(_, n)| n.trim())
                            .filter(|n| !n.is_empty())?;
                        if !scan.usemtl_names.contains(name) {
                            scan.usemtl_names.insert(name.to_string());
                        }
                    }
                    _ => {}
                }
            }
        }
        start = words.line_end() + 1;
    }
    let [v, vt, vn] = uses;
    let accepted = v.valid(true) && vt.valid(vt.seen > 0) && vn.valid(vn.seen > 0);
    accepted.then_some(scan)
}

/// The ASCII bytes `str::split_whitespace` splits at, except the line end `\n`.
const SPACE: [bool; 256] = {
    let mut table = [false; 256];
    table[b' ' as usize] = true;
    table[b'\t' as usize] = true;
    table[b'\r' as usize] = true;
    table[0x0b] = true;
    table[0x0c] = true;
    table
};

/// The words of the line starting at `at`, split at ASCII whitespace, up to its `\n`.
/// A word holding a non-ASCII byte may be several words to `split_whitespace`; the
/// callers reject such words.
struct Words<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Words<'a> {
    fn new(bytes: &'a [u8], at: usize) -> Self {
        Words { bytes, at }
    }

    /// Where the line ends: the index of its `\n`, or the text's length.
    fn line_end(&self) -> usize {
        self.bytes[self.at..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(self.bytes.len(), |i| self.at + i)
    }
}

impl<'a> Iterator for Words<'a> {
    type Item = &'a [u8];

    fn next(&mut self) -> Option<&'a [u8]> {
        let bytes = self.bytes;
        let mut at = self.at;
        while at < bytes.len() && SPACE[usize::from(bytes[at])] {
            at += 1;
        }
        let begin = at;
        while at < bytes.len() && bytes[at] != b'\n' && !SPACE[usize::from(bytes[at])] {
            at += 1;
        }
        self.at = at;
        (at > begin).then(|| &bytes[begin..at])
    }
}

/// `[+-]digits[.digits]` (or `.digits`, `digits.`), at most 30 bytes: a spelling `f32`'s
/// parser accepts, of a magnitude below 10^30, so finite.
fn is_plain_decimal(word: &[u8]) -> bool {
    if word.len() > 30 {
        return false;
    }
    let digits = word.strip_prefix(b"-").or_else(|| word.strip_prefix(b"+"));
    let digits = digits.unwrap_or(word);
    let mut any_digit = false;
    let mut dot = false;
    for &b in digits {
        match b {
            b'0'..=b'9' => any_digit = true,
            b'.' if !dot => dot = true,
            _ => return false,
        }
    }
    any_digit
}

/// The word's `f32` value is known to parse (`Some(true)`: and to be finite). `None`
/// when it does not parse or is not plain ASCII.
fn number(word: &[u8]) -> Option<bool> {
    if is_plain_decimal(word) {
        return Some(true);
    }
    if !word.is_ascii() {
        return None;
    }
    let value: f32 = std::str::from_utf8(word).ok()?.parse().ok()?;
    Some(value.is_finite())
}

/// `vt` / `vn`: at least `n` numbers; the first `n` parse (words after them are ignored,
/// as the pre-scan ignores them).
fn numbers(words: &mut Words<'_>, n: usize) -> Option<()> {
    for _ in 0..n {
        number(words.next()?)?;
    }
    Some(())
}

/// `v x y z` or `v x y z r g b` with finite coordinates; every word ASCII, so that the
/// count is the pre-scan's. `v x y z w` is left to the pre-scan.
fn vertex(words: &mut Words<'_>) -> Option<()> {
    for _ in 0..3 {
        if !number(words.next()?)? {
            return None;
        }
    }
    let mut extra = 0usize;
    for word in words {
        if !word.is_ascii() {
            return None;
        }
        extra += 1;
    }
    (extra == 3 || extra == 0).then_some(())
}

/// The corners of an `f` or `l` line (`v`, `v/vt`, `v//vn`, `v/vt/vn`), their indices
/// recorded in `uses`. Returns the number of corners.
fn face(words: &mut Words<'_>, uses: &mut [IndexUse; 3]) -> Option<usize> {
    let mut corners = 0usize;
    for corner in words {
        corners += 1;
        let mut parts = corner.split(|&b| b == b'/');
        for (k, use_) in uses.iter_mut().enumerate() {
            let Some(part) = parts.next() else {
                break;
            };
            if part.is_empty() {
                if k == 0 {
                    return None;
                }
                continue;
            }
            let index = index(part)?;
            if index > 0 {
                use_.max_positive = use_.max_positive.max(index as u64);
            } else if index == 0 || index.unsigned_abs() > use_.seen as u64 {
                use_.invalid = true;
            }
        }
        if parts.next().is_some() {
            return None;
        }
    }
    Some(corners)
}

/// `-?digits`, at most 18 digits (so an `i64`); anything else (`+5`, `1.0`) is `None`.
fn index(part: &[u8]) -> Option<i64> {
    let (negative, digits) = match part.strip_prefix(b"-") {
        Some(rest) => (true, rest),
        None => (false, part),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut value = 0i64;
    for &b in digits {
        if !b.is_ascii_digit() {
            return None;
        }
        value = value * 10 + i64::from(b - b'0');
    }
    Some(if negative { -value } else { value })
}

#[cfg(test)]
mod tests {
    use super::super::prescan;
    use super::*;

    /// The oracle is the line-numbered pre-scan: whenever the quick scan accepts, the
    /// pre-scan accepts with the same summary; whenever the pre-scan rejects, the quick
    /// scan does too.
    fn agrees(text: &str) -> Option<Prescan> {
        let quick = quick_scan(text);
        let full = prescan(text);
        if let Some(q) = &quick {
            let f = full
                .as_ref()
                .unwrap_or_else(|e| panic!("quick accepted {text:?}, pre-scan gave {e:?}"));
            assert_eq!(q.positions, f.positions, "{text:?}");
            assert_eq!(q.faces, f.faces, "{text:?}");
            assert_eq!(q.mtllibs, f.mtllibs, "{text:?}");
            assert_eq!(q.usemtl_names, f.usemtl_names, "{text:?}");
        }
        quick
    }

    const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

    #[test]
    fn accepts_what_the_prescan_accepts_with_its_summary() {
        let ok = [
            format!("{TRI}f 1 2 3\n"),
            format!("{TRI}f 1 2 3"),
            format!("{TRI}f -3 -2 -1\r\n"),
            format!("f 1 2 3\n{TRI}"), // forward reference
            format!("# c\n\n  \t{TRI}g a b\ns off\nf 1/1 2/2 3/3\nvt 0 0\nvt 1 0\nvt 0 1\n"),
            format!("{TRI}vn 0 0 1\nf 1//1 2//1 3//1\nf 1/7/1 2/0/1 3/-9/1\n"), // no vt
            format!("{TRI}f 1/1/1 2/2/2 3/3/3 \n"),                             // no vt, no vn
            format!("mtllib a b.mtl\nusemtl  red x \nusemtl red x\n{TRI}f 1 2 3 1\nl 1 2\n"),
            "v +1. -.5 1e-3 0.1 0.2 0.3\nv 1E2 2 3\nv 1\x0b2\x0c3\nf 1 2 3\n".to_string(),
            "vn nan inf 1\nvt -inf 2 9 9\nv 0 0 0\nf 1//1 1//1 1//1\n".to_string(),
            "o caf\u{e9}\n#\u{a0}x\nv 0 0 0\nf 1 1 1\n".to_string(),
            "usemtl m\u{fffd}\nv 0 0 0\nf 1 1 1\n".to_string(),
            format!("{TRI}f 001 2 3\n"),
        ];
        for text in &ok {
            assert!(agrees(text).is_some(), "{text:?}");
        }
        let summary = agrees(&ok[7]).expect("materials");
        assert_eq!(
            (summary.positions, summary.faces, summary.mtllibs),
            (3, 1, 1)
        );
        assert_eq!(summary.usemtl_names.len(), 1);
        assert!(summary.usemtl_names.contains("red x"));
    }

    #[test]
    fn rejects_what_the_prescan_rejects() {
        let bad = [
            format!("{TRI}f 1 2 4\n"),
            format!("{TRI}f 0 1 2\n"),
            format!("{TRI}f -4 1 2\n"),
            format!("f -1 1 1\n{TRI}"),
            format!("{TRI}f 1 2\n"),
            format!("{TRI}f\n"),
            format!("{TRI}l 1 9\n"),
            format!("{TRI}f /1 2 3\n"),
            format!("{TRI}f 1/1/1/1 2 3\n"),
            format!("{TRI}f 1 2 x\n"),
            format!("{TRI}f 1 2 3.0\n"),
            format!("{TRI}vt 0 0\nf 1/2 2/1 3/1\n"),
            format!("{TRI}vt 0 0\nf 1/0 2/1 3/1\n"),
            format!("{TRI}vn 0 0 1\nf 1//-2 2//1 3//1\n"),
            format!("{TRI}usemtl\n"),
            format!("{TRI}usemtl  \t\n"),
            "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n".to_string(),
            "v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n".to_string(),
            "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n".to_string(),
            "v 0 0\nf 1 1 1\n".to_string(),
            "v 0 0 0 1 1\nf 1 1 1\n".to_string(),
            "v 0 0 0 1 1 1 1\nf 1 1 1\n".to_string(),
            "v 0 . 0\nf 1 1 1\n".to_string(),
            "v 0 0 0\nvt 1\nf 1 1 1\n".to_string(),
            "v 0 0 0\nvn 1 1 -\nf 1 1 1\n".to_string(),
            "v 0 0 0\nvn 1 1 1\n".to_string(), // no faces is the caller's error, not a scan one
        ];
        for (i, text) in bad.iter().enumerate() {
            let quick = agrees(text);
            if i + 1 == bad.len() {
                assert_eq!(quick.map(|s| s.faces), Some(0));
            } else {
                assert!(quick.is_none(), "{text:?}");
                assert!(prescan(text).is_err(), "{text:?}");
            }
        }
    }

    #[test]
    fn leaves_unusual_spellings_to_the_prescan() {
        // Valid for the pre-scan; the quick scan gives the decision back.
        for text in [
            "v 1 2 3 2\nf 1 1 1\n".to_string(),
            format!("{TRI}f +1 2 3\n"),
            "v 1 2 3\u{a0}\nf 1 1 1\n".to_string(),
            "\u{a0}v 1 2 3\nf 1 1 1\n".to_string(),
            "v 0 0 0\nf\u{2003}1 1 1\n".to_string(),
        ] {
            assert!(prescan(&text).is_ok(), "{text:?}");
            assert!(agrees(&text).is_none(), "{text:?}");
        }
    }

    #[test]
    fn agrees_on_generated_texts() {
        // Lines drawn from the keywords and spellings the scans treat differently; a
        // fixed LCG, so the texts are the same every run.
        const KEYWORDS: [&str; 11] = [
            "v", "vt", "vn", "f", "l", "usemtl", "mtllib", "o", "#", "", "\u{a0}v",
        ];
        const VALUES: [&str; 28] = [
            "0", "1", "2", "3", "-1", "-2", "-4", "0.5", "+1", "1.", ".5", ".", "-", "1e39",
            "1e-3", "nan", "inf", "x", "1/1", "1//1", "1/1/1", "/1", "1/", "-1//-1", "1/0",
            "1/2/3/4", "3\u{a0}", "00",
        ];
        const SPACES: [&str; 4] = [" ", "\t", " \r", "  "];
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut pick = |n: usize| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as usize % n
        };
        let (mut accepted, mut rejected) = (0, 0);
        for _ in 0..3000 {
            let mut text = String::new();
            for _ in 0..1 + pick(6) {
                text.push_str(KEYWORDS[pick(KEYWORDS.len())]);
                for _ in 0..pick(7) {
                    text.push_str(SPACES[pick(SPACES.len())]);
                    text.push_str(VALUES[pick(VALUES.len())]);
                }
                text.push('\n');
            }
            // Mostly valid files, so that acceptance is exercised too.
            if pick(2) == 0 {
                text = format!("{TRI}{text}f 1 2 3\n");
            }
            match agrees(&text) {
                Some(_) => accepted += 1,
                None => rejected += 1,
            }
        }
        assert!(accepted > 100 && rejected > 100, "{accepted} / {rejected}");
    }

    #[test]
    fn agrees_on_every_test_mesh() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        for name in ["teapot.obj", "bunny-lowres.obj", "spider.obj", "ship.obj"] {
            let bytes = std::fs::read(dir.join(name)).expect(name);
            let text = String::from_utf8_lossy(&bytes);
            assert!(agrees(&text).is_some(), "{name}");
        }
        // The large shared meshes (next to the crate, as tests/common locates them) are
        // the files this scan exists for: it must decide them itself.
        let shared = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/meshes");
        for name in ["bunny.obj", "dragon-200k.obj", "sponza.obj", "teapots.obj"] {
            let Ok(bytes) = std::fs::read(shared.join(name)) else {
                eprintln!("skipped: {name} is absent");
                continue;
            };
            let text = String::from_utf8_lossy(&bytes);
            assert!(agrees(&text).is_some(), "{name}");
        }
    }
}
