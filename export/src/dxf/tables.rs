//! Post-processing of the `dxf` crate's ASCII DXF: what an R13+ reader needs and the crate
//! cannot write (handles, owners and entry counts of the symbol tables; the sections and
//! tables it leaves out when they are empty).
//!
//! The `dxf` crate (0.6.2) writes every `0 TABLE` head without a handle (`5`) and without an
//! owner (`330`), with `70 = 0` as its entry count, writes no owner on the table entries, and
//! gives DIMSTYLE entries their handle with group code 5, which in a DIMSTYLE entry is the
//! obsolete DIMBLK (the DXF reference: "The DIMSTYLE handle is a 105 group code, and not a 5
//! group code"). It leaves out the CLASSES section and every table that has no entries,
//! although an R13+ file needs CLASSES and the VIEW and UCS tables even when they are empty
//! (ezdxf's "Minimal DXF Content, DXF R13/14 and later"); it writes each `ENDBLK` with its
//! `BLOCK`'s handle, and no owner on an object whose owner is 0 (the root dictionary).
//! [`repair`] mends the written file at the level of its group-code pairs:
//!
//! - an empty CLASSES section follows the HEADER, if the file has none;
//! - every `0 TABLE` head gets a handle `5` (a fresh one, unless it has a non-zero one) and the
//!   owner `330 0`, both right after its `2` name, as DXF R2000 orders them, and the number of
//!   entries that follow it in its `70`;
//! - every table entry gets the owner `330` = its table's handle, right after its handle pair
//!   (and after any `102 {…}` application groups that follow the handle, per the reference);
//!   an entry that has none first gets a fresh handle;
//! - a DIMSTYLE entry's handle pair is written with group code 105;
//! - an empty UCS and an empty VIEW table (head as above, `70 0`) are added if missing, where
//!   the crate's alphabetical order of the tables puts them (after STYLE, before VPORT);
//! - in the BLOCKS section, an `ENDBLK` without a handle of its own gets a fresh one;
//! - the first object of the OBJECTS section (the root dictionary) gets the owner `330 0`
//!   (after its handle and `102 {…}` groups) if it names none;
//! - the fresh handles are allocated from `$HANDSEED` (or one past the largest handle in the
//!   file, if that were higher), in file order, and the bumped `$HANDSEED` is written back.
//!
//! A pair is a group-code line and a value line. Every pair it does not change keeps the
//! crate's bytes and its place; new pairs are formatted as the crate formats them (the code
//! right-aligned in 3 columns, 16-bit integers in 6, handles as upper-case hex). The repair
//! is a pure function of its input (the same file gives the same bytes), and repairing a
//! repaired file changes nothing.

use std::borrow::Cow;
use std::io::{Error, ErrorKind};

/// One group-code pair: the code, and its two lines as written (without the line end).
#[derive(Debug, Clone)]
struct Pair<'a> {
    code: i32,
    code_line: Cow<'a, [u8]>,
    value: Cow<'a, [u8]>,
}

impl<'a> Pair<'a> {
    /// A new pair, formatted as the `dxf` crate formats its pairs.
    fn new(code: i32, value: String) -> Pair<'a> {
        Pair {
            code,
            code_line: Cow::Owned(format!("{code:>3}").into_bytes()),
            value: Cow::Owned(value.into_bytes()),
        }
    }

    /// The same pair with group code `code` (the value's bytes kept).
    fn with_code(self, code: i32) -> Pair<'a> {
        Pair {
            code,
            code_line: Cow::Owned(format!("{code:>3}").into_bytes()),
            value: self.value,
        }
    }

    fn is(&self, code: i32, value: &str) -> bool {
        self.code == code && self.text().trim() == value
    }

    fn text(&self) -> Cow<'_, str> {
        String::from_utf8_lossy(&self.value)
    }

    /// The value as a handle (hex), if it is one.
    fn handle(&self) -> Option<u64> {
        u64::from_str_radix(self.text().trim(), 16).ok()
    }
}

