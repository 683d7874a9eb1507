//! Located findings of checkers and lenient readers: [`Diagnostic`], its [`Severity`] and
//! its [`Code`], and the [`Location`] they and [`crate::Error`] point at.
//!
//! Every code has a stable kebab-case id (what JSON output and Python show, and what
//! `docs/diagnostics.md` lists); the ids never change meaning once released.

use std::fmt;

/// Where in a source something is.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize)]
pub struct Location {
    /// Path or logical name of the source; `None` until the caller that opened it says.
    pub source: Option<String>,
    /// Byte offset from the start of the (decompressed) source.
    pub offset: u64,
    /// 1-based line, for text formats.
    pub line: Option<u32>,
    /// 1-based column in bytes, for text formats.
    pub column: Option<u32>,
}

impl Location {
    /// A location known only by its byte offset.
    pub fn at(offset: u64) -> Self {
        Location {
            offset,
            ..Location::default()
        }
    }

    /// A location in a text source.
    pub fn text(offset: u64, line: u32, column: u32) -> Self {
        Location {
            source: None,
            offset,
            line: Some(line),
            column: Some(column),
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let source = self.source.as_deref().unwrap_or("<input>");
        match (self.line, self.column) {
            (Some(line), Some(column)) => {
                write!(f, "{source}:{line}:{column} (byte {})", self.offset)
            }
            (Some(line), None) => write!(f, "{source}:{line} (byte {})", self.offset),
            _ => write!(f, "{source}: byte {}", self.offset),
        }
    }
}

/// How serious a diagnostic is.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// Worth knowing; the file is fine.
    Info,
    /// The file can be read, but something is off (a known writer bug, a misplaced block).
    Warning,
    /// The file violates its format.
    Error,
}

