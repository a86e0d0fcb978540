//! Scenarios as TOML text, and `section.key=value` overrides.

use crate::error::{ConfigError, Error};
use crate::params::Scenario;

/// The chain form of the arena, which replaces its three paper keys.
const RING_RADII: &str = "arena.ring_radii";

/// The per-task speeds, which replace `swarm.storing_speed_factor`.
const TASK_SPEEDS: &str = "swarm.task_speed_factors";

/// The arena's three keys of the paper's form.
const PAPER_ARENA_KEYS: [&str; 3] = ["nest_radius", "cache_outer_radius", "harvest_outer_radius"];

/// The known `section.key` paths, for error messages and suggestions.
pub fn known_keys() -> Vec<String> {
    let mut keys = Vec::new();
    let mut s = Scenario::default();
    s.policy.known_target = Some(0.0);
    s.swarm.task_speed_factors = Some(vec![1.0, 1.0]);
    // Written only off their defaults.
    s.swarm.speed_reading = crate::params::SpeedReading::Max;
    s.swarm.bearing_noise_scale_deg = 0.0;
    s.swarm.partition = false;
    let table: toml::Table = toml::Table::try_from(&s).expect("the default scenario serialises");
    for (section, v) in &table {
        match v {
            toml::Value::Table(t) => keys.extend(t.keys().map(|k| format!("{section}.{k}"))),
            _ => keys.push(section.clone()),
        }
    }
    // The chain form of the arena (written only for three or more tasks).
    keys.push(RING_RADII.into());
    keys.push("events".into());
    keys.sort();
    keys
}

