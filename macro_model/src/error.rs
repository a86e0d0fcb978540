//! The one error type of the crate.

/// Everything that can go wrong in `macro_model`. Each variant carries the
/// values at the failure point; the messages name the quantity and what is
/// allowed, so a command line can print them as they are.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MacroError {
    /// A model needs at least one task.
    #[error("no tasks: a model needs M >= 1 tasks")]
    NoTasks,
    /// Two sizes that must agree do not.
    #[error("{what} has {found} entries but the model has M = {expected} tasks")]
    DimensionMismatch {
        /// What had the wrong size.
        what: &'static str,
        /// The number of tasks M.
        expected: usize,
        /// The size found.
        found: usize,
    },
    /// A matrix that must be square is not.
    #[error("K must be square (M x M), found {rows} x {cols}")]
    NotSquare {
        /// Rows found.
        rows: usize,
        /// Columns found (the longest row, for ragged input).
        cols: usize,
    },
    /// A task index outside 0..M.
    #[error("task index {index} is out of range: tasks are 0..{m}")]
    TaskOutOfRange {
        /// The index given.
        index: usize,
        /// The number of tasks M.
        m: usize,
    },
    /// An edge from a task to itself.
    #[error("edge {task} -> {task} is a self-loop; a transition changes the task")]
    SelfLoop {
        /// The task.
        task: usize,
    },
    /// A rate k_ij that is NaN or infinite.
    #[error("rate k_{from}{to} = {value} (K[{to}][{from}]) is not finite; rates must be finite and >= 0")]
    NonFiniteRate {
        /// Task i the robots leave.
        from: usize,
        /// Task j the robots join.
        to: usize,
        /// The value given.
        value: f64,
    },
    /// A negative rate k_ij.
    #[error("rate k_{from}{to} = {value} (K[{to}][{from}]) is negative; rates must be finite and >= 0")]
    NegativeRate {
        /// Task i the robots leave.
        from: usize,
        /// Task j the robots join.
        to: usize,
        /// The value given.
        value: f64,
    },
    /// A non-zero rate on a pair the transition graph has no edge for.
    #[error("rate k_{from}{to} = {value} but the graph has no edge {from} -> {to}")]
    RateWithoutEdge {
        /// Task i the robots leave.
        from: usize,
        /// Task j the robots join.
        to: usize,
        /// The value given.
        value: f64,
    },
    /// A column of K that does not sum to zero (robots would appear or vanish).
    #[error("column {column} of K sums to {sum:e}; with dx/dt = Kx every column must sum to 0 (K_ii = -sum of the rates k_ij leaving task i)")]
    ColumnSumNonZero {
        /// The column (task i).
        column: usize,
        /// Its sum.
        sum: f64,
    },
    /// The graph is not strongly connected: `unreachable` cannot be reached
    /// from `from`, so the equilibrium is not unique or not positive.
    #[error("the transition graph is not strongly connected: task {unreachable} cannot be reached from task {from}, so there is no unique positive equilibrium")]
    NotStronglyConnected {
        /// The task the search started from.
        from: usize,
        /// A task it cannot reach.
        unreachable: usize,
    },
    /// A vector of fractions with a negative or non-finite entry.
    #[error("{what}[{index}] = {value}; fractions must be finite and >= 0")]
    NegativeFraction {
        /// Which vector.
        what: &'static str,
        /// The entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A vector of fractions that does not sum to one (Eq 12).
    #[error("{what} sums to {sum}; fractions must sum to 1 (Eq 12) within {tolerance:e}")]
    NotADistribution {
        /// Which vector.
        what: &'static str,
        /// Its sum.
        sum: f64,
        /// The tolerance allowed.
        tolerance: f64,
    },
    /// A Lyapunov target with a zero (or negative) entry: Eq 8 divides by it.
    #[error(
        "target x_bar[{index}] = {value}; V (Eq 8) divides by every target fraction, so each must be > 0"
    )]
    TargetNotPositive {
        /// The entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A parameter outside its allowed range.
    #[error("{name} = {value}: {allowed}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A time series whose times are not finite and non-decreasing.
    #[error("time t[{index}] = {value} is not finite or is before t[{prev}]; times must be finite and non-decreasing", prev = index.saturating_sub(1))]
    BadTime {
        /// The sample.
        index: usize,
        /// Its time.
        value: f64,
    },
    /// An empty time series.
    #[error("the time series is empty")]
    EmptySeries,
    /// A linear-algebra routine failed (faer's errors do not implement `Error`).
    #[error("{routine} did not converge")]
    NoConvergence {
        /// Which routine.
        routine: &'static str,
    },
}

/// Results of this crate.
pub type Result<T> = std::result::Result<T, MacroError>;
