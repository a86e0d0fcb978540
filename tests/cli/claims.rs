//! The claims table as a library: imported directly (no copied id list),
//! and the same table the CLI writes to `claims.json`.

use crate::common::*;
use forager::claims::{ids, specs, table, MacroFindings};
use forager::records::claims;
use forager::reproduce::macro_part;
use forager::runs::{RunData, Runs};
use reports::claims::{Evidence, Verdict};
use std::path::Path;

#[test]
fn the_table_has_one_row_per_spec_in_order_and_says_why_nothing_is_measured() {
    let t = table(&Runs::new(), &MacroFindings::default());
    let rows: Vec<&str> = t.claims.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(rows, ids());
    assert_eq!(rows, specs().iter().map(|s| s.id).collect::<Vec<_>>());
    let mut unique = rows.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), rows.len());
    for c in &t.claims {
        assert_eq!(c.verdict, Verdict::NotMeasured, "{}", c.id);
        assert!(c.evidence.is_some(), "{} says nothing of its evidence", c.id);
        assert!(
            c.note.as_deref().is_some_and(|n| n.contains("needs runs") || n.contains("macro part")),
            "{c:?}"
        );
    }
}

/// The rows a theorem settles are marked as such, so the table does not
/// present them as measurements (issue 16, section 4).
#[test]
fn theorem_rows_are_marked_and_measured_rows_are_not() {
    let t = table(&Runs::new(), &MacroFindings::default());
    let kind = |id: &str| t.claims.iter().find(|c| c.id == id).unwrap_or_else(|| panic!("{id}")).evidence;
    for id in [
        "eq13-v-decreasing-m2-fitted",
        "eq13-v-decreasing-m2-survey",
        "eq7-m3-reversible-v-decreasing",
        "eq10-m3-v-can-rise",
        "eq10-m3-whole-sum-can-be-positive",
    ] {
        assert_eq!(kind(id), Some(Evidence::Theorem), "{id}");
    }
    for id in ["eq5-rates-decrease", "sec3-macro-kt-v-non-increasing"] {
        assert_eq!(kind(id), Some(Evidence::Macro), "{id}");
    }
    for id in ["fig3a-storing-about-20", "sec3-micro-v-non-increasing", "sec3-micro-v-paper-target"] {
        assert_eq!(kind(id), Some(Evidence::Swarm), "{id}");
    }
    // Every row whose value reads a run is swarm evidence.
    for (s, c) in specs().iter().zip(&t.claims) {
        if matches!(s.how, forager::claims::Source::Runs(..)) {
            assert_eq!(c.evidence, Some(Evidence::Swarm), "{}", c.id);
        }
    }
    let hinge = t.claims.iter().filter(|c| c.depends_on.as_deref() == Some("baseline steady n_s")).count();
    assert!(hinge >= 4, "the rows the baseline's n_s decides: {hinge}");
}

/// `forager report` on a simulate folder writes the table the library
/// computes from the same folder: the claims are reachable without the CLI.
#[test]
fn the_library_table_of_a_folder_is_the_claims_json_of_report() {
    let tmp = TempDir::new("claims-library");
    let (sim, rep) = (tmp.join("sim"), tmp.join("rep"));
    let o = run(&["simulate", "--preset", "baseline", "--repeats", "2", "--steps", "300", "--out", &sim]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["report", "--from", &sim, "--out", &rep]);
    assert!(o.status.success(), "{}", stderr(&o));
    let written = claims::read(&Path::new(&rep).join(claims::CLAIMS)).unwrap();

    let run = RunData::read(Path::new(&sim)).unwrap();
    let runs: Runs = [(run.name.clone(), run)].into_iter().collect();
    let findings = macro_part::run(&runs).unwrap().findings;
    let computed = table(&runs, &findings);
    assert_eq!(computed, written);
    let text = std::fs::read_to_string(Path::new(&rep).join(claims::CLAIMS)).unwrap();
    assert_eq!(claims::to_json(&computed).unwrap(), text);
    let baseline = computed.claims.iter().find(|c| c.id == "fig3a-storing-about-20").unwrap();
    assert!(baseline.measured.is_some(), "{baseline:?}");
    // A preset run cut short (300 steps, 2 repeats) is still the preset: named, not flagged.
    assert_eq!(baseline.scenarios, vec!["baseline".to_string()]);
    assert_eq!(baseline.scenario_matches_preset, Some(true));
}
