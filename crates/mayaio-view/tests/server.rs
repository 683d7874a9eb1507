//! The viewer's server from outside: raw HTTP/1.1 over TCP, so that request lines reach
//! it exactly as written (no client normalises `..` or `%2e%2e` away).

use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::time::{Duration, Instant};

use mayaio::image::{Channels, Image, Samples, WriteOptions};
use mayaio_view::{start, Config, Running};

/// A small RGBA + Z picture whose colour encodes the frame number.
fn picture(frame: u8) -> Vec<u8> {
    let (w, h) = (48u32, 32u32);
    let mut px = Vec::new();
    for y in 0..h {
        for x in 0..w {
            px.extend_from_slice(&[frame, x as u8, y as u8, 255]);
        }
    }
    let z: Vec<f32> = (0..w * h)
        .map(|i| if i % 3 == 0 { 0.0 } else { -0.1 })
        .collect();
    let img = Image::new(w, h, Channels::Rgba, Samples::U8(px))
        .unwrap()
        .with_depth(z)
        .unwrap();
    mayaio::image::encode(&img, &WriteOptions::default()).unwrap()
}

struct Fixture {
    _dir: tempfile::TempDir,
    root: std::path::PathBuf,
    outside: std::path::PathBuf,
    server: Running,
}

fn fixture() -> Fixture {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("shots");
    std::fs::create_dir_all(root.join("seq")).unwrap();
    std::fs::write(root.join("beauty.iff"), picture(7)).unwrap();
    for f in 1..=6u8 {
        std::fs::write(root.join(format!("seq/render.{f:04}.iff")), picture(f)).unwrap();
    }
    let outside = dir.path().join("secret.txt");
    std::fs::write(&outside, b"not for the browser").unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&outside, root.join("link.txt")).unwrap();
    let config = Config {
        paths: vec![
            root.join("beauty.iff").to_string_lossy().to_string(),
            root.join("seq").to_string_lossy().to_string(),
        ],
        ..Config::default()
    };
    let server = start(&config).unwrap();
    Fixture {
        root,
        outside,
        server,
        _dir: dir,
    }
}

struct Reply {
    status: u16,
    body: Vec<u8>,
}

