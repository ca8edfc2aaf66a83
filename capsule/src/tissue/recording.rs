//! A single slider's recorded force trace, its CSV form and its force convention.

use super::*;

/// A single slider's force trace at a uniform time step (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recording {
    /// Time of each sample, s (strictly increasing, uniform step).
    pub time: Vec<f64>,
    /// Slider displacement, m (positive backward: retraction).
    pub displacement: Vec<f64>,
    /// Force, N, in the recording's [`ForceConvention`].
    pub force: Vec<f64>,
}

/// Line of sample `i` in [`Recording::to_csv`] (1-based, after the header).
pub(super) fn csv_line(i: usize) -> usize {
    i + 2
}

impl Recording {
    /// A recording from its columns, checked as [`Recording::from_csv`] checks a file
    /// (errors name the line each sample has in [`Recording::to_csv`]).
    pub fn new(
        time: Vec<f64>,
        displacement: Vec<f64>,
        force: Vec<f64>,
    ) -> Result<Recording, TissueError> {
        let rec = Recording {
            time,
            displacement,
            force,
        };
        rec.validate()?;
        Ok(rec)
    }

    /// Checks what [`Recording::new`] checks: equal column lengths, finite values, at least
    /// [`MIN_ROWS`] samples, strictly increasing time at a uniform step (errors name the
    /// line each sample has in [`Recording::to_csv`]).
    pub fn validate(&self) -> Result<(), TissueError> {
        let (time, displacement, force) = (&self.time, &self.displacement, &self.force);
        if time.len() != displacement.len() || time.len() != force.len() {
            return Err(TissueError::LengthMismatch {
                time: time.len(),
                displacement: displacement.len(),
                force: force.len(),
            });
        }
        let columns = [
            ("time_s", time),
            ("slider_displacement_m", displacement),
            ("force_n", force),
        ];
        for (column, values) in columns {
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(TissueError::NotANumber {
                    line: csv_line(i),
                    column,
                    text: values[i].to_string(),
                });
            }
        }
        self.check_time(csv_line)
    }

    /// Parses CSV text: the header [`CSV_HEADER`] (fields may be padded with blanks), then
    /// one row `time_s, slider_displacement_m, force_n` per sample. Blank lines are skipped
    /// and `\r\n` line ends accepted, and so is a UTF-8 byte-order mark before the header (as
    /// spreadsheets write it). Errors name the 1-based line.
    pub fn from_csv(text: &str) -> Result<Recording, TissueError> {
        const COLUMNS: [&str; 3] = ["time_s", "slider_displacement_m", "force_n"];
        let text = text.strip_prefix('\u{FEFF}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty());
        let Some((line, header)) = lines.next() else {
            return Err(TissueError::TooFewRows {
                found: 0,
                min: MIN_ROWS,
            });
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        if names != COLUMNS {
            return Err(TissueError::BadHeader {
                line,
                found: header.to_string(),
            });
        }
        let (mut time, mut displacement, mut force) = (Vec::new(), Vec::new(), Vec::new());
        let mut line_of = Vec::new();
        for (line, row) in lines {
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != 3 {
                return Err(TissueError::FieldCount {
                    line,
                    found: fields.len(),
                });
            }
            let mut values = [0.0; 3];
            for (k, (field, column)) in fields.iter().zip(COLUMNS).enumerate() {
                values[k] = match field.parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    _ => {
                        return Err(TissueError::NotANumber {
                            line,
                            column,
                            text: field.to_string(),
                        });
                    }
                };
            }
            time.push(values[0]);
            displacement.push(values[1]);
            force.push(values[2]);
            line_of.push(line);
        }
        let rec = Recording {
            time,
            displacement,
            force,
        };
        rec.check_time(|i| line_of[i])?;
        Ok(rec)
    }

    /// The recording as CSV text that [`Recording::from_csv`] reads back exactly.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(40 * (self.len() + 1));
        out.push_str(CSV_HEADER);
        out.push('\n');
        for j in 0..self.len() {
            out.push_str(&format!(
                "{},{},{}\n",
                self.time[j], self.displacement[j], self.force[j]
            ));
        }
        out
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether the recording has no samples (never, once checked).
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Mean time step `(t_last − t_first)/(n − 1)`, s (NaN below two samples).
    pub fn dt(&self) -> f64 {
        match self.time.as_slice() {
            [first, .., last] => (last - first) / (self.len() - 1) as f64,
            _ => f64::NAN,
        }
    }

    /// Length, strictly increasing time and a uniform step.
    pub(super) fn check_time(&self, line_of: impl Fn(usize) -> usize) -> Result<(), TissueError> {
        if self.len() < MIN_ROWS {
            return Err(TissueError::TooFewRows {
                found: self.len(),
                min: MIN_ROWS,
            });
        }
        for (j, w) in self.time.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(TissueError::TimeNotIncreasing {
                    line: line_of(j + 1),
                    time: w[1],
                    previous: w[0],
                });
            }
        }
        let mean = self.dt();
        for (j, w) in self.time.windows(2).enumerate() {
            let step = w[1] - w[0];
            if (step - mean).abs() > DT_TOLERANCE * mean {
                return Err(TissueError::NonUniformStep {
                    line: line_of(j + 1),
                    step,
                    mean,
                });
            }
        }
        Ok(())
    }
}

/// Sign convention of a recording's force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ForceConvention {
    /// Decide from the data by the sign of `Σ F_j sign(v_j)` (default).
    #[default]
    Auto,
    /// Algorithm 1's `F_wall`: positive backward on the wall, `+mu_k N` while retracting.
    WallForce,
    /// The wall traction `−F_wall` the paper plots: `−mu_k N` while retracting.
    Traction,
}

impl ForceConvention {
    /// The convention of `rec`'s force: `self` unless it is [`ForceConvention::Auto`].
    pub fn resolve(self, rec: &Recording) -> ForceConvention {
        match self {
            ForceConvention::Auto => {
                let v = displacement_steps(&rec.displacement);
                // the force over its largest magnitude: the sum cannot overflow
                let m = rec
                    .force
                    .iter()
                    .fold(f64::MIN_POSITIVE, |a, f| a.max(f.abs()));
                let s: f64 = rec
                    .force
                    .iter()
                    .zip(&v)
                    .map(|(f, v)| f / m * sign(*v))
                    .sum();
                if s < 0.0 {
                    ForceConvention::Traction
                } else {
                    ForceConvention::WallForce
                }
            }
            c => c,
        }
    }

    /// Factor from `F_wall` to this convention: 1 for `WallForce` and `Auto`, −1 for
    /// `Traction`.
    pub fn sign(self) -> f64 {
        match self {
            ForceConvention::Traction => -1.0,
            _ => 1.0,
        }
    }
}
