//! The parser's messages in the spec's words: no Rust type names (`f64`, `i64`, `field`,
//! `variant`), and a suggestion for a misspelt key or value.

/// The candidate closest to `word` by edit distance (Damerau–Levenshtein, ignoring case),
/// if it is close enough to be a slip: at most a third of the word's length, and at least
/// one edit allowed. `None` when nothing is that close, or `word` is itself a candidate.
pub fn did_you_mean<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let w = word.to_lowercase();
    let allowed = (w.chars().count() / 3).max(1);
    candidates
        .iter()
        .filter(|c| **c != word)
        .map(|c| (strsim::damerau_levenshtein(&w, &c.to_lowercase()), *c))
        .filter(|(d, _)| *d <= allowed)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// The names quoted in backticks in a serde message, in order.
fn backticked(message: &str) -> Vec<&str> {
    message.split('`').skip(1).step_by(2).collect()
}

/// Serde's type names as a designer says them.
fn expected_words(expected: &str) -> String {
    match expected.trim() {
        "f64" | "f32" => "a number".into(),
        "i64" | "i32" | "i16" | "i8" | "u64" | "u32" | "u16" | "u8" | "usize" | "isize" => {
            "an integer".into()
        }
        "a sequence" => "a list [...]".into(),
        "a boolean" | "a string" => expected.trim().into(),
        other if other.starts_with("struct ") || other.starts_with("a map") => "a table".into(),
        other => other.into(),
    }
}

/// Serde's description of a value found (`string "10 mm"`, `integer `5``).
fn found_words(found: &str) -> String {
    let found = found.trim();
    let inner = backticked(found).first().copied();
    if let Some(s) = found.strip_prefix("string ") {
        format!("the string {s}")
    } else if found.starts_with("integer") {
        format!("the integer {}", inner.unwrap_or("?"))
    } else if found.starts_with("floating point") {
        format!("the number {}", inner.unwrap_or("?"))
    } else if found.starts_with("boolean") {
        format!("the boolean {}", inner.unwrap_or("?"))
    } else if found == "sequence" {
        "a list".into()
    } else if found == "map" {
        "a table".into()
    } else {
        found.into()
    }
}

/// Rewrites a serde or toml message about the key `key` (dotted; `None` at the top level)
/// in the spec's words: an unknown key with the keys of its table and the nearest one, an
/// unknown value with the nearest allowed, a wrong type as the kind of value expected.
/// Messages it does not recognise are returned as they are.
pub fn plain(message: &str, key: Option<&str>) -> String {
    let names = backticked(message);
    if message.starts_with("unknown field `") && !names.is_empty() {
        let (word, known) = (names[0], &names[1..]);
        let (what, table) = match key.and_then(|k| k.rsplit_once('.')) {
            Some((section, _)) => ("key", format!("the keys of [{section}] are")),
            None => ("section or key", "the spec's top level takes".into()),
        };
        let list = known
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        return match did_you_mean(word, known) {
            Some(near) => {
                format!("unknown {what} `{word}`: did you mean `{near}`? ({table} {list})")
            }
            None if known.is_empty() => {
                format!("unknown {what} `{word}`: this table takes no keys")
            }
            None => format!("unknown {what} `{word}`: {table} {list}"),
        };
    }
    if message.starts_with("unknown variant `") && !names.is_empty() {
        let (word, known) = (names[0], &names[1..]);
        let list = known
            .iter()
            .map(|n| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(", ");
        return match did_you_mean(word, known) {
            Some(near) => {
                format!(
                    "unknown value \"{word}\": did you mean \"{near}\"? (expected one of {list})"
                )
            }
            None => format!("unknown value \"{word}\": expected one of {list}"),
        };
    }
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix)
            && let Some((found, expected)) = rest.rsplit_once(", expected ")
        {
            return format!(
                "expected {}, found {}",
                expected_words(expected),
                found_words(found)
            );
        }
    }
    if message.starts_with("data did not match any variant of untagged enum JumpsSpec") {
        return "expected one integer or a list of integers".into();
    }
    message.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn did_you_mean_finds_slips_only() {
        let keys = ["stroke_mm", "blend_mm", "jumps"];
        assert_eq!(did_you_mean("strok_mm", &keys), Some("stroke_mm"));
        assert_eq!(did_you_mean("Stroke_MM", &keys), Some("stroke_mm"));
        assert_eq!(did_you_mean("srtoke_mm", &keys), Some("stroke_mm"));
        assert_eq!(did_you_mean("lift_mm", &keys), None);
        assert_eq!(did_you_mean("jumps", &keys), None);
    }

    #[test]
    fn plain_has_no_rust_type_names() {
        assert_eq!(
            plain(
                "invalid type: string \"10 mm\", expected f64",
                Some("law.stroke_mm")
            ),
            "expected a number, found the string \"10 mm\""
        );
        assert_eq!(
            plain(
                "invalid type: floating point `1.5`, expected i64",
                Some("capsule.sliders")
            ),
            "expected an integer, found the number 1.5"
        );
        assert_eq!(
            plain(
                "unknown field `strok_mm`, expected `stroke_mm` or `jumps`",
                Some("law.strok_mm")
            ),
            "unknown key `strok_mm`: did you mean `stroke_mm`? (the keys of [law] are `stroke_mm`, `jumps`)"
        );
        assert_eq!(
            plain(
                "unknown variant `polyin`, expected `oscar` or `polyline`",
                Some("law.family")
            ),
            "unknown value \"polyin\": did you mean \"polyline\"? (expected one of \"oscar\", \"polyline\")"
        );
    }
}
