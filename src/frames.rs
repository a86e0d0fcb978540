//! Pictures of the arena (the paper's Fig. 2): one step, a sequence of
//! frames, or one animated SVG of a repeat.
//!
//! The frames come from re-running one repeat of the scenario with an
//! observer, [`FrameRecorder`], that copies the state at the requested
//! steps. A repeat's random stream depends only on (seed, repeat), so the
//! picture at step S is the state that `forager simulate` recorded at step
//! S of that repeat. `forager snapshot` is [`snapshot`]; `forager
//! reproduce` draws Fig. 2 with [`frames`].

use crate::error::{bad_input, Context, Result};
use crate::output::{write_file_atomic, Staged};
use agent_sim::state::NONE;
use agent_sim::{CheckedScenario, Observer, SwarmState, Task, TaskChange};
use reports::arena::{animation_svg, snapshot_svg, ArenaSnapshot, ArenaStyle, RobotTask, RobotView};
use std::path::{Path, PathBuf};

/// Copies the arena at chosen steps (an observer: it never changes the state).
#[derive(Debug, Default)]
pub struct FrameRecorder {
    /// The steps to copy, ascending.
    steps: Vec<u64>,
    /// The frames copied so far, in step order.
    pub frames: Vec<ArenaSnapshot>,
}

impl FrameRecorder {
    /// Records the arena at each of `steps` (any order, duplicates ignored).
    pub fn new(mut steps: Vec<u64>) -> Self {
        steps.sort_unstable();
        steps.dedup();
        Self { steps, frames: Vec::new() }
    }

    fn capture(&mut self, params: &CheckedScenario, state: &SwarmState) {
        if self.steps.binary_search(&state.step).is_ok() {
            self.frames.push(arena_view(params, state));
        }
    }
}

impl Observer for FrameRecorder {
    fn on_start(&mut self, params: &CheckedScenario, state: &SwarmState) {
        self.capture(params, state);
    }
    fn on_step(&mut self, params: &CheckedScenario, state: &SwarmState, _changes: &[TaskChange]) {
        self.capture(params, state);
    }
}

/// What the picture shows of a state: its rings, the robots still in the
/// swarm (red harvesting, blue storing, a colour per relay task of a chain,
/// filled when laden) and the items lying on the ground (carried items are
/// shown by their carrier's filled circle).
pub fn arena_view(params: &CheckedScenario, state: &SwarmState) -> ArenaSnapshot {
    let a = &params.scenario().arena;
    let r = &state.robots;
    // By robot index, whatever the robots' slots.
    let robots = (0..r.len())
        .map(|id| r.slot(id))
        .filter(|&i| r.alive[i])
        .map(|i| RobotView {
            x: r.x[i],
            y: r.y[i],
            task: match r.task[i] {
                Task::HARVESTING => RobotTask::Harvesting,
                Task::STORING => RobotTask::Storing,
                relay => RobotTask::Relay(relay.0 - 1),
            },
            laden: r.carrying[i] != NONE,
        })
        .collect();
    let it = &state.items;
    let items = (0..it.x.len()).filter(|&k| it.carrier[k] == NONE).map(|k| (it.x[k], it.y[k])).collect();
    ArenaSnapshot {
        step: state.step,
        nest_radius: a.nest_radius,
        cache_outer_radius: a.cache_outer_radius,
        relay_radii: a.relay_radii.clone(),
        harvest_outer_radius: a.harvest_outer_radius,
        robots,
        items,
    }
}

/// The arena of repeat `repeat` at each of `steps` (ascending, each at most
/// `run.steps`), from one run of that repeat.
pub fn frames(params: &CheckedScenario, repeat: u32, steps: Vec<u64>) -> Vec<ArenaSnapshot> {
    let mut rec = FrameRecorder::new(steps);
    agent_sim::run_repeat(params, repeat, &mut rec);
    rec.frames
}

/// The frame steps 0, K, 2K, ... below `last`, then `last`.
pub fn frame_steps(last: u64, every: u64) -> Vec<u64> {
    let every = every.max(1);
    let mut v: Vec<u64> = (0..=last).step_by(every as usize).collect();
    if v.last() != Some(&last) {
        v.push(last);
    }
    v
}

/// What to draw of a repeat (`forager snapshot`'s options).
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotOptions {
    /// The step to draw; with `every` or `animate`, the last step (`None`:
    /// the last step of the run).
    pub step: Option<u64>,
    /// Frames at steps 0, K, 2K, ... up to the last step (and the last
    /// step itself); without `animate`, the output is a folder of
    /// `step-NNNNNN.svg` files.
    pub every: Option<u64>,
    /// One animated SVG (SMIL, loops) of the frames; without `every`,
    /// frames every max(1, S / 200) steps.
    pub animate: bool,
    /// Which repeat of the scenario to draw.
    pub repeat: u32,
    /// Seconds each frame shows in an animation (> 0).
    pub frame_seconds: f64,
    /// Width of the picture in pixels, in [200, 8000].
    pub size: u32,
}

/// What [`snapshot`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotOut {
    /// One picture, a folder of frames or an animation.
    pub form: SnapshotForm,
    /// The number of frames drawn.
    pub frames: usize,
    /// The last step drawn.
    pub last: u64,
    /// The file or folder written.
    pub out: PathBuf,
}

