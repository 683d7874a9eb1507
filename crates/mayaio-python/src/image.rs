//! `mayaio.image` natives: reading Maya IFF images into numpy arrays (whole, region,
//! tile, pixel), writing them from numpy arrays, and converting between formats.
//! Decoding and encoding run with the GIL released.
//!
//! Arrays are top-down (row 0 is the top of the picture): pixels `H x W x C` (uint8 or
//! uint16), depth `H x W` float32.

use std::sync::RwLock;

use numpy::{
    PyArray1, PyArrayMethods, PyReadonlyArray2, PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde_json::Value;

use mayaio::image::{
    self, convert, metadata, Bits, ByteOrder, Channels, Compression, ConvertOptions, DepthOutput,
    FileFormat, FloatPair, Image, ImageFile, Lut, Metadata, ReadOptions, Region, Samples, TileKind,
    WriteOptions, Zoom,
};

use mayaio::report::image::TileRecord;

use crate::errors::IntoPyResult;
use crate::source::{as_name, opener, target, Source};

type Arrays<'py> = (Option<Bound<'py, PyAny>>, Option<Bound<'py, PyAny>>);

/// The decoded image as numpy arrays (pixels H x W x C, depth H x W), moving the buffers.
fn to_arrays<'py>(py: Python<'py>, img: Image) -> PyResult<Arrays<'py>> {
    let (w, h, c) = (
        img.width as usize,
        img.height as usize,
        img.channels.count(),
    );
    let pixels = match img.pixels {
        Some(Samples::U8(v)) => Some(PyArray1::from_vec(py, v).reshape([h, w, c])?.into_any()),
        Some(Samples::U16(v)) => Some(PyArray1::from_vec(py, v).reshape([h, w, c])?.into_any()),
        None => None,
    };
    let depth = match img.depth {
        Some(d) => Some(PyArray1::from_vec(py, d).reshape([h, w])?.into_any()),
        None => None,
    };
    Ok((pixels, depth))
}

fn json_to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The rows of a 2-D array of `T` (None when `lut` is not one).
fn lut_rows<'py, T: numpy::Element + Clone>(lut: &Bound<'py, PyAny>) -> Option<Vec<Vec<T>>> {
    let a = lut.extract::<PyReadonlyArray2<'py, T>>().ok()?;
    Some(
        a.as_array()
            .rows()
            .into_iter()
            .map(|r| r.to_vec())
            .collect(),
    )
}

