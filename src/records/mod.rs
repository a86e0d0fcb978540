//! One typed model per file format forager writes, each with one writer and
//! one reader; every command and the report go through these, and nothing
//! else opens the files.
//!
//! - [`run`]: the `forager simulate` folder (`scenario.toml`, `runs.csv`,
//!   `transitions.csv`, `timeseries.csv`, `summary.json`);
//! - [`sweep`]: `sweep.json` and `sweep.csv` of `forager sweep`;
//! - [`claims`]: `claims.json` of `forager reproduce` and `forager report`;
//! - [`rates`]: `rates.json` of `forager calibrate`;
//! - [`rates_timeseries`]: `rates_timeseries.csv` of `forager calibrate`;
//! - [`surface`]: the rate surface of `forager calibrate --surface`;
//! - [`thresholds`]: `thresholds.csv` of `forager simulate --record-thresholds`.

pub mod claims;
pub mod rates;
pub mod rates_timeseries;
pub mod run;
pub mod surface;
pub mod sweep;
pub mod thresholds;

use crate::error::{bad_input, Result};
use serde::{de::DeserializeOwned, Serialize};
use std::path::Path;

/// A JSON document's text as forager writes every JSON file: pretty-printed,
/// with a final newline.
pub fn json_text<T: Serialize>(doc: &T) -> Result<String> {
    Ok(serde_json::to_string_pretty(doc)? + "\n")
}

/// Reads the JSON document at `path` as a `T`. Both failures are bad input
/// naming the file: it cannot be read, or it is not `what` (e.g. "the
/// summary.json of forager simulate"), then `hint` (e.g. "; rerun simulate").
pub fn read_json<T: DeserializeOwned>(path: &Path, what: &str, hint: &str) -> Result<T> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| bad_input(format!("{}: not {what} ({e}){hint}", path.display())))
}

/// The text of a CSV file forager wrote, whole: every line forager writes
/// ends with a newline, so a file whose last line has none was cut short
/// (a cut inside the last number would otherwise still parse).
pub fn read_whole_csv(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    if !text.is_empty() && !text.ends_with('\n') {
        return Err(bad_input(format!(
            "{}: truncated (its last line has no newline); rerun the command that wrote it",
            path.display()
        )));
    }
    Ok(text)
}

/// The header of the CSV at `path` that `rdr` reads, each name trimmed.
pub fn header_of(rdr: &mut csv::Reader<&[u8]>, path: &Path) -> Result<Vec<String>> {
    Ok(rdr
        .headers()
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect())
}

/// The line of `rec` in its file (the header is line 1; `row` counts the
/// records from 0), after checking it has the header's `width` fields.
pub fn whole_row(path: &Path, row: usize, rec: &csv::StringRecord, width: usize) -> Result<u64> {
    let line = rec.position().map_or(row as u64 + 2, |p| p.line());
    if rec.len() != width {
        return Err(bad_input(format!(
            "{} line {line}: has {} fields, the header {width}; the file is truncated or ragged",
            path.display(),
            rec.len()
        )));
    }
    Ok(line)
}

/// Appends `v` to `out` in the text of `{}`, through itoa (the CSV writers
/// format millions of counts; `write!` cost most of their time).
#[inline]
pub fn push_int<I: itoa::Integer>(out: &mut String, v: I) {
    out.push_str(itoa::Buffer::new().format(v));
}

/// Appends one CSV row of counts to `out`: the fields joined by commas, in
/// the text of `{}`, and a newline.
pub fn push_count_row(out: &mut String, fields: impl IntoIterator<Item = u64>) {
    for (k, v) in fields.into_iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_int(out, v);
    }
    out.push('\n');
}

/// Appends `v` to `out` in the text of `{}`: an integral value below 2^53
/// (not -0, which `{}` writes as `-0`) through [`push_int`], which gives the
/// same digits (`{}` writes an integral f64 without a point or exponent),
/// every other value through `{}` itself. No shortest-digits crate: ryu
/// writes `1e-7` and `3.0` where `{}` writes `0.0000001` and `3`.
#[inline]
pub fn push_f64(out: &mut String, v: f64) {
    const EXACT: f64 = 9_007_199_254_740_992.0; // 2^53
    if v.fract() == 0.0 && v.abs() < EXACT && !(v == 0.0 && v.is_sign_negative()) {
        push_int(out, v as i64);
    } else {
        use std::fmt::Write as _;
        let _ = write!(out, "{v}");
    }
}

/// A CSV reader over `text` that lets ragged rows through, so the row
/// checks can say which line is short.
pub fn csv_over(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new().flexible(true).from_reader(text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn push_int_and_push_f64_write_the_text_of_display() {
        let ints: [i64; 6] = [0, 7, -12, 1999, i64::MAX, i64::MIN];
        for v in ints {
            let mut out = String::new();
            push_int(&mut out, v);
            assert_eq!(out, v.to_string());
        }
        let floats = [
            0.0,
            -0.0,
            1.0,
            -3.0,
            18.75,
            0.5,
            1e-7,
            1e15,
            4_503_599_627_370_497.0,
            9_007_199_254_740_991.0,
            9_007_199_254_740_992.0,
            1e300,
            2.0f64.sqrt(),
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
        ];
        for v in floats {
            let mut out = String::new();
            push_f64(&mut out, v);
            assert_eq!(out, v.to_string(), "{v:?}");
        }
    }
}
