//! `forager simulate` and `forager presets`.

use crate::common::*;

#[test]
fn presets_lists_every_preset_and_shows_toml() {
    let o = run(&["presets"]);
    assert!(o.status.success());
    let out = stdout(&o);
    for name in ["baseline", "double-both", "double-robots", "no-threshold", "known-target", "arena-15",
        "storing-slow", "storing-fast", "delay-50", "kidnap-1000"] {
        assert!(out.lines().any(|l| l.starts_with(name)), "{name} missing from {out}");
    }
    let o = run(&["presets", "--show", "kidnap-1000"]);
    assert!(o.status.success());
    let toml = stdout(&o);
    assert!(toml.contains("[[events]]") && toml.contains("action = \"kidnap\""), "{toml}");
    assert_bad_input(&run(&["presets", "--show", "nope"]), "nope");
}