fn invalid(message: String) -> Error {
    Error::new(ErrorKind::InvalidData, message)
}

/// Splits an ASCII DXF into its pairs; also returns the line end the file uses.
fn parse(dxf: &[u8]) -> Result<(Vec<Pair<'_>>, &'static [u8]), Error> {
    let eol: &'static [u8] = match dxf.iter().position(|&b| b == b'\n') {
        Some(i) if i > 0 && dxf[i - 1] == b'\r' => b"\r\n",
        Some(_) => b"\n",
        None => return Err(invalid("the DXF has no line end".into())),
    };
    let body = dxf
        .strip_suffix(eol)
        .ok_or_else(|| invalid("the DXF does not end with a line end".into()))?;
    let mut lines = split(body, eol);
    let mut pairs = Vec::new();
    while let Some(code_line) = lines.next() {
        let value = lines.next().ok_or_else(|| {
            invalid(format!(
                "pair {}: a group code without a value line",
                pairs.len()
            ))
        })?;
        let code = std::str::from_utf8(code_line)
            .ok()
            .and_then(|s| s.trim().parse::<i32>().ok())
            .ok_or_else(|| {
                invalid(format!(
                    "pair {}: group code {:?} is not an integer",
                    pairs.len(),
                    String::from_utf8_lossy(code_line)
                ))
            })?;
        pairs.push(Pair {
            code,
            code_line: Cow::Borrowed(code_line),
            value: Cow::Borrowed(value),
        });
    }
    Ok((pairs, eol))
}

/// The pieces of `s` between the separators `sep`.
fn split<'a>(s: &'a [u8], sep: &'a [u8]) -> impl Iterator<Item = &'a [u8]> {
    let mut rest = Some(s);
    std::iter::from_fn(move || {
        let r = rest?;
        match r.windows(sep.len()).position(|w| w == sep) {
            Some(i) => {
                rest = Some(&r[i + sep.len()..]);
                Some(&r[..i])
            }
            None => {
                rest = None;
                Some(r)
            }
        }
    })
}

/// Repairs an ASCII DXF written by the `dxf` crate as described in the [module docs](self).
/// Fails, changing nothing, if the file is not a sequence of pairs, has no `$HANDSEED`, a
/// section is not closed by ENDSEC or a table by ENDTAB.
pub(crate) fn repair(dxf: &[u8]) -> Result<Vec<u8>, Error> {
    let (pairs, eol) = parse(dxf)?;
    let seed_at = pairs
        .windows(2)
        .position(|w| w[0].is(9, "$HANDSEED") && w[1].code == 5)
        .map(|i| i + 1)
        .ok_or_else(|| invalid("the DXF has no $HANDSEED".into()))?;
    let seed = pairs[seed_at]
        .handle()
        .ok_or_else(|| invalid("$HANDSEED is not a hex handle".into()))?;
    // never hand out a handle the file already uses, even if $HANDSEED were stale
    let used = pairs
        .iter()
        .enumerate()
        .filter(|&(i, p)| i != seed_at && (p.code == 5 || p.code == 105))
        .filter_map(|(_, p)| p.handle())
        .max();
    let mut next = used
        .map_or(Some(seed), |h| h.checked_add(1).map(|h| h.max(seed)))
        // room for one fresh handle per pair at most
        .filter(|n| n.checked_add(pairs.len() as u64).is_some())
        .ok_or_else(|| invalid("no handles are left above $HANDSEED".into()))?;
    let mut fresh = || {
        let h = next;
        next += 1;
        h
    };

    let has_classes = pairs
        .windows(2)
        .any(|w| w[0].is(0, "SECTION") && w[1].is(2, "CLASSES"));
    let mut out: Vec<Pair> = Vec::with_capacity(pairs.len() + 64);
    let mut i = 0;
    while i < pairs.len() {
        let section = match pairs.get(i..i + 2) {
            Some([s, n]) if s.is(0, "SECTION") && n.code == 2 => n.text().trim().to_string(),
            _ => {
                out.push(pairs[i].clone());
                i += 1;
                continue;
            }
        };
        let end = section_end(&pairs, i, &section)?;
        match section.as_str() {
            "HEADER" if !has_classes => {
                out.extend(pairs[i..=end].iter().cloned());
                for (code, value) in [(0, "SECTION"), (2, "CLASSES"), (0, "ENDSEC")] {
                    out.push(Pair::new(code, value.into()));
                }
            }
            "TABLES" => tables(&pairs[i..=end], &mut out, &mut fresh)?,
            "BLOCKS" => blocks(&pairs[i..=end], &mut out, &mut fresh),
            "OBJECTS" => objects(&pairs[i..=end], &mut out),
            _ => out.extend(pairs[i..=end].iter().cloned()),
        }
        i = end + 1;
    }
    let seed_at = out
        .windows(2)
        .position(|w| w[0].is(9, "$HANDSEED") && w[1].code == 5)
        .map_or(seed_at, |i| i + 1);
    out[seed_at].value = Pair::new(5, format!("{next:X}")).value;

    let mut bytes = Vec::with_capacity(dxf.len() + 64 * 20);
    for p in &out {
        for line in [&p.code_line, &p.value] {
            bytes.extend_from_slice(line);
            bytes.extend_from_slice(eol);
        }
    }
    Ok(bytes)
}

