//! The scene bridge against every Maya ASCII file of the corpus: each animCurve node is
//! found (counted independently by scanning the text), evaluates to finite values, and at
//! every key time to exactly its `.ktv` value (the numbers read straight from the setAttr
//! bytes, not through the value decoder); export -> import -> export is stable.

mod common;

use mayaio::anim::file::{self, ReadOptions, WriteOptions};
use mayaio::anim::node::{input_factor, output_factor};
use mayaio::anim::scene::{self, ExportOptions, ImportOptions};
use mayaio::scene::{Origin, Scene};

/// animCurve createNode statements counted from the raw text.
fn count_by_text(bytes: &[u8]) -> usize {
    let text = String::from_utf8_lossy(bytes);
    text.lines()
        .filter(|l| {
            let l = l.trim_start();
            let Some(rest) = l.strip_prefix("createNode animCurve") else {
                return false;
            };
            let b = rest.as_bytes();
            b.len() > 2
                && b"TU".contains(&b[0])
                && b"LATU".contains(&b[1])
                && (b[2] == b' ' || b[2] == b'\t')
        })
        .count()
}

fn scenes() -> Vec<std::path::PathBuf> {
    let Some(shared) = common::shared() else {
        return Vec::new();
    };
    common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"])
}

#[test]
fn corpus_anim_curves_evaluate_and_match_ktv_at_keys() {
    let files = scenes();
    if files.is_empty() {
        return;
    }
    let (mut total, mut keys_checked, mut files_with) = (0usize, 0usize, 0usize);
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        let expected = count_by_text(&bytes);
        let scene = Scene::read(path.to_str().unwrap()).unwrap();
        let nodes: Vec<_> = scene::curve_nodes(&scene)
            .into_iter()
            .filter(|n| n.origin() == Origin::Created)
            .collect();
        assert_eq!(nodes.len(), expected, "{}", path.display());
        if expected > 0 {
            files_with += 1;
        }
        total += nodes.len();
        for node in &nodes {
            let sc = scene::scene_curve(node)
                .unwrap_or_else(|e| panic!("{} {}: {e}", path.display(), node.name()));
            let curve = &sc.curve;
            // .ktv straight from the statements' argument bytes.
            let raw: Vec<f64> = node
                .attr("ktv")
                .or_else(|| node.attr("keyTimeValue"))
                .map(|a| a.raw_values())
                .unwrap_or_default()
                .iter()
                .map(|r| std::str::from_utf8(r).unwrap().parse::<f64>().unwrap())
                .collect();
            assert_eq!(raw.len(), 2 * curve.len(), "{}", node.name());
            let tx = input_factor(curve.input(), &sc.units);
            let vy = output_factor(curve.output(), &sc.units);
            for pair in raw.chunks(2) {
                let (t, v) = (pair[0] * tx, pair[1] * vy);
                let got = curve.evaluate(t);
                assert_eq!(
                    got,
                    v,
                    "{} {} at frame {}: {got} vs .ktv {}",
                    path.display(),
                    node.name(),
                    pair[0],
                    pair[1]
                );
                // And back in file units, to the last bits.
                assert!(
                    (got / vy - pair[1]).abs() <= 4.0 * f64::EPSILON * pair[1].abs(),
                    "{}",
                    node.name()
                );
                keys_checked += 1;
            }
            // Finite everywhere, infinity ranges included.
            if let Some((a, b)) = curve.time_range() {
                let span = (b - a).max(1.0);
                let times: Vec<f64> = (0..=400)
                    .map(|i| a - span + 3.0 * span * i as f64 / 400.0)
                    .collect();
                for (t, v) in times.iter().zip(curve.evaluate_many(&times)) {
                    assert!(
                        v.is_finite(),
                        "{} {} at {t}: {v}",
                        path.display(),
                        node.name()
                    );
                }
            }
        }
    }
    eprintln!(
        "{total} animCurves in {files_with} of {} files, {keys_checked} keys match .ktv",
        files.len()
    );
    assert!(
        total >= 600,
        "the corpus holds 621 animCurves; found {total}"
    );
}

#[test]
fn corpus_export_import_export_is_stable() {
    let files = scenes();
    if files.is_empty() {
        return;
    }
    let mut checked = 0;
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        if count_by_text(&bytes) == 0 {
            continue;
        }
        let name = path.to_str().unwrap();
        let mut scene = Scene::read(name).unwrap();
        let first = scene::to_anim_file(&scene, &ExportOptions::default()).unwrap();
        if first.curves().next().is_none() {
            continue;
        }
        let anim1 = file::to_bytes(&first, &WriteOptions::default()).unwrap();
        let (parsed, _) = file::read_bytes(&anim1, &ReadOptions::default()).unwrap();
        let report = scene::import(&mut scene, &parsed, &ImportOptions::default()).unwrap();
        assert_eq!(report.created.len(), parsed.curves().count(), "{name}");
        // The edited scene parses back with the same curves and exports the same file.
        let again = Scene::parse(scene.to_bytes()).unwrap();
        assert!(again.problems().is_empty() || again.problems().len() == scene.problems().len());
        let second = scene::to_anim_file(&again, &ExportOptions::default()).unwrap();
        let anim2 = file::to_bytes(&second, &WriteOptions::default()).unwrap();
        // Same text, but for the last bits of the fixed tangents' polar form (angle and
        // weight go through the scene's vectors and back).
        let a = String::from_utf8_lossy(&anim1).into_owned();
        let b = String::from_utf8_lossy(&anim2).into_owned();
        assert_eq!(a.lines().count(), b.lines().count(), "{name}");
        for (x, y) in a.lines().zip(b.lines()) {
            let (tx, ty): (Vec<&str>, Vec<&str>) = (
                x.split_whitespace().collect(),
                y.split_whitespace().collect(),
            );
            assert_eq!(tx.len(), ty.len(), "{name}: {x:?} vs {y:?}");
            for (p, q) in tx.iter().zip(&ty) {
                let p = p.trim_end_matches(';');
                let q = q.trim_end_matches(';');
                match (p.parse::<f64>(), q.parse::<f64>()) {
                    (Ok(u), Ok(v)) => assert!(
                        (u - v).abs() <= 1e-12 * (1.0 + u.abs()),
                        "{name}: {x:?} vs {y:?}"
                    ),
                    _ => assert_eq!(p, q, "{name}: {x:?} vs {y:?}"),
                }
            }
        }
        for ((e1, c1), (_, c2)) in first.curves().zip(second.curves()) {
            assert_eq!(c1.curve.len(), c2.curve.len(), "{}", e1.channel());
            for (k1, k2) in c1.curve.keys().iter().zip(c2.curve.keys()) {
                assert!((k1.time - k2.time).abs() < 1e-12, "{}", e1.channel());
                assert!((k1.value - k2.value).abs() <= 1e-12 * (1.0 + k1.value.abs()));
                assert_eq!((k1.in_type, k1.out_type), (k2.in_type, k2.out_type));
                let slope = |t: mayaio::anim::Tangent| t.slope();
                assert!(
                    (slope(k1.out_tangent) - slope(k2.out_tangent)).abs()
                        <= 1e-9 * (1.0 + slope(k1.out_tangent).abs()),
                    "{}",
                    e1.channel()
                );
            }
        }
        checked += 1;
    }
    eprintln!("{checked} scenes round-trip export -> import -> export");
    assert!(checked >= 10, "only {checked} scenes with connected curves");
}
