//! `rates_timeseries.csv` of `forager calibrate`: at every step s the micro
//! mean task fractions beside the fitted constant-K trajectory (and the
//! feedback model's), and for every edge i -> j the Eq 5 rate of the update
//! s-1 -> s (per step and over a moving window, with 95% intervals), the
//! fitted constant k_ij and the feedback model's k_ij. `forager macro
//! --rates-timeseries` drives K(t) with one of these rate columns.
//!
//! One typed model, [`RatesTimeseries`]: named columns ([`Series`]) of
//! cells, empty where a value is undefined (no robot in the task left, or
//! step 0 of a per-step rate). One writer ([`RatesTimeseries::to_csv`]) and
//! one reader ([`RatesTimeseries::read`]); a file may hold any subset of the
//! columns after `step`, provided every task has its `x_<task>_micro`.

use super::rates::edge_label;
use crate::error::{bad_input, Result};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The file name `forager calibrate` writes.
pub const RATES_TIMESERIES: &str = "rates_timeseries.csv";

/// Which rate of an edge a column holds (the column is the edge's label and
/// [`RateKind::suffix`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum RateKind {
    /// Eq 5 over the single update s-1 -> s (`k_ij`).
    Step,
    /// Lower end of its 95% interval.
    StepLo,
    /// Upper end of its 95% interval.
    StepHi,
    /// Eq 5 over the centred moving window (`k_ij_window`).
    Window,
    /// Lower end of its 95% interval.
    WindowLo,
    /// Upper end of its 95% interval.
    WindowHi,
    /// The fitted constant k_ij (`k_ij_fitted`), the same at every step.
    Fitted,
    /// The feedback model's k_ij at the micro observations of step s-1.
    Feedback,
}

impl RateKind {
    /// Every kind, in the order of the columns of an edge.
    pub const ALL: [RateKind; 8] = [
        RateKind::Step,
        RateKind::StepLo,
        RateKind::StepHi,
        RateKind::Window,
        RateKind::WindowLo,
        RateKind::WindowHi,
        RateKind::Fitted,
        RateKind::Feedback,
    ];

    /// What follows the edge's label in the column name.
    pub fn suffix(self) -> &'static str {
        match self {
            RateKind::Step => "",
            RateKind::StepLo => "_lo",
            RateKind::StepHi => "_hi",
            RateKind::Window => "_window",
            RateKind::WindowLo => "_window_lo",
            RateKind::WindowHi => "_window_hi",
            RateKind::Fitted => "_fitted",
            RateKind::Feedback => "_feedback",
        }
    }

    /// The kind's name (`forager macro --rate-column` takes four of them).
    pub fn name(self) -> &'static str {
        match self {
            RateKind::Step => "step",
            RateKind::StepLo => "step_lo",
            RateKind::StepHi => "step_hi",
            RateKind::Window => "window",
            RateKind::WindowLo => "window_lo",
            RateKind::WindowHi => "window_hi",
            RateKind::Fitted => "fitted",
            RateKind::Feedback => "feedback",
        }
    }
}

/// What one column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Series {
    /// `x_<task>_micro`: the micro mean fraction of the task.
    Micro(usize),
    /// `x_<task>_fitted`: the fitted constant-K trajectory.
    Fitted(usize),
    /// `x_<task>_feedback`: the feedback model's trajectory.
    Feedback(usize),
    /// `cache_objects_micro`: the micro mean of the items in the cache.
    CacheMicro,
    /// `cache_objects_feedback`: the feedback model's cache.
    CacheFeedback,
    /// `k_<i><j><suffix>`: a rate of the edge `from` -> `to`.
    Rate {
        /// Task left.
        from: usize,
        /// Task taken.
        to: usize,
        /// Which rate.
        kind: RateKind,
    },
}

