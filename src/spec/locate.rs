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

/// The 1-based line and column to report for the dotted `key`: the key itself, else its
/// nearest ancestor in the file, else the end of the file (where a missing section would be
/// added; line 1 of an empty file).
pub fn locate(src: &str, key: &str) -> (usize, usize) {
    match span_of_nearest(src, &parse_path(key)) {
        Some(span) => line_col(src, span.start),
        None => line_col(src, src.len()),
    }
}

/// A key or a section given twice, found from the span of a TOML "duplicate key" error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Duplicate {
    /// Dotted path of the duplicated key (`capsule.sliders`) or section (`capsule`).
    pub key: String,
    /// Whether it is a `[section]` header rather than a `key = value` line.
    pub section: bool,
    /// Whether the second occurrence is an `[[array]]` header (an array of tables named like
    /// a table given before).
    pub array: bool,
    /// 1-based line of its first occurrence, when found.
    pub first_line: Option<usize>,
}

/// Reads the duplicated key or section at byte offset `at` (the start of the span of a TOML
/// "duplicate key" error, which points at the second occurrence) from the text: the name on
/// that line and the `[section]` header above it. The document does not parse, so this is
/// textual: it understands bare and quoted keys, dotted keys and headers, and comments.
pub fn duplicate_at(src: &str, at: usize) -> Option<Duplicate> {
    let at = at.min(src.len());
    let line_start = src[..at].rfind('\n').map_or(0, |i| i + 1);
    let line_no = src[..line_start].matches('\n').count() + 1;
    let line = src[line_start..].lines().next().unwrap_or("");
    let lines: Vec<&str> = src.lines().collect();
    let array = array_header_name(line);
    if let Some(name) = header_name(line).or_else(|| array.clone()) {
        let first_line = lines[..line_no - 1]
            .iter()
            .position(|l| {
                header_name(l).as_deref() == Some(name.as_str())
                    || array_header_name(l).as_deref() == Some(name.as_str())
            })
            .map(|i| i + 1);
        return Some(Duplicate {
            key: name,
            section: true,
            array: array.is_some(),
            first_line,
        });
    }
    let (name, _) = line.split_once('=')?;
    let name = dotted(name)?;
    // the section the key is in: the nearest header above it
    let head = lines[..line_no - 1]
        .iter()
        .rposition(|l| header_name(l).is_some());
    let table = head.and_then(|i| header_name(lines[i]));
    let from = head.map_or(0, |i| i + 1);
    let first_line = lines[from..line_no - 1]
        .iter()
        .position(|l| {
            !l.trim_start().starts_with('#')
                && l.split_once('=').and_then(|(k, _)| dotted(k)).as_deref() == Some(name.as_str())
        })
        .map(|i| from + i + 1);
    Some(Duplicate {
        key: match table {
            Some(t) => format!("{t}.{name}"),
            None => name,
        },
        section: false,
        array: false,
        first_line,
    })
}

/// The dotted name of an `[[array]]` header line, normalised like [`header_name`].
fn array_header_name(line: &str) -> Option<String> {
    let rest = line.trim_start().strip_prefix("[[")?;
    let end = rest.find("]]")?;
    let after = rest[end + 2..].trim_start();
    if !(after.is_empty() || after.starts_with('#')) {
        return None;
    }
    dotted(&rest[..end])
}

/// The dotted name of a `[header]` line (not `[[array]]`), normalised: `[ "a" . b ]` → `a.b`.
fn header_name(line: &str) -> Option<String> {
    let t = line.trim_start();
    let rest = t.strip_prefix('[')?;
    if rest.starts_with('[') {
        return None;
    }
    let end = rest.find(']')?;
    let after = rest[end + 1..].trim_start();
    if !(after.is_empty() || after.starts_with('#')) {
        return None; // e.g. `[1.0, 2.0],` inside a multi-line array
    }
    dotted(&rest[..end])
}

/// Normalises a dotted key: parts trimmed, quotes removed; `None` unless every part is a
/// bare key (`A-Za-z0-9_-`) or a quoted one.
fn dotted(text: &str) -> Option<String> {
    let bare = |p: &str| {
        !p.is_empty()
            && p.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    };
    let mut parts = Vec::new();
    for p in text.split('.') {
        let p = p.trim();
        let quoted = ['"', '\'']
            .iter()
            .find_map(|q| p.strip_prefix(*q).and_then(|r| r.strip_suffix(*q)));
        match quoted {
            Some(q) if !q.is_empty() => parts.push(q.to_string()),
            _ if bare(p) => parts.push(p.to_string()),
            _ => return None,
        }
    }
    Some(parts.join("."))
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
    fn locate_falls_back_to_ancestor_then_end() {
        assert_eq!(locate(DOC, "capsule.sliders"), (3, 1));
        assert_eq!(locate(DOC, "capsule.pitch_radius_mm"), (2, 2));
        assert_eq!(locate(DOC, "spring"), (6, 1));
        assert_eq!(locate("", "capsule"), (1, 1));
    }

    #[test]
    fn duplicates_are_named_from_the_text() {
        let src = "name = \"x\"\n[capsule]\nsliders = 12\n# sliders = 3\n sliders = 13\n[law]\n[ \"capsule\" ]\n";
        let at = src.find(" sliders = 13").unwrap() + 1;
        assert_eq!(
            duplicate_at(src, at),
            Some(Duplicate {
                key: "capsule.sliders".into(),
                section: false,
                array: false,
                first_line: Some(3)
            })
        );
        let at = src.rfind("capsule").unwrap();
        assert_eq!(
            duplicate_at(src, at),
            Some(Duplicate {
                key: "capsule".into(),
                section: true,
                array: false,
                first_line: Some(2)
            })
        );
        let src = "name = 1\nname = 2\n";
        assert_eq!(
            duplicate_at(src, 9),
            Some(Duplicate {
                key: "name".into(),
                section: false,
                array: false,
                first_line: Some(1)
            })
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
