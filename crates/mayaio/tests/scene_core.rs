//! Small hand-written scenes, one per typed edit and header edit of the scene API
//! (issue 10 / issue 15 "Scene API"): what is written, byte for byte, and what reads back.

use mayaio::scene::{Scene, SetOptions, ValueInput, ValueUnits};

const BASE: &str = "//Maya ASCII 2022 scene\n\
//Name: t.ma\n\
requires maya \"2022\";\n\
currentUnit -l centimeter -a degree -t film;\n\
fileInfo \"application\" \"maya\";\n\
createNode transform -n \"box\";\n\
\trename -uid \"11111111-2222-3333-4444-555555555555\";\n\
\tsetAttr \".t\" -type \"double3\" 1 2 3 ;\n\
createNode imagePlane -n \"imagePlaneShape1\";\n\
\tsetAttr \".imn\" -type \"string\" \"plate.exr\";\n\
createNode mesh -n \"boxShape\" -p \"box\";\n\
\taddAttr -ci true -sn \"tags\" -ln \"tags\" -dt \"stringArray\";\n\
\taddAttr -ci true -sn \"ws\" -ln \"weights\" -dt \"doubleArray\";\n\
// End of t.ma\n";

fn scene(text: &str) -> Scene {
    Scene::parse(text.as_bytes().to_vec()).unwrap()
}

fn text(s: &Scene) -> String {
    String::from_utf8(s.to_bytes()).unwrap()
}

fn set(s: &mut Scene, node: &str, attr: &str, words: &[&str]) -> mayaio::Result<()> {
    s.set_value(
        node,
        attr,
        &ValueInput::words(words.iter().copied()),
        &SetOptions::default(),
    )
    .map(|_| ())
}

#[test]
fn enum_labels_become_indices() {
    let mut s = scene(BASE);
    set(&mut s, "box", "ro", &["xzy"]).unwrap();
    assert!(text(&s).contains("\tsetAttr \".ro\" 3;\n"), "{}", text(&s));
    // The index and the long name give the same bytes.
    let mut t = scene(BASE);
    set(&mut t, "box", "rotateOrder", &["3"]).unwrap();
    assert_eq!(s.to_bytes(), t.to_bytes());
    let err = set(&mut s, "box", "ro", &["xyzw"]).unwrap_err().to_string();
    assert!(err.contains("xzy"), "{err}");
}

#[test]
fn compounds_replace_the_statement_in_place() {
    let mut s = scene(BASE);
    set(&mut s, "box", "translate", &["4", "5.5", "-6"]).unwrap();
    let out = text(&s);
    assert!(
        out.contains("\tsetAttr \".t\" -type \"double3\" 4 5.5 -6 ;\n"),
        "{out}"
    );
    assert_eq!(out.len(), BASE.len() + 3);
    assert!(set(&mut s, "box", "t", &["1", "2"]).is_err());
    assert!(set(&mut s, "box", "t", &["1", "2", "nan"]).is_err());
}

#[test]
fn units_are_converted_for_internal_numbers() {
    let mut s = scene(BASE);
    let input = ValueInput::words(["3.141592653589793"]);
    let internal = SetOptions {
        internal: true,
        ..SetOptions::default()
    };
    s.set_value("box", "rx", &input, &internal).unwrap();
    assert!(
        text(&s).contains("\tsetAttr \".rx\" 180;\n"),
        "{}",
        text(&s)
    );
    let r = s
        .get("box")
        .unwrap()
        .read("rx", ValueUnits::Internal)
        .unwrap();
    let v = r.value.unwrap().as_f64().unwrap();
    assert!((v - std::f64::consts::PI).abs() < 1e-12);
}

