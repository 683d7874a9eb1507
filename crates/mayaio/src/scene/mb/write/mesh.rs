//! A mesh shape's `.vt` / `.ed` / `.fc` statements (and the empty `.cd` `.cvd` `.pd[0]`
//! `.hfd` lists) as the one `MESH` chunk Maya writes in their place: the layout
//! [`crate::binary::mesh`] reads, written. The chunk stands where the first of those
//! statements stood (after `.covm` / `.cdvm`, before `.sdt`, as in rig_example_02); its plug
//! is `o` (25 of the 30 corpus `MESH` chunks; `ci`, the other 5, is on meshes whose `.ma`
//! has no geometry statements, whose data the `.ma` does not hold).
//!
//! The vertices are centimetres in the chunk whatever the file's linear unit (the reader's
//! [`crate::binary::mesh`]): `.vt` is converted from the unit of its statement.
//!
//! Written only in the variant the reader confirms: one UV set (`mu 0`
//! on every face vertex, its name from `.uvst[0].uvsn`, its coordinates from
//! `.uvst[0].uvsp`, which Maya also writes as their own chunks); no holes or colours;
//! `.n` in the normals block (as the reader reads it back); the tail of 16 zero bytes (Maya 2014-2015) or 20 (2016+). Any other mesh is
//! not written and each of its statements is reported.

use crate::value::data::PolyFaces;

const REVERSED: u32 = 0x8000_0000;
const END: u32 = 0x6000_0000;

/// The geometry statements of one mesh node, gathered in statement order.
#[derive(Debug, Default)]
pub struct MeshParts {
    /// Index in the node's chunks where the `MESH` chunk goes.
    pub at: Option<usize>,
    pub vertices: Vec<f64>,
    pub edges: Vec<f64>,
    /// `.n`: x y z per normal (the `MESH`'s normals block).
    pub normals: Vec<f64>,
    pub faces: Option<PolyFaces>,
    pub uv_name: Option<Vec<u8>>,
    pub uvs: Vec<f64>,
    /// Every statement taken (for the report when the mesh is not written).
    pub places: Vec<String>,
    /// Why the parts cannot make a chunk (a range out of order ...), when known early.
    pub broken: Option<String>,
}

impl MeshParts {
    pub fn is_empty(&self) -> bool {
        self.places.is_empty()
    }

    /// Appends numbers of a range starting at element `start` of `width` numbers each.
    pub fn append(list: &mut Vec<f64>, start: Option<u64>, width: usize, v: &[f64]) -> bool {
        let expected = (list.len() / width) as u64;
        if start != Some(expected) || !v.len().is_multiple_of(width) {
            return false;
        }
        list.extend_from_slice(v);
        true
    }

    /// Appends the faces of one `.fc[a:b]` statement.
    pub fn append_faces(&mut self, f: &PolyFaces) -> bool {
        let faces = self.faces.get_or_insert_with(|| PolyFaces {
            loop_starts: vec![0],
            face_starts: vec![0],
            ..PolyFaces::default()
        });
        if !f.color_sets.is_empty() || f.face_colors.is_some() {
            return false;
        }
        let base_edges = faces.edges.len() as u32;
        let base_loops = faces.loop_starts.len() as u32 - 1;
        faces.edges.extend_from_slice(&f.edges);
        faces
            .loop_starts
            .extend(f.loop_starts.iter().skip(1).map(|x| x + base_edges));
        faces
            .face_starts
            .extend(f.face_starts.iter().skip(1).map(|x| x + base_loops));
        for (set, ids) in &f.uv_sets {
            match faces.uv_sets.iter_mut().find(|(s, _)| s == set) {
                Some((_, all)) => all.extend_from_slice(ids),
                None if base_edges == 0 => faces.uv_sets.push((*set, ids.clone())),
                None => return false,
            }
        }
        true
    }