/// The known key closest to `key` by edit distance, if it is close enough to
/// be a typo.
pub fn closest_key(key: &str) -> Option<String> {
    let words = |k: &str| -> Vec<String> { k.split(['.', '_']).map(str::to_string).collect() };
    let typed = words(key);
    let keys = known_keys();
    let best = keys.iter().map(|k| (edit_distance(k, key), k.clone())).min();
    if let Some((d, k)) = &best {
        if *d <= 2 {
            return Some(k.clone());
        }
    }
    // A key that holds every word typed (`harvest_radius` ->
    // `harvest_outer_radius`) beats a longer edit.
    if let Some(k) = keys.iter().find(|k| typed.iter().all(|t| words(k).contains(t))) {
        return Some(k.clone());
    }
    best.filter(|(d, k)| *d <= 3.max(k.len() / 4)).map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Longest piece of user input echoed in a message, in characters.
const MAX_ECHO: usize = 60;

/// `s` made safe to echo on one line: control characters escaped (a newline
/// becomes `\n`), and cut to [`MAX_ECHO`] characters with an ellipsis.
fn echo(s: &str) -> String {
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i == MAX_ECHO {
            out.push_str("...");
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A message on one line: whitespace runs (newlines included) folded to one
/// space, other control characters escaped.
fn flatten(msg: &str) -> String {
    let mut out = String::new();
    for word in msg.split_whitespace() {
        if !out.is_empty() {
            out.push(' ');
        }
        out.extend(word.chars().flat_map(|c| {
            let e: Vec<char> = if c.is_control() { c.escape_default().collect() } else { vec![c] };
            e
        }));
    }
    out
}

/// Longest message from the TOML parser kept, in characters (serde echoes
/// the offending value, which can be a whole file).
const MAX_MESSAGE: usize = 400;

/// `msg` cut to [`MAX_MESSAGE`] characters.
fn capped(msg: String) -> String {
    match msg.char_indices().nth(MAX_MESSAGE) {
        Some((at, _)) => format!("{}...", &msg[..at]),
        None => msg,
    }
}

/// The 1-based line of byte offset `at` (any offset, even inside a
/// character or past the end).
fn line_of(text: &str, at: usize) -> usize {
    text.as_bytes()[..at.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Where in a scenario file a byte offset falls.
#[derive(Debug, Default, PartialEq)]
struct Location {
    /// The table's name (`swarm`; `events` for any `[[events]]`).
    table: String,
    /// The table as shown (`swarm`; `events[1]` for the second `[[events]]`).
    shown: String,
    /// The key of the offset's line, if it has one.
    key: Option<String>,
    /// 1-based line number.
    line: usize,
}

impl Location {
    /// `section.key` (or as much of it as is known).
    fn field(&self) -> String {
        match (&self.key, self.shown.is_empty()) {
            (Some(k), true) => k.clone(),
            (Some(k), false) => format!("{}.{k}", self.shown),
            (None, _) => self.shown.clone(),
        }
    }
}

/// The table header on `line`, if it is one: (name, array of tables?).
fn header(line: &str) -> Option<(String, bool)> {
    let l = line.trim();
    if let Some(h) = l.strip_prefix("[[") {
        return Some((h.split("]]").next().unwrap_or("").trim().trim_matches('"').to_string(), true));
    }
    let h = l.strip_prefix('[')?;
    Some((h.split(']').next().unwrap_or("").trim().trim_matches('"').to_string(), false))
}

/// The line holding byte offset `at`.
fn line_text(text: &str, at: usize) -> String {
    let bytes = text.as_bytes();
    let at = at.min(bytes.len());
    let start = bytes[..at].iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let end = bytes[at..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| at + i);
    String::from_utf8_lossy(&bytes[start..end]).into_owned()
}

/// Finds the table and the key around byte offset `at` (any offset, even
/// inside a character or past the end).
fn locate(text: &str, at: usize) -> Location {
    let bytes = text.as_bytes();
    let at = at.min(bytes.len());
    let start = bytes[..at].iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let before = String::from_utf8_lossy(&bytes[..start]);
    let line = line_text(text, at);
    let mut loc = Location { line: line_of(text, at), ..Location::default() };
    let mut arrays: Vec<(String, usize)> = Vec::new();
    for l in before.lines().chain(std::iter::once(line.as_str())) {
        if let Some((name, array)) = header(l) {
            loc.shown = if array {
                let n = match arrays.iter_mut().find(|(a, _)| *a == name) {
                    Some((_, n)) => {
                        *n += 1;
                        *n
                    }
                    None => {
                        arrays.push((name.clone(), 0));
                        0
                    }
                };
                format!("{name}[{n}]")
            } else {
                name.clone()
            };
            loc.table = name;
        }
    }
    if header(&line).is_none() {
        loc.key = line
            .split_once('=')
            .map(|(k, _)| k.trim().trim_matches(|c| c == '"' || c == '\'').to_string())
            .filter(|k| !k.is_empty());
    }
    loc
}

/// The fields of an `[[events]]` table, for suggestions.
const EVENT_KEYS: [&str; 3] = ["step", "action", "task"];

/// The top-level tables, for suggestions.
const TABLES: [&str; 5] = ["arena", "swarm", "policy", "run", "events"];

/// The best guess at what an unknown `key` in `table` meant.
fn suggest(table: &str, key: &str) -> Option<String> {
    let near = |candidates: &[&str]| {
        candidates
            .iter()
            .map(|c| (edit_distance(c, key), *c))
            .min()
            .filter(|(d, _)| *d <= 2)
            .map(|(_, c)| c.to_string())
    };
    match table {
        "" if !key.contains('.') => near(&TABLES).or_else(|| closest_key(key)),
        "events" => near(&EVENT_KEYS).map(|k| format!("events.{k}")),
        _ => closest_key(&format!("{table}.{key}")),
    }
}

/// A TOML error as one line naming the field: `section.key: line L: message`,
/// with a suggestion for an unknown key.
fn describe(text: &str, err: &toml::de::Error) -> String {
    let msg = capped(flatten(err.message()));
    let Some(span) = err.span() else { return msg };
    let mut loc = locate(text, span.start);
    let line = loc.line;
    if msg.contains("unknown field") {
        // The span is the key itself (a dotted key's last part).
        let key = text.get(span.clone()).unwrap_or("").trim().trim_matches(|c| c == '"' || c == '\'');
        if let Some((name, _)) = header(&line_text(text, span.start)) {
            // An unknown table: `[swarmm]` is the key `swarmm` of the top
            // level, `[swarm.extra]` the key `extra` of `swarm`.
            loc.table = name.rsplit_once('.').map(|(t, _)| t.to_string()).unwrap_or_default();
            loc.shown = loc.table.clone();
        }
        if !key.is_empty() {
            loc.key = Some(key.to_string());
        }
        let field = echo(&loc.field());
        let hint = loc
            .key
            .as_deref()
            .and_then(|k| suggest(&loc.table, k))
            .map(|k| format!("; did you mean `{k}`?"))
            .unwrap_or_default();
        return format!("{field}: unknown key (line {line}: {msg}){hint}");
    }
    // A message that names its own key in the table (the arena's checks of
    // `ring_radii`) is shown under that key.
    if let Some((key, rest)) = msg.split_once(": ") {
        if !loc.table.is_empty() && key.starts_with(&format!("{}.", loc.table)) && !key.contains(' ') {
            return format!("{key}: line {line}: {rest}");
        }
    }
    match echo(&loc.field()) {
        field if field.is_empty() => format!("line {line}: {msg}"),
        field => format!("{field}: line {line}: {msg}"),
    }
}

impl Scenario {
    /// Parses a scenario from TOML; unknown keys are rejected.
    pub fn from_toml_str(text: &str) -> Result<Scenario, Error> {
        toml::from_str::<Scenario>(text).map_err(|e| Error::Parse(describe(text, &e)))
    }

    /// The scenario as TOML (every field, defaults included).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Applies one `section.key=value` override. The value is read as a TOML
    /// value (`5`, `0.5`, `true`, `"text"`); a bare word is taken as a string.
    ///
    /// `section.key.N=value` sets entry N (from 0) of a list value, the
    /// others kept: `arena.ring_radii.3=9` on `[1, 3, 5, 7]` gives
    /// `[1, 3, 5, 9]`. The list is the effective one, whichever form the
    /// scenario uses: the paper's arena is `[nest, cache, harvest]`, and
    /// without `swarm.task_speed_factors` the speeds are 1 but storing's
    /// `storing_speed_factor` (which the list then replaces).
    pub fn with_set(&self, assignment: &str) -> Result<Scenario, Error> {
        let (path, raw) = assignment
            .split_once('=')
            .ok_or_else(|| ConfigError::new(&echo(assignment), "a --set must look like section.key=value"))?;
        let path = path.trim();
        if let Some((list, index)) = indexed(path) {
            return self.with_entry(path, list, index, raw.trim());
        }
        let (section, key) = path.split_once('.').ok_or_else(|| {
            ConfigError::new(&echo(path), "a --set path must be section.key (e.g. swarm.robots)")
        })?;
        if !known_keys().iter().any(|k| k == path) {
            let hint = closest_key(path).map(|k| format!("; did you mean `{k}`?")).unwrap_or_default();
            return Err(ConfigError::new(&echo(path), format!("unknown key{hint}")).into());
        }
        let raw = raw.trim();
        let value = match format!("v = {raw}").parse::<toml::Table>() {
            Ok(mut t) => t.remove("v").expect("parsed key"),
            Err(_) => toml::Value::String(raw.to_string()),
        };
        let mut table = toml::Table::try_from(self).expect("a scenario always serialises");
        let sec = table.entry(section.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        match sec {
            toml::Value::Table(t) => {
                if path == RING_RADII {
                    // Setting the chain form replaces the paper's form.
                    PAPER_ARENA_KEYS.iter().for_each(|k| drop(t.remove(*k)));
                }
                t.insert(key.to_string(), value);
            }
            _ => return Err(ConfigError::new(path, "not a section").into()),
        }
        table.try_into::<Scenario>().map_err(|e| {
            Error::Config(ConfigError::new(
                path,
                format!("bad value `{}`: {}", echo(raw), capped(flatten(e.message()))),
            ))
        })
    }
}

/// `section.key.N` as (`section.key`, N); `None` for any other path.
fn indexed(path: &str) -> Option<(&str, &str)> {
    let (list, index) = path.rsplit_once('.')?;
    (list.contains('.') && !index.is_empty() && index.bytes().all(|b| b.is_ascii_digit()))
        .then_some((list, index))
}

impl Scenario {
    /// The effective list value of `key`, if it is a list key.
    fn list_value(&self, key: &str) -> Option<Vec<f64>> {
        match key {
            RING_RADII => Some(self.arena.ring_radii()),
            TASK_SPEEDS => Some(self.task_speed_factors()),
            _ => None,
        }
    }

    /// `key.index=raw`: one entry of a list value (see [`Scenario::with_set`]).
    fn with_entry(&self, path: &str, key: &str, index: &str, raw: &str) -> Result<Scenario, Error> {
        let shown = echo(path);
        let Some(mut list) = self.list_value(key) else {
            let what =
                if known_keys().iter().any(|k| k == key) { "is not a list" } else { "is not a known key" };
            return Err(ConfigError::new(
                &shown,
                format!("{key} {what}; an entry .N can be set only of {RING_RADII} and {TASK_SPEEDS}"),
            )
            .into());
        };
        let n = list.len();
        let i = index.parse::<usize>().ok().filter(|&i| i < n).ok_or_else(|| {
            ConfigError::new(
                &shown,
                format!("entry {index} is out of range: {key} has {n} entries here, 0..={}", n - 1),
            )
        })?;
        list[i] = raw.parse::<f64>().map_err(|_| {
            ConfigError::new(&shown, format!("bad value `{}`: a number is expected", echo(raw)))
        })?;
        let text = list.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(", ");
        let mut s = self.clone();
        if key == TASK_SPEEDS {
            // The list now gives storing's speed too.
            s.swarm.storing_speed_factor = 1.0;
        }
        s.with_set(&format!("{key}=[{text}]")).map_err(|e| match e {
            Error::Config(c) => Error::Config(ConfigError::new(&shown, c.message)),
            other => other,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips_through_toml() {
        let s = Scenario::default();
        let back = Scenario::from_toml_str(&s.to_toml_string()).unwrap();
        assert_eq!(s, back);
    }

    #[test]
    fn unknown_key_is_rejected_with_a_suggestion() {
        let err = Scenario::from_toml_str("[swarm]\nrobot = 3\n").unwrap_err().to_string();
        assert!(err.contains("swarm.robot"), "{err}");
        assert!(err.contains("swarm.robots"), "{err}");
        assert!(!err.contains('\n'));
    }

    #[test]
    fn errors_name_the_field_as_section_key() {
        let err = |text: &str| Scenario::from_toml_str(text).unwrap_err().to_string();
        assert!(err("[swarm]\nrobots = nan\n").starts_with("swarm.robots: line 2: invalid type"));
        assert!(err("[swarm]\nrobots = 5\nrobots = 6\n").starts_with("swarm.robots: line 3: duplicate key"));
        let e =
            err("[[events]]\nstep = 1\naction = \"kidnap\"\ntask = \"storing\"\n[[events]]\ntask = \"x\"\n");
        assert!(e.starts_with("events[1].task: line 6: unknown task `x`"), "{e}");
        let e = err("[swarmm]\nrobots = 3\n");
        assert!(e.starts_with("swarmm: unknown key") && e.ends_with("did you mean `swarm`?"), "{e}");
        let e = err("[[events]]\nstpe = 3\n");
        assert!(
            e.starts_with("events[0].stpe: unknown key") && e.ends_with("did you mean `events.step`?"),
            "{e}"
        );
        assert!(err("[swarm\nrobots=").starts_with("swarm: line 1: unclosed table"));
    }

    #[test]
    fn locate_accepts_any_offset() {
        let text = "[arena]\n\"nést\" = 2\n[[events]]\n[[events]]\nstep = 1";
        for at in 0..=text.len() + 3 {
            locate(text, at);
        }
        let loc = locate(text, 12);
        assert_eq!((loc.field(), loc.line), ("arena.nést".to_string(), 2));
        assert_eq!(locate(text, text.len()).field(), "events[1].step");
        assert_eq!(line_of(text, usize::MAX), 5);
    }

    #[test]
    fn echoed_input_is_one_short_printable_line() {
        assert_eq!(echo("a\nb\u{0}"), "a\\nb\\u{0}");
        assert_eq!(echo(&"x".repeat(100)), format!("{}...", "x".repeat(MAX_ECHO)));
        assert_eq!(flatten("one\n  two\tthree\u{7}"), "one two three\\u{7}");
        assert_eq!(capped("é".repeat(MAX_MESSAGE + 1)).chars().count(), MAX_MESSAGE + 3);
    }

    #[test]
    fn set_overrides_a_value_and_rejects_unknown_paths() {
        let s = Scenario::default().with_set("arena.harvest_outer_radius=15").unwrap();
        assert_eq!(s.arena.harvest_outer_radius, 15.0);
        let s = s.with_set("policy.kind=no-threshold").unwrap();
        assert_eq!(s.policy.kind, crate::params::PolicyKind::NoThreshold);
        let err = Scenario::default().with_set("swarm.robtos=3").unwrap_err().to_string();
        assert!(err.contains("did you mean `swarm.robots`"), "{err}");
        let err = Scenario::default().with_set("swarm.robots=-3").unwrap_err().to_string();
        assert!(err.starts_with("swarm.robots"), "{err}");
        assert!(Scenario::default().with_set("swarm.robots").is_err());
    }

    #[test]
    fn one_entry_of_a_list_is_set_by_its_index() {
        let chain = Scenario::default().with_set("arena.ring_radii=[1, 3, 5, 7]").unwrap();
        let s = chain.with_set("arena.ring_radii.3=9").unwrap();
        assert_eq!(s.arena.ring_radii(), [1.0, 3.0, 5.0, 9.0]);
        // The paper's arena is [nest, cache, harvest] and keeps its form.
        let s = Scenario::default().with_set("arena.ring_radii.1=2.5").unwrap();
        assert_eq!((s.arena.cache_outer_radius, s.arena.is_chain()), (2.5, false));
        assert_eq!(s, Scenario::default().with_set("arena.cache_outer_radius=2.5").unwrap());
        // Without the list the speeds are 1 but storing's factor, which the
        // list then carries.
        let s = Scenario::default().with_set("swarm.storing_speed_factor=0.5").unwrap();
        let s = s.with_set("swarm.task_speed_factors.0=2").unwrap();
        assert_eq!(s.swarm.task_speed_factors, Some(vec![2.0, 0.5]));
        assert_eq!((s.swarm.storing_speed_factor, s.task_speed_factors()), (1.0, vec![2.0, 0.5]));
        let s = chain.with_set("swarm.task_speed_factors.1=0.5").unwrap();
        assert_eq!(s.swarm.task_speed_factors, Some(vec![1.0, 0.5, 1.0]));
        let err = |s: &Scenario, a: &str| s.with_set(a).unwrap_err().to_string();
        let e = err(&chain, "arena.ring_radii.4=9");
        assert_eq!(
            e,
            "arena.ring_radii.4: entry 4 is out of range: arena.ring_radii has 4 entries here, 0..=3"
        );
        let e = err(&chain, "swarm.robots.1=3");
        assert!(e.starts_with("swarm.robots.1: swarm.robots is not a list;"), "{e}");
        let e = err(&chain, "swarm.robotz.1=3");
        assert!(e.starts_with("swarm.robotz.1: swarm.robotz is not a known key;"), "{e}");
        let e = err(&chain, "arena.ring_radii.2=x");
        assert!(e.starts_with("arena.ring_radii.2: bad value `x`"), "{e}");
        let e = err(&chain, "arena.ring_radii.2=8");
        assert!(e.starts_with("arena.ring_radii.2: ") && e.contains("strictly increasing"), "{e}");
        assert!(!e.contains('\n'));
    }

    #[test]
    fn the_chain_arena_is_set_and_read_in_its_own_form() {
        let s = Scenario::default().with_set("arena.ring_radii=[1, 3, 5, 7]").unwrap();
        assert_eq!(s.arena.ring_radii(), [1.0, 3.0, 5.0, 7.0]);
        let text = s.to_toml_string();
        assert!(
            text.contains("ring_radii = [1.0, 3.0, 5.0, 7.0]") && !text.contains("nest_radius"),
            "{text}"
        );
        assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
        // A paper key set on a chain is the second form: refused, naming both.
        let err = s.with_set("arena.nest_radius=0.5").unwrap_err().to_string();
        assert!(err.contains("arena.ring_radii and arena.nest_radius"), "{err}");
        // [r0, r1, r2] is the paper's arena, written back in its form.
        let s = Scenario::default().with_set("arena.ring_radii=[1, 3, 5]").unwrap();
        assert_eq!(s, Scenario::default());
        let err = |text: &str| Scenario::from_toml_str(text).unwrap_err().to_string();
        let e = err("[arena]\nring_radii = [1.0, 5.0, 3.0]\n");
        assert!(e.starts_with("arena.ring_radii: line 1: must be strictly increasing"), "{e}");
        let e = err("[arena]\nharvest_outer_radius = 9.0\nring_radii = [1.0, 3.0, 5.0, 7.0]\n");
        assert!(e.contains("arena.ring_radii and arena.harvest_outer_radius are two forms"), "{e}");
        assert!(known_keys().iter().any(|k| k == "arena.ring_radii"));
        assert_eq!(closest_key("arena.ring_radius").as_deref(), Some("arena.ring_radii"));
        assert_eq!(closest_key("swarm.task_speed_factor").as_deref(), Some("swarm.task_speed_factors"));
    }
}
