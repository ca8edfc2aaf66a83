//! Maps between byte spans of a TOML spec and key paths such as `law.points[2]`, and byte
//! offsets to 1-based line and column numbers.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// A key in a table.
    Key(String),
    /// An index in an array.
    Index(usize),
}

/// Formats a path as `capsule.sliders` or `law.points[2]`.
pub fn path_string(path: &[Step]) -> String {
    let mut out = String::new();
    for step in path {
        match step {
            Step::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// Parses `a.b[3].c` into steps.
pub fn parse_path(path: &str) -> Vec<Step> {
    let mut steps = Vec::new();
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let mut rest = part;
        if let Some(b) = rest.find('[') {
            steps.push(Step::Key(rest[..b].to_string()));
            rest = &rest[b..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let end = stripped.find(']').unwrap_or(stripped.len());
                if let Ok(i) = stripped[..end].parse() {
                    steps.push(Step::Index(i));
                }
                rest = stripped.get(end + 1..).unwrap_or("");
            }
        } else {
            steps.push(Step::Key(rest.to_string()));
        }
    }
    steps
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let mut cut = offset;
    while !src.is_char_boundary(cut) {
        cut -= 1;
    }
    let before = &src[..cut];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The span of a key path in the document: the key itself for table entries, the element for
/// array items. Falls back to the deepest existing ancestor; `None` if even the first step is
/// missing or the document does not parse.
pub fn span_of(src: &str, path: &[Step]) -> Option<Range<usize>> {
    let doc = DeTable::parse(src).ok()?;
    let mut best = None;
    let mut value: &Spanned<DeValue> = &Spanned::new(0..0, DeValue::Boolean(false));
    let mut table: Option<&DeTable> = Some(doc.get_ref());
    for step in path {
        match step {
            Step::Key(k) => {
                let t = table?;
                let (key, v) = t
                    .iter()
                    .find(|(key, _)| key.get_ref().as_ref() == k.as_str())?;
                best = Some(key.span());
                value = v;
            }
            Step::Index(i) => {
                let arr = value.get_ref().as_array()?;
                let v = arr.get(*i)?;
                best = Some(v.span());
                value = v;
            }
        }
        table = value.get_ref().as_table();
    }
    best
}

/// Like [`span_of`] but falls back to the nearest ancestor that exists.
pub fn span_of_nearest(src: &str, path: &[Step]) -> Option<Range<usize>> {
    (1..=path.len())
        .rev()
        .find_map(|n| span_of(src, &path[..n]))
}

/// The key path at byte offset `span.start`: the key whose name spans it, else the deepest
/// key or array element whose value spans it. Tables opened by a `[header]` do not span
/// their body, so every table is searched.
pub fn path_at(src: &str, span: &Range<usize>) -> Vec<Step> {
    let Ok(doc) = DeTable::parse(src) else {
        return Vec::new();
    };
    let mut best: Option<(bool, usize, Vec<Step>)> = None;
    let mut path = Vec::new();
    search_table(doc.get_ref(), span.start, &mut path, &mut best);
    best.map(|(_, _, p)| p).unwrap_or_default()
}

fn contains(r: &Range<usize>, at: usize) -> bool {
    r.start <= at && at < r.end.max(r.start + 1)
}

/// Keeps the best match: a key-name hit beats a value hit; deeper beats shallower.
fn offer(best: &mut Option<(bool, usize, Vec<Step>)>, key_hit: bool, path: &[Step]) {
    let better = match best {
        None => true,
        Some((k, d, _)) => (key_hit, path.len()) > (*k, *d),
    };
    if better {
        *best = Some((key_hit, path.len(), path.to_vec()));
    }
}

fn search_table(
    t: &DeTable,
    at: usize,
    path: &mut Vec<Step>,
    best: &mut Option<(bool, usize, Vec<Step>)>,
) {
    for (k, v) in t.iter() {
        path.push(Step::Key(k.get_ref().to_string()));
        if contains(&k.span(), at) {
            offer(best, true, path);
        } else if contains(&v.span(), at) {
            offer(best, false, path);
        }
        search_value(v, at, path, best);
        path.pop();
    }
}

fn search_value(
    v: &Spanned<DeValue>,
    at: usize,
    path: &mut Vec<Step>,
    best: &mut Option<(bool, usize, Vec<Step>)>,
) {
    match v.get_ref() {
        DeValue::Table(t) => search_table(t, at, path, best),
        DeValue::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                path.push(Step::Index(i));
                if contains(&e.span(), at) {
                    offer(best, false, path);
                }
                search_value(e, at, path, best);
                path.pop();
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str =
        "name = \"x\"\n[capsule]\nsliders = 12\n[law]\npoints = [[0.0, 0.0], [1.0, 2.0]]\n";

    #[test]
    fn spans_and_lines() {
        let s = span_of(DOC, &parse_path("capsule.sliders")).unwrap();
        assert_eq!(line_col(DOC, s.start), (3, 1));
        let s = span_of(DOC, &parse_path("law.points[1]")).unwrap();
        assert_eq!(line_col(DOC, s.start), (5, 23));
        assert!(span_of(DOC, &parse_path("law.blend_mm")).is_none());
        let s = span_of_nearest(DOC, &parse_path("law.blend_mm")).unwrap();
        assert_eq!(line_col(DOC, s.start).0, 4);
    }

    #[test]
    fn path_at_finds_keys_under_headers() {
        let at = DOC.find("sliders").unwrap();
        assert_eq!(path_string(&path_at(DOC, &(at..at + 7))), "capsule.sliders");
        let at = DOC.find("2.0").unwrap();
        assert_eq!(
            path_string(&path_at(DOC, &(at..at + 3))),
            "law.points[1][1]"
        );
    }

    #[test]
    fn path_round_trip() {
        let p = parse_path("law.points[1]");
        assert_eq!(path_string(&p), "law.points[1]");
        let s = span_of(DOC, &p).unwrap();
        assert_eq!(path_at(DOC, &s), p);
    }
}
