//! The commands of the Maya ASCII grammar and the flags Maya writes for each, with their
//! arity (how many arguments follow the flag).
//!
//! The tables cover every flag seen in a census of real files plus the documented flags of
//! each command that a file may plausibly carry. A flag missing from a table is kept as an
//! "unknown flag" that takes no arguments: the bytes always survive, only the grouping of
//! the following tokens is a guess.

/// A statement's command word, classified.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[repr(u8)]
pub enum Command {
    File = 0,
    Requires,
    CurrentUnit,
    FileInfo,
    CreateNode,
    Rename,
    SetAttr,
    AddAttr,
    Parent,
    Select,
    ConnectAttr,
    DisconnectAttr,
    Relationship,
    LockNode,
    DataStructure,
    ApplyMetadata,
    Instanceable,
    /// Any other word: not part of the Maya ASCII grammar. Maya would execute it as MEL;
    /// mayaio keeps it as opaque bytes and never runs it.
    Other,
}

/// Every command of the grammar, in the order of [`Command`]'s discriminants.
pub const ALL_COMMANDS: [Command; 18] = [
    Command::File,
    Command::Requires,
    Command::CurrentUnit,
    Command::FileInfo,
    Command::CreateNode,
    Command::Rename,
    Command::SetAttr,
    Command::AddAttr,
    Command::Parent,
    Command::Select,
    Command::ConnectAttr,
    Command::DisconnectAttr,
    Command::Relationship,
    Command::LockNode,
    Command::DataStructure,
    Command::ApplyMetadata,
    Command::Instanceable,
    Command::Other,
];

impl Command {
    /// Classifies a command word.
    #[inline]
    pub fn from_word(word: &[u8]) -> Command {
        match word {
            b"setAttr" => Command::SetAttr,
            b"connectAttr" => Command::ConnectAttr,
            b"createNode" => Command::CreateNode,
            b"rename" => Command::Rename,
            b"addAttr" => Command::AddAttr,
            b"select" => Command::Select,
            b"relationship" => Command::Relationship,
            b"fileInfo" => Command::FileInfo,
            b"requires" => Command::Requires,
            b"currentUnit" => Command::CurrentUnit,
            b"dataStructure" => Command::DataStructure,
            b"file" => Command::File,
            b"lockNode" => Command::LockNode,
            b"applyMetadata" => Command::ApplyMetadata,
            b"instanceable" => Command::Instanceable,
            b"parent" => Command::Parent,
            b"disconnectAttr" => Command::DisconnectAttr,
            _ => Command::Other,
        }
    }

    /// From the `repr(u8)` value; out-of-range values are [`Command::Other`].
    #[inline]
    pub fn from_u8(v: u8) -> Command {
        ALL_COMMANDS
            .get(v as usize)
            .copied()
            .unwrap_or(Command::Other)
    }

    /// The command word (`"other"` for [`Command::Other`]; the real word is in the text).
    pub fn name(self) -> &'static str {
        match self {
            Command::File => "file",
            Command::Requires => "requires",
            Command::CurrentUnit => "currentUnit",
            Command::FileInfo => "fileInfo",
            Command::CreateNode => "createNode",
            Command::Rename => "rename",
            Command::SetAttr => "setAttr",
            Command::AddAttr => "addAttr",
            Command::Parent => "parent",
            Command::Select => "select",
            Command::ConnectAttr => "connectAttr",
            Command::DisconnectAttr => "disconnectAttr",
            Command::Relationship => "relationship",
            Command::LockNode => "lockNode",
            Command::DataStructure => "dataStructure",
            Command::ApplyMetadata => "applyMetadata",
            Command::Instanceable => "instanceable",
            Command::Other => "other",
        }
    }

    /// Parses a command name as written by [`Command::name`] (or any grammar word).
    pub fn from_name(name: &str) -> Option<Command> {
        match Command::from_word(name.as_bytes()) {
            Command::Other if name != "other" => None,
            c => Some(c),
        }
    }

    /// True for commands that set the "current node" for the statements after them.
    #[inline]
    pub fn sets_current_node(self) -> bool {
        matches!(self, Command::CreateNode | Command::Select)
    }

    /// True for commands Maya writes indented under a createNode/select and that act on
    /// the current node when they name no node themselves.
    pub fn acts_on_current_node(self) -> bool {
        matches!(
            self,
            Command::SetAttr
                | Command::AddAttr
                | Command::Rename
                | Command::LockNode
                | Command::Instanceable
        )
    }

    /// True for the commands of the Maya ASCII grammar (everything but [`Command::Other`]).
    pub fn is_grammar(self) -> bool {
        self != Command::Other
    }

    /// The flags Maya writes for this command.
    pub fn flags(self) -> &'static [FlagSpec] {
        match self {
            Command::File => FILE_FLAGS,
            Command::Requires => REQUIRES_FLAGS,
            Command::CurrentUnit => CURRENT_UNIT_FLAGS,
            Command::FileInfo => FILE_INFO_FLAGS,
            Command::CreateNode => CREATE_NODE_FLAGS,
            Command::Rename => RENAME_FLAGS,
            Command::SetAttr => SET_ATTR_FLAGS,
            Command::AddAttr => ADD_ATTR_FLAGS,
            Command::Parent => PARENT_FLAGS,
            Command::Select => SELECT_FLAGS,
            Command::ConnectAttr => CONNECT_ATTR_FLAGS,
            Command::DisconnectAttr => DISCONNECT_ATTR_FLAGS,
            Command::Relationship => RELATIONSHIP_FLAGS,
            Command::LockNode => LOCK_NODE_FLAGS,
            Command::DataStructure => DATA_STRUCTURE_FLAGS,
            Command::ApplyMetadata => APPLY_METADATA_FLAGS,
            Command::Instanceable => INSTANCEABLE_FLAGS,
            Command::Other => &[],
        }
    }

    /// Looks a flag up by its short or long name (without the dash).
    pub fn flag(self, name: &[u8]) -> Option<&'static FlagSpec> {
        self.flags()
            .iter()
            .find(|f| f.short.as_bytes() == name || f.long.as_bytes() == name)
    }
}

