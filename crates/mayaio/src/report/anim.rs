//! `mayaio anim info --json`: an `.anim` (or ATOM, or scene-exported) file's header and,
//! per curve, its channel, kinds, keys, ranges and units.

use serde::Serialize;

use crate::anim::atom::{AtomFile, AttrData};
use crate::anim::curve::TangentSources;
use crate::anim::file::{AnimFile, CurveUnits, Entry, EntryPlace, Header};
use crate::units::Units;

/// The units of a curve's input, output and tangent angles, by name.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct UnitNames {
    /// A time unit, or `unitless`.
    pub input: String,
    pub output: String,
    pub tangent_angle: String,
}

impl UnitNames {
    pub fn of(units: &CurveUnits) -> UnitNames {
        UnitNames {
            input: units
                .input
                .as_ref()
                .map_or("unitless".to_string(), |u| u.name().to_string()),
            output: units.output.name(),
            tangent_angle: units.tangent_angle.name().to_string(),
        }
    }
}

/// One curve (times in the file's time unit, values in its display units).
#[derive(Debug, Clone, Serialize)]
pub struct CurveInfo {
    /// Channel and clipboard place (`channel` ... `attr`), flattened.
    #[serde(flatten)]
    pub place: EntryPlace,
    pub input: &'static str,
    pub output: &'static str,
    pub weighted: bool,
    pub pre_infinity: &'static str,
    pub post_infinity: &'static str,
    pub keys: usize,
    pub time_range: Option<[f64; 2]>,
    pub value_range: Option<[f64; 2]>,
    pub units: UnitNames,
    /// The in and out tangent types the keys use, sorted, each once.
    pub tangent_types: Vec<&'static str>,
    pub approximate_tangents: bool,
    pub tangent_sources: TangentSources,
}

/// A placeholder object of the clipboard (a row without a curve).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Placeholder {
    pub node: Option<String>,
    pub row: u32,
    pub child: u32,
    pub attr: u32,
}

/// A node block of an ATOM file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct AtomNodeInfo {
    pub name: String,
    pub kind: crate::anim::atom::NodeKind,
    pub depth: u32,
    pub children: u32,
    pub attributes: usize,
}

/// What an ATOM entry that is not a curve holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum AtomValues {
    /// A static value's words.
    Static(Vec<String>),
    /// A baked channel's number of values.
    Cached(usize),
}

/// An ATOM entry that is not a curve (static value, baked channel).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct AtomValue {
    pub channel: String,
    /// `static` or `cached`.
    pub kind: &'static str,
    pub layer: Option<String>,
    pub values: AtomValues,
}

/// Curves, static values and baked channels of an ATOM file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct AtomCounts {
    pub curves: usize,
    #[serde(rename = "static")]
    pub statics: usize,
    pub cached: usize,
}

/// The ATOM-only part: the header's scene and range, node blocks, entries that are not
/// curves.
#[derive(Debug, Clone, Serialize)]
pub struct AtomInfo {
    pub atom_version: String,
    pub maya_version: String,
    pub scene_file: Option<String>,
    pub start_time: Option<f64>,
    pub end_time: Option<f64>,
    pub layers: Vec<String>,
    pub nodes: Vec<AtomNodeInfo>,
    pub counts: AtomCounts,
    pub values: Vec<AtomValue>,
    /// Bytes of the embedded edits file (`offlineFileData`), when there is one.
    pub embedded_edits: Option<usize>,
}

impl AtomInfo {
    pub fn of(file: &AtomFile) -> AtomInfo {
        let h = &file.header;
        let (curves, statics, cached) = file.counts();
        let mut values = Vec::new();
        for n in &file.nodes {
            for attr in &n.attributes {
                let v = match &attr.data {
                    AttrData::Static(words) => AtomValues::Static(words.clone()),
                    AttrData::Cached(v) => AtomValues::Cached(v.len()),
                    AttrData::Curve(_) => continue,
                };
                values.push(AtomValue {
                    channel: format!("{}.{}", n.name, attr.leaf),
                    kind: attr.data.keyword(),
                    layer: attr.layer.clone(),
                    values: v,
                });
            }
        }
        AtomInfo {
            atom_version: h.atom_version.clone(),
            maya_version: h.maya_version.clone(),
            scene_file: h.scene_file.clone(),
            start_time: h.start_time,
            end_time: h.end_time,
            layers: file.layers.clone(),
            nodes: file
                .nodes
                .iter()
                .map(|n| AtomNodeInfo {
                    name: n.name.clone(),
                    kind: n.kind,
                    depth: n.depth,
                    children: n.child_count,
                    attributes: n.attributes.len(),
                })
                .collect(),
            counts: AtomCounts {
                curves,
                statics,
                cached,
            },
            values,
            embedded_edits: file.offline_data.as_ref().map(Vec::len),
        }
    }
}

