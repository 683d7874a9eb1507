//! Writing a new file from scratch in the order the format prescribes: header, file
//! references, requires, currentUnit, fileInfo, nodes (each createNode with its indented
//! attribute statements), script nodes, disconnections, connections, metadata, footer. The
//! file starts with `//Maya`, as Maya requires.

use super::codepage::CodePage;
use super::command::Command;
use super::document::{Document, Newline};
use super::format::{Stmt, Style};
use super::header::Header;
use super::parse;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Section {
    References,
    Requires,
    Units,
    FileInfo,
    Nodes,
    Scripts,
    Disconnections,
    Connections,
    Metadata,
}

const SECTIONS: usize = 9;

/// Collects statements in any order and writes them in the prescribed order. Node
/// statements (setAttr, addAttr, rename, lockNode, instanceable) belong to the createNode
/// or select added before them.
#[derive(Debug, Clone)]
pub struct SceneBuilder {
    header: Header,
    newline: Newline,
    /// Per section: blocks; a block is a head statement and its indented members.
    sections: [Vec<Vec<Vec<u8>>>; SECTIONS],
    current: Option<Section>,
}

impl SceneBuilder {
    /// A new scene for Maya `version`, saved as `name` (the `//Name:` and footer), strings
    /// in UTF-8.
    pub fn new(version: &str, name: &str) -> SceneBuilder {
        SceneBuilder {
            header: Header {
                version: Some(version.to_string()),
                name: Some(name.to_string()),
                last_modified: None,
                codeset: Some("UTF-8".to_string()),
                has_signature: true,
            },
            newline: Newline::Lf,
            sections: Default::default(),
            current: None,
        }
    }

    /// Sets the `//Last modified:` line (Maya writes e.g. `Mon, Feb 22, 2021 01:09:37 PM`).
    pub fn last_modified(mut self, when: &str) -> Self {
        self.header.last_modified = Some(when.to_string());
        self
    }

    /// Sets the `//Codeset:` line (the caller's strings must be in that code page).
    pub fn codeset(mut self, codeset: &str) -> Self {
        self.header.codeset = Some(codeset.to_string());
        self
    }

    /// Writes CRLF line breaks.
    pub fn crlf(mut self, yes: bool) -> Self {
        self.newline = if yes { Newline::CrLf } else { Newline::Lf };
        self
    }

    fn style(&self) -> Style {
        Style {
            newline: self.newline.bytes().to_vec(),
            code_page: CodePage::of_encoding(self.header.encoding()),
            ..Style::default()
        }
    }

    /// Adds a statement written in Maya's style.
    pub fn add(&mut self, stmt: &Stmt) -> crate::Result<&mut Self> {
        let text = stmt.to_bytes(&self.style());
        self.add_text(&text)
    }

    /// Adds a statement given as text (exactly one statement).
    pub fn add_text(&mut self, text: &[u8]) -> crate::Result<&mut Self> {
        let trimmed = text.trim_ascii();
        let parsed = parse::parse_in(trimmed, self.style().code_page).map_err(|e| {
            crate::Error::format(e.offset as u64, e.expected, e.found).with_source("new statement")
        })?;
        let section = match parsed.command {
            Command::File => Section::References,
            Command::Requires => Section::Requires,
            Command::CurrentUnit => Section::Units,
            Command::FileInfo => Section::FileInfo,
            Command::CreateNode => {
                let is_script = parsed.args.first().is_some_and(|a| a.raw == b"script");
                if is_script {
                    Section::Scripts
                } else {
                    Section::Nodes
                }
            }
            Command::Select | Command::Parent => Section::Nodes,
            Command::SetAttr
            | Command::AddAttr
            | Command::Rename
            | Command::LockNode
            | Command::Instanceable => {
                let block = self
                    .current
                    .and_then(|c| self.sections[c as usize].last_mut())
                    .ok_or_else(|| {
                        crate::Error::Invalid(format!(
                            "{} needs a createNode or select before it",
                            parsed.command
                        ))
                    })?;
                block.push(trimmed.to_vec());
                return Ok(self);
            }
            Command::DisconnectAttr => Section::Disconnections,
            Command::ConnectAttr | Command::Relationship => Section::Connections,
            Command::DataStructure | Command::ApplyMetadata => Section::Metadata,
            Command::Other => {
                return Err(crate::Error::Invalid(format!(
                    "`{}` is not part of the Maya ASCII grammar",
                    String::from_utf8_lossy(parsed.word)
                )))
            }
        };
        self.sections[section as usize].push(vec![trimmed.to_vec()]);
        self.current =
            matches!(parsed.command, Command::CreateNode | Command::Select).then_some(section);
        Ok(self)
    }

    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let nl = self.newline.bytes();
        let mut out = self.header.to_lines(nl);
        out.extend_from_slice(nl);
        for section in &self.sections {
            for block in section {
                for (i, stmt) in block.iter().enumerate() {
                    if i > 0 {
                        out.push(b'\t');
                    }
                    out.extend_from_slice(stmt);
                    out.extend_from_slice(nl);
                }
            }
        }
        let name = self.header.name.as_deref().unwrap_or("untitled");
        out.extend_from_slice(format!("// End of {name}").as_bytes());
        out.extend_from_slice(nl);
        out
    }

    /// The scene as a document.
    pub fn build(&self) -> crate::Result<Document> {
        Document::parse(crate::io::Data::Owned(self.to_bytes()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ascii::format::Value;

    #[test]
    fn writes_sections_in_order() {
        let mut b = SceneBuilder::new("2024", "x.ma");
        b.add(&Stmt::new("connectAttr").arg("a.t").arg("b.t"))
            .unwrap();
        b.add(
            &Stmt::new("createNode")
                .arg(Value::Word("transform".into()))
                .flag("n", ["a"]),
        )
        .unwrap();
        b.add(&Stmt::new("setAttr").arg(".v").arg(false)).unwrap();
        b.add(
            &Stmt::new("requires")
                .arg(Value::Word("maya".into()))
                .arg("2024"),
        )
        .unwrap();
        b.add(
            &Stmt::new("createNode")
                .arg(Value::Word("script".into()))
                .flag("n", ["s"]),
        )
        .unwrap();
        b.add(
            &Stmt::new("createNode")
                .arg(Value::Word("transform".into()))
                .flag("n", ["b"]),
        )
        .unwrap();
        let text = String::from_utf8(b.to_bytes()).unwrap();
        assert_eq!(
            text,
            "//Maya ASCII 2024 scene\n//Name: x.ma\n//Codeset: UTF-8\nrequires maya \"2024\";\ncreateNode transform -n \"a\";\n\tsetAttr \".v\" no;\ncreateNode transform -n \"b\";\ncreateNode script -n \"s\";\nconnectAttr \"a.t\" \"b.t\";\n// End of x.ma\n"
        );
        let doc = b.build().unwrap();
        // Only the script node is reported (info: the file is fine).
        let problems = crate::ascii::check(&doc).problems;
        assert_eq!(
            problems.iter().map(|p| p.code).collect::<Vec<_>>(),
            ["script-node"]
        );
        assert!(SceneBuilder::new("2024", "y.ma")
            .add_text(b"setAttr \".v\" 1;")
            .is_err());
        assert!(SceneBuilder::new("2024", "y.ma")
            .add_text(b"python(\"x\");")
            .is_err());
    }
}
