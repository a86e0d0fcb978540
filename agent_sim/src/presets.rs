//! Built-in presets: one per experiment of the paper (Section V), and the
//! chains of M >= 3 tasks that forager adds (issue 12).

use crate::params::{Arena, Event, EventAction, PolicyKind, Scenario};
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

/// The presets of the paper's experiments, in the paper's order (what
/// `forager reproduce` and `forager bench --paper` run).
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

/// A chain preset: the paper's robots and rules on the arena `ring_radii`
/// with `robots` robots and as many items, run `steps` steps.
fn chain(name: &str, ring_radii: &[f64], robots: u64, steps: u64) -> Scenario {
    named(name, |s| {
        s.arena = Arena::from_ring_radii(ring_radii).expect("a chain preset has ring radii");
        s.swarm.robots = robots;
        s.swarm.objects = robots;
        s.run.steps = steps;
    })
}

/// forager's chains of M >= 3 subtasks (issue 12; not experiments of the
/// paper): cache rings 2 m wide like the paper's, about the paper's density
/// of robots and items per m^2 of arena (50 on 25 pi m^2; 100 on 49 pi, 160
/// on 81 pi), 20 repeats. The runs are longer than the paper's 2000 steps
/// so that every count has settled before the averaging window (the second
/// half): chain-3 settles by step 2000 and runs 4000, chain-4 by step 4000
/// and runs 8000 (MODEL.md, "Chains": the check and its numbers).
pub fn chains() -> Vec<Preset> {
    vec![
        Preset {
            name: "chain-3",
            description: "forager's chain of 3 tasks: ring radii 1, 3, 5, 7 m, 100 robots, 100 items",
            scenario: chain("chain-3", &[1.0, 3.0, 5.0, 7.0], 100, 4000),
        },
        Preset {
            name: "chain-4",
            description: "forager's chain of 4 tasks: ring radii 1, 3, 5, 7, 9 m, 160 robots, 160 items",
            scenario: chain("chain-4", &[1.0, 3.0, 5.0, 7.0, 9.0], 160, 8000),
        },
    ]
}

/// Section VI's strategies without task allocation, against which the
/// paper's conclusion is checked (issue 16; not an experiment of the paper):
/// `no-partition`, the baseline's arena, robots and objects with
/// `swarm.partition = false` (every robot carries its item to the nest).
pub fn strategies() -> Vec<Preset> {
    vec![Preset {
        name: "no-partition",
        description: "Sec. VI's first strategy: every robot carries its item straight to the nest, no cache, no task changes",
        scenario: named("no-partition", |s| s.swarm.partition = false),
    }]
}

/// Every preset, in listing order: the paper's experiments, the chains,
/// the strategies.
pub fn every() -> Vec<Preset> {
    all().into_iter().chain(chains()).chain(strategies()).collect()
}

/// The preset called `name`: a paper experiment, a chain or a strategy.
pub fn get(name: &str) -> Option<Preset> {
    every().into_iter().find(|p| p.name == name)
}

/// The preset names, comma separated (for error messages).
pub fn names() -> String {
    every().iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_named_after_itself() {
        for p in every() {
            assert_eq!(p.scenario.name, p.name);
            p.scenario.clone().check().unwrap();
            let text = p.scenario.to_toml_string();
            assert_eq!(Scenario::from_toml_str(&text).unwrap(), p.scenario);
        }
        assert!(get("baseline").is_some());
        assert!(get("nope").is_none());
        let c = get("chain-4").unwrap().scenario.check().unwrap();
        assert_eq!((c.tasks(), c.scenario().run.repeats), (4, 20));
        assert_eq!(c.scenario().arena.ring_radii(), [1.0, 3.0, 5.0, 7.0, 9.0]);
    }
}