impl Severity {
    /// The lowercase name (`info`, `warning`, `error`).
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Info => "info",
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

macro_rules! codes {
    ($($(#[doc = $doc:literal])+ $variant:ident = $id:literal in $area:literal,)*) => {
        /// What a [`Diagnostic`] is about. The string id ([`Code::as_str`]) is stable; the
        /// table in `docs/diagnostics.md` lists every code with the format it belongs to.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        #[non_exhaustive]
        pub enum Code {
            $($(#[doc = $doc])+ $variant,)*
        }

        impl Code {
            /// Every code, in the order of the documentation table.
            pub const ALL: &'static [Code] = &[$(Code::$variant,)*];

            /// The stable kebab-case id, such as `size-past-parent`.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Code::$variant => $id,)*
                }
            }

            /// The format the code belongs to: `iff`, `image`, `mb`, `ascii`, `scene`,
            /// `anim` or `any`.
            pub fn area(self) -> &'static str {
                match self {
                    $(Code::$variant => $area,)*
                }
            }

            /// One line saying what the code means.
            pub fn description(self) -> &'static str {
                match self {
                    $(Code::$variant => concat!($($doc),+).trim_ascii(),)*
                }
            }

            /// The code with this id.
            pub fn from_id(id: &str) -> Option<Code> {
                Code::ALL.iter().copied().find(|c| c.as_str() == id)
            }
        }
    };
}

codes! {
    /// The file has no bytes.
    EmptyFile = "empty-file" in "iff",
    /// A group of unknown size has no GEND end marker.
    NoGend = "no-gend" in "iff",
    /// Bytes follow the last top-level chunk.
    TrailingBytes = "trailing-bytes" in "iff",
    /// A chunk header is cut off by the end of its parent or the file.
    TruncatedHeader = "truncated-header" in "iff",
    /// A chunk tag is not four printable characters.
    BadTag = "bad-tag" in "iff",
    /// A GEND marker outside a group of unknown size.
    StrayGend = "stray-gend" in "iff",
    /// A GEND marker with a non-zero size.
    GendSize = "gend-size" in "iff",
    /// Bytes inside a group after its GEND marker.
    DataAfterGend = "data-after-gend" in "iff",
    /// Groups nest deeper than the reader allows.
    TooDeep = "too-deep" in "iff",
    /// A group's type tag is not a valid tag.
    BadGroupType = "bad-group-type" in "iff",
    /// A PROP group after the FORMs of a LIST.
    PropAfterForm = "prop-after-form" in "iff",
    /// A PROP group outside a LIST.
    MisplacedProp = "misplaced-prop" in "iff",
    /// A group nested inside a PROP.
    GroupInProp = "group-in-prop" in "iff",
    /// A group too small to hold its type tag.
    GroupTooSmall = "group-too-small" in "iff",
    /// A data chunk directly inside a LIST or CAT.
    ChunkInCollection = "chunk-in-collection" in "iff",
    /// A chunk's size runs past the end of its parent.
    SizePastParent = "size-past-parent" in "iff",
    /// A chunk's data runs past the end of the file.
    TruncatedData = "truncated-data" in "iff",
    /// A fifo chunk of unknown size has no EOVC end marker.
    NoEovc = "no-eovc" in "iff",
    /// A chunk size that was never patched (a writer stopped early).
    UnpatchedSize = "unpatched-size" in "iff",
    /// An odd-sized or misaligned chunk lacks its padding bytes.
    MissingPadding = "missing-padding" in "iff",
    /// A group aligned less strictly than its parent.
    Alignment = "alignment" in "iff",
    /// A data chunk at the top level instead of inside a group.
    TopLevelChunk = "top-level-chunk" in "iff",
    /// More problems than are listed; the rest are counted.
    TooManyProblems = "too-many-problems" in "any",
    /// The file could not be read at all.
    Unreadable = "unreadable" in "any",
    /// Not a kind of file the checker knows.
    UnknownKind = "unknown-kind" in "any",
    /// The file failed to decode (the message says where and what was expected).
    Invalid = "invalid" in "any",
    /// A reference the path rules refused to open.
    RefusedReference = "refused-reference" in "scene",
    /// A referenced file that was not found.
    MissingReference = "missing-reference" in "scene",
    /// A reference that loads one of its own ancestors.
    ReferenceCycle = "reference-cycle" in "scene",
    /// References nest deeper than the loader allows.
    ReferenceDepth = "reference-depth" in "scene",
    /// A referenced file that exists but could not be read.
    UnreadableReference = "unreadable-reference" in "scene",
    /// A short node name that matches more than one node.
    AmbiguousName = "ambiguous-name" in "scene",
    /// A node name Maya would not accept.
    InvalidName = "invalid-name" in "scene",
    /// Two nodes with the same name under the same parent.
    DuplicateName = "duplicate-name" in "scene",
    /// A setAttr or addAttr before any createNode or select.
    NoCurrentNode = "no-current-node" in "scene",
    /// A parent statement that would make a DAG cycle.
    ParentCycle = "parent-cycle" in "scene",
    /// A plug relative to a current node that does not exist.
    RelativePlug = "relative-plug" in "scene",
    /// The same metadata chunk twice.
    DuplicateMetadata = "duplicate-metadata" in "image",
    /// A metadata chunk that does not decode.
    BadMetadata = "bad-metadata" in "image",
    /// A metadata value outside its plausible range.
    ImplausibleMetadata = "implausible-metadata" in "image",
    /// An alpha channel in the byte order OpenImageIO writes.
    OiioAlphaByteOrder = "oiio-alpha-byte-order" in "image",
    /// The alpha byte order cannot be told from the data.
    OiioAlphaUndecided = "oiio-alpha-undecided" in "image",
    /// A raw tile of the size OpenImageIO writes.
    OiioRawTileSize = "oiio-raw-tile-size" in "image",
    /// Chunks after the image data.
    DataAfterImage = "data-after-image" in "image",
    /// The image is not in a FOR4 group.
    NotFor4 = "not-for4" in "image",
    /// A group this reader does not know.
    UnknownGroup = "unknown-group" in "image",
    /// A chunk this reader does not know.
    UnknownChunk = "unknown-chunk" in "image",
    /// A tile block of unknown kind.
    UnknownTileBlock = "unknown-tile-block" in "image",
    /// A tile outside the image or repeated.
    UnexpectedTile = "unexpected-tile" in "image",
    /// Fields of a chunk this reader does not decode.
    UnparsedFields = "unparsed-fields" in "image",
    /// A connection chunk that does not decode.
    MbBadConnection = "mb-bad-connection" in "mb",
    /// A relationship chunk that does not decode.
    MbBadRelationship = "mb-bad-relationship" in "mb",
    /// A chunk of a binary scene this reader does not know.
    MbUnknownChunk = "mb-unknown-chunk" in "mb",
    /// A node type id not in the type table.
    MbUnknownTypeId = "mb-unknown-type-id" in "mb",
    /// A group of a binary scene this reader does not know.
    MbUnknownGroup = "mb-unknown-group" in "mb",
    /// Binary data that could not be expressed in the ASCII conversion.
    MbNotConverted = "mb-not-converted" in "mb",
    /// A version this reader does not know.
    Version = "version" in "anim",
    /// A weighted keyword in an animVersion 1.0 file.
    WeightedIn10 = "weighted-in-1.0" in "anim",
    /// A single '/' where a comment was meant.
    LoneSlash = "lone-slash" in "anim",
    /// A statement without its ';'.
    MissingSemicolon = "missing-semicolon" in "anim",
    /// A block without its '{' or '}'.
    MissingBrace = "missing-brace" in "anim",
    /// A number that does not parse.
    BadNumber = "bad-number" in "anim",
    /// An integer that does not parse.
    BadInteger = "bad-integer" in "anim",
    /// A keyword without its value.
    MissingValue = "missing-value" in "anim",
    /// More values than the statement takes.
    ExtraValue = "extra-value" in "anim",
    /// No version line at the start.
    MissingVersion = "missing-version" in "anim",
    /// A unit line is missing; Maya's default is assumed.
    DefaultUnits = "default-units" in "anim",
    /// A header line after the first curve.
    HeaderInBody = "header-in-body" in "anim",
    /// A keyword this format does not have.
    UnknownKeyword = "unknown-keyword" in "anim",
    /// A unit name Maya does not know.
    UnknownUnit = "unknown-unit" in "anim",
    /// A line with the wrong number of fields.
    FieldCount = "field-count" in "anim",
    /// A curve header without its animData block.
    MissingAnimData = "missing-anim-data" in "anim",
    /// A placeholder line without a node name.
    NamelessPlaceholder = "nameless-placeholder" in "anim",
    /// A ';' where none belongs.
    StraySemicolon = "stray-semicolon" in "anim",
    /// An animData block without keys.
    MissingKeys = "missing-keys" in "anim",
    /// A word where none belongs.
    StrayToken = "stray-token" in "anim",
    /// Keys whose times do not increase.
    KeysOutOfOrder = "keys-out-of-order" in "anim",
    /// A key flag that is not 0 or 1.
    BadFlag = "bad-flag" in "anim",
    /// A word this reader does not know.
    UnknownWord = "unknown-word" in "anim",
    /// A global tangent type that cannot be applied per key.
    GlobalTangent = "global-tangent" in "anim",
    /// A tangent type Maya does not have.
    UnknownTangentType = "unknown-tangent-type" in "anim",
    /// A negative tangent weight.
    NegativeWeight = "negative-weight" in "anim",
    /// A node line without a name.
    MissingName = "missing-name" in "anim",
    /// A statement that does not parse.
    Syntax = "syntax" in "ascii",
    /// The file ends inside a statement.
    UnexpectedEnd = "unexpected-end" in "ascii",
    /// A relationship statement with unusable arguments.
    RelationshipArguments = "relationship-arguments" in "ascii",
    /// A statement that does not parse.
    UnparsableStatement = "unparsable-statement" in "ascii",
    /// A createNode without a node type.
    MissingType = "missing-type" in "ascii",
    /// A parent statement with unusable arguments.
    ParentArguments = "parent-arguments" in "ascii",
    /// A connectAttr or disconnectAttr with unusable arguments.
    LinkArguments = "link-arguments" in "ascii",
    /// A script node (code that runs when the file opens).
    ScriptNode = "script-node" in "ascii",
    /// A node used before its createNode.
    UsedBeforeCreated = "used-before-created" in "ascii",
    /// A MEL command Maya ASCII files do not use.
    UnknownCommand = "unknown-command" in "ascii",
    /// A flag the command does not have.
    UnknownFlag = "unknown-flag" in "ascii",
    /// A statement in an unusual section of the file.
    SectionOrder = "section-order" in "ascii",
    /// A setAttr whose value count disagrees with its -s size.
    ArraySize = "array-size" in "ascii",
    /// No "//Maya ASCII" first line.
    MissingSignature = "missing-signature" in "ascii",
    /// A codeset fileInfo this reader does not know.
    UnknownCodeset = "unknown-codeset" in "ascii",
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl serde::Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> serde::Deserialize<'de> for Code {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let id = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        Code::from_id(&id)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown diagnostic code {id:?}")))
    }
}

