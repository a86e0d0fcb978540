//! One module per subcommand: an `Args` struct (clap derive, doc comments are
//! the help text) and an `exec` function.

pub mod bench;
pub mod calibrate;
pub mod common;
pub mod macro_cmd;
pub mod merge;
pub mod predict;
pub mod presets;
pub mod report;
pub mod reproduce;
pub mod simulate;
pub mod snapshot;
pub mod sweep;