fn request(server: &Running, target: &str, headers: &[(&str, String)]) -> Reply {
    let mut s = TcpStream::connect(server.addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    let mut req = format!("GET {target} HTTP/1.1\r\nConnection: close\r\n");
    let mut has_host = false;
    for (k, v) in headers {
        has_host |= k.eq_ignore_ascii_case("host");
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    if !has_host {
        req.push_str(&format!("Host: {}\r\n", server.addr));
    }
    req.push_str("\r\n");
    s.write_all(req.as_bytes()).unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    let head_end = out
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a complete reply");
    let head = String::from_utf8_lossy(&out[..head_end]).to_string();
    let status = head
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    Reply {
        status,
        body: out[head_end + 4..].to_vec(),
    }
}

fn get(server: &Running, target: &str) -> Reply {
    let sep = if target.contains('?') { '&' } else { '?' };
    request(server, &format!("{target}{sep}token={}", server.token), &[])
}

#[test]
fn token_is_required_except_for_the_page() {
    let f = fixture();
    let s = &f.server;
    assert_eq!(request(s, "/", &[]).status, 200);
    assert_eq!(request(s, "/assets/app.js", &[]).status, 200);
    assert_eq!(request(s, "/api/items", &[]).status, 403);
    assert_eq!(request(s, "/api/items?token=wrong", &[]).status, 403);
    // One character off (never the token itself: a token ending in '0' once made this 200).
    let last = if s.token.ends_with('0') { '1' } else { '0' };
    let almost = format!("{}{last}", &s.token[..s.token.len() - 1]);
    assert_eq!(
        request(s, &format!("/api/items?token={almost}"), &[]).status,
        403
    );
    assert_eq!(get(s, "/api/items").status, 200);
    assert_eq!(
        request(s, "/api/items", &[("X-Mayaio-Token", s.token.clone())]).status,
        200
    );
    assert_eq!(
        request(
            s,
            "/api/items",
            &[("Authorization", format!("token {}", s.token))]
        )
        .status,
        200
    );
    // The raw-file route needs it too.
    assert_eq!(request(s, "/files/beauty.iff", &[]).status, 403);
    assert_eq!(get(s, "/files/beauty.iff").status, 200);
    let v: serde_json::Value = serde_json::from_slice(&get(s, "/api/items").body).unwrap();
    assert_eq!(v["items"].as_array().unwrap().len(), 2);
    assert_eq!(v["items"][1]["kind"], "sequence");
    assert_eq!(v["items"][1]["frames"], 6);
}

#[test]
fn foreign_host_headers_are_refused() {
    let f = fixture();
    let s = &f.server;
    let port = s.addr.port();
    for host in [
        "evil.example".to_string(),
        format!("evil.example:{port}"),
        format!("127.0.0.1:{}", port.wrapping_add(1)),
        "127.0.0.1".to_string(),
    ] {
        let r = request(s, "/", &[("Host", host.clone())]);
        assert_eq!(r.status, 403, "Host {host} was accepted");
        let r = request(
            s,
            &format!("/api/items?token={}", s.token),
            &[("Host", host)],
        );
        assert_eq!(r.status, 403);
    }
    assert_eq!(
        request(s, "/", &[("Host", format!("localhost:{port}"))]).status,
        200
    );
    // HTTP/1.0 without a Host header.
    let mut c = TcpStream::connect(s.addr).unwrap();
    c.write_all(b"GET / HTTP/1.0\r\n\r\n").unwrap();
    let mut out = String::new();
    c.read_to_string(&mut out).unwrap();
    assert!(
        out.starts_with("HTTP/1.0 403") || out.starts_with("HTTP/1.1 403"),
        "{out}"
    );
}

#[test]
fn nothing_outside_the_roots_is_served() {
    let f = fixture();
    let s = &f.server;
    let secret = f.outside.to_string_lossy().to_string();
    let checks: Vec<String> = vec![
        // Absolute path outside, as a file and as an item to open.
        format!("/files/{secret}"),
        format!("/api/open?path={secret}"),
        // Plain and encoded traversal.
        "/files/../secret.txt".into(),
        "/files/%2e%2e/secret.txt".into(),
        "/files/%2E%2E%2Fsecret.txt".into(),
        "/files/seq/%2e%2e/%2e%2e/secret.txt".into(),
        "/files/seq/..%2f..%2fsecret.txt".into(),
        "/api/open?path=..%2fsecret.txt".into(),
        "/api/open?path=seq/%2e%2e/%2e%2e/secret.txt".into(),
        "/api/open?path=/etc/passwd".into(),
    ];
    for c in &checks {
        let r = get(s, c);
        assert!(
            r.status == 403 || r.status == 404,
            "{c}: status {} ({})",
            r.status,
            String::from_utf8_lossy(&r.body)
        );
        assert!(!String::from_utf8_lossy(&r.body).contains("not for the browser"));
    }
    // A symlink inside a root pointing outside it.
    #[cfg(unix)]
    {
        assert_eq!(
            get(s, "/files/link.txt").status,
            404,
            "the root is beauty.iff, not its folder"
        );
        let dir_server = start(&Config {
            paths: vec![f.root.to_string_lossy().to_string()],
            ..Config::default()
        })
        .unwrap();
        let r = get(&dir_server, "/files/link.txt");
        assert_eq!(r.status, 403, "{}", String::from_utf8_lossy(&r.body));
        let r = get(&dir_server, "/api/open?path=link.txt");
        assert_eq!(r.status, 403);
        assert_eq!(get(&dir_server, "/files/beauty.iff").status, 200);
        assert_eq!(get(&dir_server, "/files/seq/render.0001.iff").status, 200);
        let r = get(&dir_server, "/api/open?path=seq/render.0002.iff");
        assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    }
    // Assets are looked up by exact name: no way out through them either.
    assert_eq!(request(s, "/assets/../api/items", &[]).status, 404);
    assert_eq!(request(s, "/assets/%2e%2e/secret.txt", &[]).status, 404);
}

#[test]
fn frames_are_decoded_by_the_library_and_read_ahead() {
    let f = fixture();
    let s = &f.server;
    let r = get(s, "/api/item/1/frame/0?ahead=5");
    assert_eq!(r.status, 200);
    let b = &r.body;
    assert_eq!(&b[..4], b"MIOF");
    let n = u32::from_le_bytes([b[4], b[5], b[6], b[7]]) as usize;
    let h: serde_json::Value = serde_json::from_slice(&b[8..8 + n]).unwrap();
    assert_eq!(
        (h["width"].as_u64(), h["height"].as_u64()),
        (Some(48), Some(32))
    );
    let co = h["colour_offset"].as_u64().unwrap() as usize;
    // Top-left pixel of frame 1: R = frame, G = x, B = y (rows top-down).
    assert_eq!(&b[co..co + 4], &[1, 0, 0, 255]);
    let stride = 48 * 4;
    assert_eq!(
        &b[co + stride * 31 + 4 * 47..co + stride * 31 + 4 * 48],
        &[1, 47, 31, 255]
    );
    // The next frames get decoded without being asked for.
    let deadline = Instant::now() + Duration::from_secs(20);
    while s.app.cache.stats().frames < 6 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(s.app.cache.stats().frames, 6);
    let before = s.app.cache.stats().decodes;
    let r = get(s, "/api/item/1/frame/4?ahead=0");
    assert_eq!(r.status, 200);
    assert_eq!(
        s.app.cache.stats().decodes,
        before,
        "a cached frame was decoded again"
    );
    // The probe's exact read agrees with the blob.
    let p: serde_json::Value =
        serde_json::from_slice(&get(s, "/api/item/0/frame/0/pixel/5/3").body).unwrap();
    assert_eq!(p["values"], serde_json::json!([7, 5, 3, 255]));
    assert_eq!(get(s, "/api/item/1/frame/6").status, 404);
    assert_eq!(get(s, "/api/item/9").status, 404);
}

#[test]
fn many_parallel_requests_are_served() {
    let f = fixture();
    let s = &f.server;
    let expected = get(s, "/api/item/1/frame/2?ahead=0").body;
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..48)
            .map(|i| {
                let expected = &expected;
                scope.spawn(move || {
                    for k in 0..4 {
                        let target = match (i + k) % 3 {
                            0 => "/api/item/1/frame/2?ahead=0".to_string(),
                            1 => "/api/items".to_string(),
                            _ => format!("/api/item/1/frame/{}/info", (i + k) % 6),
                        };
                        let r = get(s, &target);
                        assert_eq!(r.status, 200, "{target}");
                        if target.contains("frame/2?") {
                            assert_eq!(&r.body, expected);
                        }
                    }
                })
            })
            .collect();
        for h in handles {
            h.join().unwrap();
        }
    });
}