/// `mayaio anim info --json`.
#[derive(Debug, Clone, Serialize)]
pub struct AnimInfo {
    pub file: String,
    /// `anim` or `atom`.
    pub kind: &'static str,
    pub header: Header,
    pub curves: Vec<CurveInfo>,
    pub placeholders: Vec<Placeholder>,
    /// Set for ATOM files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub atom: Option<AtomInfo>,
}

impl AnimInfo {
    /// The report of `file` (named `name`; `atom` when it was read from an ATOM file).
    pub fn of(name: &str, file: &AnimFile, atom: Option<&AtomFile>) -> AnimInfo {
        let header = file.header.units(&Units::default());
        let mut curves = Vec::new();
        let mut placeholders = Vec::new();
        for e in &file.entries {
            let Some(fc) = &e.curve else {
                placeholders.push(Placeholder {
                    node: e.node.clone(),
                    row: e.row,
                    child: e.child,
                    attr: e.attr,
                });
                continue;
            };
            let c = &fc.curve;
            let units = fc.file_units(&header);
            let vy = units.output_factor();
            let mut types: Vec<&'static str> = c
                .keys()
                .iter()
                .flat_map(|k| [k.in_type.name(), k.out_type.name()])
                .collect();
            types.sort_unstable();
            types.dedup();
            curves.push(CurveInfo {
                place: e.place(),
                input: c.input().name(),
                output: c.output().name(),
                weighted: c.is_weighted(),
                pre_infinity: c.pre_infinity().name(),
                post_infinity: c.post_infinity().name(),
                keys: c.len(),
                time_range: c
                    .time_range()
                    .map(|(a, b)| [units.input_in_file(a), units.input_in_file(b)]),
                value_range: c.value_range().map(|(a, b)| [a / vy, b / vy]),
                units: UnitNames::of(&units),
                tangent_types: types,
                approximate_tangents: c.has_approximate_tangents(),
                tangent_sources: c.tangent_sources(),
            });
        }
        AnimInfo {
            file: name.to_string(),
            kind: if atom.is_some() { "atom" } else { "anim" },
            header: file.header.clone(),
            curves,
            placeholders,
            atom: atom.map(AtomInfo::of),
        }
    }
}

/// Units of an evaluated curve: `internal` (seconds, internal units) or the file's.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum EvalUnits {
    /// The string `internal`.
    Internal(&'static str),
    File(UnitNames),
}

/// One evaluated curve.
#[derive(Debug, Clone, Serialize)]
pub struct EvalCurve {
    pub channel: String,
    pub units: EvalUnits,
    /// One value per time.
    pub values: Vec<f64>,
}

/// `mayaio anim eval --json`: the times and each curve's values at them.
#[derive(Debug, Clone, Serialize)]
pub struct EvalReport {
    pub times: Vec<f64>,
    pub curves: Vec<EvalCurve>,
}

impl EvalReport {
    /// The report of `curves` (channel, file units, values); `internal` when times and
    /// values are in seconds and internal units.
    pub fn of<'a>(
        times: &[f64],
        curves: impl IntoIterator<Item = (&'a str, &'a CurveUnits, &'a [f64])>,
        internal: bool,
    ) -> EvalReport {
        EvalReport {
            times: times.to_vec(),
            curves: curves
                .into_iter()
                .map(|(channel, units, values)| EvalCurve {
                    channel: channel.to_string(),
                    units: if internal {
                        EvalUnits::Internal("internal")
                    } else {
                        EvalUnits::File(UnitNames::of(units))
                    },
                    values: values.to_vec(),
                })
                .collect(),
        }
    }
}

/// An entry of an exported clipboard: its channel, the entry's place (node, attribute,
/// row, child, attr: [`Entry`]'s own fields, flattened), its key count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportEntry {
    pub channel: String,
    #[serde(flatten)]
    pub entry: Entry,
    /// Keys of the curve (None for a placeholder).
    pub keys: Option<usize>,
    pub placeholder: bool,
}

/// A curve not exported, with the reason.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SkippedCurve {
    pub curve: String,
    pub reason: String,
}

