//! A string value in the file's code page (a leaf: [`super::data`] and [`super::refedits`]
//! hold it, and so does [`super::Value`]).

/// A string value: its bytes (escapes resolved, in the file's code page) and the
/// document's codeset, which [`Text::text`] decodes with (malformed bytes become U+FFFD;
/// ASCII and valid UTF-8 in a UTF-8 file are borrowed, not copied).
#[derive(Clone, PartialEq, Eq)]
pub struct Text {
    pub bytes: Vec<u8>,
    pub encoding: &'static encoding_rs::Encoding,
}

impl std::fmt::Debug for Text {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.text())
    }
}

impl serde::Serialize for Text {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.text())
    }
}

impl Text {
    pub fn new(bytes: Vec<u8>, encoding: &'static encoding_rs::Encoding) -> Text {
        Text { bytes, encoding }
    }

    /// A string from Rust text (UTF-8).
    pub fn from_utf8_str(s: &str) -> Text {
        Text {
            bytes: s.as_bytes().to_vec(),
            encoding: encoding_rs::UTF_8,
        }
    }

    /// The decoded text.
    pub fn text(&self) -> std::borrow::Cow<'_, str> {
        if self.encoding == encoding_rs::UTF_8 || self.bytes.is_ascii() {
            if let Ok(s) = std::str::from_utf8(&self.bytes) {
                return std::borrow::Cow::Borrowed(s);
            }
        }
        self.encoding.decode(&self.bytes).0
    }
}

impl PartialEq<str> for Text {
    fn eq(&self, other: &str) -> bool {
        self.text() == other
    }
}
