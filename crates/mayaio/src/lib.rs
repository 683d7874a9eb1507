//! mayaio: Maya's file formats without Maya.
//!
//! Layers, lowest first (nothing depends on a layer above it; `tests/test_architecture.py`
//! checks that the top-level modules form no import circle and that the file layers never
//! name [`scene`]):
//! - [`diagnostic`] (located findings, their codes, [`Location`]) under [`error`] (the one
//!   [`Error`] type and its [`Category`]).
//! - [`io`]: logical file names (flib's `FLopen`), search paths, compression, atomic writes.
//! - [`units`]: time, linear and angular units.
//! - The layer-neutral scene vocabulary both file layers and the scene model speak:
//!   [`names`] (node name and plug syntax), [`schema`] (attribute definitions of Maya's node
//!   types) and [`value`] (typed attribute values, the decoded record of one assignment).
//! - [`iff`]: generic structured files (IFF / flib): reader, writer, walker, checker;
//!   [`image`]: Maya IFF images on top of it; [`detect`]: what kind of file a prefix is.
//! - The file layers, like OpenUSD's Sdf: [`ascii`] (Maya ASCII scenes, lossless) and
//!   [`binary`] (Maya binary scenes, `.mb`, on top of [`iff`]: structure, values, chunk
//!   edits, the conversion to `.ma`).
//! - [`scene`]: the scene model over a file layer, like OpenUSD's Usd over Sdf (nodes, DAG,
//!   connections, references, typed edits); the `.ma` loader (`scene::ma`) and the scene's
//!   side of a `.mb` ([`scene::mb`]) live there, not in the layers.
//! - [`anim`]: animation curves, their evaluation, `.anim` and `.mov` files.
//! - [`batch`]: one command over thousands of files: discovery, shards, records, merge;
//!   [`jobs`]: pipeline jobs (dependencies, repath, requires, downgrade, diff);
//!   [`audit`]: scene security; [`report`]: the summaries of every file kind.
#![deny(unsafe_code)]

pub mod anim;
pub mod ascii;
pub mod audit;
pub mod batch;
pub mod binary;
pub mod detect;
pub mod diagnostic;
pub mod error;
pub mod iff;
pub mod image;
pub mod io;
pub mod jobs;
pub mod names;
pub mod report;
pub mod scene;
pub mod schema;
pub mod units;
pub mod value;

pub use error::{Category, Error, Location, Result};