/// The form of a [`SnapshotOut`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SnapshotForm {
    /// One picture of the last step, in a file.
    Step,
    /// One picture per frame, in a folder of `step-NNNNNN.svg`.
    Frames,
    /// One animated SVG of the frames, in a file.
    Animation,
}

/// Draws repeat `opts.repeat` of `params` as `opts` asks and writes it to
/// `out` (a file, or a folder of frames, each written whole or not at all).
/// Options out of range are refused as bad input, naming the flag.
pub fn snapshot(params: &CheckedScenario, opts: &SnapshotOptions, out: &Path) -> Result<SnapshotOut> {
    let s = params.scenario();
    let last = opts.step.unwrap_or(s.run.steps);
    if last > s.run.steps {
        return Err(bad_input(format!(
            "--step {last}: beyond the run's last step {} (raise --steps)",
            s.run.steps
        )));
    }
    if opts.repeat >= s.run.repeats {
        return Err(bad_input(format!(
            "--repeat {}: the scenario has repeats 0..{} (raise --repeats)",
            opts.repeat, s.run.repeats
        )));
    }
    if opts.every == Some(0) {
        return Err(bad_input("--every 0: must be at least 1"));
    }
    if !(opts.frame_seconds.is_finite() && opts.frame_seconds > 0.0) {
        return Err(bad_input(format!("--frame-seconds {}: must be > 0", opts.frame_seconds)));
    }
    if !(200..=8000).contains(&opts.size) {
        return Err(bad_input(format!("--size {}: must be in [200, 8000] px", opts.size)));
    }
    let style = ArenaStyle {
        size_px: opts.size,
        title: format!("Fig. 2 (forager): {} repeat {}", s.name, opts.repeat),
        robot_diameter: s.swarm.robot_diameter,
        frame_seconds: opts.frame_seconds,
    };
    let steps = match (opts.every, opts.animate) {
        (None, false) => vec![last],
        (Some(k), _) => frame_steps(last, k),
        (None, true) => frame_steps(last, (last / 200).max(1)),
    };
    let frames = frames(params, opts.repeat, steps);
    let (form, out) = if opts.animate {
        write_file_atomic(out, animation_svg(&frames, &style)?.as_bytes())?;
        (SnapshotForm::Animation, out.to_path_buf())
    } else if opts.every.is_some() {
        let staged = Staged::new(out)?;
        for f in &frames {
            let name = format!("step-{:06}.svg", f.step);
            std::fs::write(staged.file(&name), snapshot_svg(f, &style)?)
                .with_context(|| format!("writing {name}"))?;
        }
        (SnapshotForm::Frames, staged.commit()?)
    } else {
        write_file_atomic(out, snapshot_svg(&frames[0], &style)?.as_bytes())?;
        (SnapshotForm::Step, out.to_path_buf())
    };
    Ok(SnapshotOut { form, frames: frames.len(), last, out })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_steps_end_at_the_last_step() {
        assert_eq!(frame_steps(10, 5), vec![0, 5, 10]);
        assert_eq!(frame_steps(11, 5), vec![0, 5, 10, 11]);
        assert_eq!(frame_steps(0, 3), vec![0]);
        assert_eq!(frame_steps(2, 0), vec![0, 1, 2]);
    }

    #[test]
    fn frames_show_the_recorded_state() {
        let mut sc = agent_sim::presets::get("baseline").unwrap().scenario;
        sc.run.steps = 120;
        sc.run.repeats = 1;
        let params = sc.check().unwrap();
        let fr = frames(&params, 0, vec![120, 0, 60]);
        assert_eq!(fr.iter().map(|f| f.step).collect::<Vec<_>>(), vec![0, 60, 120]);
        // Step 0: every robot harvests, every item lies in the harvest ring.
        assert_eq!(fr[0].robots.len(), 50);
        assert!(fr[0].robots.iter().all(|r| r.task == RobotTask::Harvesting && !r.laden));
        assert_eq!(fr[0].items.len(), 50);
        assert!(fr[0].items.iter().all(|(x, y)| x.hypot(*y) >= 3.0));
        // Later: items lying + laden robots = all items (none lost, none doubled).
        let mut rec = agent_sim::Recorder::default();
        agent_sim::run_repeat(&params, 0, &mut rec);
        for f in &fr {
            let laden = f.robots.iter().filter(|r| r.laden).count();
            assert_eq!(f.items.len() + laden, 50, "step {}", f.step);
            let storing = f.robots.iter().filter(|r| r.task == RobotTask::Storing).count();
            assert_eq!(storing as u32, rec.series[f.step as usize].n_storing(), "step {}", f.step);
        }
    }

    /// A swarm kept in spatial order (robots in other slots than their
    /// indices) is drawn as the same picture: robots by index.
    #[test]
    fn a_frame_shows_the_robots_by_index_whatever_their_slots() {
        let params = agent_sim::presets::get("baseline").unwrap().scenario.check().unwrap();
        let mut rng = agent_sim::repeat_rng(1, 0);
        let mut state = SwarmState::new(&params, &mut rng);
        state.robots.task[3] = Task::STORING;
        state.robots.alive[7] = false;
        let view = arena_view(&params, &state);
        let reversed: Vec<u32> = (0..50).rev().collect();
        state.robots.reorder(&reversed, 1, &mut agent_sim::state::Robots::default());
        assert!(!state.robots.in_index_order() && state.robots.x[0] == view.robots.last().unwrap().x);
        assert_eq!(arena_view(&params, &state), view);
    }
}
