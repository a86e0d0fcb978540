//! `forager snapshot`: the arena at one step (the paper's Fig. 2), a
//! sequence of frames, or one animated SVG of a run ([`forager::frames`]).

use crate::cmd::common::ScenarioArgs;
use forager::frames::{snapshot, SnapshotForm, SnapshotOptions};
use forager::Result;
use std::path::PathBuf;

/// Options of `forager snapshot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The step to draw; with `--every` or `--animate`, the last step
    /// (default: the last step of the run).
    #[arg(long)]
    pub step: Option<u64>,
    /// Draw frames at steps 0, K, 2K, ... up to `--step` (and `--step`
    /// itself). Without `--animate`, `--out` is a folder of
    /// `step-NNNNNN.svg` files.
    #[arg(long, value_name = "K")]
    pub every: Option<u64>,
    /// Write one animated SVG (SMIL, loops) of the frames instead; without
    /// `--every`, frames every max(1, S / 200) steps.
    #[arg(long)]
    pub animate: bool,
    /// Which repeat of the scenario to draw.
    #[arg(long, default_value_t = 0)]
    pub repeat: u32,
    /// Seconds each frame shows in an animation.
    #[arg(long, default_value_t = 0.1)]
    pub frame_seconds: f64,
    /// Width of the picture in pixels.
    #[arg(long, default_value_t = 720)]
    pub size: u32,
    /// Output: an `.svg` file, or a folder for `--every` without `--animate`.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `forager snapshot`.
pub fn exec(args: Args) -> Result<()> {
    let params = args.scenario.checked()?;
    let opts = SnapshotOptions {
        step: args.step,
        every: args.every,
        animate: args.animate,
        repeat: args.repeat,
        frame_seconds: args.frame_seconds,
        size: args.size,
    };
    let name = &params.scenario().name;
    let done = snapshot(&params, &opts, &args.out)?;
    let (n, last, out) = (done.frames, done.last, done.out.display());
    match done.form {
        SnapshotForm::Animation => eprintln!("{name}: {n} frames, steps 0..={last}, animated -> {out}"),
        SnapshotForm::Frames => eprintln!("{name}: {n} frames, steps 0..={last} -> {out}"),
        SnapshotForm::Step => eprintln!("{name}: step {last} -> {out}"),
    }
    Ok(())
}
