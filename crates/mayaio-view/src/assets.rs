//! The page and its scripts and styles, embedded in the binary (no CDN; works offline).

const INDEX: &str = include_str!("../assets/index.html");

/// Assets by the name the page uses: (name, content type, bytes).
pub const ASSETS: &[(&str, &str, &[u8])] = &[
    (
        "app.css",
        "text/css; charset=utf-8",
        include_bytes!("../assets/app.css"),
    ),
    (
        "api.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/api.js"),
    ),
    (
        "image.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/image.js"),
    ),
    (
        "scene.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/scene.js"),
    ),
    (
        "curves.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/curves.js"),
    ),
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../assets/app.js"),
    ),
];

/// The page: the same HTML for the server and for `--static` (which marks itself).
pub fn page(static_site: bool) -> &'static str {
    static STATIC: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    if static_site {
        STATIC.get_or_init(|| {
            INDEX.replace(
                r#"<meta name="mayaio-mode" content="live">"#,
                r#"<meta name="mayaio-mode" content="static">"#,
            )
        })
    } else {
        INDEX
    }
}

/// An asset by exact name.
pub fn get(name: &str) -> Option<(&'static str, &'static [u8])> {
    ASSETS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, mime, bytes)| (*mime, *bytes))
}
