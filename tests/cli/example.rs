//! The library example a researcher would write (examples/check_claim.rs),
//! run as a test: no CLI, no files.

#[path = "../../examples/check_claim.rs"]
mod check_claim;

#[test]
fn the_check_claim_example_simulates_fits_monitors_and_judges_a_claim() {
    let c = check_claim::check(3).unwrap();
    // The claim measures the steady storers of the very run simulated.
    let (id, measured, verdict) = &c.claim;
    assert_eq!(id, check_claim::CLAIM);
    assert_eq!(*measured, Some(c.n_storing));
    assert!(verdict == "Holds" || verdict == "DoesNotHold", "{verdict}");
    // The fitted K's equilibrium is the run's own steady state (within noise).
    assert!((c.x_storing - c.n_storing / 50.0).abs() < 0.03, "{} vs {}", c.x_storing, c.n_storing / 50.0);
    // For two tasks V never rises along a constant K's solution (Eq 13).
    assert!(c.v_monotone);
    assert!(c.k.iter().all(|k| *k > 0.0 && *k < 0.1), "{:?}", c.k);
}
