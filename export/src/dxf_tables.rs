//! Post-processing of the `dxf` crate's ASCII DXF: handles, owners and entry counts of the
//! symbol tables.
//!
//! The `dxf` crate (0.6.2) writes every `0 TABLE` head without a handle (`5`) and without an
//! owner (`330`), with `70 = 0` as its entry count, writes no owner on the table entries, and
//! gives DIMSTYLE entries their handle with group code 5, which in a DIMSTYLE entry is the
//! obsolete DIMBLK (the DXF reference: "The DIMSTYLE handle is a 105 group code, and not a 5
//! group code"). A strict R2000 reader expects every object to carry a handle and an owner.
//! [`fix_table_handles`] repairs the written file at the level of its group-code pairs:
//!
//! - every `0 TABLE` head gets a handle `5` (a fresh one, unless it has a non-zero one) and the
//!   owner `330 0`, both right after its `2` name, as DXF R2000 orders them, and the number of
//!   entries that follow it in its `70`;
//! - every table entry gets the owner `330` = its table's handle, right after its handle pair
//!   (and after any `102 {…}` application groups that follow the handle, per the reference);
//!   an entry that has none first gets a fresh handle;
//! - a DIMSTYLE entry's handle pair is written with group code 105;
//! - the fresh handles are allocated from `$HANDSEED` (or one past the largest handle in the
//!   file, if that were higher), in file order, and the bumped `$HANDSEED` is written back.
//!
//! A pair is a group-code line and a value line. Every pair it does not change keeps the
//! crate's bytes; new pairs are formatted as the crate formats them (the code right-aligned
//! in 3 columns, 16-bit integers in 6, handles as upper-case hex). The repair is a pure
//! function of its input (the same file gives the same bytes), and repairing a repaired file
//! changes nothing.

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

/// Gives the symbol tables of an ASCII DXF written by the `dxf` crate their handles, owners
/// and entry counts, as described in the [module docs](self). Fails, changing nothing, if the
/// file is not a sequence of pairs, has no `$HANDSEED`, or a TABLES section is not closed.
pub(crate) fn fix_table_handles(dxf: &[u8]) -> Result<Vec<u8>, Error> {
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

    let mut out: Vec<Pair> = Vec::with_capacity(pairs.len() + 64);
    let mut i = 0;
    while i < pairs.len() {
        let starts_tables =
            pairs[i].is(0, "SECTION") && pairs.get(i + 1).is_some_and(|p| p.is(2, "TABLES"));
        if !starts_tables {
            out.push(pairs[i].clone());
            i += 1;
            continue;
        }
        out.extend(pairs[i..i + 2].iter().cloned());
        i += 2;
        loop {
            let p = pairs
                .get(i)
                .ok_or_else(|| invalid("the TABLES section is not closed".into()))?;
            if p.is(0, "ENDSEC") {
                break;
            }
            if p.is(0, "TABLE") {
                i = table(&pairs, i, &mut out, &mut fresh)?;
            } else {
                out.push(p.clone());
                i += 1;
            }
        }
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
    while entry
        .get(k)
        .is_some_and(|p| p.code == 102 && p.text().starts_with('{'))
    {
        let close = entry[k + 1..]
            .iter()
            .position(|p| p.is(102, "}"))
            .map_or(entry.len(), |c| k + 1 + c + 1);
        out.extend(entry[k..close].iter().cloned());
        k = close;
    }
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
        let out = fix_table_handles(&dxf(INPUT)).unwrap();
        let expected = INPUT
            .replace("5 1A\n", "5 1C\n")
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
            .replace("5 A\n", "105 A\n 330 1B\n");
        assert_eq!(listing(&out), normal(&expected));
        // every pair left alone keeps its bytes: here, all but the new and changed ones
        let text = String::from_utf8(out.clone()).unwrap();
        assert!(text.starts_with("  0\r\nSECTION\r\n  2\r\nHEADER\r\n"));
        assert!(text.ends_with("  8\r\nPITCH\r\n  0\r\nENDSEC\r\n  0\r\nEOF\r\n"));
        // a repaired file stays as it is
        assert_eq!(fix_table_handles(&out).unwrap(), out);
    }

    #[test]
    fn fresh_handles_start_above_every_handle_in_use() {
        // $HANDSEED is 1A, but the LINE uses 30: the new handles are 31 and 32, the seed 33
        let out = listing(&fix_table_handles(&dxf(&INPUT.replace("5 17", "5 30"))).unwrap());
        assert!(out.contains("9 $HANDSEED\n5 33\n"), "{out}");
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
        let out = listing(&fix_table_handles(&dxf(&input)).unwrap());
        assert!(out.contains("2 LAYER\n5 1A\n330 0\n"), "{out}");
        assert!(out.contains("0 LAYER\n5 1B\n330 1A\n100 "), "{out}");
        assert!(
            out.contains("5 19\n102 {ACAD_XDICTIONARY\n360 2F\n102 }\n330 1A\n100 "),
            "{out}"
        );
        assert!(!out.contains("330 99"), "{out}");
        assert!(out.contains("2 DIMSTYLE\n5 1C\n330 0\n"), "{out}");
        assert!(out.contains("9 $HANDSEED\n5 1D\n"), "{out}");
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
            (whole[..whole.len() - 5].to_vec(), "without a value"),
            (whole[..whole.len() - 2].to_vec(), "line end"),
            (b"  0".to_vec(), "line end"),
        ] {
            let e = fix_table_handles(&input).unwrap_err().to_string();
            assert!(e.contains(why), "{why}: {e}");
        }
    }
}