impl PartialEq<str> for Code {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for Code {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// A located finding of a checker or a lenient reader.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Diagnostic {
    pub severity: Severity,
    /// What the finding is about; serialised as its stable id.
    pub code: Code,
    pub location: Location,
    pub message: String,
}

impl Diagnostic {
    pub fn new(
        severity: Severity,
        code: Code,
        location: Location,
        message: impl Into<String>,
    ) -> Self {
        Diagnostic {
            severity,
            code,
            location,
            message: message.into(),
        }
    }

    pub fn error(code: Code, offset: u64, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, code, Location::at(offset), message)
    }

    pub fn warning(code: Code, offset: u64, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, code, Location::at(offset), message)
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} [{}]: {}",
            self.location, self.severity, self.code, self.message
        )
    }
}

/// The documentation table of every code (what `docs/diagnostics.md` holds between its
/// markers; a test keeps the two equal).
pub fn markdown_table() -> String {
    let mut out = String::from("| code | format | meaning |\n|---|---|---|\n");
    for code in Code::ALL {
        out.push_str(&format!(
            "| `{}` | {} | {} |\n",
            code.as_str(),
            code.area(),
            code.description()
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_unique_kebab_case_and_round_trip() {
        let mut seen = std::collections::HashSet::new();
        for &code in Code::ALL {
            let id = code.as_str();
            assert!(seen.insert(id), "{id} twice");
            assert!(
                id.bytes().all(|b| b.is_ascii_lowercase()
                    || b.is_ascii_digit()
                    || b == b'-'
                    || b == b'.'),
                "{id}"
            );
            assert_eq!(Code::from_id(id), Some(code));
            assert!(!code.description().is_empty());
        }
        assert!(Code::ALL.len() >= 80);
    }

    #[test]
    fn docs_table_is_current() {
        let docs = include_str!("../../../docs/diagnostics.md");
        let start = docs.find("<!-- codes:start -->\n").expect("start marker") + 21;
        let end = docs.find("<!-- codes:end -->").expect("end marker");
        assert_eq!(
            &docs[start..end],
            markdown_table(),
            "docs/diagnostics.md is stale: regenerate its table from mayaio::diagnostic::markdown_table"
        );
    }

    #[test]
    fn serialises_as_its_id() {
        let d = Diagnostic::error(Code::TooDeep, 3, "x");
        let json = serde_json::to_value(&d).unwrap();
        assert_eq!(json["code"], "too-deep");
        assert_eq!(json["severity"], "error");
    }
}