/// Index of the `0 ENDSEC` that closes the section `name` opened at `pairs[start]`.
fn section_end(pairs: &[Pair], start: usize, name: &str) -> Result<usize, Error> {
    pairs[start + 2..]
        .iter()
        .position(|p| p.is(0, "ENDSEC") || p.is(0, "SECTION") || p.is(0, "EOF"))
        .map(|k| start + 2 + k)
        .filter(|&e| pairs[e].is(0, "ENDSEC"))
        .ok_or_else(|| invalid(format!("the {name} section is not closed")))
}

/// The tables an R13+ file needs that may be empty, which the `dxf` crate leaves out when
/// they are.
const EMPTY_TABLES: [&str; 2] = ["UCS", "VIEW"];

/// Repairs the TABLES section `section` (from its `0 SECTION` to its `0 ENDSEC`) into `out`:
/// every table as [`table`] does, and an empty table for each of [`EMPTY_TABLES`] that is
/// missing, put where the crate's alphabetical order of the tables would put it.
fn tables<'a>(
    section: &[Pair<'a>],
    out: &mut Vec<Pair<'a>>,
    fresh: &mut impl FnMut() -> u64,
) -> Result<(), Error> {
    let name_at = |i: usize| {
        section
            .get(i + 1)
            .filter(|p| p.code == 2)
            .map(|p| p.text().trim().to_string())
            .unwrap_or_default()
    };
    let present: Vec<String> = (0..section.len())
        .filter(|&i| section[i].is(0, "TABLE"))
        .map(name_at)
        .collect();
    let mut missing: Vec<&str> = EMPTY_TABLES
        .into_iter()
        .filter(|t| !present.iter().any(|p| p == t))
        .collect();
    let mut add_missing =
        |before: Option<&str>, out: &mut Vec<Pair<'a>>, fresh: &mut dyn FnMut() -> u64| {
            while let Some(&t) = missing.first().filter(|&&t| before.is_none_or(|b| t < b)) {
                empty_table(t, out, fresh());
                missing.remove(0);
            }
        };
    out.extend(section[..2].iter().cloned());
    let last = section.len() - 1; // the ENDSEC
    let mut i = 2;
    while i < last {
        if section[i].is(0, "TABLE") {
            add_missing(Some(&name_at(i)), out, fresh);
            i = table(&section[..last], i, out, fresh)?;
        } else {
            out.push(section[i].clone());
            i += 1;
        }
    }
    add_missing(None, out, fresh);
    out.push(section[last].clone());
    Ok(())
}

