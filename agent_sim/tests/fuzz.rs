//! Fuzzing the scenario parser and the `--set` parser with proptest (cargo
//! fuzz needs a nightly toolchain, which this project does not assume).
//!
//! The property is the same for every input: parsing then checking never
//! panics, and a rejected input gets a non-empty one-line message of bounded
//! length. Inputs are arbitrary bytes, TOML-ish text, and structured
//! mutations of every preset's TOML (a line deleted, duplicated or cut, a
//! value swapped for junk: NaN, inf, huge or negative numbers, wrong types,
//! duplicate keys and tables, typos in keys).
//!
//! The committed case count is small so the suite stays fast; a long run is
//! `PROPTEST_CASES=200000 cargo test --release -p agent_sim --test fuzz`.
//! Every crasher found is kept in `tests/fuzz_regressions/` (`*.toml` for the
//! scenario parser, `*.set` with one `--set` argument per line, `\n` for a
//! newline inside one) and replayed
//! by [`fuzz_regressions_stay_fixed`].

use agent_sim::{presets, Scenario};
use proptest::prelude::*;
use proptest::test_runner::Config;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// Longest error message accepted: one screen line or two, whatever the input.
const MAX_MESSAGE: usize = 600;

fn config() -> Config {
    // PROPTEST_CASES in the environment overrides the default.
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64);
    Config { cases, failure_persistence: None, ..Config::default() }
}

/// The contract for a message shown to the user.
fn assert_one_line(msg: &str, input: &str) -> Result<(), TestCaseError> {
    prop_assert!(!msg.trim().is_empty(), "empty message for {input:?}");
    prop_assert!(!msg.contains('\n') && !msg.contains('\r'), "multi-line message {msg:?} for {input:?}");
    prop_assert!(!msg.chars().any(char::is_control), "control character in {msg:?} for {input:?}");
    prop_assert!(msg.len() <= MAX_MESSAGE, "message of {} bytes for {input:?}: {msg}", msg.len());
    Ok(())
}

/// Parses and checks `text`; panics are caught and reported as failures.
fn parse_and_check(text: &str) -> Result<(), TestCaseError> {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        Scenario::from_toml_str(text).map_err(|e| e.to_string()).and_then(|s| {
            let back = s.to_toml_string();
            s.check().map(|c| (back, c.warnings().to_vec())).map_err(|e| e.to_string())
        })
    }));
    match outcome {
        Err(_) => Err(TestCaseError::fail(format!("panic on {text:?}"))),
        Ok(Err(msg)) => assert_one_line(&msg, text),
        Ok(Ok((back, warnings))) => {
            for w in &warnings {
                assert_one_line(w, text)?;
            }
            // An accepted scenario survives its own round trip.
            let again = Scenario::from_toml_str(&back);
            prop_assert!(again.is_ok(), "accepted {text:?} but not its own TOML {back:?}");
            Ok(())
        }
    }
}

/// Applies `--set` assignments to the baseline, then checks.
fn set_and_check(sets: &[String]) -> Result<(), TestCaseError> {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let mut s = presets::get("baseline").unwrap().scenario;
        for a in sets {
            s = s.with_set(a).map_err(|e| e.to_string())?;
        }
        s.check().map(|_| ()).map_err(|e| e.to_string())
    }));
    match outcome {
        Err(_) => Err(TestCaseError::fail(format!("panic on --set {sets:?}"))),
        Ok(Err(msg)) => assert_one_line(&msg, &format!("{sets:?}")),
        Ok(Ok(())) => Ok(()),
    }
}

/// Every preset as TOML (the paper's and the chains): the seeds of the
/// structured mutations.
fn seeds() -> Vec<String> {
    presets::all().into_iter().chain(presets::chains()).map(|p| p.scenario.to_toml_string()).collect()
}

/// Values that have broken parsers and validators before.
const JUNK: &[&str] = &[
    "nan",
    "+nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "-1",
    "0",
    "-0.0",
    "1e308",
    "1e309",
    "5e-324",
    "1e-320",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "1000000000000",
    "4294967296",
    "0x7fffffffffffffff",
    "0b1",
    "1_000",
    "\"text\"",
    "\"\"",
    "'''multi\nline'''",
    "\"\"\"a\nb\"\"\"",
    "true",
    "[1, 2]",
    "[]",
    "{ a = 1 }",
    "{}",
    "1979-05-27T07:32:00Z",
    "07:32:00",
    "\"kidnap\"",
    "\"storign\"",
    "\"2\"",
    "\"\\u0000\"",
    "\"\u{1F980}\"",
    "=",
    "[",
    "\"",
];