    /// The `MESH` payload; `Err(why)` for a mesh this writer does not write.
    pub fn payload(&self, year: u32) -> Result<Vec<u8>, String> {
        if let Some(b) = &self.broken {
            return Err(b.clone());
        }
        let faces = self
            .faces
            .as_ref()
            .ok_or("a mesh without .fc faces".to_string())?;
        if self.vertices.is_empty() || self.edges.is_empty() {
            return Err("a mesh without .vt vertices or .ed edges".into());
        }
        if faces.loop_count() != faces.face_count() {
            return Err("faces with holes are not confirmed in MESH".into());
        }
        let vcount = self.vertices.len() / 3;
        let ecount = self.edges.len() / 3;
        // Vertex ids share their word with the hard-edge bit 31, face edge ids theirs with
        // bits 29-31.
        if vcount > REVERSED as usize {
            return Err("more than 2^31 vertices".into());
        }
        if ecount > (1usize << 29) {
            return Err("more than 2^29 edges".into());
        }
        if !self.normals.len().is_multiple_of(3) {
            return Err("normals that are not x y z triples".into());
        }
        let uv_name = self
            .uv_name
            .as_ref()
            .ok_or("no .uvst[0].uvsn UV set name".to_string())?;
        let ids = match faces.uv_sets.as_slice() {
            [(0, ids)] if ids.len() == faces.edges.len() => ids,
            _ => return Err("a mesh without one UV set on every face vertex".into()),
        };
        let uv_count = self.uvs.len() / 2;
        if ids.iter().any(|&u| u < 0 || u as usize >= uv_count) {
            return Err("UV ids past the .uvst[0].uvsp coordinates".into());
        }
        let u32_of = |x: usize| u32::try_from(x).map_err(|_| "a count past 2^32".to_string());
        let mut d = Vec::with_capacity(self.vertices.len() * 4 + faces.edges.len() * 8 + 64);
        d.extend_from_slice(&u32_of(self.vertices.len())?.to_be_bytes());
        for x in &self.vertices {
            d.extend_from_slice(&(*x as f32).to_be_bytes());
        }
        d.extend_from_slice(&u32_of(ecount * 2)?.to_be_bytes());
        // A vertex id: finite, integral, below the vertex count.
        let vertex = |x: f64| -> Result<u32, String> {
            if !x.is_finite() || x.fract() != 0.0 || x < 0.0 || x >= vcount as f64 {
                return Err(format!(
                    "an edge vertex {x} that is not one of the {vcount} vertex ids"
                ));
            }
            Ok(x as u32)
        };
        for e in self.edges.chunks_exact(3) {
            let (a, b) = (vertex(e[0])?, vertex(e[1])?);
            if e[2] != 0.0 && e[2] != 1.0 {
                return Err(format!("an edge smooth flag {} that is not 0 or 1", e[2]));
            }
            let hard = e[2] == 0.0;
            let start = a | if hard { REVERSED } else { 0 };
            d.extend_from_slice(&start.to_be_bytes());
            d.extend_from_slice(&b.to_be_bytes());
        }
        d.extend_from_slice(&u32_of(faces.edges.len())?.to_be_bytes());
        for l in 0..faces.loop_count() {
            let (a, b) = (
                faces.loop_starts[l] as usize,
                faces.loop_starts[l + 1] as usize,
            );
            let Some(lp) = faces.edges.get(a..b) else {
                return Err("a face loop past its edges".into());
            };
            for (i, &e) in lp.iter().enumerate() {
                let (id, rev) = if e < 0 { (-(e + 1), REVERSED) } else { (e, 0) };
                if id as usize >= ecount {
                    return Err("a face edge past the edges".into());
                }
                let last = if i + 1 == lp.len() { END } else { 0 };
                d.extend_from_slice(&(id as u32 | rev | last).to_be_bytes());
            }
        }
        // Normals: float count, x y z f32 each, then (when there are any) a u32 0.
        d.extend_from_slice(&u32_of(self.normals.len())?.to_be_bytes());
        if !self.normals.is_empty() {
            for x in &self.normals {
                d.extend_from_slice(&(*x as f32).to_be_bytes());
            }
            d.extend_from_slice(&0u32.to_be_bytes());
        }
        // One UV set, of index 0.
        d.extend_from_slice(&1u32.to_be_bytes());
        d.extend_from_slice(&0u32.to_be_bytes());
        if uv_name.contains(&0) {
            return Err("a UV set name with a NUL byte".into());
        }
        d.extend_from_slice(uv_name);
        d.push(0);
        d.extend_from_slice(&u32_of(self.uvs.len())?.to_be_bytes());
        for x in &self.uvs {
            d.extend_from_slice(&(*x as f32).to_be_bytes());
        }
        d.extend_from_slice(&u32_of(ids.len())?.to_be_bytes());
        for &u in ids {
            d.extend_from_slice(&(u as u32).to_be_bytes());
        }
        let tail = if year >= 2016 { 20 } else { 16 };
        d.resize(d.len() + tail, 0);
        Ok(d)
    }

