//! Metadata chunks decoded by their real layout (issue 15): mental ray's `FLDS` data
//! window is integers (it showed as 1.34e-42 floats) and its `DATE` is C's `ctime` with
//! a trailing newline (which showed in the text). A file in mental ray's chunk order is
//! made here; every Maya image of the corpus must also decode to clean text and
//! integer-looking fields as integers.

mod common;

use mayaio::image::fields::{Field, FieldValue, Fields};
use mayaio::image::{self, encode, Channels, Image, ImageFile, Metadata, Samples, WriteOptions};

#[test]
fn a_mental_ray_file_shows_its_data_window_and_date() {
    let (w, h) = (96u32, 54u32);
    let img = Image::new(
        w,
        h,
        Channels::Rgba,
        Samples::U8(vec![7; (w * h * 4) as usize]),
    )
    .unwrap();
    let window = Field {
        id: *b"DWN\x14",
        data: [0i32, 0, 959, 539]
            .iter()
            .flat_map(|v| v.to_be_bytes())
            .collect(),
        offset: 0,
    };
    let metadata = Metadata {
        author: Some("render on farm7".into()),
        // What mental ray writes: ctime(), newline included.
        date: Some("Thu Jan 15 10:20:30 2015\n".into()),
        fields: Some(Fields::from_fields(vec![window])),
        ..Metadata::default()
    };
    let bytes = encode(
        &img,
        &WriteOptions {
            metadata,
            ..WriteOptions::default()
        },
    )
    .unwrap();
    let f = ImageFile::new(&bytes[..]).unwrap();
    let info = f.info();
    assert_eq!(
        info.metadata.date.as_deref(),
        Some("Thu Jan 15 10:20:30 2015")
    );
    assert_eq!(info.date_iso.as_deref(), Some("2015-01-15T10:20:30"));
    let field = &info.metadata.fields.as_ref().unwrap().fields[0];
    assert_eq!(field.value(), FieldValue::Integer(vec![0, 0, 959, 539]));
    let json = serde_json::to_value(&info.metadata).unwrap();
    let shown = &json["fields"]["fields"][0];
    assert_eq!(shown["value"]["type"], "integer");
    assert_eq!(
        shown["numbers"],
        serde_json::json!([0.0, 0.0, 959.0, 539.0])
    );
}

#[test]
fn every_corpus_image_has_clean_text_and_integer_fields() {
    let Some(shared) = common::shared() else {
        return;
    };
    let mut checked = 0;
    for path in common::files_with_suffix(&shared.join("corpus/iff"), &[".iff"]) {
        let Ok(f) = image::open(path.to_str().unwrap()) else {
            continue;
        };
        let m = &f.info().metadata;
        for (what, text) in [
            ("AUTH", &m.author),
            ("DATE", &m.date),
            ("HIST", &m.history),
            ("VERS", &m.maya_version),
        ] {
            if let Some(t) = text {
                assert!(
                    !t.chars().any(char::is_control),
                    "{}: {what} {t:?} holds a control character",
                    path.display()
                );
            }
        }
        for field in m.fields.iter().flat_map(|f| &f.fields) {
            if let FieldValue::Float(v) = field.value() {
                assert!(
                    v.iter().all(|x| *x == 0.0 || x.is_normal()),
                    "{}: FLDS {} decoded as denormal floats {v:?}",
                    path.display(),
                    field.name()
                );
            }
        }
        checked += 1;
    }
    eprintln!("{checked} Maya images checked");
    assert!(checked >= 8, "{checked} Maya images");
}