/// A structured edit of a valid scenario.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapValue(usize, usize),
    RenameKey(usize, usize),
    InsertLine(usize, String),
    Truncate(usize),
    DuplicateTable(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), 0..JUNK.len()).prop_map(|(l, j)| Mutation::SwapValue(l, j)),
        (any::<usize>(), any::<usize>()).prop_map(|(l, c)| Mutation::RenameKey(l, c)),
        (any::<usize>(), "[a-z_\\[\\]\\.=\" 0-9\\-]{0,30}").prop_map(|(l, s)| Mutation::InsertLine(l, s)),
        any::<usize>().prop_map(Mutation::Truncate),
        any::<usize>().prop_map(Mutation::DuplicateTable),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let n = lines.len();
    match m {
        Mutation::DeleteLine(l) => {
            lines.remove(l % n);
        }
        Mutation::DuplicateLine(l) => {
            let line = lines[l % n].clone();
            lines.insert(l % n, line);
        }
        Mutation::SwapValue(l, j) => {
            let line = &mut lines[l % n];
            if let Some((k, _)) = line.split_once('=') {
                *line = format!("{k}= {}", JUNK[*j]);
            }
        }
        Mutation::RenameKey(l, c) => {
            let line = &mut lines[l % n];
            if let Some((k, v)) = line.split_once('=') {
                let mut key: Vec<char> = k.trim().chars().collect();
                if !key.is_empty() {
                    let len = key.len();
                    let i = c % len;
                    // A typo: drop, double or swap a letter.
                    match c % 3 {
                        0 => {
                            key.remove(i);
                        }
                        1 => key.insert(i, key[i]),
                        _ => key.swap(i, (i + 1) % len),
                    }
                }
                *line = format!("{} ={v}", key.into_iter().collect::<String>());
            }
        }
        Mutation::InsertLine(l, s) => lines.insert(l % (n + 1), s.clone()),
        Mutation::Truncate(c) => {
            let text = lines.join("\n");
            let mut cut = c % (text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            return text[..cut].to_string();
        }
        Mutation::DuplicateTable(l) => {
            let headers: Vec<String> = lines.iter().filter(|x| x.starts_with('[')).cloned().collect();
            if !headers.is_empty() {
                lines.push(headers[l % headers.len()].clone());
                lines.push("seed = 3".into());
            }
        }
    }
    lines.join("\n")
}

/// A `--set` assignment: a known key (or a near miss) and a junk value.
fn assignment() -> impl Strategy<Value = String> {
    let keys = agent_sim::known_keys();
    (0..keys.len(), 0..JUNK.len(), any::<u8>(), "[ -~]{0,12}").prop_map(move |(k, j, how, free)| {
        let key = &keys[k];
        match how % 4 {
            0 => format!("{key}={}", JUNK[j]),
            1 => format!("{key}={free}"),
            2 => format!("{key}{free}={}", JUNK[j]),
            _ => format!("{free}={}", JUNK[j]),
        }
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        parse_and_check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn toml_like_text_never_panics(text in "[\\[\\]{}=\"'a-z_.,0-9 \n\t#+\\-]{0,300}") {
        parse_and_check(&text)?;
    }

    #[test]
    fn mutated_presets_never_panic(
        seed in 0..presets::all().len() + presets::chains().len(),
        edits in proptest::collection::vec(mutation(), 1..5),
    ) {
        let mut text = seeds()[seed].clone();
        for m in &edits {
            text = apply(&text, m);
        }
        parse_and_check(&text)?;
    }

    #[test]
    fn arbitrary_set_text_never_panics(sets in proptest::collection::vec(any::<String>(), 1..4)) {
        set_and_check(&sets)?;
    }

    #[test]
    fn junk_set_values_never_panic(sets in proptest::collection::vec(assignment(), 1..4)) {
        set_and_check(&sets)?;
    }
}

/// Replays every crasher the fuzzer found (and a few hand-made worst cases).
#[test]
fn fuzz_regressions_stay_fixed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    let mut entries: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    let mut replayed = 0;
    for path in entries {
        let text = std::fs::read_to_string(&path).unwrap();
        let result = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => parse_and_check(&text),
            // One argument a line; `\n` stands for a newline inside one.
            Some("set") => set_and_check(&text.lines().map(|l| l.replace("\\n", "\n")).collect::<Vec<_>>()),
            _ => continue,
        };
        if let Err(e) = result {
            panic!("{}: {e}", path.display());
        }
        replayed += 1;
    }
    assert!(replayed > 0, "no regression inputs in {}", dir.display());
}

/// Nesting deep enough to overflow a recursive parser's stack.
#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    for (open, close) in [("[", "]"), ("{a=", "}")] {
        let text = format!("[swarm]\nrobots = {}1{}\n", open.repeat(100_000), close.repeat(100_000));
        parse_and_check(&text).unwrap();
        assert!(Scenario::from_toml_str(&text).is_err());
    }
    let dotted = format!("{} = 1\n", vec!["a"; 100_000].join("."));
    parse_and_check(&dotted).unwrap();
}

/// The typical typos and junk each give the message a user needs.
#[test]
fn rejected_inputs_name_the_field() {
    let cases: &[(&str, &str)] = &[
        ("[swarm]\nrobots = nan\n", "swarm.robots"),
        ("[swarm]\nnoise = nan\n", "swarm.noise"),
        ("[swarm]\nspeed = inf\n", "swarm.speed"),
        ("[swarm]\nrobots = -5\n", "swarm.robots"),
        ("[swarm]\nrobots = 1000000000000\n", "swarm.robots"),
        ("[arena]\nnest_radius = 0\n", "arena.nest_radius"),
        ("[arena]\nharvest_outer_radius = 1e9\n", "arena.harvest_outer_radius"),
        ("[policy]\ntheta_min = 60\n", "policy.theta_min"),
        ("[policy]\ntau = 0\n", "policy.tau"),
        ("[run]\nsteps = 0\n", "run.steps"),
        ("[[events]]\nstep = 10\naction = \"kidnap\"\ntask = \"storign\"\n", "storing"),
        ("[[events]]\nstep = 5000\naction = \"kidnap\"\ntask = \"storing\"\n", "events[0].step"),
        ("[swarm]\nrobots = 5\nrobots = 6\n", "robots"),
        ("[swarm]\nrobots = 5\n[swarm]\nobjects = 6\n", "swarm"),
        ("[swarm]\nrobot_diamter = 0.1\n", "swarm.robot_diameter"),
    ];
    for (text, needle) in cases {
        let msg = match Scenario::from_toml_str(text) {
            Err(e) => e.to_string(),
            Ok(s) => s.check().expect_err(text).to_string(),
        };
        assert!(msg.contains(needle), "{text:?}: {msg}");
        assert_one_line(&msg, text).unwrap();
    }
}