impl Series {
    /// The column's name among `tasks`.
    pub fn name(self, tasks: &[String]) -> String {
        match self {
            Series::Micro(i) => format!("x_{}_micro", tasks[i]),
            Series::Fitted(i) => format!("x_{}_fitted", tasks[i]),
            Series::Feedback(i) => format!("x_{}_feedback", tasks[i]),
            Series::CacheMicro => "cache_objects_micro".into(),
            Series::CacheFeedback => "cache_objects_feedback".into(),
            Series::Rate { from, to, kind } => format!("{}{}", edge_label(tasks, from, to), kind.suffix()),
        }
    }

    /// Every column a file of `m` tasks may hold, by name.
    fn known(tasks: &[String]) -> BTreeMap<String, Series> {
        let m = tasks.len();
        let mut all: Vec<Series> =
            (0..m).flat_map(|i| [Series::Micro(i), Series::Fitted(i), Series::Feedback(i)]).collect();
        all.extend([Series::CacheMicro, Series::CacheFeedback]);
        for from in 0..m {
            for to in (0..m).filter(|&j| j != from) {
                all.extend(RateKind::ALL.map(|kind| Series::Rate { from, to, kind }));
            }
        }
        all.into_iter().map(|s| (s.name(tasks), s)).collect()
    }
}

/// One column: its series and a cell per step 0..=S (none = empty).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// What it holds.
    pub series: Series,
    /// One cell per step.
    pub cells: Vec<Option<f64>>,
}

/// `rates_timeseries.csv`: `step`, then the columns in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct RatesTimeseries {
    /// Task names, in index order.
    pub tasks: Vec<String>,
    /// The columns after `step`.
    pub columns: Vec<Column>,
}

fn finite_cell(text: &str) -> std::result::Result<Option<f64>, ()> {
    match text.trim() {
        "" => Ok(None),
        t => t.parse::<f64>().ok().filter(|v| v.is_finite()).map(Some).ok_or(()),
    }
}