/// Writes the empty table `name`, with the handle `handle`, into `out`.
fn empty_table(name: &str, out: &mut Vec<Pair>, handle: u64) {
    out.extend([
        Pair::new(0, "TABLE".into()),
        Pair::new(2, name.into()),
        Pair::new(5, format!("{handle:X}")),
        Pair::new(330, "0".into()),
        Pair::new(100, "AcDbSymbolTable".into()),
        Pair::new(70, format!("{:>6}", 0)),
        Pair::new(0, "ENDTAB".into()),
    ]);
}

/// Copies the BLOCKS section `section` into `out`, giving every `ENDBLK` that has no handle
/// or its BLOCK's handle (as the crate writes it) a fresh one.
fn blocks<'a>(section: &[Pair<'a>], out: &mut Vec<Pair<'a>>, fresh: &mut impl FnMut() -> u64) {
    let mut block = None;
    let mut i = 0;
    while i < section.len() {
        let p = &section[i];
        out.push(p.clone());
        i += 1;
        if p.is(0, "BLOCK") {
            block = section
                .get(i)
                .filter(|h| h.code == 5)
                .and_then(Pair::handle);
        } else if p.is(0, "ENDBLK") {
            let own = section.get(i).filter(|h| h.code == 5);
            match own.map(|h| h.handle()) {
                Some(h) if h.is_some() && h != block => {}
                Some(_) => {
                    out.push(Pair {
                        value: Pair::new(5, format!("{:X}", fresh())).value,
                        ..section[i].clone()
                    });
                    i += 1;
                }
                None => out.push(Pair::new(5, format!("{:X}", fresh()))),
            }
        }
    }
}

/// Copies the OBJECTS section `section` into `out`, giving its first object (the root
/// dictionary, which the crate writes without an owner because it is 0) the owner `330 0`
/// after its handle and any `102 {…}` groups, if it has no owner.
fn objects<'a>(section: &[Pair<'a>], out: &mut Vec<Pair<'a>>) {
    out.extend(section[..2].iter().cloned());
    let rest = &section[2..];
    let root = match rest.first() {
        Some(p) if p.code == 0 && !p.is(0, "ENDSEC") => &rest[..next_zero(rest, 1)],
        _ => &[],
    };
    let mut k = 1;
    if root.get(k).is_some_and(|p| p.code == 5) {
        k += 1;
    }
    k = after_app_groups(root, k);
    if root.is_empty() || root.get(k).is_some_and(|p| p.code == 330) {
        out.extend(rest.iter().cloned());
        return;
    }
    out.extend(rest[..k].iter().cloned());
    out.push(Pair::new(330, "0".into()));
    out.extend(rest[k..].iter().cloned());
}

/// Index of the pair after the application-defined groups `102 {NAME … 102 }` that start at
/// `entry[k]` (`k` if there are none).
fn after_app_groups(entry: &[Pair], mut k: usize) -> usize {
    while entry
        .get(k)
        .is_some_and(|p| p.code == 102 && p.text().starts_with('{'))
    {
        k = entry[k + 1..]
            .iter()
            .position(|p| p.is(102, "}"))
            .map_or(entry.len(), |c| k + 1 + c + 1);
    }
    k
}

/// Index of the next pair with group code 0 at or after `i` (or the end).
fn next_zero(pairs: &[Pair], i: usize) -> usize {
    pairs[i..]
        .iter()
        .position(|p| p.code == 0)
        .map_or(pairs.len(), |k| i + k)
}

