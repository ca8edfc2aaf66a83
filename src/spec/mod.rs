//! The TOML spec: its serde shape (units in key names), validation with precise messages,
//! and conversion to the SI [`Design`] the libraries work on.
//!
//! Each section is a struct of its own in [`sections`] with `deny_unknown_fields`; adding a
//! section is a new struct, a field of [`SpecFile`] and a block in [`SpecFile::validate`]
//! ([`validate`]). The ranges are in [`limits`], the law in [`law`], the error in [`error`].
//! A [`Spec`] is a validated design with the text it came from, so errors found later (by a
//! command or an export) are located in that text, whether it came from a file or a string.

pub mod contact;
pub mod design;
pub mod error;
pub mod law;
pub mod limits;
pub mod locate;
pub mod sections;
pub mod validate;
pub mod words;

use std::path::{Path, PathBuf};

pub use self::contact::{ContactSpec, MaterialChoice};
pub use self::design::{Design, LawKind, Tissue};
pub use self::error::{Invalid, SpecError};
pub use self::limits::{MAX_CORNERS, MAX_JUMPS, MAX_SLIDERS};
pub use self::sections::*;

use self::locate::{duplicate_at, line_col, locate, path_at, path_string};

/// A validated spec: the SI design, the text it was parsed from and the path that names it
/// in messages.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The path that names the spec in messages (the file, or a name given to a string).
    pub path: PathBuf,
    /// The TOML text.
    pub source: String,
    /// The validated design.
    pub design: Design,
}

impl Spec {
    /// Reads, parses and validates a spec file.
    pub fn load(path: &Path) -> Result<Spec, SpecError> {
        let bytes = std::fs::read(path).map_err(|e| SpecError {
            file: path.to_path_buf(),
            at: None,
            key: None,
            message: format!("cannot read the spec: {}", crate::format::io_words(&e)),
        })?;
        Spec::parse(path, utf8(path, bytes)?)
    }

    /// Parses and validates spec text; `path` names it in messages, and its file stem names a
    /// design without `name` (`design` when it has none).
    pub fn parse(path: &Path, source: impl Into<String>) -> Result<Spec, SpecError> {
        let source = source.into();
        let stem = path.file_stem().map_or_else(
            || "design".to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        let design = parse(path, &source, &stem)?;
        Ok(Spec {
            path: path.to_path_buf(),
            source,
            design,
        })
    }

    /// An error about the dotted `key`, found after loading: at the line and column of the
    /// key in the spec's text, else of its nearest section, else of the end of the text
    /// (where a missing section would be added; see [`locate::locate`]).
    pub fn error_at(&self, key: &str, message: impl Into<String>) -> SpecError {
        SpecError {
            file: self.path.clone(),
            at: Some(locate(&self.source, key)),
            key: Some(key.to_string()),
            message: message.into(),
        }
    }

    /// Refuses to use the spec's law as given when the follower tip cannot follow it.
    pub fn require_starting_surface(&self) -> Result<(), SpecError> {
        match &self.design.starting_undercut {
            None => Ok(()),
            Some(why) => Err(self.error_at(
                "follower.tip_radius_mm",
                format!("the [law] as given: {why} (`optimize` and `design` replace it)"),
            )),
        }
    }

    /// An error about the spec as a whole (no key, no position).
    pub fn error(&self, message: impl Into<String>) -> SpecError {
        SpecError {
            file: self.path.clone(),
            at: None,
            key: None,
            message: message.into(),
        }
    }
}

/// Reads, parses and validates a spec file.
pub fn load(path: &Path) -> Result<Design, SpecError> {
    let src = std::fs::read_to_string(path).map_err(|e| SpecError {
        file: path.to_path_buf(),
        at: None,
        key: None,
        message: format!("cannot read the spec: {}", crate::format::io_words(&e)),
    })?;
    let stem = path.file_stem().map_or_else(
        || "design".to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    parse(path, &src, &stem)
}

/// Parses and validates spec text (`path` only names it in messages).
pub fn parse(path: &Path, src: &str, stem: &str) -> Result<Design, SpecError> {
    let spec: SpecFile = toml::from_str(src).map_err(|e| toml_error(path, src, &e))?;
    spec.validate(stem).map_err(|inv| {
        let message = if is_default(src, &inv) {
            format!("{} (the default: the spec does not set this key)", inv.rule)
        } else {
            inv.rule
        };
        SpecError {
            file: path.to_path_buf(),
            at: Some(locate(src, &inv.key)),
            key: Some(inv.key),
            message,
        }
    })
}

/// Whether the rule broken is about a key the spec does not set, so that its value is the
/// default: a key of a section (not a section, not an element of a list), absent from the
/// text, with a rule about its value (not one asking for the key).
fn is_default(src: &str, inv: &Invalid) -> bool {
    inv.key.contains('.')
        && !inv.key.contains('[')
        && !inv.rule.starts_with("is required")
        && locate::span_of(src, &locate::parse_path(&inv.key)).is_none()
}

/// The spec's bytes as text, or an error at the line and column of the first byte that is not
/// UTF-8 (a spec saved in Latin-1, say).
fn utf8(path: &Path, bytes: Vec<u8>) -> Result<String, SpecError> {
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let bad = e.utf8_error().valid_up_to();
        let line_start = bytes[..bad]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        let line = bytes[..line_start].iter().filter(|&&b| b == b'\n').count() + 1;
        let column = bad - line_start + 1;
        SpecError {
            file: path.to_path_buf(),
            at: Some((line, column)),
            key: None,
            message: format!(
                "byte {column} of line {line} (0x{:02x}) is not UTF-8: save the spec as UTF-8 text",
                bytes[bad]
            ),
        }
    })
}

