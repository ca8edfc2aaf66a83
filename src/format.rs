//! Numbers (and I/O errors) as text: the one place that decides how camforge writes a number, for the
//! terminal, the Markdown report, the plots' labels and the spec's messages.
//!
//! The rules every human-facing number follows:
//! - its digits come from what the quantity is known to: a fixed resolution ([`to_resolution`],
//!   [`fixed`]) where the unit sets it (0.001 mm³ of a volume, 0.01 mN·m of a torque), a number
//!   of significant digits ([`significant`], [`sig_digits`]) where the magnitude varies;
//! - no negative zero (`-0.000` reads `0.000`), integers as integers ([`clean`]: `12`, not `12.0`);
//! - no exponent notation of the machine (`9.16e0`, `2.3e-23`): very small or large figures read
//!   `1.6 × 10⁻⁸`, and lengths far below a millimetre take their own unit ([`length_mm`]:
//!   `0.72 µm`, `3.9 nm`); a length below a picometre is round-off and reads `< 0.001 nm`.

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
/// 10⁻⁴ to below 10⁷, else as `a × 10ⁿ`; `—` for a non-finite value.
pub fn significant(v: f64) -> String {
    sig_digits(v, 4)
}

/// `digits` significant digits (at least 1): plain from 10⁻⁴ to below 10⁷ (trailing zeros kept:
/// they are significant), else as `1.592 × 10⁻⁸`; `0` for zero, `—` for a non-finite value;
/// never a negative zero.
pub fn sig_digits(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let digits = digits.max(1);
    let r: f64 = format!("{v:.*e}", digits - 1).parse().unwrap_or(v);
    if r == 0.0 {
        return "0".into();
    }
    let mag = r.abs().log10().floor() as i32;
    if !(-4..7).contains(&mag) {
        return times_ten(r, digits);
    }
    fixed(r, (digits as i32 - 1 - mag).max(0) as usize)
}

/// `r` as `m × 10ⁿ` with `digits` significant digits in `m`.
fn times_ten(r: f64, digits: usize) -> String {
    let s = format!("{r:.*e}", digits - 1);
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let sup: String = e
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            c => c,
        })
        .collect();
    format!("{m} × 10{sup}")
}

/// A value known to `resolution` (a power of ten in the value's unit, e.g. `0.001` for a
/// volume in mm³): as many decimals as the resolution has, no negative zero; `0` when it
/// rounds to zero; `—` for a non-finite value.
pub fn to_resolution(v: f64, resolution: f64) -> String {
    let decimals = if resolution > 0.0 && resolution.is_finite() {
        (-resolution.log10()).ceil().clamp(0.0, 12.0) as usize
    } else {
        0
    };
    let s = fixed(v, decimals);
    if s.chars().all(|c| c == '0' || c == '.') {
        "0".into()
    } else {
        s
    }
}

/// A number as short as it reads cleanly: rounded to six significant digits, trailing zeros
/// and a trailing point dropped (`12`, `0.3`, `-600000`), no negative zero, below 10⁻¹² in
/// magnitude `0` (the round-off of a zero tick); `—` for a non-finite value. For counts and
/// plot ticks, whose values are round by construction.
pub fn clean(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let r: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    if r.abs() < 1e-12 {
        return "0".into();
    }
    if r.abs() >= 1e15 || r.abs() < 1e-6 {
        return times_ten(r, 3);
    }
    let mag = r.abs().log10().floor() as i32;
    let s = format!("{r:.*}", (5 - mag).max(0) as usize);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// A small length given in mm (a deviation, a tolerance, a round-off), with the unit that
/// reads best and two significant digits: `0.64 mm` from 0.01 mm up, `7.2 µm` from 0.01 µm,
/// `3.9 nm` from 0.001 nm, and `< 0.001 nm` below (round-off: a picometre is far below any
/// machine); `—` for a non-finite value.
pub fn length_mm(v_mm: f64) -> String {
    if !v_mm.is_finite() {
        return "—".into();
    }
    let a = v_mm.abs();
    if a == 0.0 {
        return "0 mm".into();
    }
    if a < 1e-9 {
        return "< 0.001 nm".into();
    }
    let (value, unit) = if a >= 0.01 {
        (v_mm, "mm")
    } else if a >= 1e-5 {
        (v_mm * 1e3, "µm")
    } else {
        (v_mm * 1e6, "nm")
    };
    format!("{} {unit}", sig_digits(value, 2))
}

/// A plot label: four significant digits, plain from 10⁻³ to below 10⁶, else as `a × 10ⁿ`;
/// no negative zero; `–` for a non-finite value.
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
        return times_ten(v, 4);
    }
    fixed(v, (3 - mag).max(0) as usize)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_has_no_machine_noise() {
        assert_eq!(significant(1.592e-8), "1.592 × 10⁻⁸");
        assert_eq!(significant(-2.9999999884925615e-8), "-3.000 × 10⁻⁸");
        assert_eq!(significant(9.16), "9.160");
        assert_eq!(significant(-0.0), "0");
        assert_eq!(sig_digits(0.15000000015, 3), "0.150");
        assert_eq!(to_resolution(1.592e-8, 1e-6), "0");
        assert_eq!(to_resolution(-0.00004, 1e-4), "0");
        assert_eq!(to_resolution(3052.985994, 1e-3), "3052.986");
        assert_eq!(clean(12.0), "12");
        assert_eq!(clean(-0.0), "0");
        assert_eq!(clean(-600000.0), "-600000");
        assert_eq!(clean(0.30000000000000004), "0.3");
        assert_eq!(clean(-1e-17), "0");
        assert_eq!(clean(2e-9), "2.00 × 10⁻⁹");
        assert_eq!(length_mm(6.42e-1), "0.64 mm");
        assert_eq!(length_mm(7.23e-4), "0.72 µm");
        assert_eq!(length_mm(3.9e-6), "3.9 nm");
        assert_eq!(length_mm(2.3e-23), "< 0.001 nm");
        assert_eq!(length_mm(0.0), "0 mm");
        assert_eq!(axis_label(-0.0), "0");
        assert_eq!(axis_label(-1e-9), "-1.000 × 10⁻⁹");
        assert_eq!(fixed(-0.00001, 3), "0.000");
    }
}
