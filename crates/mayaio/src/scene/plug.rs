//! Attribute names inside plugs, a leaf every scene module uses: the two spellings of the
//! attributes mayaio reads itself (`t` / `translate`), whether a plug as written sets an
//! attribute or part of it, and which attributes have one element per DAG instance. Names
//! of nodes are [`super::names`]'s.

/// Long and short names of the attributes mayaio itself reads (transforms, joints, script
/// nodes), so that `translate` finds `.t` whatever the file wrote.
pub const KNOWN_ATTRS: &[(&str, &str)] = &[
    ("translate", "t"),
    ("translateX", "tx"),
    ("translateY", "ty"),
    ("translateZ", "tz"),
    ("rotate", "r"),
    ("rotateX", "rx"),
    ("rotateY", "ry"),
    ("rotateZ", "rz"),
    ("scale", "s"),
    ("scaleX", "sx"),
    ("scaleY", "sy"),
    ("scaleZ", "sz"),
    ("shear", "sh"),
    ("shearXY", "shxy"),
    ("shearXZ", "shxz"),
    ("shearYZ", "shyz"),
    ("rotateOrder", "ro"),
    ("rotatePivot", "rp"),
    ("rotatePivotX", "rpx"),
    ("rotatePivotY", "rpy"),
    ("rotatePivotZ", "rpz"),
    ("rotatePivotTranslate", "rpt"),
    ("rotatePivotTranslateX", "rptx"),
    ("rotatePivotTranslateY", "rpty"),
    ("rotatePivotTranslateZ", "rptz"),
    ("scalePivot", "sp"),
    ("scalePivotX", "spx"),
    ("scalePivotY", "spy"),
    ("scalePivotZ", "spz"),
    ("scalePivotTranslate", "spt"),
    ("scalePivotTranslateX", "sptx"),
    ("scalePivotTranslateY", "spty"),
    ("scalePivotTranslateZ", "sptz"),
    ("rotateAxis", "ra"),
    ("rotateAxisX", "rax"),
    ("rotateAxisY", "ray"),
    ("rotateAxisZ", "raz"),
    ("inheritsTransform", "it"),
    ("jointOrient", "jo"),
    ("jointOrientX", "jox"),
    ("jointOrientY", "joy"),
    ("jointOrientZ", "joz"),
    ("inverseScale", "is"),
    ("inverseScaleX", "isx"),
    ("inverseScaleY", "isy"),
    ("inverseScaleZ", "isz"),
    ("segmentScaleCompensate", "ssc"),
    ("visibility", "v"),
    ("before", "b"),
    ("after", "a"),
    ("scriptType", "st"),
    ("sourceType", "stp"),
    ("expression", "exp"),
    ("fileTextureName", "ftn"),
    ("fileNames", "fn"),
    ("message", "msg"),
    ("worldMatrix", "wm"),
    ("matrix", "m"),
];

/// Both spellings of a known attribute name (`t` <-> `translate`).
pub fn other_spelling(name: &[u8]) -> Option<&'static str> {
    KNOWN_ATTRS.iter().find_map(|&(l, s)| {
        if l.as_bytes() == name {
            Some(s)
        } else if s.as_bytes() == name {
            Some(l)
        } else {
            None
        }
    })
}

/// Does a plug as written (`t`, `t.tx`, `vt[0:7]`) set attribute `want` or part of it?
/// `exact` demands the whole attribute (no element or child).
pub fn plug_matches(plug: &[u8], want: &[u8], exact: bool) -> bool {
    let (head, rest) = split_first_component(plug);
    let (want_head, want_rest) = split_first_component(want);
    let same_head =
        head == want_head || other_spelling(head).is_some_and(|o| o.as_bytes() == want_head);
    if !same_head {
        return false;
    }
    if want_rest.is_empty() {
        return !exact || rest.is_empty();
    }
    rest == want_rest
}

/// `vt[0:7].x` -> (`vt`, `[0:7].x`).
pub fn split_first_component(plug: &[u8]) -> (&[u8], &[u8]) {
    let end = plug
        .iter()
        .position(|&b| b == b'[' || b == b'.')
        .unwrap_or(plug.len());
    (&plug[..end], &plug[end..])
}

/// Attributes of DAG nodes that have one element per instance: a plug on such an
/// attribute written through a DAG path means that instance's element.
pub fn per_instance_attr(attr: &[u8]) -> bool {
    let end = attr
        .iter()
        .position(|&b| b == b'[' || b == b'.')
        .unwrap_or(attr.len());
    // With an explicit index the element is named by number, not by the path.
    if attr.get(end) == Some(&b'[') {
        return false;
    }
    matches!(
        &attr[..end],
        b"iog"
            | b"instObjGroups"
            | b"wm"
            | b"worldMatrix"
            | b"wim"
            | b"worldInverseMatrix"
            | b"pm"
            | b"parentMatrix"
            | b"pim"
            | b"parentInverseMatrix"
            | b"w"
            | b"worldMesh"
            | b"ws"
            | b"worldSpace"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plugs_match_by_either_name() {
        assert!(plug_matches(b"t", b"translate", true));
        assert!(plug_matches(b"translate", b"t", true));
        assert!(plug_matches(b"vt[0:7]", b"vt", false));
        assert!(!plug_matches(b"vt[0:7]", b"vt", true));
        assert!(plug_matches(
            b"uvst[0].uvsp[0:3]",
            b"uvst[0].uvsp[0:3]",
            true
        ));
        assert!(!plug_matches(b"tx", b"t", false));
    }
}
