//! A claim of the paper checked from Rust, with no CLI and no files:
//! simulate the baseline, fit K with calibration, run the Lyapunov monitor on
//! the fitted model, and judge one row of the claims table.
//!
//! `cargo run --release --example check_claim`

use forager::calibrate::{calibrate, CalibrateOptions, Source};
use forager::claims::{table, MacroFindings};
use forager::records::run::RunTables;
use forager::runs::{RunData, Runs};
use macro_model::lyapunov::{monitor_macro, MonitorOptions, Target};
use macro_model::solve::{exact, uniform_times};

/// What the example found.
pub struct Checked {
    /// Steady storers, mean of the repeats.
    pub n_storing: f64,
    /// The fitted k_hs and k_sh.
    pub k: [f64; 2],
    /// The fitted equilibrium's storing fraction.
    pub x_storing: f64,
    /// Whether V of the fitted K falls along its solution from all-harvesting.
    pub v_monotone: bool,
    /// The claim judged, its measured value and its verdict.
    pub claim: (String, Option<f64>, String),
}

/// The claim this example judges (Section V-A, Eq 20: n_s = 18.8 of 50).
pub const CLAIM: &str = "eq20-storing-appendix-a";

/// Runs the check on `repeats` repeats of the baseline.
pub fn check(repeats: u32) -> forager::Result<Checked> {
    // 1. Simulate the paper's baseline (fewer repeats than its 20).
    let mut scenario = agent_sim::presets::get("baseline").expect("a built-in preset").scenario;
    scenario.run.repeats = repeats;
    let params = forager::scenario::check(scenario)?;
    let tables = RunTables::from_records(&agent_sim::run_all(&params, false)?);

    // 2. Fit a constant K to the run's transitions (clarabel QP).
    let opts = CalibrateOptions {
        bootstrap: calibration::Bootstrap { replicates: 50, seed: 1 },
        ..Default::default()
    };
    let source = Source::from_tables("baseline", params.scenario().clone(), &tables, None)?;
    let fit = calibrate(&[source], &opts)?;
    let rows: Vec<Vec<f64>> = fit.fit.k.row_iter().map(|r| r.iter().copied().collect()).collect();
    let k = macro_model::RateMatrix::from_k_rows(&rows)?;

    // 3. The Lyapunov monitor (Eq 8-9) along the fitted model's solution
    //    from all robots harvesting, against its own equilibrium.
    let x_bar = macro_model::spectrum::equilibrium(&k)?.x_bar;
    let solution = exact(&k, &[1.0, 0.0], &uniform_times(2000.0, 1.0)?)?;
    let v = monitor_macro(
        &k,
        &solution.trajectory,
        &Target::new(x_bar.clone())?,
        MonitorOptions::new(1e-12, 1e-3)?,
    )?;

    // 4. One row of the claims table, on this run.
    let mut runs = Runs::new();
    let run = RunData::new(
        "baseline".into(),
        params.scenario().clone(),
        params.scenario().to_toml_string(),
        tables,
    )?;
    let n_storing = {
        let steady = forager::records::run::Summary::of(&params, run.tables(), 0.0)?.steady_state;
        steady.n_storing.mean
    };
    runs.insert("baseline".into(), run);
    let claims = table(&runs, &MacroFindings::default());
    let row = claims.claims.iter().find(|c| c.id == CLAIM).expect("the claim is in the table");
    Ok(Checked {
        n_storing,
        k: [fit.fit.k[(1, 0)], fit.fit.k[(0, 1)]],
        x_storing: x_bar[1],
        v_monotone: v.report.monotone,
        claim: (row.id.clone(), row.measured, format!("{:?}", row.verdict)),
    })
}

#[allow(dead_code)]
fn main() -> forager::Result<()> {
    let c = check(5)?;
    println!("baseline, 5 repeats: steady n_storing {:.2}", c.n_storing);
    println!(
        "fitted K: k_hs = {:.5}, k_sh = {:.5}; equilibrium storing fraction {:.3}",
        c.k[0], c.k[1], c.x_storing
    );
    println!(
        "V along the fitted model from all harvesting: {}",
        if c.v_monotone { "non-increasing" } else { "rises" }
    );
    let (id, measured, verdict) = &c.claim;
    println!(
        "claim {id}: measured {}, verdict {verdict}",
        measured.map_or("-".into(), |m| format!("{m:.2}"))
    );
    Ok(())
}
