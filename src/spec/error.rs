//! The spec's error: where (file, line, column, key) and why.

use std::fmt;
use std::path::{Path, PathBuf};

use super::locate::locate;

/// A spec that could not be read, parsed or validated: says where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecError {
    /// The spec file.
    pub file: PathBuf,
    /// 1-based line and column, when known.
    pub at: Option<(usize, usize)>,
    /// Dotted key path, when known.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((l, c)) = self.at {
            write!(f, ":{l}:{c}")?;
        }
        write!(f, ": ")?;
        if let Some(k) = &self.key {
            write!(f, "key `{k}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for SpecError {}

impl SpecError {
    /// An error about the dotted `key` of the spec file `path`, found after loading (by a
    /// command or an export): reads the file again to give the line and column of the key,
    /// else of its nearest section, else of the end of the file, where a missing section
    /// would be added (see [`locate()`]). Without a readable file, no position.
    pub fn at_key(path: &Path, key: &str, message: impl Into<String>) -> SpecError {
        SpecError {
            file: path.to_path_buf(),
            at: std::fs::read_to_string(path)
                .ok()
                .map(|src| locate(&src, key)),
            key: Some(key.to_string()),
            message: message.into(),
        }
    }
}

/// A validation failure before it is located in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Dotted key path (`law.points[2]`).
    pub key: String,
    /// The rule broken, with the value.
    pub rule: String,
}

pub(crate) fn invalid(key: impl Into<String>, rule: impl Into<String>) -> Invalid {
    Invalid {
        key: key.into(),
        rule: rule.into(),
    }
}