/// Repairs the table whose `0 TABLE` is `pairs[start]` into `out`; returns the index of the
/// pair after its `0 ENDTAB`.
fn table<'a>(
    pairs: &[Pair<'a>],
    start: usize,
    out: &mut Vec<Pair<'a>>,
    fresh: &mut impl FnMut() -> u64,
) -> Result<usize, Error> {
    let head_end = next_zero(pairs, start + 1);
    let head = &pairs[start..head_end];
    let name = head
        .iter()
        .find(|p| p.code == 2)
        .map(|p| p.text().trim().to_string())
        .unwrap_or_default();
    // the entries: from each 0 pair up to the next, until ENDTAB
    let mut entries = Vec::new();
    let mut e = head_end;
    loop {
        let p = pairs
            .get(e)
            .ok_or_else(|| invalid(format!("table {name} is not closed by ENDTAB")))?;
        if p.is(0, "ENDTAB") {
            break;
        }
        if p.is(0, "ENDSEC") || p.is(0, "EOF") || p.is(0, "TABLE") {
            return Err(invalid(format!("table {name} is not closed by ENDTAB")));
        }
        let end = next_zero(pairs, e + 1);
        entries.push(e..end);
        e = end;
    }

    // the head: 0 TABLE, 2 name, 5 handle, 330 0, then the rest with the true count in 70
    let handle = head
        .iter()
        .filter(|p| p.code == 5)
        .find_map(|p| p.handle().filter(|&h| h != 0))
        .unwrap_or_else(&mut *fresh);
    let after_name = head.iter().position(|p| p.code == 2).map_or(1, |k| k + 1);
    let mut count_written = false;
    for (k, p) in head.iter().enumerate() {
        if k == after_name {
            out.push(Pair::new(5, format!("{handle:X}")));
            out.push(Pair::new(330, "0".into()));
        }
        if k > 0 && (p.code == 5 || p.code == 330) {
            continue; // replaced by the pairs above
        }
        if p.code == 70 && !count_written {
            out.push(Pair {
                value: Pair::new(70, format!("{:>6}", entries.len())).value,
                ..p.clone()
            });
            count_written = true;
        } else {
            out.push(p.clone());
        }
    }
    if after_name == head.len() {
        out.push(Pair::new(5, format!("{handle:X}")));
        out.push(Pair::new(330, "0".into()));
    }
    if !count_written {
        out.push(Pair::new(70, format!("{:>6}", entries.len())));
    }

    for r in entries {
        entry(&pairs[r], handle, out, fresh);
    }
    out.push(pairs[e].clone()); // ENDTAB
    Ok(e + 1)
}