impl RatesTimeseries {
    /// Rows: steps 0..=S.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.cells.len())
    }

    /// The cells of `series`, if the file has that column.
    pub fn column(&self, series: Series) -> Option<&[Option<f64>]> {
        self.columns.iter().find(|c| c.series == series).map(|c| c.cells.as_slice())
    }

    /// The micro mean fractions at `step`, in task order.
    pub fn micro(&self, step: usize) -> Vec<f64> {
        (0..self.tasks.len())
            .map(|i| self.column(Series::Micro(i)).and_then(|c| c[step]).unwrap_or(f64::NAN))
            .collect()
    }

    /// The header line (without its newline).
    pub fn header(&self) -> String {
        let mut head = vec!["step".to_string()];
        head.extend(self.columns.iter().map(|c| c.series.name(&self.tasks)));
        head.join(",")
    }

    /// `rates_timeseries.csv`'s text: numbers in Rust's shortest round-trip
    /// form, undefined cells empty.
    pub fn to_csv(&self) -> String {
        let mut out = self.header() + "\n";
        for s in 0..self.rows() {
            let _ = write!(out, "{s}");
            for c in &self.columns {
                out.push(',');
                if let Some(v) = c.cells[s] {
                    let _ = write!(out, "{v}");
                }
            }
            out.push('\n');
        }
        out
    }

    /// Reads `rates_timeseries.csv` at `path`: `step` first and running 0, 1,
    /// 2, ...; an `x_<task>_micro` column for each of at least two tasks,
    /// never empty; other columns among those of [`Series`], each cell a
    /// finite number or empty.
    pub fn read(path: &Path) -> Result<Self> {
        let at = path.display();
        let text = super::read_whole_csv(path)?;
        let mut rd = csv::ReaderBuilder::new().has_headers(true).from_reader(text.as_bytes());
        let head: Vec<String> = rd
            .headers()
            .map_err(|e| bad_input(format!("{at}: not CSV: {e}")))?
            .iter()
            .map(str::to_string)
            .collect();
        if head.first().map(String::as_str) != Some("step") {
            return Err(bad_input(format!(
                "{at}: the first column must be \"step\" (forager calibrate's rates_timeseries.csv)"
            )));
        }
        let tasks: Vec<String> = head
            .iter()
            .filter_map(|h| h.strip_prefix("x_").and_then(|r| r.strip_suffix("_micro")).map(str::to_string))
            .collect();
        if tasks.len() < 2 {
            return Err(bad_input(format!(
                "{at}: needs x_<task>_micro columns for at least 2 tasks (forager calibrate's rates_timeseries.csv)"
            )));
        }
        let known = Series::known(&tasks);
        let mut columns: Vec<Column> = Vec::with_capacity(head.len() - 1);
        for name in &head[1..] {
            let series = *known.get(name).ok_or_else(|| {
                bad_input(format!(
                    "{at}: column {name} is not one of rates_timeseries.csv's (x_<task>_micro, _fitted, _feedback; \
                     cache_objects_micro, _feedback; k_<from><to> with {})",
                    RateKind::ALL.map(|k| if k.suffix().is_empty() { "no suffix" } else { k.suffix() }).join(", ")
                ))
            })?;
            if columns.iter().any(|c| c.series == series) {
                return Err(bad_input(format!("{at}: column {name} appears twice")));
            }
            columns.push(Column { series, cells: Vec::new() });
        }
        for (n, rec) in rd.records().enumerate() {
            let row = n + 2;
            let rec = rec.map_err(|e| bad_input(format!("{at}: row {row}: {e}")))?;
            let cell = |c: usize| -> Result<Option<f64>> {
                let text = rec.get(c).unwrap_or("");
                finite_cell(text).map_err(|()| {
                    bad_input(format!(
                        "{at}: row {row} column {}: {:?} is not a finite number",
                        head[c],
                        text.trim()
                    ))
                })
            };
            match cell(0)? {
                Some(s) if s == n as f64 => {}
                other => {
                    return Err(bad_input(format!(
                        "{at}: row {row}: step {} where {n} was expected (steps must run 0, 1, 2, ...)",
                        other.map_or("(empty)".to_string(), |s| s.to_string())
                    )))
                }
            }
            for (c, column) in columns.iter_mut().enumerate() {
                let value = cell(c + 1)?;
                if value.is_none() && matches!(column.series, Series::Micro(_)) {
                    return Err(bad_input(format!("{at}: row {row}: {} is empty", head[c + 1])));
                }
                column.cells.push(value);
            }
        }
        Ok(RatesTimeseries { tasks, columns })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Tmp(std::path::PathBuf);
    impl Tmp {
        fn new(tag: &str) -> Self {
            let p = std::env::temp_dir().join(format!("forager-rates-ts-{tag}-{}", std::process::id()));
            std::fs::create_dir_all(&p).unwrap();
            Tmp(p)
        }
        fn write(&self, text: &str) -> std::path::PathBuf {
            let p = self.0.join(RATES_TIMESERIES);
            std::fs::write(&p, text).unwrap();
            p
        }
    }
    impl Drop for Tmp {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn example() -> RatesTimeseries {
        let tasks = vec!["harvesting".to_string(), "storing".to_string()];
        let col = |series, cells: &[Option<f64>]| Column { series, cells: cells.to_vec() };
        let rate = |kind| Series::Rate { from: 0, to: 1, kind };
        RatesTimeseries {
            tasks,
            columns: vec![
                col(Series::Micro(0), &[Some(1.0), Some(0.9), Some(1.0 / 3.0)]),
                col(Series::Fitted(0), &[Some(1.0), Some(0.91), Some(0.8)]),
                col(Series::Micro(1), &[Some(0.0), Some(0.1), Some(2.0 / 3.0)]),
                col(Series::Fitted(1), &[Some(0.0), Some(0.09), Some(0.2)]),
                col(Series::CacheMicro, &[Some(0.0), Some(2.5), Some(1e-7)]),
                col(rate(RateKind::Step), &[None, Some(0.1), Some(-0.0)]),
                col(rate(RateKind::WindowHi), &[None, None, Some(0.25)]),
                col(rate(RateKind::Fitted), &[Some(0.0079), Some(0.0079), Some(0.0079)]),
            ],
        }
    }

    #[test]
    fn write_read_write_gives_the_same_bytes() {
        let tmp = Tmp::new("round-trip");
        let ts = example();
        let text = ts.to_csv();
        assert!(text.starts_with(
            "step,x_harvesting_micro,x_harvesting_fitted,x_storing_micro,x_storing_fitted,cache_objects_micro,k_hs,k_hs_window_hi,k_hs_fitted\n0,1,1,0,0,0,,,0.0079\n"
        ), "{text}");
        let back = RatesTimeseries::read(&tmp.write(&text)).unwrap();
        assert_eq!(back, ts);
        assert_eq!(back.to_csv(), text);
        assert_eq!(back.micro(2), vec![1.0 / 3.0, 2.0 / 3.0]);
        assert_eq!(back.rows(), 3);
    }

    #[test]
    fn a_chain_of_four_tasks_round_trips_with_index_labels() {
        let tmp = Tmp::new("chain");
        let tasks: Vec<String> = agent_sim::task::task_names(4);
        let col = |series, cells: &[Option<f64>]| Column { series, cells: cells.to_vec() };
        let mut columns: Vec<Column> = (0..4)
            .map(|i| col(Series::Micro(i), &[Some(if i == 0 { 1.0 } else { 0.0 }), Some(0.25)]))
            .collect();
        for (i, j) in [(0, 1), (1, 0), (1, 2), (2, 1), (2, 3), (3, 2)] {
            columns.push(col(Series::Rate { from: i, to: j, kind: RateKind::Window }, &[None, Some(0.01)]));
            columns.push(col(
                Series::Rate { from: i, to: j, kind: RateKind::Fitted },
                &[Some(0.02), Some(0.02)],
            ));
        }
        let ts = RatesTimeseries { tasks, columns };
        let text = ts.to_csv();
        assert!(text.starts_with(
            "step,x_harvesting_micro,x_relay_1_micro,x_relay_2_micro,x_storing_micro,k_0_1_window,k_0_1_fitted,k_1_0_window,"
        ), "{text}");
        let back = RatesTimeseries::read(&tmp.write(&text)).unwrap();
        assert_eq!(back, ts);
        assert_eq!(back.to_csv(), text);
    }

    #[test]
    fn bad_files_are_refused_naming_the_row_and_column() {
        let tmp = Tmp::new("bad");
        let good = example().to_csv();
        for (text, needle) in [
            (good.replacen("step,", "t,", 1), "the first column must be \"step\""),
            ("step,x_a_micro,k_aa\n0,1,\n".to_string(), "at least 2 tasks"),
            (good.replacen("k_hs_window_hi", "k_hs_windowed", 1), "column k_hs_windowed is not one of"),
            (good.replacen("k_hs_window_hi", "k_hs", 1), "column k_hs appears twice"),
            (
                good.replacen("\n1,0.9,", "\n1,abc,", 1),
                "row 3 column x_harvesting_micro: \"abc\" is not a finite number",
            ),
            (good.replacen("\n1,0.9,", "\n1,,", 1), "row 3: x_harvesting_micro is empty"),
            (good.replacen("\n1,", "\n3,", 1), "row 3: step 3 where 1 was expected"),
            (good.replacen("\n1,0.9,", "\n1,inf,", 1), "\"inf\" is not a finite number"),
        ] {
            let e = RatesTimeseries::read(&tmp.write(&text)).unwrap_err();
            assert!(e.is_bad_input() && e.to_string().contains(needle), "{e} ({needle})");
            assert!(e.to_string().contains(RATES_TIMESERIES), "{e}");
        }
    }
}
