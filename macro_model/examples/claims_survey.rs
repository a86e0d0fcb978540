//! Prints the survey of Section III's Lyapunov claims that MODEL.md §3
//! quotes: `cargo run -p macro_model --example claims_survey -- [CASES] [SEED]`.

use macro_model::claims::{survey, Family, SurveyConfig, TargetChoice};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let cases: usize = args.next().map_or(Ok(1000), |a| a.parse())?;
    let seed: u64 = args.next().map_or(Ok(20261214), |a| a.parse())?;
    println!("family,target,M,cases,increasing,positive_dVdt,forced,eq10_positive_term,max_increase,max_relative_increase");
    let mut worst = Vec::new();
    for family in [Family::StronglyConnected, Family::Reversible] {
        for target in [TargetChoice::Stationary, TargetChoice::Random] {
            for m in 2..=6 {
                let mut rng = Pcg64Mcg::seed_from_u64(seed ^ (m as u64) << 8);
                let r = survey(SurveyConfig::new(m, cases, family, target), &mut rng)?;
                println!(
                    "{family:?},{target:?},{m},{cases},{},{},{},{},{:.3e},{:.3e}",
                    r.increasing_cases,
                    r.positive_dv_dt_cases,
                    r.forced_cases,
                    r.eq10_positive_term_cases,
                    r.max_increase,
                    r.max_relative_increase
                );
                if let Some(w) = r.worst {
                    worst.push((family, target, m, w));
                }
            }
        }
    }
    for (family, target, m, w) in worst {
        println!("worst {family:?} {target:?} M={m}: {}", serde_json::to_string(&w)?);
    }
    Ok(())
}
