//! Numbers (and I/O errors) as text: the one place that decides how camforge writes a number, for the
//! terminal, the Markdown report, the plots' labels and the spec's messages.

/// A number as the spec gives it, for a message: as written (shortest round trip), in
/// scientific notation when tiny or huge (`1e-9`, `1e308`, not 309 digits).
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Fixed decimals; `—` for a non-finite value; `-0.000` shows as `0.000`.
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// [`fixed`], or `—` for `None`.
pub fn fixed_or_dash(v: Option<f64>, decimals: usize) -> String {
    v.map_or("—".into(), |v| fixed(v, decimals))
}

/// Four significant digits (for values of unknown magnitude, such as checks): plain from
/// 10⁻⁴ to below 10⁷, else in scientific notation; `—` for a non-finite value.
pub fn significant(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let r: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    if r == 0.0 {
        return "0".into();
    }
    let mag = r.abs().log10().floor() as i32;
    if !(-4..7).contains(&mag) {
        return format!("{r:.3e}");
    }
    fixed(r, (3 - mag).max(0) as usize)
}

/// A plot label: four significant digits, plain from 10⁻³ to below 10⁶, else in scientific
/// notation; `–` for a non-finite value.
pub fn axis_label(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    // round to four significant digits first, so 9.999999999999998 reads 10.00
    let v: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A length given in metres, written in mm as the libraries' messages write it.
pub fn mm(v: f64) -> String {
    camdesign::LawError::format_mm(v)
}

/// `value` with 4 decimals and ` N`, or `—` for `None` (the terminal's force column).
pub fn newtons_or_dash(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |v| format!("{v:.4} N"))
}

/// `n one` or `n many`.
pub fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// An I/O error in plain words for a message: what the system said, without Rust's or the
/// system's codes (`No such file or directory (os error 2)` → `no such file or directory`).
pub fn io_words(e: &std::io::Error) -> String {
    use std::io::ErrorKind as K;
    let plain = match e.kind() {
        K::NotFound => "no such file or directory",
        K::PermissionDenied => "permission denied",
        K::AlreadyExists => "it exists already",
        K::IsADirectory => "it is a directory, not a file",
        K::NotADirectory => "a part of the path is a file, not a directory",
        K::StorageFull => "no space left on the device",
        K::ReadOnlyFilesystem => "the file system is read-only",
        K::DirectoryNotEmpty => "the directory is not empty",
        K::InvalidFilename => "the file name is too long or not valid",
        _ => "",
    };
    if !plain.is_empty() {
        return plain.to_string();
    }
    // anything else: the system's own words, without the code
    let text = e.to_string();
    let text = match text.rfind(" (os error ") {
        Some(i) if text.ends_with(')') => text[..i].to_string(),
        _ => text,
    };
    let mut c = text.chars();
    match c.next() {
        Some(first) => first.to_lowercase().chain(c).collect(),
        None => text,
    }
}
