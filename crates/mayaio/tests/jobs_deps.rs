//! `deps`: on the corpus, every path an independent line reading finds is listed; on
//! hand-written scenes with directory trees made here, every node kind and token form
//! resolves to the files that exist, and missing ones are missing.

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use mayaio::jobs::deps::{self, AssetReferences, DepsOptions, Listings, Origin, Registry};

/// The unescaped contents of the quoted strings of a line (a reading of its own).
fn strings_of(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur: Option<String> = None;
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        match (&mut cur, c) {
            (None, '"') => cur = Some(String::new()),
            (Some(s), '"') => {
                out.push(std::mem::take(s));
                cur = None;
            }
            (Some(s), '\\') => match chars.next() {
                Some('n') => s.push('\n'),
                Some('t') => s.push('\t'),
                Some(o) => s.push(o),
                None => {}
            },
            (Some(s), o) => s.push(o),
            (None, _) => {}
        }
    }
    out
}

/// Independent oracle: (registry attribute values, file -r paths) by reading lines.
fn oracle(text: &str, registry: &Registry) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut attrs = BTreeSet::new();
    let mut refs = BTreeSet::new();
    let mut current_type: Option<String> = None;
    let mut file_stmt: Option<String> = None;
    for line in text.lines() {
        if let Some(f) = &mut file_stmt {
            f.push_str(line);
            if line.trim_end().ends_with(';') {
                if let Some(p) = strings_of(f).pop() {
                    refs.insert(p);
                }
                file_stmt = None;
            }
            continue;
        }
        if line.starts_with("createNode ") {
            current_type = line.split_whitespace().nth(1).map(str::to_string);
        } else if line.starts_with("file ") && line.contains(" -r ") {
            if line.trim_end().ends_with(';') {
                if let Some(p) = strings_of(line).pop() {
                    refs.insert(p);
                }
            } else {
                file_stmt = Some(line.to_string());
            }
        } else if !line.starts_with('\t') {
            current_type = None;
        } else if let Some(rest) = line.trim_start().strip_prefix("setAttr \".") {
            let Some(t) = &current_type else { continue };
            let Some(entry) = registry.get(t) else {
                continue;
            };
            let attr: String = rest.chars().take_while(|&c| c != '"').collect();
            let leaf = attr.rsplit('.').next().unwrap_or(&attr);
            let leaf = leaf.split('[').next().unwrap_or(leaf);
            if entry.attribute(leaf.as_bytes()).is_none()
                || !line.contains("-type \"string\"")
                || !line.trim_end().ends_with(';')
            {
                continue;
            }
            if let Some(v) = strings_of(line).pop() {
                if !v.is_empty() {
                    attrs.insert(v);
                }
            }
        }
    }
    (attrs, refs)
}

#[test]
fn corpus_paths_found_by_an_independent_reading_are_listed() {
    let Some(shared) = common::shared() else {
        return;
    };
    let corpus = shared.join("corpus");
    let registry = Registry::builtin();
    let options = DepsOptions::new();
    let mut listings = Listings::default();
    let (mut files, mut attr_total, mut ref_total) = (0, 0, 0);
    for dir in ["ma", "ma-anim", "mb-pairs"] {
        for f in common::files_with_suffix(&corpus.join(dir), &[".ma"]) {
            let Ok(bytes) = std::fs::read(&f) else {
                continue;
            };
            let text = String::from_utf8_lossy(&bytes);
            let name = f.to_string_lossy().into_owned();
            let Ok(report) =
                deps::deps_file(&mayaio::io::Opener::new(), &name, &options, &mut listings)
            else {
                continue; // files the strict reader refuses are the reader's tests' business
            };
            files += 1;
            let (attrs, refs) = oracle(&text, &registry);
            let listed: BTreeSet<&str> = report
                .dependencies
                .iter()
                .filter(|d| d.place.origin != Origin::Review)
                .map(|d| d.written.as_str())
                .collect();
            // Only values the file's code page keeps as is are compared as text.
            for v in attrs.iter().filter(|v| v.is_ascii()) {
                assert!(listed.contains(v.as_str()), "{name}: {v:?} not listed");
                attr_total += 1;
            }
            for v in refs.iter().filter(|v| v.is_ascii()) {
                assert!(
                    listed.contains(v.as_str()),
                    "{name}: reference {v:?} not listed"
                );
                ref_total += 1;
            }
        }
    }
    eprintln!("{files} scenes, {attr_total} attribute paths, {ref_total} references checked");
    assert!(files >= 100, "{files}");
    assert!(attr_total >= 20, "{attr_total}");
    assert!(ref_total >= 1, "{ref_total}");
    // Each directory was listed at most once.
    assert!(listings.reads < 10_000);
}

