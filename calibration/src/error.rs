//! The one error type of the crate.

/// What can go wrong while estimating or fitting rates. Each variant carries
/// the values at the point of failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationError {
    /// The input tables are empty or hold no step after step 0.
    #[error("no data: {what}")]
    NoData {
        /// What was missing.
        what: String,
    },
    /// A row names a task index outside `0..tasks`.
    #[error("task index {task} out of range (the run has {tasks} tasks) in {context}")]
    TaskOutOfRange {
        /// The offending index.
        task: usize,
        /// Number of tasks.
        tasks: usize,
        /// Which row.
        context: String,
    },
    /// The run table is not a full grid of repeats x steps 0..=S.
    #[error("run table: {detail}")]
    RaggedRuns {
        /// What is wrong with the grid.
        detail: String,
    },
    /// A transition that the run table cannot explain.
    #[error("transition table: {detail}")]
    InconsistentTransition {
        /// What is wrong.
        detail: String,
    },
    /// A step window outside the run.
    #[error("step window {first}..={last} outside the recorded transition steps 1..={steps}")]
    BadWindow {
        /// First transition step.
        first: usize,
        /// Last transition step.
        last: usize,
        /// Last recorded step.
        steps: usize,
    },
    /// An option or parameter value is out of its domain.
    #[error("invalid {name} = {value}: {allowed}")]
    InvalidOption {
        /// Option name.
        name: String,
        /// Value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A task graph edge or shape problem.
    #[error("task graph: {detail}")]
    BadGraph {
        /// What is wrong.
        detail: String,
    },
    /// The QP solver did not return a usable solution.
    #[error("{problem}: clarabel stopped with status {status} after {iterations} iterations")]
    Solver {
        /// Which problem was solved.
        problem: &'static str,
        /// Clarabel's status.
        status: String,
        /// Iterations done.
        iterations: u32,
    },
    /// The QP could not be set up (dimension mismatch inside clarabel).
    #[error("{problem}: clarabel rejected the problem data: {detail}")]
    SolverSetup {
        /// Which problem.
        problem: &'static str,
        /// Clarabel's message.
        detail: String,
    },
    /// A linear-algebra step failed (singular matrix, logarithm not converging).
    #[error("{operation}: {detail}")]
    Numerical {
        /// Which operation.
        operation: &'static str,
        /// What happened.
        detail: String,
    },
    /// The rate surface was asked about a parameter it was not fitted on.
    #[error("unknown parameter {key}: the surface was fitted on {known}")]
    UnknownParameter {
        /// The key given.
        key: String,
        /// The keys the surface knows, comma separated.
        known: String,
    },
}
