//! `.anim` files (Maya's animImportExport plug-in, versions 1.0 and 1.1): the header, one
//! [`Entry`] per clipboard item (a curve connected to an attribute, or a placeholder for
//! an un-animated node in a hierarchy), reading ([`read()`]: strict or lenient, errors and
//! warnings at line:column) and writing ([`write()`]: the layout Maya's importer expects).
//!
//! Curves are held in internal units (seconds, cm, radians); the units a file states are
//! remembered so that writing it back uses them again.
//!
//! Fixed tangents carry an angle and a weight per tangent: the Bezier handle in polar
//! form, in the file's units — the handle spans `w·cos a` input units (frames) and `w·sin a`
//! output units, so the tangent vector is `x = 3·w·cos(a)·(seconds per frame)`,
//! `y = 3·w·sin(a)·(internal units per file unit)`. This follows Maya's importer, which
//! sets the scene's UI units to the file's before setting tangents by angle and weight
//! (medium confidence in the factor 3, which makes Maya's weights handle lengths). Files
//! from Maya 2.x (`mayaVersion 2.*`) measured the polar form in seconds and internal
//! units; the reader and writer convert those as Maya 3+ does.

pub(in crate::anim) mod lexer;
pub mod read;
pub mod write;

pub use read::{read, read_bytes, ReadOptions, Strictness};
pub use write::{to_bytes, write, WriteOptions};

use super::curve::Curve;
use super::types::{InputKind, OutputKind};
use crate::units::{AngularUnit, LinearUnit, TimeUnit, Units};

/// The latest format version, which adds `weighted` and the breakdown flag.
pub const ANIM_VERSION: &str = "1.1";

/// The header of an `.anim` file. Units that the file does not state are `None` (Maya
/// then uses the scene's UI units; readers here use [`ReadOptions::default_units`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Header {
    /// `animVersion`: "1.0" or "1.1".
    pub anim_version: String,
    /// `mayaVersion`: free text (everything up to the `;`).
    pub maya_version: String,
    #[serde(with = "unit_names::time")]
    pub time_unit: Option<TimeUnit>,
    #[serde(with = "unit_names::linear")]
    pub linear_unit: Option<LinearUnit>,
    #[serde(with = "unit_names::angular")]
    pub angular_unit: Option<AngularUnit>,
    /// Clipboard range of time-input curves, in frames of the file's time unit.
    pub start_time: Option<f64>,
    pub end_time: Option<f64>,
    /// Clipboard range of unitless-input curves.
    pub start_unitless: Option<f64>,
    pub end_unitless: Option<f64>,
}

impl Default for Header {
    fn default() -> Self {
        Header {
            anim_version: ANIM_VERSION.to_string(),
            maya_version: "2024".to_string(),
            time_unit: None,
            linear_unit: None,
            angular_unit: None,
            start_time: None,
            end_time: None,
            start_unitless: None,
            end_unitless: None,
        }
    }
}

/// The units a header (`.anim` or ATOM) states, with `defaults` for those it does not.
pub(in crate::anim) fn stated_units(
    time: Option<&TimeUnit>,
    linear: Option<LinearUnit>,
    angular: Option<AngularUnit>,
    defaults: &Units,
) -> Units {
    Units {
        time: time.cloned().unwrap_or_else(|| defaults.time.clone()),
        linear: linear.unwrap_or(defaults.linear),
        angular: angular.unwrap_or(defaults.angular),
    }
}

impl Header {
    /// The header's units, with `defaults` for those it does not state.
    pub fn units(&self, defaults: &Units) -> Units {
        stated_units(
            self.time_unit.as_ref(),
            self.linear_unit,
            self.angular_unit,
            defaults,
        )
    }

    /// True for files written by Maya 2.x, whose tangent angles use the old convention.
    pub fn is_maya2(&self) -> bool {
        self.maya_version.trim().starts_with("2.")
    }
}

/// The unit a curve's values are written in.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputUnit {
    Linear(LinearUnit),
    Angular(AngularUnit),
    Time(TimeUnit),
    Unitless,
}

