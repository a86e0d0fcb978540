//! End-to-end tests of `forager macro` (being built).
