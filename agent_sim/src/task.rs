//! Tasks: harvesting, storing and, in a chain of M >= 3 subtasks, the relay
//! tasks between them.
//!
//! The paper's foraging task is "a series of subtasks" (title, Section II);
//! its experiments use two, harvesting (resource -> cache) and storing
//! (cache -> nest). forager also runs chains of M tasks (issue 12), outer to
//! inner: `harvesting`, `relay_1`, ..., `relay_{M-2}`, `storing`.
//!
//! A [`Task`] is an identity that does not depend on the chain's length:
//! `Task(0)` is harvesting and `Task(1)` storing for every M, and `relay_k`
//! is `Task(k + 1)`. So a task's name never needs M, the two-task model keeps
//! its indices (and its bytes), and a scenario's `task = "storing"` means the
//! innermost task whatever the chain. A task's *stage* is its position in the
//! chain, 0 (harvesting) to M-1 (storing), outer to inner:
//! [`Task::stage`] and [`Task::at_stage`] convert. Stages are the task
//! indices of `transitions.csv` and the order of every per-task column.

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::borrow::Cow;
use std::fmt;

/// Largest number of tasks in a chain (the budget of `arena.ring_radii`,
/// which then has `MAX_TASKS + 1` entries). Per-step counts are kept in
/// arrays of this size, so a step's record does not allocate.
pub const MAX_TASKS: usize = 8;

/// A task, by its identity (see the module doc): 0 harvesting, 1 storing,
/// `k + 1` the relay task `relay_k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Task(pub u8);

impl Task {
    /// Harvesting: carry items from the harvest ring to the outermost cache.
    pub const HARVESTING: Task = Task(0);
    /// Storing: carry items from the innermost cache to the nest.
    pub const STORING: Task = Task(1);
    /// Number of tasks in the paper's chain.
    pub const COUNT: usize = 2;
    /// The paper's tasks' names, by index.
    pub const NAMES: [&'static str; Task::COUNT] = ["harvesting", "storing"];

    /// Relay task `relay_k` (k = 1..M-2 in a chain of M tasks): it carries
    /// items from cache k to cache k+1 (caches numbered from the outside in).
    pub fn relay(k: u8) -> Task {
        Task(k.saturating_add(1))
    }

    /// The identity as a `usize` (0 harvesting, 1 storing, k + 1 relay_k);
    /// for the position in the chain use [`Task::stage`].
    pub fn index(self) -> usize {
        usize::from(self.0)
    }

    /// The task's name: `harvesting`, `storing` or `relay_k`.
    pub fn name(self) -> Cow<'static, str> {
        match Task::NAMES.get(self.index()) {
            Some(n) => Cow::Borrowed(n),
            None => Cow::Owned(format!("relay_{}", self.0 - 1)),
        }
    }

    /// Whether this task exists in a chain of `m` tasks (harvesting and
    /// storing always, relay_k for k <= m - 2).
    pub fn exists_in(self, m: usize) -> bool {
        self.index() < m.max(Task::COUNT)
    }

    /// The task's stage in a chain of `m` tasks: its position outer to
    /// inner, 0 for harvesting, m - 1 for storing, k for relay_k.
    #[inline]
    pub fn stage(self, m: usize) -> usize {
        // A select, not a match nor a branch: loops over robots meet the
        // tasks in no order, and the match's jump mispredicted (callgrind
        // --branch-sim), as did the `if` that the compiler had made a
        // branch (0.43 times a robot-step in the paper's arena; in the plan
        // phase the branch on the task moves to the task's own work, but
        // elsewhere, at 1000 robots, mispredicts fell 6.36 -> 6.15).
        let k = usize::from(self.0);
        std::hint::select_unpredictable(k == 1, m - 1, k.saturating_sub(1))
    }

    /// The task at stage `stage` (0..m) of a chain of `m` tasks.
    #[inline]
    pub fn at_stage(stage: usize, m: usize) -> Task {
        if stage == 0 {
            Task::HARVESTING
        } else if stage + 1 == m {
            Task::STORING
        } else {
            Task(stage as u8 + 1)
        }
    }

    /// Parses a name (`harvesting`, `relay_k` with k >= 1, `storing`) or the
    /// two-task indices `0` and `1`.
    pub fn parse(s: &str) -> Option<Task> {
        if let Some(i) = Task::NAMES.iter().position(|n| *n == s) {
            return Some(Task(i as u8));
        }
        if let Some(text) = s.strip_prefix("relay_") {
            // No leading zeros or signs: the name as it prints; at most the
            // relays of the longest chain, relay_1..relay_{MAX_TASKS-2}.
            return match text.parse::<u8>() {
                Ok(k) if k >= 1 && usize::from(k) + 2 <= MAX_TASKS && k.to_string() == text => {
                    Some(Task::relay(k))
                }
                _ => None,
            };
        }
        match s.parse::<u8>() {
            Ok(i) if usize::from(i) < Task::COUNT => Some(Task(i)),
            _ => None,
        }
    }

    /// The other task of the two-stage chain.
    pub fn other(self) -> Task {
        if self == Task::HARVESTING {
            Task::STORING
        } else {
            Task::HARVESTING
        }
    }
}

/// The names of a chain of `m` tasks, outer to inner (stage order).
pub fn task_names(m: usize) -> Vec<String> {
    (0..m).map(|s| Task::at_stage(s, m).name().into_owned()).collect()
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

impl Serialize for Task {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name())
    }
}

impl<'de> Deserialize<'de> for Task {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Task::parse(&s).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown task `{s}`, expected one of: harvesting, relay_1, relay_2, ..., storing"
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_indices_round_trip() {
        for i in 0..Task::COUNT {
            let t = Task(i as u8);
            assert_eq!(Task::parse(&t.name()), Some(t));
            assert_eq!(Task::parse(&i.to_string()), Some(t));
        }
        assert_eq!(Task::parse("foraging"), None);
        assert_eq!(Task::parse("2"), None);
        assert_eq!(Task::HARVESTING.other(), Task::STORING);
        assert_eq!(Task::STORING.other(), Task::HARVESTING);
    }

    #[test]
    fn relays_are_named_and_parsed() {
        assert_eq!(Task::relay(1), Task(2));
        assert_eq!(Task(3).name(), "relay_2");
        assert_eq!(Task::parse("relay_2"), Some(Task(3)));
        for bad in ["relay_0", "relay_", "relay_01", "relay_+1", "relay_7", "relay_x"] {
            assert_eq!(Task::parse(bad), None, "{bad}");
        }
        assert_eq!(Task::parse("relay_6"), Some(Task(7)));
    }

    #[test]
    fn stages_run_outer_to_inner() {
        assert_eq!(task_names(2), ["harvesting", "storing"]);
        assert_eq!(task_names(4), ["harvesting", "relay_1", "relay_2", "storing"]);
        for m in 2..=MAX_TASKS {
            for s in 0..m {
                let t = Task::at_stage(s, m);
                assert_eq!(t.stage(m), s);
                assert!(t.exists_in(m));
            }
            assert!(!Task(m as u8).exists_in(m));
        }
        // With two tasks a stage is the identity (the paper's indices).
        assert_eq!((Task::HARVESTING.stage(2), Task::STORING.stage(2)), (0, 1));
        assert_eq!(Task::STORING.stage(3), 2);
    }
}