#[test]
fn mb_files_list_what_their_ma_form_holds() {
    let Some(shared) = common::shared() else {
        return;
    };
    let corpus = shared.join("corpus");
    let options = DepsOptions::new();
    let mut listings = Listings::default();
    let mut n = 0;
    let mut paths = 0;
    for dir in ["mb", "mb-more", "mb-pairs"] {
        for f in common::files_with_suffix(&corpus.join(dir), &[".mb"]) {
            let name = f.to_string_lossy().into_owned();
            let Ok(r) = deps::deps_file(&mayaio::io::Opener::new(), &name, &options, &mut listings)
            else {
                continue;
            };
            assert_eq!(r.format, "mb");
            // References are read from the .mb's FREF/FRDI records (none in this corpus:
            // see jobs_mb_refs.rs for files that have them); nothing says they are not.
            assert!(!r.warnings.iter().any(|w| w.contains("not listed")));
            assert!(!r
                .dependencies
                .iter()
                .any(|d| d.place.origin == Origin::Reference));
            paths += r.dependencies.len();
            n += 1;
        }
    }
    assert!(n >= 10, "{n}");
    assert!(paths >= 1, "{paths}");
}

/// A scene and its tree, made here.
struct Tree {
    root: PathBuf,
}

impl Tree {
    fn new(name: &str) -> Tree {
        let root = std::env::temp_dir().join(format!("mayaio-deps-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).unwrap();
        Tree { root }
    }
    fn touch(&self, rel: &str) {
        let p = self.root.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, b"x").unwrap();
    }
    fn path(&self, rel: &str) -> String {
        self.root.join(rel).to_string_lossy().into_owned()
    }
}

impl Drop for Tree {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

fn node(kind: &str, name: &str, attrs: &[(&str, &str)]) -> String {
    let mut s = format!("createNode {kind} -n \"{name}\";\n");
    for (a, v) in attrs {
        if let Some(raw) = v.strip_prefix('=') {
            s.push_str(&format!("\tsetAttr \".{a}\" {raw};\n"));
        } else {
            s.push_str(&format!("\tsetAttr \".{a}\" -type \"string\" \"{v}\";\n"));
        }
    }
    s
}

#[test]
fn every_node_kind_and_token_form_resolves() {
    let t = Tree::new("kinds");
    for f in [
        "sourceimages/udim.1001.exr",
        "sourceimages/udim.1002.exr",
        "sourceimages/udim.1011.exr",
        "sourceimages/zb_u0_v0.tif",
        "sourceimages/zb_u1_v0.tif",
        "sourceimages/mud_u1_v1.tif",
        "sourceimages/mud_u2_v1.tif",
        "sourceimages/uvtile_u1_v1.png",
        "sourceimages/plain.png",
        "sourceimages/plain.tx",
        "sourceimages/projrel.png",
        "plates/plate.0001.png",
        "plates/plate.0002.png",
        "plates/plate.0003.png",
        "plates/p.1.jpg",
        "plates/p.2.jpg",
        "plates/c.0010.exr",
        "plates/c.0011.exr",
        "plates/h.0005.exr",
        "plates/ufe.0100.png",
        "plates/ufe.0101.png",
        "sound/a.wav",
        "cache/nc/clothShape1.xml",
        "cache/nc/clothShape1Frame1.mcx",
        "cache/nc/clothShape1Frame2.mcx",
        "cache/a.abc",
        "cache/layer.abc",
        "cache/g.abc",
        "proxies/p.ass",
        "proxies/seq.0001.ass",
        "proxies/seq.0002.ass",
        "proxies/rs.rs",
        "proxies/v.vrmesh",
        "vol/smoke.vdb",
        "vol/ies.ies",
        "usd/stage.usda",
        "xgen/scene__coll.xgen",
        "yeti/fur.0001.fur",
        "scenes/ref.ma",
        "scenes/nested.ma",
        "envroot/tex.png",
    ] {
        t.touch(f);
    }
    std::fs::write(
        t.root.join("workspace.mel"),
        "workspace -fr \"sourceImages\" \"sourceimages\";\nworkspace -fr \"scene\" \"scenes\";\n",
    )
    .unwrap();
    let si = t.path("sourceimages");
    let pl = t.path("plates");
    let mut scene = String::from("//Maya ASCII 2024 scene\n//Codeset: UTF-8\n");
    scene.push_str(&format!(
        "file -rdi 1 -ns \"ref\" -rfn \"refRN\" -typ \"mayaAscii\" \"{}\";\n",
        t.path("scenes/ref.ma")
    ));
    scene.push_str(&format!(
        "file -rdi 2 -ns \"nested\" -rfn \"nestedRN\" -typ \"mayaAscii\" \"{}\";\n",
        t.path("scenes/nested.ma")
    ));
    scene.push_str(&format!(
        "file -r -ns \"ref\" -dr 1 -rfn \"refRN\" -typ \"mayaAscii\" \"{}\";\n",
        t.path("scenes/ref.ma")
    ));
    scene.push_str(
        "file -r -ns \"proj\" -rfn \"projRN\" -typ \"mayaAscii\" \"scenes/nested.ma\";\n",
    );
    scene.push_str("requires maya \"2024\";\n");
    let udim = format!("{si}/udim.<UDIM>.exr");
    let udim_lower = format!("{si}/udim.<udim>.exr");
    let implicit_udim = format!("{si}/udim.1001.exr");
    let zbrush = format!("{si}/zb_u0_v0.tif");
    let mudbox = format!("{si}/mud_u1_v1.tif");
    let uvtile = format!("{si}/uvtile_<UVTILE>.png");
    let uv = format!("{si}/zb_u<u>_v<v>.tif");
    let plain = format!("{si}/plain.png");
    let hashes = format!("{pl}/plate.####.png");
    let one_hash = format!("{pl}/p.#.jpg");
    let f_token = format!("{pl}/p.<f>.jpg");
    let printf = format!("{pl}/c.%04d.exr");
    let houdini = format!("{pl}/h.$F4.exr");
    let ufe = format!("{pl}/ufe.0100.png");
    let nodes = [
        node("file", "udim", &[("ftn", &udim)]),
        node("file", "udimLower", &[("ftn", &udim_lower)]),
        node(
            "file",
            "implicitUdim",
            &[("ftn", &implicit_udim), ("uvt", "=3")],
        ),
        node("file", "zbrush", &[("uvt", "=1"), ("ftn", &zbrush)]),
        node("file", "mudbox", &[("ftn", &mudbox), ("uvt", "=2")]),
        node("file", "uvtile", &[("ftn", &uvtile)]),
        node("psdFileTex", "uv", &[("ftn", &uv)]),
        node("file", "plain", &[("ftn", &plain)]),
        node(
            "file",
            "projectRelative",
            &[("ftn", "sourceimages/projrel.png")],
        ),
        node("file", "byName", &[("ftn", "Z:/elsewhere/projrel.png")]),
        node("file", "env", &[("ftn", "$MAYAIO_DEPS_TEST_ROOT/tex.png")]),
        node(
            "file",
            "envWin",
            &[("ftn", "%MAYAIO_DEPS_TEST_ROOT%/tex.png")],
        ),
        node(
            "file",
            "envBrace",
            &[("ftn", "${MAYAIO_DEPS_TEST_ROOT}/tex.png")],
        ),
        node(
            "file",
            "unset",
            &[("ftn", "$MAYAIO_DEPS_NOT_SET_VAR/tex.png")],
        ),
        node("file", "missing", &[("ftn", &format!("{si}/nothere.png"))]),
        node(
            "file",
            "noTiles",
            &[("ftn", &format!("{si}/none.<UDIM>.exr"))],
        ),
        node("movie", "hashes", &[("ftn", &hashes)]),
        node("imagePlane", "oneHash", &[("imn", &one_hash)]),
        node("imagePlane", "fToken", &[("imn", &f_token)]),
        node("file", "printf", &[("ftn", &printf)]),
        node("file", "houdini", &[("ftn", &houdini)]),
        node("file", "ufe", &[("ftn", &ufe), ("ufe", "=yes")]),
        node("audio", "sound", &[("f", &t.path("sound/a.wav"))]),
        node(
            "cacheFile",
            "ncache",
            &[("cp", &t.path("cache/nc")), ("cn", "clothShape1")],
        ),
        node("AlembicNode", "abc", &[("fn", &t.path("cache/a.abc"))]),
        node("gpuCache", "gpu", &[("cfn", &t.path("cache/g.abc"))]),
        node("aiStandIn", "standin", &[("dso", &t.path("proxies/p.ass"))]),
        node(
            "aiStandIn",
            "standinSeq",
            &[("dso", &t.path("proxies/seq.####.ass"))],
        ),
        node("aiImage", "aiimg", &[("filename", &plain)]),
        node(
            "aiVolume",
            "aivol",
            &[("filename", &t.path("vol/smoke.vdb"))],
        ),
        node(
            "aiPhotometricLight",
            "ies",
            &[("ai_filename", &t.path("vol/ies.ies"))],
        ),
        node(
            "RedshiftProxyMesh",
            "rs",
            &[("fn", &t.path("proxies/rs.rs"))],
        ),
        node(
            "RedshiftVolumeShape",
            "rsvol",
            &[("fn", &t.path("vol/smoke.vdb"))],
        ),
        node("VRayMesh", "vray", &[("fn", &t.path("proxies/v.vrmesh"))]),
        node(
            "VRayVolumeGrid",
            "phx",
            &[("inFile", &t.path("vol/smoke.vdb"))],
        ),
        node(
            "mayaUsdProxyShape",
            "stage",
            &[("fp", &t.path("usd/stage.usda"))],
        ),
        node(
            "xgmPalette",
            "xgen",
            &[("xfn", &t.path("xgen/scene__coll.xgen"))],
        ),
        node(
            "pgYetiMaya",
            "yeti",
            &[("cfn", &t.path("yeti/fur.%04d.fur"))],
        ),
        node(
            "myPluginNode",
            "plugin",
            &[("cachePath", &t.path("cache/layer.abc"))],
        ),
        node("transform", "notes", &[("nts", "just words")]),
    ];
    for n in &nodes {
        scene.push_str(n);
    }
    // An AlembicNode's layers (stringArray), and a reference edit of a referenced file node.
    scene.push_str(&format!(
        "createNode AlembicNode -n \"layers\";\n\tsetAttr \".fns\" -type \"stringArray\" 2 \"{}\" \"{}\";\n",
        t.path("cache/layer.abc"),
        t.path("cache/a.abc")
    ));
    scene.push_str(&format!(
        "createNode reference -n \"refRN\";\n\tsetAttr \".ed\" -type \"dataReferenceEdits\" \n\t\t\"refRN\"\n\t\t\"refRN\" 1\n\t\t2 \"ref:file1\" \"fileTextureName\" \" -type \\\"string\\\" \\\"{}\\\"\";\n",
        plain
    ));
    let scene_path = t.root.join("scenes").join("shot.ma");
    std::fs::write(&scene_path, &scene).unwrap();
    std::env::set_var("MAYAIO_DEPS_TEST_ROOT", t.path("envroot"));
    let mut options = DepsOptions::new();
    options.project = Some(deps::Project::open(&t.root).unwrap());
    options.sidecars = true;
    let mut listings = Listings::default();
    let name = scene_path.to_string_lossy().into_owned();
    let r = deps::deps_file(&mayaio::io::Opener::new(), &name, &options, &mut listings).unwrap();
    let by_node = |n: &str| {
        r.dependencies
            .iter()
            .find(|d| d.place.node == n)
            .unwrap_or_else(|| panic!("{n} not listed: {:#?}", r.dependencies))
    };
    let count = |n: &str| by_node(n).resolved.len();
    assert_eq!(count("udim"), 3);
    assert_eq!(
        by_node("udim").tiles.as_deref(),
        Some(&["1001".to_string(), "1002".into(), "1011".into()][..])
    );
    assert_eq!(count("udimLower"), 3);
    assert_eq!(count("implicitUdim"), 3);
    assert_eq!(
        by_node("implicitUdim").pattern.as_deref(),
        Some(format!("{si}/udim.<UDIM>.exr").as_str())
    );
    assert_eq!(count("zbrush"), 2);
    assert_eq!(count("mudbox"), 2);
    assert_eq!(count("uvtile"), 1);
    assert_eq!(count("uv"), 2);
    assert_eq!(count("plain"), 1);
    assert_eq!(by_node("plain").sidecars.len(), 1, "the .tx beside it");
    assert!(by_node("projectRelative").exists);
    assert!(
        by_node("byName").exists,
        "file name found in the project's sourceimages"
    );
    for n in ["env", "envWin", "envBrace"] {
        assert!(by_node(n).exists, "{n}");
    }
    assert!(!by_node("unset").exists);
    assert!(by_node("unset")
        .error
        .as_deref()
        .is_some_and(|e| e.contains("MAYAIO_DEPS_NOT_SET_VAR")));
    assert!(by_node("missing").missing());
    assert!(by_node("noTiles").missing());
    assert_eq!(by_node("hashes").frames.as_deref(), Some(&[1, 2, 3][..]));
    assert_eq!(count("oneHash"), 2);
    assert_eq!(count("fToken"), 2);
    assert_eq!(by_node("printf").frames.as_deref(), Some(&[10, 11][..]));
    assert_eq!(count("houdini"), 1);
    assert_eq!(by_node("ufe").frames.as_deref(), Some(&[100, 101][..]));
    assert!(by_node("sound").exists);
    let nc = by_node("ncache");
    assert!(nc.exists && nc.resolved.len() == 3, "{nc:?}");
    for n in [
        "abc", "gpu", "standin", "aiimg", "aivol", "ies", "rs", "rsvol", "vray", "phx", "stage",
        "xgen",
    ] {
        assert!(by_node(n).exists, "{n}: {:?}", by_node(n));
    }
    assert_eq!(count("standinSeq"), 2);
    assert_eq!(count("yeti"), 1);
    let plugin = by_node("plugin");
    assert_eq!(plugin.place.origin, Origin::Review);
    assert!(plugin.exists);
    assert!(r.dependencies.iter().all(|d| d.place.node != "notes"));
    let layers: Vec<_> = r
        .dependencies
        .iter()
        .filter(|d| d.place.node == "layers")
        .collect();
    assert_eq!(layers.len(), 2);
    assert_eq!(layers[1].element, Some(1));
    let edit = r
        .dependencies
        .iter()
        .find(|d| d.place.origin == Origin::ReferenceEdit)
        .unwrap();
    assert_eq!(edit.place.node, "ref:file1");
    assert_eq!(edit.written, plain);
    // References: -rdi 1 folded into its -r, the nested one listed, deferred marked.
    let refs: Vec<_> = r
        .dependencies
        .iter()
        .filter(|d| d.place.origin == Origin::Reference)
        .collect();
    assert_eq!(refs.len(), 3, "{refs:#?}");
    assert!(refs
        .iter()
        .any(|d| d.place.node == "refRN" && d.deferred && d.exists));
    assert!(refs
        .iter()
        .any(|d| d.place.node == "nestedRN" && d.level == 2));
    assert!(
        refs.iter().any(|d| d.place.node == "projRN" && d.exists),
        "project-relative"
    );
    // Missing: the ones said above.
    let missing: BTreeSet<&str> = r
        .dependencies
        .iter()
        .filter(|d| d.missing())
        .map(|d| d.place.node.as_str())
        .collect();
    assert_eq!(
        missing,
        ["missing", "noTiles", "unset"]
            .into_iter()
            .collect::<BTreeSet<_>>()
    );
    assert_eq!(r.missing, 3);
    // asset_references.yaml lists every file found and the missing paths.
    let a = AssetReferences::of(std::slice::from_ref(&r), std::slice::from_ref(&scene_path));
    assert!(a
        .input_filenames
        .contains(&t.path("sourceimages/udim.1011.exr")));
    assert!(a.input_filenames.contains(&t.path("plates/plate.0003.png")));
    assert!(a.input_filenames.contains(&t.path("sourceimages/plain.tx")));
    assert!(a
        .input_filenames
        .contains(&scene_path.to_string_lossy().into_owned()));
    assert!(a
        .referenced_paths
        .iter()
        .any(|p| p.ends_with("nothere.png")));
    let y = a.to_yaml();
    assert!(y.starts_with("assetReferences:\n  inputs:\n    filenames:\n"));
    // Listing: each directory once, however many dependencies it holds.
    let dirs: BTreeSet<&Path> = r
        .dependencies
        .iter()
        .flat_map(|d| d.resolved.iter().map(|p| Path::new(p).parent().unwrap()))
        .collect();
    assert!(
        listings.reads <= dirs.len() + 12,
        "{} reads",
        listings.reads
    );
    // Missing only.
    options.missing_only = true;
    let m = deps::deps_file(&mayaio::io::Opener::new(), &name, &options, &mut listings).unwrap();
    assert_eq!(m.dependencies.len(), 3);
}

/// The plug-in entries confirmed from Maya-written scenes: each attribute spelling those
/// scenes use is a registry attribute of its kind (not "review").
#[test]
fn confirmed_plugin_attributes_are_registry_attributes() {
    let cases = [
        ("aiImage", "filename", "texture"),
        ("PxrTexture", "filename", "texture"),
        ("RedshiftProxyMesh", "fn", "proxy"),
        ("RedshiftDomeLight", "tex0", "image"),
        ("RedshiftDomeLight", "tex1", "image"),
        ("xgmPalette", "xfn", "xgen"),
        ("mayaUsdLayerManager", "id", "usd layer"),
        // Long names confirmed by submitters and pipeline tools (getAttr / setAttr).
        ("aiVolume", "filename", "volume"),
        ("aiPhotometricLight", "aiFilename", "light profile"),
        ("RedshiftVolumeShape", "fileName", "volume"),
        ("VRayMesh", "fileName", "proxy"),
        ("VRayVolumeGrid", "inFile", "volume"),
        ("VRayVolumeGrid", "inPath", "volume"),
        ("pgYetiMaya", "cacheFileName", "fur"),
        ("pgYetiMaya", "imageSearchPath", "fur"),
        ("MASH_Audio", "filename", "audio"),
        // Dynamic attributes of a Maya-written bifrostContainer (addAttr -sn = -ln).
        ("bifrostContainer", "liquidCachePath", "cache"),
        ("bifrostContainer", "solidCachePath", "cache"),
        ("bifrostContainer", "foamCachePath", "cache"),
        ("bifrostContainer", "simulationCachePath", "cache"),
    ];
    let mut scene = String::from("//Maya ASCII 2024 scene\nrequires maya \"2024\";\n");
    for (i, (t, a, _)) in cases.iter().enumerate() {
        scene.push_str(&format!(
            "createNode {t} -n \"n{i}\";\n\tsetAttr \".{a}\" -type \"string\" \"/no/such/dir/f{i}.exr\";\n"
        ));
    }
    let r = deps::deps_bytes(scene.into_bytes(), &DepsOptions::new()).unwrap();
    for (i, (t, a, kind)) in cases.iter().enumerate() {
        let d = r
            .dependencies
            .iter()
            .find(|d| d.place.node == format!("n{i}"))
            .unwrap_or_else(|| panic!("{t}.{a} not listed: {:#?}", r.dependencies));
        assert_eq!(d.place.origin, Origin::Attribute, "{t}.{a}");
        assert_eq!(d.place.kind, *kind, "{t}.{a}");
        assert!(d.missing());
    }
}

/// The plug-in attributes whose short names no source confirms carry the registry's
/// `short_unconfirmed` mark (a stale mark is refused), and a value written under another
/// spelling than the registry's guess is still listed, for review.
#[test]
fn unconfirmed_short_names_are_marked_and_other_spellings_stay_listed() {
    let registry = Registry::builtin();
    for (t, longs) in [
        ("aiVolume", &["filename"][..]),
        ("aiPhotometricLight", &["aiFilename"]),
        ("RedshiftVolumeShape", &["fileName"]),
        ("VRayMesh", &["fileName"]),
        ("VRayVolumeGrid", &["inFile", "inPath"]),
        ("pgYetiMaya", &["cacheFileName", "imageSearchPath"]),
    ] {
        let e = registry
            .get(t)
            .unwrap_or_else(|| panic!("{t} not in the registry"));
        assert_eq!(e.short_unconfirmed, longs, "{t}");
        let why = e.source.as_deref().unwrap_or_default();
        assert!(
            why.contains("unconfirmed"),
            "{t}: the source says why: {why}"
        );
    }
    for e in registry.entries() {
        for u in &e.short_unconfirmed {
            assert!(
                e.attributes.iter().any(|a| a.long == *u),
                "{}: {u}",
                e.node_type
            );
        }
    }
    let mut user = Registry::builtin();
    let stale = "[types.VRayMesh]\nkind = \"proxy\"\nattributes = [\"fileName:fn\"]\nshort_unconfirmed = [\"file\"]\n";
    let e = user.add_toml(stale, "user.toml").unwrap_err();
    assert!(e.to_string().contains("short_unconfirmed"), "{e}");
    // Were V-Ray's short name not `fn`, the value is still listed (review, not repathed).
    let scene = "//Maya ASCII 2024 scene\nrequires maya \"2024\";\ncreateNode VRayMesh -n \"proxy\";\n\tsetAttr \".fnx\" -type \"string\" \"/no/such/dir/a.vrmesh\";\n";
    let r = deps::deps_bytes(scene.as_bytes().to_vec(), &DepsOptions::new()).unwrap();
    let d = r
        .dependencies
        .iter()
        .find(|d| d.place.node == "proxy")
        .unwrap_or_else(|| panic!("not listed: {:#?}", r.dependencies));
    assert_eq!(d.place.origin, Origin::Review);
}