/// `mayaio anim export --json`.
#[derive(Debug, Clone, Serialize)]
pub struct ExportReport {
    pub scene: String,
    pub output: String,
    pub entries: Vec<ExportEntry>,
    pub skipped: Vec<SkippedCurve>,
}

impl ExportReport {
    /// The report of `file` exported from `scene` to `output`; the `skipped` curves were
    /// left out for `reason`.
    pub fn of(
        scene: &str,
        output: &str,
        file: &AnimFile,
        skipped: &[String],
        reason: &str,
    ) -> ExportReport {
        ExportReport {
            scene: scene.to_string(),
            output: output.to_string(),
            entries: file
                .entries
                .iter()
                .map(|e| ExportEntry {
                    channel: e.channel(),
                    entry: e.clone(),
                    keys: e.curve.as_ref().map(|c| c.curve.len()),
                    placeholder: e.is_placeholder(),
                })
                .collect(),
            skipped: skipped
                .iter()
                .map(|curve| SkippedCurve {
                    curve: curve.clone(),
                    reason: reason.to_string(),
                })
                .collect(),
        }
    }
}

/// A curve node pasted onto a plug.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct PastedCurve {
    pub plug: String,
    pub curve: String,
}

/// A channel not pasted, with the reason.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct SkippedChannel {
    pub channel: String,
    pub reason: String,
}

/// `mayaio anim import --json`.
#[derive(Debug, Clone, Serialize)]
pub struct ImportSummary {
    pub scene: String,
    pub output: String,
    /// `replace`, `merge` or `insert`.
    pub mode: &'static str,
    /// Curve nodes created (a replaced curve is listed under `replaced` only).
    pub created: Vec<PastedCurve>,
    pub replaced: Vec<PastedCurve>,
    pub skipped: Vec<SkippedChannel>,
}

impl ImportSummary {
    pub fn of(
        scene: &str,
        output: &str,
        mode: crate::anim::scene::PasteMode,
        report: &crate::anim::scene::ImportReport,
    ) -> ImportSummary {
        use crate::anim::scene::PasteMode;
        let entry = |(plug, curve): &(String, String)| PastedCurve {
            plug: plug.clone(),
            curve: curve.clone(),
        };
        let (replaced, created): (Vec<_>, Vec<_>) = report
            .created
            .iter()
            .partition(|(_, node)| report.replaced.contains(node));
        ImportSummary {
            scene: scene.to_string(),
            output: output.to_string(),
            mode: match mode {
                PasteMode::Replace => "replace",
                PasteMode::Merge => "merge",
                PasteMode::Insert => "insert",
            },
            created: created.into_iter().map(entry).collect(),
            replaced: replaced.into_iter().map(entry).collect(),
            skipped: report
                .skipped
                .iter()
                .map(|(c, why)| SkippedChannel {
                    channel: c.clone(),
                    reason: why.clone(),
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The export report's JSON, byte for byte as before [`ExportEntry`] flattened
    /// [`Entry`]: channel, node, attribute, row, child, attr, keys, placeholder.
    #[test]
    fn export_entries_keep_their_json() {
        let text = b"animVersion 1.1;\nmayaVersion 2024;\ntimeUnit film;\nlinearUnit cm;\n\
            angularUnit deg;\nstartTime 1;\nendTime 2;\n\
            anim translate.translateY translateY ball 0 1 2;\nanimData {\n  input time;\n\
            output linear;\n  weighted 0;\n  preInfinity constant;\n  postInfinity constant;\n\
            keys {\n    1 0 linear linear 1 1 0;\n    2 5 linear linear 1 1 0;\n  }\n}\n\
            anim lamp 1 0 0;\n";
        let (file, _) =
            crate::anim::file::read::read_bytes(text, &Default::default()).expect("parses");
        let report = ExportReport::of("s.ma", "o.anim", &file, &["c1".into()], "why");
        let json = serde_json::to_string(&report).expect("serialises");
        assert_eq!(
            json,
            "{\"scene\":\"s.ma\",\"output\":\"o.anim\",\"entries\":[\
             {\"channel\":\"ball.translateY\",\"node\":\"ball\",\"attribute\":\"translate.translateY\",\
             \"row\":0,\"child\":1,\"attr\":2,\"keys\":2,\"placeholder\":false},\
             {\"channel\":\"lamp\",\"node\":\"lamp\",\"attribute\":null,\
             \"row\":1,\"child\":0,\"attr\":0,\"keys\":null,\"placeholder\":true}],\
             \"skipped\":[{\"curve\":\"c1\",\"reason\":\"why\"}]}"
        );
    }
}