#[test]
fn arrays_with_or_without_maya_counts() {
    let mut s = scene(BASE);
    set(&mut s, "boxShape", "ws", &["3", "0.5", "0.25", "0.125"]).unwrap();
    let a = s.to_bytes();
    let mut t = scene(BASE);
    set(&mut t, "boxShape", "weights", &["0.5", "0.25", "0.125"]).unwrap();
    assert_eq!(a, t.to_bytes());
    assert!(text(&s).contains("\tsetAttr \".ws\" -type \"doubleArray\" 3 0.5 0.25 0.125 ;\n"));
    set(&mut s, "boxShape", "tags", &["2", "a b", "c"]).unwrap();
    assert!(
        text(&s).contains("\tsetAttr \".tags\" -type \"stringArray\" 2 \"a b\" \"c\"  ;\n"),
        "{}",
        text(&s)
    );
}

#[test]
fn long_strings_stay_on_one_line() {
    let mut s = scene(BASE);
    let long = "x".repeat(3000);
    set(&mut s, "imagePlaneShape1", "imageName", &[long.as_str()]).unwrap();
    let want = format!("\tsetAttr \".imn\" -type \"string\" \"{long}\";\n");
    assert!(text(&s).contains(&want));
}

#[test]
fn long_and_short_names_read_the_same() {
    let s = scene(BASE);
    let n = s.get("imagePlaneShape1").unwrap();
    let long = n.read("imageName", ValueUnits::File).unwrap();
    let short = n.read("imn", ValueUnits::File).unwrap();
    assert!(long.set && short.set);
    assert_eq!(long.value, short.value);
    assert_eq!(
        long.value.and_then(|v| v.as_str().map(|t| t.into_owned())),
        Some("plate.exr".to_string())
    );
    // Not set by the file: the schema's default, in file units.
    let v = s
        .get("box")
        .unwrap()
        .read("visibility", ValueUnits::File)
        .unwrap();
    assert!(!v.set && v.default);
}

#[test]
fn requires_and_the_version_line() {
    let mut s = scene(BASE);
    s.add_requires("maya", "2024", &[], &[]).unwrap();
    let out = text(&s);
    assert!(out.starts_with("//Maya ASCII 2024 scene\n"), "{out}");
    assert!(out.contains("\nrequires maya \"2024\";\n"));
    assert!(!out.contains("\"2022\""));
    s.add_requires("mtoa", "5.3.1", &["aiOptions"], &[])
        .unwrap();
    assert!(text(&s).contains("\nrequires -nodeType \"aiOptions\" \"mtoa\" \"5.3.1\";\n"));
    s.set_file_info("license", "student").unwrap();
    assert!(text(&s).contains("\nfileInfo \"license\" \"student\";\n"));
    s.remove_requires("mtoa").unwrap();
    assert!(!text(&s).contains("mtoa"));
    // Everything else is as it was.
    let back = text(&s)
        .replace("2024 scene", "2022 scene")
        .replace("maya \"2024\"", "maya \"2022\"")
        .replace("fileInfo \"license\" \"student\";\n", "");
    assert_eq!(back, BASE);
}

#[test]
fn non_ascii_names_in_code_page_scenes() {
    // `箱` in Shift_JIS (cp932) is 0x94 0xA0.
    let mut bytes = b"//Maya ASCII 2016 scene\n//Codeset: 932\ncreateNode transform -n \"".to_vec();
    bytes.extend_from_slice(b"\x94\xa0");
    bytes.extend_from_slice(b"\";\n\tsetAttr \".tx\" 2;\n");
    let mut s = Scene::parse(bytes.clone()).unwrap();
    let n = s.get("箱").unwrap();
    assert_eq!(n.name(), "箱");
    assert_eq!(
        n.read("tx", ValueUnits::File)
            .unwrap()
            .value
            .unwrap()
            .as_f64(),
        Some(2.0)
    );
    set(&mut s, "箱", "tx", &["5"]).unwrap();
    let out = s.to_bytes();
    assert_eq!(out.len(), bytes.len());
    assert!(out.ends_with(b"\tsetAttr \".tx\" 5;\n"));
    assert!(s.get("櫃").is_err());
}
