//! The HTTP server: hyper on a small tokio runtime, loopback by default.
//!
//! Every request must name this server in its `Host` header (DNS rebinding). The page
//! and its embedded assets are served to anyone who can reach the port; everything under
//! `/api/` and `/files/` needs the access token (`?token=`, an `X-Mayaio-Token` header,
//! or `Authorization: token ...`/`Bearer ...`). Only GET and HEAD are answered.

use std::convert::Infallible;
use std::future::Future;
use std::net::SocketAddr;
use std::sync::Arc;
use std::task::Poll;

use bytes::Bytes;
use http_body_util::Full;
use hyper::body::Incoming;
use hyper::header::{self, HeaderValue};
use hyper::{Method, Request, Response, StatusCode};
use percent_encoding::percent_decode_str;
use serde_json::json;

use crate::app::{Answer, App, Query};
use crate::assets;
use crate::security::{same_token, HostAllow};

/// What every request is checked against.
pub struct Guard {
    pub token: String,
    pub hosts: HostAllow,
}

type Body = Full<Bytes>;

/// A blob shared with the cache, handed to hyper without a copy.
struct Shared(crate::cache::Blob);

impl AsRef<[u8]> for Shared {
    fn as_ref(&self) -> &[u8] {
        self.0.as_slice()
    }
}

fn respond(status: StatusCode, content_type: &str, body: Bytes) -> Response<Body> {
    let mut r = Response::new(Full::new(body));
    *r.status_mut() = status;
    let h = r.headers_mut();
    let set = |h: &mut hyper::HeaderMap, k: header::HeaderName, v: &str| {
        if let Ok(v) = HeaderValue::from_str(v) {
            h.insert(k, v);
        }
    };
    set(h, header::CONTENT_TYPE, content_type);
    set(h, header::CACHE_CONTROL, "no-store");
    set(h, header::X_CONTENT_TYPE_OPTIONS, "nosniff");
    set(h, header::X_FRAME_OPTIONS, "DENY");
    set(h, header::REFERRER_POLICY, "no-referrer");
    set(
        h,
        header::CONTENT_SECURITY_POLICY,
        "default-src 'self'; img-src 'self' data: blob:; connect-src 'self' data:; frame-ancestors 'none'",
    );
    r
}

fn error(status: u16, message: &str) -> Response<Body> {
    let status = StatusCode::from_u16(status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    respond(
        status,
        "application/json",
        Bytes::from(json!({"error": message}).to_string()),
    )
}

fn token_of(req: &Request<Incoming>, query: &Query) -> Option<String> {
    if let Some(t) = query.iter().find(|(k, _)| k == "token") {
        return Some(t.1.clone());
    }
    let h = req.headers();
    if let Some(t) = h.get("x-mayaio-token").and_then(|v| v.to_str().ok()) {
        return Some(t.trim().to_string());
    }
    let auth = h.get(header::AUTHORIZATION)?.to_str().ok()?;
    let (scheme, value) = auth.trim().split_once(' ')?;
    matches!(scheme.to_ascii_lowercase().as_str(), "token" | "bearer")
        .then(|| value.trim().to_string())
}

fn decode(s: &str) -> String {
    percent_decode_str(s).decode_utf8_lossy().to_string()
}

fn parse_query(q: Option<&str>) -> Query {
    q.unwrap_or("")
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let (k, v) = p.split_once('=').unwrap_or((p, ""));
            (decode(&k.replace('+', " ")), decode(&v.replace('+', " ")))
        })
        .collect()
}

fn answer_response(a: Answer) -> Response<Body> {
    match a {
        Answer::Json(v) => respond(
            StatusCode::OK,
            "application/json",
            Bytes::from(v.to_string()),
        ),
        Answer::Blob(b) => respond(
            StatusCode::OK,
            "application/octet-stream",
            Bytes::from_owner(Shared(b)),
        ),
        Answer::File(bytes) => respond(
            StatusCode::OK,
            "application/octet-stream",
            Bytes::from(bytes),
        ),
        Answer::Error(code, m) => error(code, &m),
    }
}

