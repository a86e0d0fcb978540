//! End-to-end tests of `forager calibrate` (being built).