fn parse_lut(lut: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Lut>> {
    let Some(lut) = lut else { return Ok(None) };
    if let Some(rows) = lut_rows::<u8>(lut) {
        return Ok(Some(Lut::U8(rows)));
    }
    if let Some(rows) = lut_rows::<u16>(lut) {
        return Ok(Some(Lut::U16(rows)));
    }
    Err(PyTypeError::new_err(
        "lut must be a 2-D uint8 (N x 256) or uint16 (N x 65536) array",
    ))
}

fn parse_zoom(zoom: Option<&str>) -> PyResult<Zoom> {
    match zoom {
        None => Ok(Zoom::None),
        Some(z) => Zoom::parse(z).ok_or_else(|| {
            PyValueError::new_err(format!(
                "zoom '{z}' is not understood: use an integer n (enlarge), '1/n' or -n (reduce)"
            ))
        }),
    }
}

/// A coordinate or size from Python: any int, checked here so that a negative or huge
/// value is a ValueError naming it (not an OverflowError).
fn coordinate(what: &str, v: i64) -> PyResult<u32> {
    u32::try_from(v).map_err(|_| {
        PyValueError::new_err(format!(
            "{what}={v} is out of range: coordinates and sizes are 0..{}",
            u32::MAX
        ))
    })
}

fn parse_region(region: Option<(i64, i64, i64, i64)>) -> PyResult<Option<Region>> {
    let Some((x, y, w, h)) = region else {
        return Ok(None);
    };
    Ok(Some(Region::new(
        coordinate("x", x)?,
        coordinate("y", y)?,
        coordinate("width", w)?,
        coordinate("height", h)?,
    )))
}

/// A thread count from Python (None or 0: every core), checked by the library's rule.
fn parse_threads(threads: Option<i64>) -> PyResult<Option<usize>> {
    let Some(t) = threads else { return Ok(None) };
    let n = usize::try_from(t).map_err(|_| {
        PyValueError::new_err(format!(
            "threads={t}: give a positive count (None or 0 uses every core)"
        ))
    })?;
    image::check_threads(Some(n)).py_err()?;
    Ok(Some(n))
}

#[allow(clippy::too_many_arguments)]
fn read_options(
    threads: Option<i64>,
    region: Option<(i64, i64, i64, i64)>,
    zoom: Option<&str>,
    lut: Option<&Bound<'_, PyAny>>,
    colour: bool,
    depth: bool,
    max_pixels: Option<u64>,
) -> PyResult<ReadOptions> {
    Ok(ReadOptions {
        threads: parse_threads(threads)?,
        region: parse_region(region)?,
        zoom: parse_zoom(zoom)?,
        lut: parse_lut(lut)?,
        colour,
        depth,
        max_pixels: max_pixels.unwrap_or(image::DEFAULT_MAX_PIXELS),
    })
}

/// An opened Maya IFF image: the structure is checked, pixels decode on demand.
#[pyclass(frozen, name = "ImageFile", module = "mayaio._native")]
pub struct PyImageFile {
    inner: RwLock<ImageFile<mayaio::io::Data>>,
    name: String,
}

fn poisoned() -> PyErr {
    PyValueError::new_err("the image file is unusable after a panic in another thread")
}

fn open_source(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
) -> PyResult<(ImageFile<mayaio::io::Data>, String)> {
    let src = Source::from_py(source)?;
    let name = src.name();
    let file = match src {
        Source::Name(n) => py.detach(|| image::open_with(&opener(), &n)).py_err()?,
        other => {
            let data = other.data(py)?;
            let mut file = py
                .detach(|| ImageFile::new(data))
                .map_err(|e| e.with_source(&name))
                .py_err()?;
            file.set_source(&name);
            file
        }
    };
    Ok((file, name))
}

#[pymethods]
impl PyImageFile {
    /// The file name (or `<bytes>`).
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// Size, channels, tiles, metadata, warnings (a dict).
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let info = self.inner.read().map_err(|_| poisoned())?.info();
        json_to_py(py, &info)
    }

    #[getter]
    fn width(&self) -> PyResult<u32> {
        Ok(self.inner.read().map_err(|_| poisoned())?.width())
    }

    #[getter]
    fn height(&self) -> PyResult<u32> {
        Ok(self.inner.read().map_err(|_| poisoned())?.height())
    }

    /// Decodes (all or `region=(x, y, w, h)`, top-down) -> (pixels | None, depth | None).
    #[pyo3(signature = (*, threads=None, region=None, zoom=None, lut=None, colour=true, depth=true, max_pixels=None))]
    #[allow(clippy::too_many_arguments)]
    fn read<'py>(
        &self,
        py: Python<'py>,
        threads: Option<i64>,
        region: Option<(i64, i64, i64, i64)>,
        zoom: Option<&str>,
        lut: Option<&Bound<'py, PyAny>>,
        colour: bool,
        depth: bool,
        max_pixels: Option<u64>,
    ) -> PyResult<Arrays<'py>> {
        let options = read_options(threads, region, zoom, lut, colour, depth, max_pixels)?;
        let file = self.inner.read().map_err(|_| poisoned())?;
        let img = py.detach(|| file.read_with(&options)).py_err()?;
        drop(file);
        to_arrays(py, img)
    }

    /// Row bands `(first row, count)` that follow tile rows, top-down.
    fn bands(&self) -> PyResult<Vec<(u32, u32)>> {
        Ok(self.inner.read().map_err(|_| poisoned())?.bands())
    }

    /// The tiles of one kind (`"colour"` or `"depth"`) as dicts, in file order.
    fn tiles<'py>(&self, py: Python<'py>, kind: &str) -> PyResult<Bound<'py, PyAny>> {
        let kind = parse_kind(kind)?;
        let file = self.inner.read().map_err(|_| poisoned())?;
        let h = file.height();
        let list: Vec<TileRecord> = file
            .tiles(kind)
            .iter()
            .map(|t| TileRecord::of(t, h))
            .collect();
        json_to_py(py, &list)
    }

    /// Decodes tile `index` of `kind` -> (pixels | None, depth | None, (x, y, w, h)).
    #[allow(clippy::type_complexity)]
    fn read_tile<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        index: usize,
    ) -> PyResult<(
        Option<Bound<'py, PyAny>>,
        Option<Bound<'py, PyAny>>,
        (u32, u32, u32, u32),
    )> {
        let kind = parse_kind(kind)?;
        let file = self.inner.read().map_err(|_| poisoned())?;
        let tile = py.detach(|| file.read_tile(kind, index)).py_err()?;
        drop(file);
        let r = tile.region;
        let (p, d) = to_arrays(py, tile.image)?;
        Ok((p, d, (r.x, r.y, r.width, r.height)))
    }

    /// Every channel at (x, y), y counted from the top (a dict).
    fn pixel<'py>(&self, py: Python<'py>, x: i64, y: i64) -> PyResult<Bound<'py, PyAny>> {
        let (x, y) = (coordinate("x", x)?, coordinate("y", y)?);
        let p = self
            .inner
            .read()
            .map_err(|_| poisoned())?
            .pixel(x, y)
            .py_err()?;
        json_to_py(py, &p)
    }

    /// Depth statistics (dict) or None.
    fn depth_stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let file = self.inner.read().map_err(|_| poisoned())?;
        let stats = py.detach(|| file.depth_stats()).py_err()?;
        json_to_py(py, &stats)
    }

    /// Forces OpenImageIO's 16-bit alpha byte-order fix on or off; False when the file
    /// is not laid out like OpenImageIO's output.
    fn set_oiio_alpha_fix(&self, on: bool) -> PyResult<bool> {
        Ok(self
            .inner
            .write()
            .map_err(|_| poisoned())?
            .set_oiio_alpha_fix(on))
    }
}