/// A TOML or serde error of the spec, with its position and, wherever the span or the
/// message tells it, the key: a duplicated key or section is read from the text at the span
/// (the document does not parse, so no key path is known), and a missing field is named as
/// the key it is (`capsule.pitch_radius_mm`, or the section `capsule`).
fn toml_error(path: &Path, src: &str, e: &toml::de::Error) -> SpecError {
    let span = e.span();
    let message = e.message().trim();
    let mut at = span.as_ref().map(|s| line_col(src, s.start));
    let parent = span
        .as_ref()
        .map(|s| path_at(src, s))
        .filter(|p| !p.is_empty())
        .map(|p| path_string(&p));
    let (key, message) = if message == "duplicate key"
        && let Some(dup) = span.as_ref().and_then(|s| duplicate_at(src, s.start))
    {
        let first = dup
            .first_line
            .map_or(String::new(), |l| format!(" (first at line {l})"));
        let message = if dup.array {
            format!(
                "duplicate section: [[{0}]] declares an array of tables named like the section [{0}]{first}; camforge's sections are single tables: give [{0}] once",
                dup.key
            )
        } else if dup.section {
            format!(
                "duplicate section: [{}] is given a second time here{first}; give each section once",
                dup.key
            )
        } else {
            format!("duplicate key: it is given a second time here{first}; give each key once")
        };
        (Some(dup.key), message)
    } else if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        // a field missing from the document itself comes with the empty span 0..0; one
        // missing from a table, with the span of the table's header
        let root = span.as_ref().is_none_or(|s| s.is_empty());
        match parent.filter(|_| !root) {
            Some(p) => (
                Some(format!("{p}.{field}")),
                format!("is required in [{p}] but missing"),
            ),
            None => {
                at = Some(locate(src, field));
                (
                    Some(field.to_string()),
                    format!("the [{field}] section is required but missing: add it"),
                )
            }
        }
    } else if parent.is_some() {
        let plain = words::plain(message, parent.as_deref());
        (parent, plain)
    } else if message.starts_with("unknown field `") {
        (None, words::plain(message, None))
    } else {
        (None, format!("invalid TOML: {message}"))
    };
    SpecError {
        file: path.to_path_buf(),
        at: at.or_else(|| Some(line_col(src, src.len()))),
        key,
        message,
    }
}

#[cfg(test)]
mod tests;
