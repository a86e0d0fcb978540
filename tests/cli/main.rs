//! End-to-end tests of the `forager` command line: one test binary, a module
//! per area.

mod bad_input;
mod bench;
mod calibrate;
mod chain;
mod claims;
mod common;
mod example;
mod heldout;
mod interrupt;
mod macro_cmd;
mod readings;
mod reproduce;
mod simulate;
mod sweep;