fn parse_kind(kind: &str) -> PyResult<TileKind> {
    match kind.to_ascii_lowercase().as_str() {
        "colour" | "color" | "rgba" => Ok(TileKind::Colour),
        "depth" | "z" | "zbuf" => Ok(TileKind::Depth),
        _ => Err(PyValueError::new_err(format!(
            "tile kind '{kind}' is not 'colour' or 'depth'"
        ))),
    }
}

/// Opens an image (a logical file name or bytes) without decoding pixels.
#[pyfunction]
fn image_open(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<PyImageFile> {
    let (file, name) = open_source(py, source)?;
    Ok(PyImageFile {
        inner: RwLock::new(file),
        name,
    })
}

fn float_pair(v: &Value, key: &str) -> PyResult<Option<FloatPair>> {
    let bad = || {
        PyValueError::new_err(format!(
            "metadata '{key}' must be [a, b] or {{\"values\": [a, b], \"byte_order\": ...}}"
        ))
    };
    if v.is_null() {
        return Ok(None);
    }
    let (values, order) = match v {
        Value::Array(_) => (v, None),
        Value::Object(o) => (o.get("values").ok_or_else(bad)?, o.get("byte_order")),
        _ => return Err(bad()),
    };
    let vals: Vec<f32> = values
        .as_array()
        .ok_or_else(bad)?
        .iter()
        .map(|x| x.as_f64().map(|f| f as f32))
        .collect::<Option<_>>()
        .ok_or_else(bad)?;
    let [a, b] = vals[..] else { return Err(bad()) };
    let byte_order = match order.and_then(Value::as_str) {
        None | Some("big-endian") | Some("big") => ByteOrder::BigEndian,
        Some("little-endian") | Some("little") => ByteOrder::LittleEndian,
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "byte_order '{other}' is not 'big-endian' or 'little-endian'"
            )))
        }
    };
    Ok(Some(FloatPair {
        values: [a, b],
        byte_order,
    }))
}

/// Metadata from the dict `info["metadata"]` has, or a hand-written one.
fn parse_metadata(text: Option<&str>) -> PyResult<Metadata> {
    let Some(text) = text else {
        return Ok(Metadata::default());
    };
    let v: Value = serde_json::from_str(text).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let Value::Object(map) = &v else {
        return Err(PyTypeError::new_err("metadata must be a dict"));
    };
    let known = [
        "version",
        "author",
        "date",
        "history",
        "maya_version",
        "clip_planes",
        "eye_ratios",
        "fields",
        "extra",
    ];
    if let Some(k) = map.keys().find(|k| !known.contains(&k.as_str())) {
        return Err(PyValueError::new_err(format!(
            "unknown metadata key '{k}' (known: {})",
            known.join(", ")
        )));
    }
    let text_of = |key: &str| -> PyResult<Option<String>> {
        match map.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.clone())),
            Some(_) => Err(PyTypeError::new_err(format!(
                "metadata '{key}' must be a string"
            ))),
        }
    };
    let version = match map.get("version") {
        None | Some(Value::Null) => None,
        Some(Value::Bool(true)) => Some(0x0001_0001),
        Some(Value::Bool(false)) => None,
        Some(v) => Some(
            v.as_u64()
                .and_then(|n| u32::try_from(n).ok())
                .ok_or_else(|| {
                    PyValueError::new_err("metadata 'version' must be a 32-bit number or True")
                })?,
        ),
    };
    let date = text_of("date")?.map(|d| if d == "now" { metadata::ctime_now() } else { d });
    Ok(Metadata {
        version,
        author: text_of("author")?,
        date,
        history: text_of("history")?,
        maya_version: text_of("maya_version")?,
        clip_planes: float_pair(
            map.get("clip_planes").unwrap_or(&Value::Null),
            "clip_planes",
        )?,
        eye_ratios: float_pair(map.get("eye_ratios").unwrap_or(&Value::Null), "eye_ratios")?,
        // Raw FLDS and unknown chunks are not in the dict; convert() carries them over.
        fields: None,
        extra: Vec::new(),
    })
}

