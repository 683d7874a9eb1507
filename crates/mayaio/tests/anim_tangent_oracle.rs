//! Exploratory: our computed tangents vs Maya's stored ones.
mod common;

use std::collections::BTreeMap;

use mayaio::anim::node::NodeArrays;
use mayaio::anim::scene;
use mayaio::anim::{Curve, Key, TangentType};
use mayaio::ascii::scene::Scene;

#[derive(Default, Debug)]
struct Tally {
    compared: usize,
    equal: usize,
    worst: f64,
}

#[test]
fn stored_tangents_oracle() {
    let Some(shared) = common::shared() else { return };
    let mut files = common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]);
    files.extend(common::files_with_suffix(&shared.join("corpus/ma-anim"), &[".ma"]));
    let mut tallies: BTreeMap<String, Tally> = BTreeMap::new();
    for path in &files {
        let Ok(scene) = Scene::read(path.to_str().unwrap()) else { continue };
        for node in scene::curve_nodes(&scene) {
            let Ok(arrays) = scene::node_arrays(&node) else { continue };
            let Ok(curve) = arrays.to_curve() else { continue };
            let at = |v: &Vec<Option<f64>>, i: usize| v.get(i).copied().flatten();
            for (i, key) in curve.keys().iter().enumerate() {
                for (inward, kind, ours, sx, sy) in [
                    (true, key.in_type, key.in_tangent, at(&arrays.kix, i), at(&arrays.kiy, i)),
                    (false, key.out_type, key.out_tangent, at(&arrays.kox, i), at(&arrays.koy, i)),
                ] {
                    if kind == TangentType::Fixed { continue; }
                    let (Some(sx), Some(sy)) = (sx, sy) else { continue };
                    let a = ours.y.atan2(ours.x);
                    let b = sy.atan2(sx);
                    let d = (a - b).abs();
                    let name = format!("{}{}", kind, if curve.is_weighted() {"/w"} else {""});
                    let t = tallies.entry(name).or_default();
                    t.compared += 1;
                    if d < 1e-9 { t.equal += 1 } else {
                        if d > 1e-6 {
                        let k = curve.keys();
                        eprintln!("{} {} key {i} {} {kind}: ours {:?} stored ({sx},{sy}) d={d:.3e} prev {:?} this ({},{}) next {:?}",
                            path.file_name().unwrap().to_string_lossy(), node.name(), if inward {"in"} else {"out"}, ours,
                            i.checked_sub(1).map(|j| (k[j].time, k[j].value)), key.time, key.value, k.get(i+1).map(|k| (k.time, k.value)));
                        }
                    }
                    t.worst = t.worst.max(d);
                }
            }
            let _ = (&curve as &Curve, None::<Key>, None::<NodeArrays>);
        }
    }
    eprintln!("{tallies:#?}");
}