#[test]
fn the_server_stops_cleanly() {
    let f = fixture();
    let addr = f.server.addr;
    // A keep-alive connection left open must not hold the server up.
    let mut idle = TcpStream::connect(addr).unwrap();
    idle.write_all(format!("GET / HTTP/1.1\r\nHost: {addr}\r\n\r\n").as_bytes())
        .unwrap();
    let t = Instant::now();
    f.server.stop();
    assert!(
        t.elapsed() < Duration::from_secs(5),
        "stop took {:?}",
        t.elapsed()
    );
    assert!(TcpStream::connect_timeout(&addr, Duration::from_secs(1)).is_err());
}

#[test]
fn static_site_has_every_answer() {
    let f = fixture();
    let out = tempfile::tempdir().unwrap();
    let report = mayaio_view::static_site::write(&f.server.app, out.path()).unwrap();
    assert!(report.errors.is_empty(), "{:?}", report.errors);
    let page = std::fs::read_to_string(out.path().join("index.html")).unwrap();
    assert!(page.contains(r#"content="static""#));
    for rel in [
        "assets/app.js",
        "api/items.js",
        "api/item/0.js",
        "api/item/0/frame/0.js",
        "api/item/0/frame/0/info.js",
        "api/item/1/frame/5.js",
    ] {
        assert!(Path::new(&out.path().join(rel)).is_file(), "{rel} missing");
    }
    let items = std::fs::read_to_string(out.path().join("api/items.js")).unwrap();
    let json = items
        .strip_prefix("mayaioStatic(\"items\", ")
        .and_then(|t| t.trim_end().strip_suffix(");"))
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    assert_eq!(v["items"].as_array().unwrap().len(), 2);
}

/// The header and the sections of a frame blob.
fn parse_blob(b: &[u8]) -> (serde_json::Value, &[u8], &[u8]) {
    assert_eq!(&b[..4], b"MIOF");
    let n = u32::from_le_bytes([b[4], b[5], b[6], b[7]]) as usize;
    let h: serde_json::Value = serde_json::from_slice(&b[8..8 + n]).unwrap();
    let at = |k: &str| h[k].as_u64().unwrap() as usize;
    let colour = &b[at("colour_offset")..at("colour_offset") + at("colour_bytes")];
    let depth = &b[at("depth_offset")..at("depth_offset") + at("depth_bytes")];
    (h, colour, depth)
}

#[test]
fn reduced_frames_are_the_librarys_zoomed_decode() {
    use mayaio::image::{ReadOptions, Zoom};
    let f = fixture();
    let s = &f.server;
    let file = mayaio::image::open(&f.root.join("beauty.iff").to_string_lossy()).unwrap();
    for n in [2u32, 3, 5, 64] {
        let r = get(s, &format!("/api/item/0/frame/0?reduce={n}&ahead=0"));
        assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
        let (h, colour, depth) = parse_blob(&r.body);
        // The oracle: the library's own read with zoom (48x32 reduced 3x: 16x11, partial
        // blocks at the bottom; 64x: one pixel).
        let want = file
            .read_with(&ReadOptions {
                zoom: Zoom::Reduce(n),
                ..ReadOptions::default()
            })
            .unwrap();
        assert_eq!(
            (h["width"].as_u64(), h["height"].as_u64()),
            (Some(u64::from(want.width)), Some(u64::from(want.height))),
            "reduce={n}"
        );
        assert_eq!(h["reduce"], n);
        assert_eq!(
            (h["full_width"].as_u64(), h["full_height"].as_u64()),
            (Some(48), Some(32))
        );
        assert_eq!(
            Some(colour.to_vec()),
            want.pixels.as_ref().map(|p| p.to_u8())
        );
        let z: Vec<f32> = depth
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect();
        assert_eq!(Some(z), want.depth, "reduce={n}");
    }
    // One decode served all of them and the full frame after them.
    let decodes = s.app.cache.stats().decodes;
    let full = get(s, "/api/item/0/frame/0?ahead=0");
    assert_eq!(
        s.app.cache.stats().decodes,
        decodes,
        "the full frame was decoded again"
    );
    let (h, colour, _) = parse_blob(&full.body);
    assert_eq!(
        (h["width"].as_u64(), h["reduce"].as_u64()),
        (Some(48), Some(1))
    );
    assert_eq!(
        Some(colour.to_vec()),
        file.read().unwrap().pixels.map(|p| p.to_u8())
    );
    assert_eq!(get(s, "/api/item/0/frame/0?reduce=1").body, full.body);
    // fit=WxH: the largest reduction still at least the size the picture is shown at.
    for (fit, n) in [
        ("24x16", 2),
        ("20x30", 2),
        ("15x100", 3),
        ("48x32", 1),
        ("4000x4000", 1),
    ] {
        let r = get(s, &format!("/api/item/0/frame/0?fit={fit}"));
        assert_eq!(r.status, 200);
        assert_eq!(parse_blob(&r.body).0["reduce"], n, "fit={fit}");
    }
    assert_eq!(get(s, "/api/item/0/frame/0?fit=1x1").status, 200);
    for bad in [
        "reduce=0",
        "reduce=65",
        "reduce=x",
        "fit=0x10",
        "fit=10",
        "fit=axb",
    ] {
        let r = get(s, &format!("/api/item/0/frame/0?{bad}"));
        assert_eq!(r.status, 400, "{bad}: {}", String::from_utf8_lossy(&r.body));
    }
}