fn samples_from(array: &Bound<'_, PyAny>) -> PyResult<(Vec<usize>, Samples)> {
    // Contiguous arrays (what the Python layer passes) are copied with one memcpy.
    if let Ok(a) = array.extract::<PyReadonlyArrayDyn<'_, u8>>() {
        let v = a
            .as_slice()
            .map_or_else(|_| a.as_array().iter().copied().collect(), <[u8]>::to_vec);
        return Ok((a.shape().to_vec(), Samples::U8(v)));
    }
    if let Ok(a) = array.extract::<PyReadonlyArrayDyn<'_, u16>>() {
        let v = a
            .as_slice()
            .map_or_else(|_| a.as_array().iter().copied().collect(), <[u16]>::to_vec);
        return Ok((a.shape().to_vec(), Samples::U16(v)));
    }
    Err(PyTypeError::new_err(
        "pixels must be a uint8 or uint16 numpy array",
    ))
}

/// Builds the image to write from numpy arrays.
fn image_from(
    pixels: Option<&Bound<'_, PyAny>>,
    depth: Option<&Bound<'_, PyAny>>,
    channels: Option<&str>,
) -> PyResult<Image> {
    let mut size: Option<(usize, usize)> = None;
    let mut img = Image {
        width: 0,
        height: 0,
        channels: Channels::None,
        pixels: None,
        depth: None,
    };
    if let Some(p) = pixels {
        let (shape, samples) = samples_from(p)?;
        let (h, w, c) = match shape[..] {
            [h, w] => (h, w, 1),
            [h, w, c] => (h, w, c),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "pixels must be H x W or H x W x C, not shape {shape:?}"
                )))
            }
        };
        let layout = match channels {
            Some(name) => Channels::parse(name).ok_or_else(|| {
                PyValueError::new_err(format!("channels '{name}' is not RGB, RGBA, Y, YA or A"))
            })?,
            None => Channels::for_count(c).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "{c} channels: Maya IFF holds 1 (Y), 2 (YA), 3 (RGB) or 4 (RGBA)"
                ))
            })?,
        };
        if layout.count() != c {
            return Err(PyValueError::new_err(format!(
                "channels '{}' need {} samples per pixel, the array has {c}",
                layout.label(),
                layout.count()
            )));
        }
        size = Some((w, h));
        img.channels = layout;
        img.pixels = Some(samples);
    }
    if let Some(d) = depth {
        let a = d
            .extract::<PyReadonlyArrayDyn<'_, f32>>()
            .map_err(|_| PyTypeError::new_err("depth must be a float32 numpy array"))?;
        let shape = a.shape().to_vec();
        let [h, w] = shape[..] else {
            return Err(PyValueError::new_err(format!(
                "depth must be H x W, not shape {shape:?}"
            )));
        };
        if let Some(s) = size {
            if s != (w, h) {
                return Err(PyValueError::new_err(format!(
                    "depth is {w}x{h} but pixels are {}x{}",
                    s.0, s.1
                )));
            }
        }
        size = Some((w, h));
        img.depth = Some(
            a.as_slice()
                .map_or_else(|_| a.as_array().iter().copied().collect(), <[f32]>::to_vec),
        );
    }
    let (w, h) = size.ok_or_else(|| PyValueError::new_err("give pixels, depth, or both"))?;
    img.width = u32::try_from(w).map_err(|_| PyValueError::new_err("image too wide"))?;
    img.height = u32::try_from(h).map_err(|_| PyValueError::new_err("image too tall"))?;
    Ok(img)
}

fn parse_compression(c: &str) -> PyResult<Compression> {
    Compression::parse(c)
        .ok_or_else(|| PyValueError::new_err(format!("compression '{c}' is not 'rle' or 'none'")))
}

