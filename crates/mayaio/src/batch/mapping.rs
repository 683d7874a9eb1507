//! Path mapping at run time: the listed path of a file (a submitter's `P:\proj\a.ma`) to
//! where this worker reads it (`/mnt/proj/a.ma`). Shards are decided before mapping, on
//! keys, so mapping never changes which task does a file.
//!
//! Rules come from Open Job Description's session path-mapping file (`pathmapping-1.0`:
//! `{"version": "pathmapping-1.0", "path_mapping_rules": [{"source_path_format":
//! "WINDOWS"|"POSIX", "source_path", "destination_path"}]}`, given to a task as
//! `{{Session.PathMappingRulesFile}}`) or from `FROM=TO` strings. Both go through the
//! library's one root-mapping engine ([`crate::scene::references::map_root`]: the first rule
//! whose source starts the path, compared by whole components, `\` and `/` alike, ASCII
//! case ignored); the longest source is tried first, as OpenJD prescribes.

use crate::scene::references::map_root;
use crate::scene::RootMapping;

/// The rules of a run.
#[derive(Debug, Clone, Default)]
pub struct PathMapping {
    rules: Vec<RootMapping>,
}

#[derive(serde::Deserialize)]
struct OpenJdRules {
    version: String,
    #[serde(default)]
    path_mapping_rules: Vec<OpenJdRule>,
}

#[derive(serde::Deserialize)]
struct OpenJdRule {
    #[allow(dead_code)]
    source_path_format: String,
    source_path: String,
    destination_path: String,
}

impl PathMapping {
    /// Adds a `FROM=TO` rule.
    pub fn add_rule(&mut self, rule: &str) -> crate::Result<()> {
        let m = RootMapping::parse(rule)
            .ok_or_else(|| crate::Error::Invalid(format!("a mapping is FROM=TO, not '{rule}'")))?;
        self.rules.push(m);
        self.sort();
        Ok(())
    }

    /// Adds the rules of an OpenJD path-mapping file (an empty file or `{}` has none).
    pub fn add_openjd(&mut self, json: &str, name: &str) -> crate::Result<()> {
        if json.trim().is_empty() || json.trim() == "{}" {
            return Ok(());
        }
        let rules: OpenJdRules = serde_json::from_str(json).map_err(|e| {
            crate::Error::Invalid(format!("{name}: not OpenJD path-mapping rules: {e}"))
        })?;
        if rules.version != "pathmapping-1.0" {
            return Err(crate::Error::Invalid(format!(
                "{name}: path-mapping version '{}', expected 'pathmapping-1.0'",
                rules.version
            )));
        }
        for r in rules.path_mapping_rules {
            self.rules.push(RootMapping {
                from: r.source_path,
                to: r.destination_path,
            });
        }
        self.sort();
        Ok(())
    }

    fn sort(&mut self) {
        // Longest source first (stable: equal lengths keep their order).
        self.rules
            .sort_by_key(|r| std::cmp::Reverse(r.from.trim_end_matches(['/', '\\']).len()));
    }

    pub fn is_empty(&self) -> bool {
        self.rules.is_empty()
    }

    /// Where to read `path`: mapped by the first rule that applies, or unchanged.
    pub fn apply(&self, path: &str) -> String {
        if self.rules.is_empty() {
            return path.to_string();
        }
        map_root(path, &self.rules).unwrap_or_else(|| path.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn openjd_rules_longest_first() {
        let mut m = PathMapping::default();
        m.add_openjd(
            r#"{"version":"pathmapping-1.0","path_mapping_rules":[
                {"source_path_format":"WINDOWS","source_path":"P:\\proj","destination_path":"/mnt/proj"},
                {"source_path_format":"WINDOWS","source_path":"P:\\proj\\shots","destination_path":"/fast/shots"}]}"#,
            "rules.json",
        )
        .unwrap();
        assert_eq!(m.apply("P:\\proj\\assets\\a.ma"), "/mnt/proj/assets/a.ma");
        assert_eq!(m.apply("P:\\proj\\shots\\s1.ma"), "/fast/shots/s1.ma");
        assert_eq!(m.apply("/other/x.ma"), "/other/x.ma");
        // A component boundary: P:\projects is not under P:\proj.
        assert_eq!(m.apply("P:\\projects\\x.ma"), "P:\\projects\\x.ma");
        assert!(m.add_openjd(r#"{"version":"2"}"#, "r").is_err());
        let mut none = PathMapping::default();
        none.add_openjd("", "empty").unwrap();
        assert!(none.is_empty());
    }
}