impl OutputUnit {
    pub fn name(&self) -> String {
        match self {
            OutputUnit::Linear(u) => u.name().to_string(),
            OutputUnit::Angular(u) => u.name().to_string(),
            OutputUnit::Time(u) => u.name().to_string(),
            OutputUnit::Unitless => "unitless".to_string(),
        }
    }

    /// Parses a unit name for a curve of `output` kind.
    pub fn parse(output: OutputKind, name: &str) -> Option<Self> {
        match output {
            OutputKind::Linear => LinearUnit::parse(name).map(OutputUnit::Linear),
            OutputKind::Angular => AngularUnit::parse(name).map(OutputUnit::Angular),
            OutputKind::Time => TimeUnit::parse(name).map(OutputUnit::Time),
            OutputKind::Unitless => (name == "unitless").then_some(OutputUnit::Unitless),
        }
    }
}

impl serde::Serialize for OutputUnit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name())
    }
}

/// A curve as an `.anim` file holds it: the curve (internal units) and the units the file
/// stated for it, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct FileCurve {
    pub curve: Curve,
    /// `inputUnit` (time-input curves).
    pub input_unit: Option<TimeUnit>,
    /// `outputUnit`.
    pub output_unit: Option<OutputUnit>,
    /// `tangentAngleUnit`.
    pub tangent_angle_unit: Option<AngularUnit>,
}

impl FileCurve {
    pub fn new(curve: Curve) -> Self {
        FileCurve {
            curve,
            input_unit: None,
            output_unit: None,
            tangent_angle_unit: None,
        }
    }

    /// The units the values are written in: the curve's own, else the header's.
    pub fn file_units(&self, header: &Units) -> CurveUnits {
        curve_units(
            self.curve.input(),
            self.curve.output(),
            self.input_unit.as_ref(),
            self.output_unit.as_ref(),
            self.tangent_angle_unit,
            header,
        )
    }
}

/// The units of a curve of `input` and `output` kind: those it states, else the header's.
pub fn curve_units(
    input: InputKind,
    output: OutputKind,
    input_unit: Option<&TimeUnit>,
    output_unit: Option<&OutputUnit>,
    tangent_angle_unit: Option<AngularUnit>,
    header: &Units,
) -> CurveUnits {
    let input = match input {
        InputKind::Time => Some(input_unit.cloned().unwrap_or_else(|| header.time.clone())),
        InputKind::Unitless => None,
    };
    let output = output_unit.cloned().unwrap_or_else(|| match output {
        OutputKind::Linear => OutputUnit::Linear(header.linear),
        OutputKind::Angular => OutputUnit::Angular(header.angular),
        OutputKind::Time => OutputUnit::Time(header.time.clone()),
        OutputKind::Unitless => OutputUnit::Unitless,
    });
    CurveUnits {
        input,
        output,
        tangent_angle: tangent_angle_unit.unwrap_or(header.angular),
    }
}

/// The resolved units of one curve in a file.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveUnits {
    /// `None` for unitless input.
    pub input: Option<TimeUnit>,
    pub output: OutputUnit,
    pub tangent_angle: AngularUnit,
}

impl CurveUnits {
    /// Internal input units (seconds) per file input unit.
    pub fn input_factor(&self) -> f64 {
        self.input.as_ref().map_or(1.0, |u| u.seconds())
    }

    /// An internal input value (seconds) in file units (frames), snapped through whole
    /// ticks when it lies on Maya's tick grid.
    pub fn input_in_file(&self, seconds: f64) -> f64 {
        match &self.input {
            Some(unit) => write::seconds_to_units(seconds, unit),
            None => seconds,
        }
    }

    /// Internal output units per file output unit.
    pub fn output_factor(&self) -> f64 {
        match &self.output {
            OutputUnit::Linear(u) => u.to_cm(),
            OutputUnit::Angular(u) => u.to_rad(),
            OutputUnit::Time(u) => u.seconds(),
            OutputUnit::Unitless => 1.0,
        }
    }
}

