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
//! `.uvst[0].uvsp`, which Maya also writes as their own chunks); no holes, colours or
//! normals; the tail of 16 zero bytes (Maya 2014-2015) or 20 (2016+). Any other mesh is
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
        if start != Some(expected) || v.len() % width != 0 {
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
        for e in self.edges.chunks_exact(3) {
            let (a, b) = (e[0], e[1]);
            if a < 0.0 || b < 0.0 || a as usize >= vcount || b as usize >= vcount {
                return Err("an edge past the vertices".into());
            }
            let hard = e[2] == 0.0;
            let start = a as u32 | if hard { REVERSED } else { 0 };
            d.extend_from_slice(&start.to_be_bytes());
            d.extend_from_slice(&(b as u32).to_be_bytes());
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
        d.extend_from_slice(&0u32.to_be_bytes());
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
}