impl std::fmt::Display for Command {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One flag of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FlagSpec {
    /// Short name without the dash (`n`), the form Maya writes.
    pub short: &'static str,
    /// Long name without the dash (`name`).
    pub long: &'static str,
    /// Number of arguments after the flag.
    pub arity: u8,
}

const fn f(short: &'static str, long: &'static str, arity: u8) -> FlagSpec {
    FlagSpec { short, long, arity }
}

const FILE_FLAGS: &[FlagSpec] = &[
    f("r", "reference", 0),
    f("rdi", "referenceDepthInfo", 1),
    f("ns", "namespace", 1),
    f("rfn", "referenceNode", 1),
    f("op", "options", 1),
    f("typ", "type", 1),
    f("dr", "deferReference", 1),
    f("rpr", "renamingPrefix", 1),
    f("shd", "sharedNodes", 1),
    f("lcu", "lockContainerUnpublished", 1),
    f("lck", "lockReference", 0),
    f("lf", "lockFile", 1),
    f("gl", "groupLocator", 0),
    f("gr", "groupReference", 0),
    f("gn", "groupName", 1),
    f("iv", "ignoreVersion", 0),
    f("f", "force", 0),
    f("i", "import", 0),
    f("o", "open", 0),
    f("pr", "preserveReferences", 0),
    f("dns", "defaultNamespace", 0),
    f("mnc", "mergeNamespacesOnClash", 1),
    f("lnr", "loadNoReferences", 0),
    f("lar", "loadAllReferences", 0),
    f("lad", "loadAllDeferred", 1),
    f("lrd", "loadReferenceDepth", 1),
    f("lr", "loadReference", 1),
    f("ur", "unloadReference", 1),
    f("srf", "sharedReferenceFile", 0),
    f("esn", "executeScriptNodes", 1),
    f("pmt", "prompt", 1),
    f("rnn", "returnNewNodes", 0),
    f("uns", "usingNamespaces", 1),
    f("pns", "parentNamespace", 0),
    f("an", "absoluteName", 0),
    f("ra", "relativeNamespace", 1),
];

const REQUIRES_FLAGS: &[FlagSpec] = &[f("nt", "nodeType", 1), f("dt", "dataType", 1)];

const CURRENT_UNIT_FLAGS: &[FlagSpec] = &[
    f("l", "linear", 1),
    f("a", "angle", 1),
    f("t", "time", 1),
    f("f", "fullName", 0),
    f("ua", "updateAnimation", 1),
];

const FILE_INFO_FLAGS: &[FlagSpec] = &[f("rm", "remove", 1)];

const CREATE_NODE_FLAGS: &[FlagSpec] = &[
    f("n", "name", 1),
    f("p", "parent", 1),
    f("s", "shared", 0),
    f("ss", "skipSelect", 0),
];

const RENAME_FLAGS: &[FlagSpec] = &[f("uid", "uuid", 0), f("is", "ignoreShape", 0)];

const SET_ATTR_FLAGS: &[FlagSpec] = &[
    f("typ", "type", 1),
    f("s", "size", 1),
    f("k", "keyable", 1),
    f("l", "lock", 1),
    f("cb", "channelBox", 1),
    f("av", "alteredValue", 0),
    f("ca", "caching", 1),
    f("c", "clamp", 0),
    f("ch", "capacityHint", 1),
];

const ADD_ATTR_FLAGS: &[FlagSpec] = &[
    f("sn", "shortName", 1),
    f("ln", "longName", 1),
    f("nn", "niceName", 1),
    f("ci", "cachedInternally", 1),
    f("at", "attributeType", 1),
    f("dt", "dataType", 1),
    f("dv", "defaultValue", 1),
    f("k", "keyable", 1),
    f("h", "hidden", 1),
    f("min", "minValue", 1),
    f("max", "maxValue", 1),
    f("smn", "softMinValue", 1),
    f("smx", "softMaxValue", 1),
    f("hnv", "hasMinValue", 1),
    f("hxv", "hasMaxValue", 1),
    f("hsn", "hasSoftMinValue", 1),
    f("hsx", "hasSoftMaxValue", 1),
    f("p", "parent", 1),
    f("r", "readable", 1),
    f("w", "writable", 1),
    f("s", "storable", 1),
    f("nc", "numberOfChildren", 1),
    f("m", "multi", 0),
    f("im", "indexMatters", 1),
    f("en", "enumName", 1),
    f("uac", "usedAsColor", 0),
    f("uaf", "usedAsFilename", 1),
    f("uap", "usedAsProxy", 0),
    f("is", "internalSet", 1),
    f("dcb", "disconnectBehaviour", 1),
    f("ct", "category", 1),
    f("bt", "binaryTag", 1),
    f("pxy", "proxy", 1),
    f("fp", "fromPlugin", 0),
    f("ex", "exists", 0),
];

const PARENT_FLAGS: &[FlagSpec] = &[
    f("s", "shape", 0),
    f("nc", "noConnections", 0),
    f("r", "relative", 0),
    f("a", "absolute", 0),
    f("add", "addObject", 0),
    f("w", "world", 0),
    f("rm", "removeObject", 0),
    f("nis", "noInvScale", 0),
];

const SELECT_FLAGS: &[FlagSpec] = &[
    f("ne", "noExpand", 0),
    f("r", "replace", 0),
    f("add", "add", 0),
    f("af", "addFirst", 0),
    f("d", "deselect", 0),
    f("tgl", "toggle", 0),
    f("cl", "clear", 0),
    f("hi", "hierarchy", 0),
    f("all", "all", 0),
    f("adn", "allDependencyNodes", 0),
    f("ado", "allDagObjects", 0),
    f("vis", "visible", 0),
];

const CONNECT_ATTR_FLAGS: &[FlagSpec] = &[
    f("na", "nextAvailable", 0),
    f("f", "force", 0),
    f("l", "lock", 1),
    f("rd", "referenceDest", 1),
];

const DISCONNECT_ATTR_FLAGS: &[FlagSpec] = &[f("na", "nextAvailable", 0)];

const RELATIONSHIP_FLAGS: &[FlagSpec] = &[f("b", "break", 0)];

const LOCK_NODE_FLAGS: &[FlagSpec] = &[
    f("l", "lock", 1),
    f("ln", "lockName", 1),
    f("lu", "lockUnpublished", 1),
    f("ic", "ignoreComponents", 0),
];

const DATA_STRUCTURE_FLAGS: &[FlagSpec] = &[
    f("fmt", "format", 1),
    f("as", "asString", 1),
    f("af", "asFile", 1),
    f("n", "name", 1),
    f("rem", "remove", 0),
    f("rma", "removeAll", 0),
];

const APPLY_METADATA_FLAGS: &[FlagSpec] = &[
    f("fmt", "format", 1),
    f("v", "value", 1),
    f("sc", "scene", 0),
    f("cn", "channelName", 1),
    f("sn", "streamName", 1),
];

const INSTANCEABLE_FLAGS: &[FlagSpec] = &[
    f("a", "allow", 1),
    f("s", "shape", 1),
    f("r", "recursive", 0),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_round_trip_and_flags_resolve() {
        for c in ALL_COMMANDS {
            if c != Command::Other {
                assert_eq!(Command::from_word(c.name().as_bytes()), c);
                assert_eq!(Command::from_u8(c as u8), c);
            }
        }
        assert_eq!(Command::from_word(b"python"), Command::Other);
        assert_eq!(Command::SetAttr.flag(b"type").map(|f| f.arity), Some(1));
        assert_eq!(
            Command::CreateNode.flag(b"name").map(|f| f.short),
            Some("n")
        );
        assert_eq!(Command::ConnectAttr.flag(b"na").map(|f| f.arity), Some(0));
        assert!(Command::SetAttr.flag(b"zz").is_none());
    }

    #[test]
    fn short_names_are_unique_per_command() {
        for c in ALL_COMMANDS {
            let flags = c.flags();
            for (i, a) in flags.iter().enumerate() {
                for b in &flags[i + 1..] {
                    assert_ne!(a.short, b.short, "{c}");
                    assert_ne!(a.long, b.long, "{c}");
                }
            }
        }
    }
}
