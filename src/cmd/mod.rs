//! One module per subcommand: an `Args` struct (clap derive, doc comments are
//! the help text) and an `exec` function.

pub mod macro_cmd;
pub mod presets;
pub mod simulate;