/// Where an entry sits: its channel ([`Entry::channel`]) and its place on the clipboard,
/// the fields every shape of an entry shows in this order: the JSON form
/// ([`crate::anim::json`], which flattens it), `anim info`'s curves
/// ([`crate::report::anim::CurveInfo`]) and Python's `Entry`. For an ATOM attribute, the
/// binding fills it from the node block.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct EntryPlace {
    /// `node.leaf`, the attribute name or the node name ([`Entry::channel`]); derived from
    /// the other fields, so it is not read back.
    #[serde(default, skip_deserializing)]
    pub channel: String,
    pub attribute: Option<String>,
    pub leaf: Option<String>,
    pub node: Option<String>,
    #[serde(default)]
    pub row: u32,
    #[serde(default)]
    pub child: u32,
    #[serde(default)]
    pub attr: u32,
}

impl EntryPlace {
    /// The entry at this place, holding `curve` (None: a placeholder), read at `line`.
    pub fn into_entry(self, curve: Option<FileCurve>, line: u32) -> Entry {
        Entry {
            node: self.node,
            attribute: self.attribute,
            leaf: self.leaf,
            row: self.row,
            child: self.child,
            attr: self.attr,
            curve,
            line,
        }
    }
}

/// One clipboard item: `anim` line plus, unless it is a placeholder, its curve.
/// (Equality ignores [`Entry::line`], which only says where it was read.)
///
/// It serialises as its place on the clipboard (`node`, `attribute`, `row`, `child`,
/// `attr`), the fields reports show for it ([`crate::report::anim::ExportEntry`] flattens
/// it); the whole entry, curve included, is the JSON of [`crate::anim::json`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct Entry {
    /// The node name, when the line names it (always, for placeholders).
    pub node: Option<String>,
    /// The full attribute name (`rotate.rotateX`); `None` for an unconnected curve or a
    /// placeholder.
    pub attribute: Option<String>,
    /// The leaf attribute name (`rotateX`), when the line names it.
    #[serde(skip)]
    pub leaf: Option<String>,
    /// Clipboard addressing: row (object), child (hierarchy depth), attr (attribute index).
    pub row: u32,
    pub child: u32,
    pub attr: u32,
    /// `None` for a placeholder object.
    #[serde(skip)]
    pub curve: Option<FileCurve>,
    /// Line of the `anim` statement in the file it came from (0 when built in memory).
    #[serde(skip)]
    pub line: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        (
            &self.attribute,
            &self.leaf,
            &self.node,
            self.row,
            self.child,
            self.attr,
            &self.curve,
        ) == (
            &o.attribute,
            &o.leaf,
            &o.node,
            o.row,
            o.child,
            o.attr,
            &o.curve,
        )
    }
}

impl Entry {
    /// A curve connected to `node.attribute`.
    pub fn new(node: &str, attribute: &str, curve: FileCurve) -> Self {
        let leaf = attribute
            .rsplit('.')
            .next()
            .unwrap_or(attribute)
            .to_string();
        Entry {
            attribute: Some(attribute.to_string()),
            leaf: Some(leaf),
            node: Some(node.to_string()),
            row: 0,
            child: 0,
            attr: 0,
            curve: Some(curve),
            line: 0,
        }
    }

    /// A placeholder for an un-animated node.
    pub fn placeholder(node: &str, row: u32, child: u32) -> Self {
        Entry {
            attribute: None,
            leaf: None,
            node: Some(node.to_string()),
            row,
            child,
            attr: 0,
            curve: None,
            line: 0,
        }
    }

    pub fn is_placeholder(&self) -> bool {
        self.curve.is_none()
    }

    /// The channel name: `node.leaf` when both are known, else the attribute name, else
    /// the node name.
    pub fn channel(&self) -> String {
        match (&self.node, &self.leaf, &self.attribute) {
            (Some(n), Some(l), _) if self.curve.is_some() => format!("{n}.{l}"),
            (_, _, Some(a)) => a.clone(),
            (Some(n), _, _) => n.clone(),
            _ => String::new(),
        }
    }

