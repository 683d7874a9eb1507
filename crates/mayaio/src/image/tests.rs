//! Unit tests of the image layer on synthetic files.
