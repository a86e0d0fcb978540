//! End-to-end tests of `forager reproduce` (being built).