/// Writes a Maya IFF image (atomically) from numpy arrays; or returns its bytes when
/// `dest` is None.
#[pyfunction]
#[pyo3(signature = (dest, pixels=None, depth=None, *, channels=None, compression="rle", metadata=None, tile_size=64, aspect=(1, 1), origin=(0, 0), threads=None))]
#[allow(clippy::too_many_arguments)]
fn image_write<'py>(
    py: Python<'py>,
    dest: Option<&Bound<'py, PyAny>>,
    pixels: Option<&Bound<'py, PyAny>>,
    depth: Option<&Bound<'py, PyAny>>,
    channels: Option<&str>,
    compression: &str,
    metadata: Option<&str>,
    tile_size: u32,
    aspect: (u16, u16),
    origin: (i32, i32),
    threads: Option<i64>,
) -> PyResult<Option<Bound<'py, PyBytes>>> {
    let threads = parse_threads(threads)?;
    let img = image_from(pixels, depth, channels)?;
    let options = WriteOptions {
        compression: parse_compression(compression)?,
        tile_size,
        metadata: parse_metadata(metadata)?,
        aspect,
        origin,
        threads,
    };
    match dest.map(target).transpose()? {
        Some(name) => {
            py.detach(|| image::write_file(&name, &img, &options))
                .py_err()?;
            Ok(None)
        }
        None => {
            let bytes = py.detach(|| image::encode(&img, &options)).py_err()?;
            Ok(Some(PyBytes::new(py, &bytes)))
        }
    }
}

/// Converts `src` to `dst`; returns a report dict.
#[pyfunction]
#[pyo3(signature = (src, dst, *, format=None, bits=None, depth="keep", depth_to=None, depth_range=None, compression="rle", premultiply=false, unpremultiply=false, quality=95))]
#[allow(clippy::too_many_arguments)]
fn image_convert<'py>(
    py: Python<'py>,
    src: &Bound<'py, PyAny>,
    dst: &Bound<'py, PyAny>,
    format: Option<&str>,
    bits: Option<u32>,
    depth: &str,
    depth_to: Option<&Bound<'py, PyAny>>,
    depth_range: Option<(f64, f64)>,
    compression: &str,
    premultiply: bool,
    unpremultiply: bool,
    quality: u8,
) -> PyResult<Bound<'py, PyAny>> {
    let format = match format {
        None => None,
        Some(f) => Some(
            FileFormat::parse(f)
                .ok_or_else(|| PyValueError::new_err(format!("unknown format '{f}'")))?,
        ),
    };
    let options = ConvertOptions {
        format,
        bits: match bits {
            None => None,
            Some(8) => Some(Bits::Eight),
            Some(16) => Some(Bits::Sixteen),
            Some(b) => {
                return Err(PyValueError::new_err(format!(
                    "bits must be 8 or 16, not {b}"
                )))
            }
        },
        depth: match depth {
            "keep" => DepthOutput::Keep,
            "picture" => DepthOutput::Picture,
            "drop" => DepthOutput::Drop,
            other => {
                return Err(PyValueError::new_err(format!(
                    "depth '{other}' is not keep, picture or drop"
                )))
            }
        },
        depth_to: depth_to.map(target).transpose()?,
        depth_range,
        compression: parse_compression(compression)?,
        premultiply,
        unpremultiply,
        jpeg_quality: quality,
        threads: None,
    };
    // The library converts between names (it checks that `dst` is not `src`).
    let src = as_name(src)?.ok_or_else(|| {
        PyTypeError::new_err("src must be a path (str or os.PathLike); decode content with read()")
    })?;
    let dst = target(dst)?;
    let opener = opener();
    let report = py
        .detach(|| convert::convert(&opener, &src, &dst, &options))
        .py_err()?;
    json_to_py(py, &report)
}

/// Writes a PNG preview (colour, alpha, Z side by side) of an image to `dest`.
#[pyfunction]
#[pyo3(signature = (src, dest, depth_range=None))]
fn image_preview(
    py: Python<'_>,
    src: &Bound<'_, PyAny>,
    dest: &Bound<'_, PyAny>,
    depth_range: Option<(f64, f64)>,
) -> PyResult<()> {
    let src = Source::from_py(src)?;
    let name = src.name();
    let data = src.data(py)?;
    let dest = target(dest)?;
    py.detach(|| -> mayaio::Result<()> {
        let opener = opener();
        let img = convert::load_bytes(&data, &name)?.image;
        let preview = convert::preview(&img, depth_range)?;
        convert::save(
            &opener,
            &dest,
            &preview,
            FileFormat::Png,
            None,
            &ConvertOptions::default(),
        )
    })
    .py_err()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyImageFile>()?;
    m.add_function(wrap_pyfunction!(image_open, m)?)?;
    m.add_function(wrap_pyfunction!(image_write, m)?)?;
    m.add_function(wrap_pyfunction!(image_convert, m)?)?;
    m.add_function(wrap_pyfunction!(image_preview, m)?)?;
    Ok(())
}
