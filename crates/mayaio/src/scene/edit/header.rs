//! Header edits: `requires` (the `//Maya ASCII <version> scene` line kept in step with
//! `requires maya`), and `fileInfo`. Written as Maya writes them: `requires maya "2024";`
//! with `maya` bare and a plug-in's name quoted (`requires "mtoa" "5.3.1";`, the form of
//! every requires line in the corpus), flags first (`-nodeType "aiOptions" ...`).

use super::{invalid, EditReport};
use crate::ascii::command::Command;
use crate::ascii::edit;
use crate::ascii::format::{Stmt, Value};
use crate::ascii::StatementId;
use crate::scene::Scene;
use crate::Result;

impl Scene {
    /// Adds (or replaces) the `requires` line of `plugin` (`maya` for Maya itself, whose
    /// version also goes into the header's `//Maya ASCII <version> scene` line).
    pub fn add_requires(
        &mut self,
        plugin: &str,
        version: &str,
        node_types: &[&str],
        data_types: &[&str],
    ) -> Result<EditReport> {
        if plugin.is_empty() || plugin.contains(['"', '\n', '\r']) {
            return Err(invalid(format!("'{plugin}' is not a plug-in name")));
        }
        if version.contains(['"', '\n', '\r']) {
            return Err(invalid(format!("'{version}' is not a version")));
        }
        let mut stmt = Stmt::new("requires");
        for t in node_types {
            stmt = stmt.flag("nodeType", [*t]);
        }
        for t in data_types {
            stmt = stmt.flag("dataType", [*t]);
        }
        let name = if plugin == "maya" {
            Value::Word(plugin.to_string())
        } else {
            Value::Str(self.encode(plugin))
        };
        stmt = stmt.arg(name).arg(Value::Str(self.encode(version)));
        let text = self.stmt_text(&stmt);
        let mut report = EditReport::default();
        let existing: Vec<StatementId> = self
            .requires
            .iter()
            .filter(|r| r.plugin == plugin)
            .map(|r| r.statement)
            .collect();
        let id = if let Some((&first, rest)) = existing.split_first() {
            self.doc_mut().replace(first, text)?;
            report.changed.push(first);
            self.delete_header_records(rest, &mut report)?;
            first
        } else {
            let anchor = edit::header_end(self.document(), &[Command::File, Command::Requires]);
            let id = edit::insert_after_or_start(self.doc_mut(), anchor, text)?;
            report.inserted.push(id);
            id
        };
        if plugin == "maya" {
            self.doc_mut().set_header_version(version);
        }
        // The tables: the new line replaces the first old one in place, or comes last.
        let parsed = self
            .document()
            .get(id)
            .ok_or_else(|| invalid("statement gone"))?
            .parse()?;
        let r = crate::scene::ma::load::requirement(id, &parsed);
        match self.requires.iter().position(|x| x.statement == id) {
            Some(i) => self.requires[i] = r,
            None => self.requires.push(r),
        }
        Ok(self.edited(report))
    }

    /// Removes the `requires` lines of a plug-in.
    pub fn remove_requires(&mut self, plugin: &str) -> Result<EditReport> {
        let ids: Vec<StatementId> = self
            .requires
            .iter()
            .filter(|r| r.plugin == plugin)
            .map(|r| r.statement)
            .collect();
        if ids.is_empty() {
            return Err(invalid(format!("the scene does not require '{plugin}'")));
        }
        let mut report = EditReport::default();
        self.delete_header_records(&ids, &mut report)?;
        Ok(self.edited(report))
    }

    /// Sets the Maya version: `requires maya` and the header line (the `fileInfo
    /// "version"` entry, when the file has one, too).
    pub fn set_maya_version(&mut self, version: &str) -> Result<EditReport> {
        let mut report = self.add_requires("maya", version, &[], &[])?;
        if self.file_info_value("version").is_some() {
            report = report.merge(self.set_file_info("version", version)?);
        }
        Ok(report)
    }

    /// Sets a `fileInfo` key (replacing its statement, or adding one after the others).
    pub fn set_file_info(&mut self, key: &str, value: &str) -> Result<EditReport> {
        let mut report = EditReport::default();
        let existing: Vec<StatementId> = self
            .file_info
            .iter()
            .filter(|f| f.key == key)
            .map(|f| f.statement)
            .collect();
        let args = [Value::Str(self.encode(key)), Value::Str(self.encode(value))];
        if let Some((&last, rest)) = existing.split_last() {
            self.doc_mut().set_args(last, &args)?;
            report.changed.push(last);
            self.delete_header_records(rest, &mut report)?;
            if let Some(f) = self.file_info.iter_mut().find(|f| f.statement == last) {
                f.value = value.to_string();
            }
        } else {
            let stmt = Stmt::new("fileInfo").args(args);
            let text = self.stmt_text(&stmt);
            let anchor = edit::header_end(
                self.document(),
                &[
                    Command::File,
                    Command::Requires,
                    Command::CurrentUnit,
                    Command::FileInfo,
                ],
            );
            let id = edit::insert_after_or_start(self.doc_mut(), anchor, text)?;
            report.inserted.push(id);
            let opener = crate::io::Opener::new();
            self.builder(&opener)
                .file_info(id, key.to_string(), value.to_string());
        }
        Ok(self.edited(report))
    }

    /// Removes a `fileInfo` key.
    pub fn remove_file_info(&mut self, key: &str) -> Result<EditReport> {
        let ids: Vec<StatementId> = self
            .file_info
            .iter()
            .filter(|f| f.key == key)
            .map(|f| f.statement)
            .collect();
        if ids.is_empty() {
            return Err(invalid(format!("no fileInfo '{key}'")));
        }
        let mut report = EditReport::default();
        self.delete_header_records(&ids, &mut report)?;
        Ok(self.edited(report))
    }

    /// Deletes header statements (requires, fileInfo) and their table entries.
    fn delete_header_records(
        &mut self,
        ids: &[StatementId],
        report: &mut EditReport,
    ) -> Result<()> {
        for &id in ids {
            self.doc_mut().delete(id)?;
            report.deleted.push(id);
        }
        self.requires.retain(|r| !ids.contains(&r.statement));
        self.file_info.retain(|f| !ids.contains(&f.statement));
        Ok(())
    }
}
