//! Scenarios as TOML text, and `section.key=value` overrides.

use crate::error::{ConfigError, Error};
use crate::params::Scenario;

/// The known `section.key` paths, for error messages and suggestions.
pub fn known_keys() -> Vec<String> {
    let mut keys = Vec::new();
    let mut s = Scenario::default();
    s.policy.known_target = Some(0.0);
    let table: toml::Table = toml::Table::try_from(&s).expect("the default scenario serialises");
    for (section, v) in &table {
        match v {
            toml::Value::Table(t) => keys.extend(t.keys().map(|k| format!("{section}.{k}"))),
            _ => keys.push(section.clone()),
        }
    }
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

/// Folds a multi-line TOML error into one line: `line L: message`.
fn one_line(text: &str, err: &toml::de::Error) -> String {
    let msg = err.message().trim().replace('\n', " ");
    match err.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {msg}")
        }
        None => msg,
    }
}

/// Adds a suggestion to serde's `unknown field` messages.
fn with_suggestion(msg: String, text: &str, err: &toml::de::Error) -> String {
    if !msg.contains("unknown field") {
        return msg;
    }
    let Some(span) = err.span() else { return msg };
    let key = text.get(span.clone()).unwrap_or("").trim().trim_matches('"');
    let section = text[..span.start.min(text.len())]
        .lines()
        .rev()
        .find_map(|l| {
            let l = l.trim();
            l.strip_prefix('[').map(|s| s.trim_matches(|c| c == '[' || c == ']').to_string())
        })
        .unwrap_or_default();
    let full = if section.is_empty() { key.to_string() } else { format!("{section}.{key}") };
    match closest_key(&full) {
        Some(k) => format!("{full}: unknown key ({msg}); did you mean `{k}`?"),
        None => format!("{full}: unknown key ({msg})"),
    }
}

impl Scenario {
    /// Parses a scenario from TOML; unknown keys are rejected.
    pub fn from_toml_str(text: &str) -> Result<Scenario, Error> {
        toml::from_str::<Scenario>(text).map_err(|e| {
            let msg = one_line(text, &e);
            Error::Parse(with_suggestion(msg, text, &e))
        })
    }

    /// The scenario as TOML (every field, defaults included).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Applies one `section.key=value` override. The value is read as a TOML
    /// value (`5`, `0.5`, `true`, `"text"`); a bare word is taken as a string.
    pub fn with_set(&self, assignment: &str) -> Result<Scenario, Error> {
        let (path, raw) = assignment
            .split_once('=')
            .ok_or_else(|| ConfigError::new(assignment, "a --set must look like section.key=value"))?;
        let path = path.trim();
        let (section, key) = path
            .split_once('.')
            .ok_or_else(|| ConfigError::new(path, "a --set path must be section.key (e.g. swarm.robots)"))?;
        if !known_keys().iter().any(|k| k == path) {
            let hint = closest_key(path).map(|k| format!("; did you mean `{k}`?")).unwrap_or_default();
            return Err(ConfigError::new(path, format!("unknown key{hint}")).into());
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
                t.insert(key.to_string(), value);
            }
            _ => return Err(ConfigError::new(path, "not a section").into()),
        }
        table.try_into::<Scenario>().map_err(|e| {
            let msg = e.message().trim().replace('\n', " ");
            Error::Config(ConfigError::new(path, format!("bad value `{raw}`: {msg}")))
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
}