    /// Its channel and place ([`EntryPlace`]).
    pub fn place(&self) -> EntryPlace {
        EntryPlace {
            channel: self.channel(),
            attribute: self.attribute.clone(),
            leaf: self.leaf.clone(),
            node: self.node.clone(),
            row: self.row,
            child: self.child,
            attr: self.attr,
        }
    }
}

/// A whole `.anim` file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AnimFile {
    pub header: Header,
    pub entries: Vec<Entry>,
}

impl AnimFile {
    /// The entries that hold curves.
    pub fn curves(&self) -> impl Iterator<Item = (&Entry, &FileCurve)> {
        self.entries
            .iter()
            .filter_map(|e| e.curve.as_ref().map(|c| (e, c)))
    }

    /// Finds a curve by channel name (`node.leaf`), attribute name, or index among the
    /// curves (`#3` or `3`).
    pub fn find(&self, name: &str) -> Option<(&Entry, &FileCurve)> {
        let index = name.strip_prefix('#').unwrap_or(name).parse::<usize>().ok();
        if let Some(i) = index {
            return self.curves().nth(i);
        }
        self.curves()
            .find(|(e, _)| e.channel() == name)
            .or_else(|| {
                self.curves()
                    .find(|(e, _)| e.attribute.as_deref() == Some(name))
            })
            .or_else(|| self.curves().find(|(e, _)| e.leaf.as_deref() == Some(name)))
    }

    /// Every curve `name` selects, in file order, the way `ls` selects nodes:
    /// - what [`AnimFile::find`] finds (a channel, attribute, leaf or index): that curve;
    /// - a glob (`*`, `?`) over channel names, namespaces and DAG paths included, also
    ///   tried on the name without its DAG path: `*:IKLeg_R.translateY` is that channel in
    ///   every namespace, `rig:*.rotate?` every rotation of the `rig` namespace;
    /// - a short name, the node without its namespaces and DAG path
    ///   (`IKLeg_R.translateY` for `rig:IKLeg_R.translateY`), when exactly one curve has it.
    ///
    /// Errors name what was looked for: nothing matched (with some channel names), or a
    /// short name that several curves share (with them).
    pub fn select(&self, name: &str) -> crate::Result<Vec<(&Entry, &FileCurve)>> {
        use crate::names::glob_match;
        if let Some(hit) = self.find(name) {
            return Ok(vec![hit]);
        }
        let hits: Vec<(&Entry, &FileCurve)> = if name.contains(['*', '?']) {
            self.curves()
                .filter(|(e, _)| {
                    let channel = e.channel();
                    glob_match(name.as_bytes(), channel.as_bytes())
                        || glob_match(name.as_bytes(), without_path(&channel).as_bytes())
                })
                .collect()
        } else {
            let hits: Vec<_> = self
                .curves()
                .filter(|(e, _)| short_channel(&e.channel()) == name)
                .collect();
            if hits.len() > 1 {
                let names: Vec<String> = hits.iter().map(|(e, _)| e.channel()).collect();
                return Err(crate::Error::Invalid(format!(
                    "{name:?} names {} curves: {} (give the namespace or a glob)",
                    hits.len(),
                    names.join(", ")
                )));
            }
            hits
        };
        if hits.is_empty() {
            let known: Vec<String> = self.curves().map(|(e, _)| e.channel()).take(20).collect();
            return Err(crate::Error::Invalid(format!(
                "no curve {name:?} (curves: {})",
                known.join(", ")
            )));
        }
        Ok(hits)
    }
}

/// A channel name without the DAG path of its node (`|grp|rig:a.tx` -> `rig:a.tx`).
fn without_path(channel: &str) -> &str {
    let (node, _) = channel.split_once('.').unwrap_or((channel, ""));
    match node.rfind('|') {
        Some(i) => &channel[i + 1..],
        None => channel,
    }
}