    /// Reads `payload` back with the `.mb` reader ([`crate::binary::mesh::decode`]):
    /// `Err(why)` unless it gives these parts' vertex, edge, face-vertex and normal
    /// counts.
    pub fn read_back(&self, payload: &[u8]) -> Result<(), String> {
        use crate::binary::mesh::{decode, Decoded};
        let data = crate::binary::edit::attr_data(b"o", 0x20, payload);
        let chunk =
            crate::binary::file::split_attr_data(crate::iff::Tag::new(b"MESH"), 0, 0, &data);
        let m = match decode(&chunk, crate::units::LinearUnit::Centimeter) {
            Ok(Decoded::Mesh(m)) => m,
            Ok(Decoded::Unconfirmed { what, .. }) => {
                return Err(format!(
                    "the MESH chunk made reads back as unconfirmed: {what}"
                ))
            }
            Err(e) => return Err(format!("the MESH chunk made does not read back: {e}")),
        };
        let face_vertices = self.faces.as_ref().map_or(0, |f| f.edges.len());
        if m.vertices.len() != self.vertices.len()
            || m.edges.len() * 3 != self.edges.len()
            || m.faces.edges.len() != face_vertices
            || Some(m.faces.face_count()) != self.faces.as_ref().map(|f| f.face_count())
            || m.normals.len() != self.normals.len()
        {
            return Err("the MESH chunk made reads back with other counts".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A triangle's parts with edges `ed` (3 numbers an edge).
    fn triangle(ed: &[f64]) -> MeshParts {
        MeshParts {
            vertices: vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            edges: ed.to_vec(),
            faces: Some(PolyFaces {
                edges: vec![0, 1, 2],
                loop_starts: vec![0, 3],
                face_starts: vec![0, 1],
                uv_sets: vec![(0, vec![0, 1, 2])],
                ..PolyFaces::default()
            }),
            uv_name: Some(b"map1".to_vec()),
            uvs: vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
            places: vec!["t".into()],
            ..MeshParts::default()
        }
    }

    #[test]
    fn edge_ids_are_checked_before_they_are_written() {
        let good = triangle(&[0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 2.0, 0.0, 0.0]);
        let p = good.payload(2018).unwrap();
        good.read_back(&p).unwrap();
        for bad in [
            [0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 2.0, f64::NAN, 0.0],
            [0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 2.0, 1.7, 0.0],
            [0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 2.0, -0.5, 0.0],
            [0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 2.0, 0.0, 0.5],
            [0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 2.0, 0.0, f64::INFINITY],
        ] {
            assert!(triangle(&bad).payload(2018).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn a_payload_that_does_not_read_back_is_refused() {
        let m = triangle(&[0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 2.0, 0.0, 0.0]);
        let mut p = m.payload(2018).unwrap();
        // A face edge without its END bits: the reader sees an unmarked face.
        let at = 4 + 9 * 4 + 4 + 6 * 4 + 4 + 2 * 4;
        p[at] &= 0x9f;
        assert!(m.read_back(&p).is_err());
    }
}
