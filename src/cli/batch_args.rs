//! The values of the batch flags: `--shard K/N`, `--views LIST`, `--turntable N`. Every
//! error says what was expected.

use crate::scene::View;

/// `--shard K/N`: the K-th (1-based) of N slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based, at most `count`.
    pub index: u32,
    pub count: u32,
}

/// Parses `K/N` with `1 ≤ K ≤ N`.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let (k, n) = text
        .split_once('/')
        .ok_or_else(|| format!("expected K/N such as 2/8, got '{text}'"))?;
    let whole = |part: &str, what: &str| -> Result<u32, String> {
        part.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{text}': {what} '{part}' is not a whole number"))
    };
    let (index, count) = (whole(k, "K")?, whole(n, "N")?);
    if count == 0 {
        return Err(format!("'{text}': N must be at least 1"));
    }
    if index == 0 || index > count {
        return Err(format!(
            "'{text}': K counts from 1 and must be at most N (1 ≤ K ≤ {count})"
        ));
    }
    Ok(Shard { index, count })
}

/// `--views`: named views in the order given, each with its name as written in
/// lower case.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewList(pub Vec<(String, View)>);

/// Parses `iso,front,top`: each a name of [`View::parse`], none twice.
pub fn parse_views(text: &str) -> Result<ViewList, String> {
    let mut views: Vec<(String, View)> = Vec::new();
    for part in text.split(',') {
        let name = part.trim().to_ascii_lowercase();
        let view = View::parse(&name)?;
        if views.iter().any(|(n, _)| *n == name) {
            return Err(format!("'{text}': the view '{name}' is given twice"));
        }
        views.push((name, view));
    }
    Ok(ViewList(views))
}

/// Most views `--turntable` makes of one mesh.
pub const MAX_TURNTABLE: u32 = 3600;

/// `--turntable N` with `1 ≤ N ≤ MAX_TURNTABLE`.
pub fn parse_turntable(text: &str) -> Result<u32, String> {
    let n: u32 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a whole number"))?;
    if n == 0 || n > MAX_TURNTABLE {
        return Err(format!(
            "{n}: the number of turntable views must be in [1, {MAX_TURNTABLE}]"
        ));
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_reject() {
        assert_eq!(parse_shard("2/8"), Ok(Shard { index: 2, count: 8 }));
        assert_eq!(parse_shard(" 1 / 1 "), Ok(Shard { index: 1, count: 1 }));
        for bad in ["0/4", "5/4", "1/0", "2", "a/4", "2/b", "-1/4", ""] {
            let e = parse_shard(bad).expect_err(bad);
            assert!(e.contains(bad) || bad.is_empty(), "{bad}: {e}");
        }
        assert!(parse_shard("0/4").unwrap_err().contains("counts from 1"));
    }

    #[test]
    fn views_parse_in_order_and_reject_repeats() {
        let ViewList(v) = parse_views("iso, Front,top").expect("views");
        let names: Vec<&str> = v.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["iso", "front", "top"]);
        assert_eq!(v[1].1, View::Front);
        assert!(parse_views("iso,iso").unwrap_err().contains("twice"));
        assert!(parse_views("iso,sideways")
            .unwrap_err()
            .contains("sideways"));
        assert!(parse_views("").is_err());
    }

    #[test]
    fn turntable_counts() {
        assert_eq!(parse_turntable("8"), Ok(8));
        assert!(parse_turntable("0").is_err());
        assert!(parse_turntable("3601").is_err());
        assert!(parse_turntable("x").is_err());
    }
}