/// A channel name with its node's short name: no DAG path, no namespaces
/// (`|grp|rig:a.tx` -> `a.tx`).
fn short_channel(channel: &str) -> &str {
    let channel = without_path(channel);
    let (node, _) = channel.split_once('.').unwrap_or((channel, ""));
    match node.rfind(':') {
        Some(i) => &channel[i + 1..],
        None => channel,
    }
}

/// serde helpers: units as their Maya names.
mod unit_names {
    macro_rules! unit_module {
        ($name:ident, $ty:ty) => {
            pub mod $name {
                use serde::{Deserialize, Deserializer, Serializer};
                pub fn serialize<S: Serializer>(u: &Option<$ty>, s: S) -> Result<S::Ok, S::Error> {
                    match u {
                        Some(u) => s.serialize_some(u.name()),
                        None => s.serialize_none(),
                    }
                }
                pub fn deserialize<'de, D: Deserializer<'de>>(
                    d: D,
                ) -> Result<Option<$ty>, D::Error> {
                    let name: Option<String> = Option::deserialize(d)?;
                    name.map(|n| {
                        <$ty>::parse(&n)
                            .ok_or_else(|| serde::de::Error::custom(format!("unknown unit {n:?}")))
                    })
                    .transpose()
                }
            }
        };
    }
    unit_module!(time, crate::units::TimeUnit);
    unit_module!(linear, crate::units::LinearUnit);
    unit_module!(angular, crate::units::AngularUnit);
}

#[cfg(test)]
mod select_tests {
    use super::*;

    /// Issue 15: channel names with namespace wildcards and unambiguous short names.
    #[test]
    fn channels_by_glob_namespace_wildcard_and_short_name() {
        let mut text = String::from(
            "animVersion 1.1;\nmayaVersion 2024;\ntimeUnit film;\nlinearUnit cm;\nangularUnit deg;\n",
        );
        let channels = [
            ("rig:IKLeg_R", "translateY", 0),
            ("rig2:IKLeg_R", "translateY", 1),
            ("rig:IKLeg_L", "translateY", 2),
            ("rig:Main", "rotateX", 3),
        ];
        for (node, leaf, row) in channels {
            text.push_str(&format!(
                "anim translate.{leaf} {leaf} {node} {row} 0 0;\nanimData {{\n  input time;\n  output linear;\n  weighted 0;\n  preInfinity constant;\n  postInfinity constant;\n  keys {{\n    1 0 linear linear 1 1 0;\n    10 {row} linear linear 1 1 0;\n  }}\n}}\n"
            ));
        }
        let (file, _) = read_bytes(text.as_bytes(), &ReadOptions::default()).unwrap();
        let names = |pattern: &str| -> Vec<String> {
            file.select(pattern)
                .unwrap()
                .into_iter()
                .map(|(e, _)| e.channel())
                .collect()
        };
        assert_eq!(
            names("*:IKLeg_R.translateY"),
            ["rig:IKLeg_R.translateY", "rig2:IKLeg_R.translateY"]
        );
        assert_eq!(names("rig:IKLeg_?.translateY").len(), 2);
        assert_eq!(names("rig:IKLeg_R.translateY"), ["rig:IKLeg_R.translateY"]);
        // Short names: unique ones resolve, shared ones are refused with the candidates.
        assert_eq!(names("IKLeg_L.translateY"), ["rig:IKLeg_L.translateY"]);
        assert_eq!(names("Main.rotateX"), ["rig:Main.rotateX"]);
        let err = file.select("IKLeg_R.translateY").unwrap_err().to_string();
        assert!(
            err.contains("2 curves") && err.contains("rig2:IKLeg_R"),
            "{err}"
        );
        let err = file.select("*:Nope.tx").unwrap_err().to_string();
        assert!(
            err.contains("no curve") && err.contains("rig:Main.rotateX"),
            "{err}"
        );
        assert_eq!(short_channel("|grp|rig:a.tx"), "a.tx");
        assert_eq!(without_path("|grp|rig:a.tx"), "rig:a.tx");
        assert_eq!(short_channel("a:b:c.t.x"), "c.t.x");
    }
}
