//! Tasks are indices of a stage chain, ordered from the resource to the nest.
//!
//! With the paper's two subtasks, stage 0 is harvesting (resource -> cache)
//! and stage 1 is storing (cache -> nest). The equations of Section II are for
//! M tasks; the chain keeps that generality in the types.

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// A task: the index of a stage in the chain resource -> cache -> nest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Task(pub u8);

impl Task {
    /// Harvesting: carry items from the harvest ring to the cache ring.
    pub const HARVESTING: Task = Task(0);
    /// Storing: carry items from the cache ring to the nest.
    pub const STORING: Task = Task(1);
    /// Number of tasks in the paper's chain.
    pub const COUNT: usize = 2;
    /// The tasks' names, by index.
    pub const NAMES: [&'static str; Task::COUNT] = ["harvesting", "storing"];

    /// The index as a `usize`.
    pub fn index(self) -> usize {
        usize::from(self.0)
    }

    /// The task's name (`harvesting` or `storing`).
    pub fn name(self) -> &'static str {
        Task::NAMES.get(self.index()).copied().unwrap_or("unknown")
    }

    /// Parses a name or an index.
    pub fn parse(s: &str) -> Option<Task> {
        if let Some(i) = Task::NAMES.iter().position(|n| *n == s) {
            return Some(Task(i as u8));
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

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Task {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Task {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Task::parse(&s).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown task `{s}`, expected one of: {}",
                Task::NAMES.join(", ")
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
            assert_eq!(Task::parse(t.name()), Some(t));
            assert_eq!(Task::parse(&i.to_string()), Some(t));
        }
        assert_eq!(Task::parse("foraging"), None);
        assert_eq!(Task::parse("2"), None);
        assert_eq!(Task::HARVESTING.other(), Task::STORING);
        assert_eq!(Task::STORING.other(), Task::HARVESTING);
    }
}
