//! How the binary reports failures: bad input exits with status 2, a failure
//! while running with status 1 (documented in `forager --help`).

use std::fmt;

/// Bad input from the user: a missing file, an unknown key, a value out of
/// range. The message names the field and what is allowed, on one line.
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Wraps a message as bad input (exit status 2).
pub fn bad_input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(BadInput(msg.into()))
}

/// Exit status for an error: 2 when any cause in the chain is bad input.
pub fn exit_code(err: &anyhow::Error) -> i32 {
    if err.chain().any(|c| c.is::<BadInput>()) {
        2
    } else {
        1
    }
}
