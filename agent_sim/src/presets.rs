//! Built-in presets: one per experiment of the paper (Section V).

use crate::params::{Event, EventAction, PolicyKind, Scenario};
use crate::task::Task;

/// A built-in scenario with a one-line description.
#[derive(Debug, Clone)]
pub struct Preset {
    /// The preset's name (`forager simulate --preset NAME`).
    pub name: &'static str,
    /// What experiment of the paper it reproduces.
    pub description: &'static str,
    /// The scenario.
    pub scenario: Scenario,
}

fn named(name: &str, edit: impl FnOnce(&mut Scenario)) -> Scenario {
    let mut s = Scenario { name: name.to_string(), ..Scenario::default() };
    edit(&mut s);
    s
}

/// Every built-in preset, in the paper's order.
pub fn all() -> Vec<Preset> {
    vec![
        Preset {
            name: "baseline",
            description: "Fig. 3-4 (black): 50 robots, 50 items, 5 m arena, threshold method",
            scenario: named("baseline", |_| {}),
        },
        Preset {
            name: "double-both",
            description: "Fig. 3-4 (red): 100 robots and 100 items",
            scenario: named("double-both", |s| {
                s.swarm.robots = 100;
                s.swarm.objects = 100;
            }),
        },
        Preset {
            name: "double-robots",
            description: "Fig. 3-4 (blue): 100 robots, 50 items",
            scenario: named("double-robots", |s| s.swarm.robots = 100),
        },
        Preset {
            name: "no-threshold",
            description: "Fig. 5 (red): Eq 18, threshold replaced by the observed storers",
            scenario: named("no-threshold", |s| s.policy.kind = PolicyKind::NoThreshold),
        },
        Preset {
            name: "known-target",
            description: "Fig. 6: Eq 19, unlimited camera and the Appendix A target",
            scenario: named("known-target", |s| s.policy.kind = PolicyKind::KnownTarget),
        },
        Preset {
            name: "arena-15",
            description: "Fig. 7 (red): harvest ring out to 15 m",
            scenario: named("arena-15", |s| s.arena.harvest_outer_radius = 15.0),
        },
        Preset {
            name: "storing-slow",
            description: "Fig. 8 (blue): storers move at half speed",
            scenario: named("storing-slow", |s| s.swarm.storing_speed_factor = 0.5),
        },
        Preset {
            name: "storing-fast",
            description: "Fig. 8 (red): storers move four times faster",
            scenario: named("storing-fast", |s| s.swarm.storing_speed_factor = 4.0),
        },
        Preset {
            name: "delay-50",
            description: "Fig. 9: a robot pauses 50 steps after each task change",
            scenario: named("delay-50", |s| s.policy.task_change_delay = 50),
        },
        Preset {
            name: "kidnap-1000",
            description: "Fig. 10: every storer is removed at step 1000",
            scenario: named("kidnap-1000", |s| {
                s.events.push(Event { step: 1000, action: EventAction::Kidnap, task: Task::STORING })
            }),
        },
    ]
}

/// The preset called `name`.
pub fn get(name: &str) -> Option<Preset> {
    all().into_iter().find(|p| p.name == name)
}

/// The preset names, comma separated (for error messages).
pub fn names() -> String {
    all().iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_named_after_itself() {
        for p in all() {
            assert_eq!(p.scenario.name, p.name);
            p.scenario.clone().check().unwrap();
            let text = p.scenario.to_toml_string();
            assert_eq!(Scenario::from_toml_str(&text).unwrap(), p.scenario);
        }
        assert!(get("baseline").is_some());
        assert!(get("nope").is_none());
    }
}