/// Writes the table entry `entry` (its `0 TYPE` first) into `out` with its handle and the
/// owner `table`.
fn entry<'a>(
    entry: &[Pair<'a>],
    table: u64,
    out: &mut Vec<Pair<'a>>,
    fresh: &mut impl FnMut() -> u64,
) {
    let dimstyle = entry[0].is(0, "DIMSTYLE");
    let handle_code = if dimstyle { 105 } else { 5 };
    out.push(entry[0].clone());
    let mut k = 1;
    match entry.get(1) {
        Some(p) if p.code == 5 || p.code == 105 => {
            out.push(if p.code == handle_code {
                p.clone()
            } else {
                p.clone().with_code(handle_code)
            });
            k = 2;
        }
        _ => out.push(Pair::new(handle_code, format!("{:X}", fresh()))),
    }
    // application-defined groups `102 {NAME … 102 }` precede the owner
    let groups_end = after_app_groups(entry, k);
    out.extend(entry[k..groups_end].iter().cloned());
    k = groups_end;
    let owner = Pair::new(330, format!("{table:X}"));
    match entry.get(k) {
        Some(p) if p.code == 330 => {
            out.push(Pair {
                value: owner.value,
                ..p.clone()
            });
            k += 1;
        }
        _ => out.push(owner),
    }
    out.extend(entry[k..].iter().cloned());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A DXF of the shape the `dxf` crate writes from one pair a line, `CODE VALUE` (the
    /// value is everything after the first space): the code right-aligned in 3 columns,
    /// CRLF line ends.
    fn dxf(pairs: &str) -> Vec<u8> {
        let mut s = String::new();
        for l in pairs.lines().map(str::trim_start).filter(|l| !l.is_empty()) {
            let (code, value) = l.split_once(' ').unwrap_or((l, ""));
            s.push_str(&format!("{code:>3}\r\n{value}\r\n"));
        }
        s.into_bytes()
    }

    /// The pairs of a DXF in the notation of [`dxf`], checking each code line is formatted
    /// as the crate formats it.
    fn listing(bytes: &[u8]) -> String {
        let s = std::str::from_utf8(bytes).unwrap();
        let lines: Vec<&str> = s.strip_suffix("\r\n").unwrap().split("\r\n").collect();
        lines
            .chunks(2)
            .map(|c| {
                let code = c[0].trim();
                assert_eq!(c[0], format!("{code:>3}"));
                format!("{code} {}\n", c[1])
            })
            .collect()
    }

    /// `listing` of `pairs`, for comparing with it.
    fn normal(pairs: &str) -> String {
        listing(&dxf(pairs))
    }

    const INPUT: &str = "
        0 SECTION
        2 HEADER
        9 $ACADVER
        1 AC1015
        9 $HANDSEED
        5 1A
        0 ENDSEC
        0 SECTION
        2 TABLES
        0 TABLE
        2 LAYER
        100 AcDbSymbolTable
        70      0
        0 LAYER
        5 7
        100 AcDbSymbolTableRecord
        100 AcDbLayerTableRecord
        2 0
        70      0
        0 LAYER
        5 19
        100 AcDbSymbolTableRecord
        100 AcDbLayerTableRecord
        2 PITCH
        70      0
        0 ENDTAB
        0 TABLE
        2 DIMSTYLE
        100 AcDbSymbolTable
        70      0
        0 DIMSTYLE
        5 A
        100 AcDbSymbolTableRecord
        100 AcDbDimStyleTableRecord
        2 STANDARD
        70      0
        40 1.0
        0 ENDTAB
        0 ENDSEC
        0 SECTION
        2 ENTITIES
        0 LINE
        5 17
        100 AcDbEntity
        8 PITCH
        0 ENDSEC
        0 EOF
    ";

    #[test]
    fn tables_get_handles_owners_and_counts() {
        let out = repair(&dxf(INPUT)).unwrap();
        let expected = INPUT
            .replace("5 1A\n", "5 1E\n")
            .replace(
                "0 ENDSEC\n        0 SECTION\n        2 TABLES",
                "0 ENDSEC\n 0 SECTION\n 2 CLASSES\n 0 ENDSEC\n 0 SECTION\n 2 TABLES",
            )
            .replace(
                "2 LAYER\n        100 AcDbSymbolTable\n        70      0",
                "2 LAYER\n 5 1A\n 330 0\n 100 AcDbSymbolTable\n 70      2",
            )
            .replace("5 7\n", "5 7\n 330 1A\n")
            .replace("5 19\n", "5 19\n 330 1A\n")
            .replace(
                "2 DIMSTYLE\n        100 AcDbSymbolTable\n        70      0",
                "2 DIMSTYLE\n 5 1B\n 330 0\n 100 AcDbSymbolTable\n 70      1",
            )
            .replace("5 A\n", "105 A\n 330 1B\n")
            .replace(
                "40 1.0\n        0 ENDTAB\n",
                "40 1.0\n 0 ENDTAB\n
                 0 TABLE\n 2 UCS\n 5 1C\n 330 0\n 100 AcDbSymbolTable\n 70      0\n 0 ENDTAB\n
                 0 TABLE\n 2 VIEW\n 5 1D\n 330 0\n 100 AcDbSymbolTable\n 70      0\n 0 ENDTAB\n",
            );
        assert_eq!(listing(&out), normal(&expected));
        // every pair left alone keeps its bytes: here, all but the new and changed ones
        let text = String::from_utf8(out.clone()).unwrap();
        assert!(text.starts_with("  0\r\nSECTION\r\n  2\r\nHEADER\r\n"));
        assert!(text.ends_with("  8\r\nPITCH\r\n  0\r\nENDSEC\r\n  0\r\nEOF\r\n"));
        // a repaired file stays as it is
        assert_eq!(repair(&out).unwrap(), out);
    }

    #[test]
    fn fresh_handles_start_above_every_handle_in_use() {
        // $HANDSEED is 1A, but the LINE uses 30: the new handles are 31 to 34, the seed 35
        let out = listing(&repair(&dxf(&INPUT.replace("5 17", "5 30"))).unwrap());
        assert!(out.contains("9 $HANDSEED\n5 35\n"), "{out}");
        assert!(out.contains("2 VIEW\n5 34\n330 0\n"), "{out}");
        assert!(out.contains("2 LAYER\n5 31\n330 0\n"), "{out}");
        assert!(out.contains("2 DIMSTYLE\n5 32\n330 0\n"), "{out}");
    }

    #[test]
    fn owner_follows_the_handle_and_its_application_groups() {
        // the first LAYER has no handle; the second has an extension dictionary group after
        // its handle and a wrong owner
        let input = INPUT.replace("5 7\n", "").replace(
            "5 19\n",
            "5 19\n 102 {ACAD_XDICTIONARY\n 360 2F\n 102 }\n 330 99\n",
        );
        let out = listing(&repair(&dxf(&input)).unwrap());
        assert!(out.contains("2 LAYER\n5 1A\n330 0\n"), "{out}");
        assert!(out.contains("0 LAYER\n5 1B\n330 1A\n100 "), "{out}");
        assert!(
            out.contains("5 19\n102 {ACAD_XDICTIONARY\n360 2F\n102 }\n330 1A\n100 "),
            "{out}"
        );
        assert!(!out.contains("330 99"), "{out}");
        assert!(out.contains("2 DIMSTYLE\n5 1C\n330 0\n"), "{out}");
        assert!(out.contains("9 $HANDSEED\n5 1F\n"), "{out}");
    }

    /// A file in the crate's R2000 shape with blocks and objects: no CLASSES section, no UCS
    /// or VIEW table, ENDBLK with its BLOCK's handle, a root dictionary without an owner.
    const R2000: &str = "
        0 SECTION
        2 HEADER
        9 $HANDSEED
        5 30
        0 ENDSEC
        0 SECTION
        2 TABLES
        0 TABLE
        2 STYLE
        100 AcDbSymbolTable
        70      0
        0 STYLE
        5 3
        100 AcDbSymbolTableRecord
        2 STANDARD
        0 ENDTAB
        0 TABLE
        2 VPORT
        100 AcDbSymbolTable
        70      0
        0 ENDTAB
        0 ENDSEC
        0 SECTION
        2 BLOCKS
        0 BLOCK
        5 20
        330 1
        100 AcDbEntity
        8 0
        2 *MODEL_SPACE
        0 ENDBLK
        5 20
        330 1
        100 AcDbEntity
        0 BLOCK
        5 21
        330 2
        2 *PAPER_SPACE
        0 ENDBLK
        5 2A
        330 2
        0 ENDSEC
        0 SECTION
        2 ENTITIES
        0 LINE
        5 22
        330 1
        8 0
        0 ENDSEC
        0 SECTION
        2 OBJECTS
        0 DICTIONARY
        5 23
        102 {ACAD_REACTORS
        330 99
        102 }
        100 AcDbDictionary
        3 ACAD_GROUP
        350 24
        0 DICTIONARY
        5 24
        330 23
        100 AcDbDictionary
        0 ENDSEC
        0 EOF
    ";

    #[test]
    fn r13_structure_is_completed() {
        let out = repair(&dxf(R2000)).unwrap();
        let expected = R2000
            .replace("5 30\n", "5 35\n")
            .replace(
                "0 ENDSEC\n        0 SECTION\n        2 TABLES",
                "0 ENDSEC\n 0 SECTION\n 2 CLASSES\n 0 ENDSEC\n 0 SECTION\n 2 TABLES",
            )
            .replace(
                "2 STYLE\n        100 AcDbSymbolTable\n        70      0",
                "2 STYLE\n 5 30\n 330 0\n 100 AcDbSymbolTable\n 70      1",
            )
            .replace("5 3\n", "5 3\n 330 30\n")
            .replace(
                "0 ENDTAB\n        0 TABLE\n        2 VPORT\n        100 AcDbSymbolTable",
                "0 ENDTAB
                 0 TABLE\n 2 UCS\n 5 31\n 330 0\n 100 AcDbSymbolTable\n 70      0\n 0 ENDTAB
                 0 TABLE\n 2 VIEW\n 5 32\n 330 0\n 100 AcDbSymbolTable\n 70      0\n 0 ENDTAB
                 0 TABLE\n 2 VPORT\n 5 33\n 330 0\n 100 AcDbSymbolTable",
            )
            // the first ENDBLK repeats its BLOCK's handle; the second has its own
            .replace("0 ENDBLK\n        5 20", "0 ENDBLK\n 5 34")
            .replace("102 }\n", "102 }\n 330 0\n");
        assert_eq!(listing(&out), normal(&expected));
        assert_eq!(repair(&out).unwrap(), out);
        // an ENDBLK without a handle gets one after its 0 pair; a CLASSES section is kept
        let input = R2000.replace("0 ENDBLK\n        5 2A", "0 ENDBLK").replace(
            "0 ENDSEC\n        0 SECTION\n        2 TABLES",
            "0 ENDSEC\n 0 SECTION\n 2 CLASSES\n 0 CLASS\n 1 X\n 0 ENDSEC\n 0 SECTION\n 2 TABLES",
        );
        let out = listing(&repair(&dxf(&input)).unwrap());
        assert!(out.contains("0 ENDBLK\n5 35\n330 2\n"), "{out}");
        assert_eq!(out.matches("2 CLASSES\n").count(), 1, "{out}");
        assert!(out.contains("2 CLASSES\n0 CLASS\n1 X\n0 ENDSEC\n"), "{out}");
        // a root dictionary that names an owner keeps it; an empty OBJECTS section stays empty
        let owned = R2000.replace("102 }\n", "102 }\n 330 0\n");
        let out = listing(&repair(&dxf(&owned)).unwrap());
        assert_eq!(out.matches("330 0\n100 AcDbDictionary").count(), 1, "{out}");
        let empty = R2000.replace(
            &R2000[R2000.find("0 DICTIONARY").unwrap()
                ..R2000.find("0 ENDSEC\n        0 EOF").unwrap()],
            "",
        );
        let out = listing(&repair(&dxf(&empty)).unwrap());
        assert!(out.ends_with("2 OBJECTS\n0 ENDSEC\n0 EOF\n"), "{out}");
    }

    #[test]
    fn malformed_files_are_refused() {
        let whole = dxf(INPUT);
        for (input, why) in [
            (dxf(&INPUT.replace("$HANDSEED", "$OTHER")), "$HANDSEED"),
            (
                dxf(&INPUT.replace("9 $HANDSEED\n        5 1A", "9 $HANDSEED\n 5 X")),
                "hex",
            ),
            (
                dxf(&INPUT.replace("0 ENDTAB\n        0 ENDSEC", "0 ENDSEC")),
                "ENDTAB",
            ),
            (dxf(&INPUT.replace("40 1.0", "x40 1.0")), "not an integer"),
            (
                dxf(&INPUT.replace("5 19", "5 FFFFFFFFFFFFFFFF")),
                "no handles",
            ),
            (
                dxf(&INPUT.replace("8 PITCH\n        0 ENDSEC", "8 PITCH")),
                "ENTITIES section is not closed",
            ),
            (
                dxf(&R2000.replace("330 2\n        0 ENDSEC", "330 2")),
                "BLOCKS section is not closed",
            ),
            (whole[..whole.len() - 5].to_vec(), "without a value"),
            (whole[..whole.len() - 2].to_vec(), "line end"),
            (b"  0".to_vec(), "line end"),
        ] {
            let e = repair(&input).unwrap_err().to_string();
            assert!(e.contains(why), "{why}: {e}");
        }
    }
}
