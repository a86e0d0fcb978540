//! agent_sim: work in progress.
#![deny(missing_docs)]