/// Answers one request.
pub async fn handle(
    app: Arc<App>,
    guard: Arc<Guard>,
    req: Request<Incoming>,
) -> Result<Response<Body>, Infallible> {
    let host = req
        .headers()
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .map(str::to_string)
        .or_else(|| req.uri().authority().map(|a| a.to_string()));
    if !guard.hosts.permits(host.as_deref()) {
        return Ok(error(
            403,
            "this server answers only to its own address (Host header refused)",
        ));
    }
    if req.method() != Method::GET && req.method() != Method::HEAD {
        return Ok(error(405, "only GET and HEAD"));
    }
    let path = req.uri().path().to_string();
    let query = parse_query(req.uri().query());
    if path == "/" || path == "/index.html" {
        return Ok(respond(
            StatusCode::OK,
            "text/html; charset=utf-8",
            Bytes::from_static(assets::page(false).as_bytes()),
        ));
    }
    if path == "/favicon.ico" {
        return Ok(respond(
            StatusCode::NO_CONTENT,
            "image/x-icon",
            Bytes::new(),
        ));
    }
    if let Some(name) = path.strip_prefix("/assets/") {
        return Ok(match assets::get(name) {
            Some((mime, bytes)) => respond(StatusCode::OK, mime, Bytes::from_static(bytes)),
            None => error(404, "no such asset"),
        });
    }
    let api = path.strip_prefix("/api/").map(str::to_string);
    let files = path.strip_prefix("/files/").map(str::to_string);
    if api.is_none() && files.is_none() {
        return Ok(error(404, "not found"));
    }
    let authorised = token_of(&req, &query).is_some_and(|t| same_token(&t, &guard.token));
    if !authorised {
        return Ok(error(
            403,
            "missing or wrong access token: open the URL mayaio view printed",
        ));
    }
    let work = move || match (api, files) {
        (Some(rest), _) => {
            let segments: Vec<String> = rest.split('/').map(decode).collect();
            let refs: Vec<&str> = segments.iter().map(String::as_str).collect();
            app.answer(&refs, &query)
        }
        (None, Some(rest)) => app.file(&decode(&rest)),
        _ => Answer::Error(404, "not found".into()),
    };
    let answer = tokio::task::spawn_blocking(work)
        .await
        .unwrap_or_else(|e| Answer::Error(500, format!("request failed: {e}")));
    Ok(answer_response(answer))
}

/// Accepts connections until `stop` fires, then lets open connections finish.
pub async fn run(
    listener: tokio::net::TcpListener,
    app: Arc<App>,
    guard: Arc<Guard>,
    stop: tokio::sync::watch::Receiver<bool>,
) {
    let mut tasks = tokio::task::JoinSet::new();
    loop {
        let mut stop_rx = stop.clone();
        let accept = listener.accept();
        let stopped = async move {
            let _ = stop_rx.wait_for(|s| *s).await;
        };
        match first(accept, stopped).await {
            Either::Left(Ok((stream, _))) => {
                let _ = stream.set_nodelay(true);
                let (app, guard) = (app.clone(), guard.clone());
                let mut stop_rx = stop.clone();
                tasks.spawn(async move {
                    let service = hyper::service::service_fn(move |req| {
                        handle(app.clone(), guard.clone(), req)
                    });
                    let conn = hyper::server::conn::http1::Builder::new()
                        .serve_connection(hyper_util::rt::TokioIo::new(stream), service);
                    let mut conn = std::pin::pin!(conn);
                    let stopped = async move {
                        let _ = stop_rx.wait_for(|s| *s).await;
                    };
                    // On stop: current requests complete, keep-alive ends.
                    if let Either::Right(()) = first(conn.as_mut(), stopped).await {
                        conn.as_mut().graceful_shutdown();
                        let _ = conn.await;
                    }
                });
                // Reap finished connections so the set stays small.
                while tasks.try_join_next().is_some() {}
            }
            Either::Left(Err(_)) => {
                // Out of file descriptors and the like: wait a little, keep serving.
                tokio::time::sleep(std::time::Duration::from_millis(50)).await;
            }
            Either::Right(()) => break,
        }
    }
    drop(listener);
    let drain = async { while tasks.join_next().await.is_some() {} };
    let _ = tokio::time::timeout(std::time::Duration::from_secs(3), drain).await;
    tasks.abort_all();
}

enum Either<A, B> {
    Left(A),
    Right(B),
}

/// The output of whichever future finishes first.
async fn first<A: Future, B: Future>(a: A, b: B) -> Either<A::Output, B::Output> {
    let mut a = std::pin::pin!(a);
    let mut b = std::pin::pin!(b);
    std::future::poll_fn(|cx| {
        if let Poll::Ready(v) = a.as_mut().poll(cx) {
            return Poll::Ready(Either::Left(v));
        }
        if let Poll::Ready(v) = b.as_mut().poll(cx) {
            return Poll::Ready(Either::Right(v));
        }
        Poll::Pending
    })
    .await
}

/// The address the server listens on, and the name used in its URL.
pub fn bind(bind: Option<&str>, port: u16) -> std::io::Result<(std::net::TcpListener, String)> {
    let name = bind.unwrap_or("127.0.0.1").to_string();
    let addrs: Vec<SocketAddr> =
        std::net::ToSocketAddrs::to_socket_addrs(&(name.as_str(), port))?.collect();
    let mut last = None;
    for addr in addrs {
        match std::net::TcpListener::bind(addr) {
            Ok(l) => return Ok((l, name)),
            Err(e) => last = Some(e),
        }
    }
    Err(last.unwrap_or_else(|| {
        std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("{name}: no address to listen on"),
        )
    }))
}
