//! `forager reproduce --readings`: the claims under each reading of the paper.

use crate::common::*;
use std::path::Path;

#[test]
fn reproduce_readings_writes_the_contract_of_readings_json() {
    let dir = TempDir::new("readings");
    let out = dir.join("r");
    let o = run(&["reproduce", "--quick", "--readings", "drop_rule", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(&out).join("readings.json")).unwrap())
            .unwrap();
    let readings = v["readings"].as_array().unwrap();
    assert_eq!(readings[0]["name"], "default");
    assert_eq!(readings[1]["name"], "swarm.drop_rule=uniform-path");
    assert_eq!(
        (readings[1]["option"].as_str(), readings[1]["value"].as_str()),
        (Some("swarm.drop_rule"), Some("uniform-path"))
    );
    let claims = v["claims"].as_array().unwrap();
    assert_eq!(claims.len(), forager::claims::ids().len());
    // The default reading is the reproduce's own claims table.
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(&out).join("claims.json")).unwrap()).unwrap();
    for (c, t) in claims.iter().zip(table["claims"].as_array().unwrap()) {
        assert_eq!(c["id"], t["id"]);
        let by = c["by_reading"].as_array().unwrap();
        assert_eq!(by[0]["reading"], "default");
        assert_eq!(by[0]["verdict"], t["verdict"]);
        assert_eq!(by[0]["measured"], t["measured"]);
        assert_eq!(c["robust"].as_bool().unwrap(), by.iter().all(|b| b["verdict"] == by[0]["verdict"]));
    }
    assert!(std::fs::read_to_string(Path::new(&out).join("readings.md"))
        .unwrap()
        .contains("| claim | robust |"));
    // The page gains the section, linking both files, a column per reading.
    let page = std::fs::read_to_string(Path::new(&out).join("index.html")).unwrap();
    assert!(page.contains("<h2 id=\"readings\">Claims under every reading</h2>"), "no readings section");
    assert!(page.contains("<a href=\"readings.json\">readings.json</a>"));
    for r in c_names(&v) {
        assert!(page.contains(&format!("<th>{r}</th>")), "no column {r}");
    }
    assert_bad_input(
        &run(&["reproduce", "--quick", "--readings", "gravity", "--out", &dir.join("x")]),
        "--readings gravity",
    );
    assert!(!Path::new(&dir.join("x")).exists());
}

/// The reading names of a readings.json.
fn c_names(v: &serde_json::Value) -> Vec<String> {
    v["readings"].as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap().to_string()).collect()
}
