//! `claims.json`: the claims table of `forager reproduce` and `forager
//! report`, one typed model ([`ClaimsTable`], serde) with one writer
//! ([`to_json`]) and one reader ([`read`]).
//!
//! The rows are [`crate::claims::table`]'s, in [`crate::claims::ids`]
//! order; `claims.md` and the page are drawn from the same table and are
//! not read back.

use crate::error::{bad_input, Result};
use reports::claims::ClaimsTable;
use std::path::Path;

/// `claims.json`: the file name in a reproduce or report folder.
pub const CLAIMS: &str = "claims.json";

/// `claims.json`'s text: the table pretty-printed, with a final newline.
pub fn to_json(table: &ClaimsTable) -> Result<String> {
    Ok(table.to_json()? + "\n")
}

/// Reads `claims.json` at `path`.
pub fn read(path: &Path) -> Result<ClaimsTable> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    ClaimsTable::from_json(&text).map_err(|e| {
        bad_input(format!("{}: not the claims.json of forager reproduce or report ({e})", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::{ids, table, MacroFindings};

    #[test]
    fn write_read_write_gives_the_same_bytes() {
        // Measured values with many digits, spreads, notes and empty rows.
        let m = MacroFindings {
            m2_fitted_v_rise: Some(4.911_465_494_870_869_6e-30),
            m2_survey: Some((0, 200)),
            m3_survey: Some((7, 400)),
            m3_eq10_terms: Some((399, 400)),
            eq5_rate_ratio: Some((0.358_069_334_674_520_35, 0.1 / 3.0)),
            kt_v_rise: Some(0.020_120_089_841_198_608),
            notes: vec!["the Lyapunov monitor failed: \"quoted\"".into()],
            ..MacroFindings::default()
        };
        let t = table(&crate::runs::Runs::new(), &m);
        let dir = std::env::temp_dir().join(format!("forager-claims-json-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(CLAIMS);
        let text = to_json(&t).unwrap();
        std::fs::write(&path, &text).unwrap();
        let back = read(&path);
        std::fs::write(dir.join("bad.json"), "{\"claims\": [{\"id\": 1}]}").unwrap();
        let bad = read(&dir.join("bad.json")).unwrap_err();
        std::fs::remove_dir_all(&dir).ok();
        let back = back.unwrap();
        assert_eq!(back, t);
        assert_eq!(to_json(&back).unwrap(), text);
        assert_eq!(back.claims.iter().map(|c| c.id.as_str()).collect::<Vec<_>>(), ids());
        assert!(bad.is_bad_input() && bad.to_string().contains("bad.json"), "{bad}");
    }
}
