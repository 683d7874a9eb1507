//! `mayaio view`: fcheck in the browser. A small local HTTP server with a JSON API over
//! the library (pictures, depth maps, sequences, scenes, curves) and a page embedded in
//! the binary; or the same page written out as static files (`--static`).
//!
//! The page is a thin face: pixels come decoded from the library (stored values, see
//! [`picture`]), curves are evaluated by the library ([`curves`]), scenes are read with
//! its scene model ([`scene`]). The API is documented in `docs/view-api.md`.
//!
//! Modules: [`security`] (token, Host allow-list, roots), [`sequence`] (frame patterns),
//! [`items`] (what the paths are), [`cache`] (frames within a memory budget, read-ahead),
//! [`app`] (the API), [`server`] (HTTP), [`static_site`] (`--static`), [`assets`].

pub mod app;
pub mod assets;
pub mod cache;
pub mod curves;
pub mod items;
pub mod picture;
pub mod scene;
pub mod security;
pub mod sequence;
pub mod server;
pub mod static_site;

use std::sync::Arc;

pub use app::App;

/// How to serve.
#[derive(Debug, Clone)]
pub struct Config {
    /// Files, sequence patterns and directories to view.
    pub paths: Vec<String>,
    /// The address to listen on (default 127.0.0.1).
    pub bind: Option<String>,
    /// 0 picks a free port.
    pub port: u16,
    /// Frame cache budget in bytes.
    pub cache_bytes: usize,
    /// The access token (default: a new random one).
    pub token: Option<String>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            paths: Vec::new(),
            bind: None,
            port: 0,
            cache_bytes: 1 << 30,
            token: None,
        }
    }
}

/// Why the viewer could not start.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{0}")]
    Input(String),
    #[error("cannot listen: {0}")]
    Listen(std::io::Error),
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// A running server.
pub struct Running {
    /// `http://HOST:PORT/?token=...`
    pub url: String,
    pub addr: std::net::SocketAddr,
    pub token: String,
    pub app: Arc<App>,
    stop: tokio::sync::watch::Sender<bool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Running {
    /// Stops accepting, lets open requests finish (3 s at most), and waits for the
    /// server's threads.
    pub fn stop(mut self) {
        self.shutdown();
    }

    fn shutdown(&mut self) {
        let _ = self.stop.send(true);
        self.app.stop();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    /// A handle that stops the server from another thread or a signal handler.
    pub fn stopper(&self) -> tokio::sync::watch::Sender<bool> {
        self.stop.clone()
    }

    /// Blocks until the server has stopped (after a stopper fired).
    pub fn wait(mut self) {
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        self.app.stop();
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.shutdown();
    }
}

/// Starts the server on its own threads and returns once it listens.
pub fn start(config: &Config) -> Result<Running, Error> {
    let mut app = App::new(&config.paths, config.cache_bytes).map_err(Error::Input)?;
    app.read_ahead = 8;
    let app = Arc::new(app);
    let (listener, name) =
        server::bind(config.bind.as_deref(), config.port).map_err(Error::Listen)?;
    listener.set_nonblocking(true)?;
    let addr = listener.local_addr()?;
    let token = match &config.token {
        Some(t) => t.clone(),
        None => security::new_token()?,
    };
    let hosts = security::HostAllow::new(&name, addr);
    let url_host = if name.contains(':') && !name.starts_with('[') {
        format!("[{name}]")
    } else {
        name.clone()
    };
    let url = format!("http://{url_host}:{}/?token={token}", addr.port());
    let guard = Arc::new(server::Guard {
        token: token.clone(),
        hosts,
    });
    let (stop, stop_rx) = tokio::sync::watch::channel(false);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name("mayaio-view")
        .enable_all()
        .build()?;
    for _ in 0..crate::cache::AHEAD_WORKERS {
        let app = app.clone();
        std::thread::Builder::new()
            .name("mayaio-view-ahead".into())
            .spawn(move || app.ahead_worker())?;
    }
    let thread_app = app.clone();
    let thread = std::thread::Builder::new()
        .name("mayaio-view-server".into())
        .spawn(move || {
            runtime.block_on(async move {
                match tokio::net::TcpListener::from_std(listener) {
                    Ok(l) => server::run(l, thread_app, guard, stop_rx).await,
                    Err(e) => eprintln!("mayaio view: {e}"),
                }
            });
            runtime.shutdown_timeout(std::time::Duration::from_secs(2));
        })?;
    Ok(Running {
        url,
        addr,
        token,
        app,
        stop,
        thread: Some(thread),
    })
}

/// Waits for Ctrl-C (SIGINT) or SIGTERM, then fires `stop`.
pub fn stop_on_signals(stop: tokio::sync::watch::Sender<bool>) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()?;
    std::thread::Builder::new()
        .name("mayaio-view-signals".into())
        .spawn(move || {
            runtime.block_on(async move {
                let stop_int = stop.clone();
                let int = async move {
                    let _ = tokio::signal::ctrl_c().await;
                    let _ = stop_int.send(true);
                };
                #[cfg(unix)]
                let term = async move {
                    use tokio::signal::unix::{signal, SignalKind};
                    if let Ok(mut s) = signal(SignalKind::terminate()) {
                        s.recv().await;
                        let _ = stop.send(true);
                    }
                };
                #[cfg(not(unix))]
                let term = async move {
                    std::future::pending::<()>().await;
                    drop(stop);
                };
                let a = tokio::spawn(int);
                let b = tokio::spawn(term);
                let _ = a.await;
                let _ = b.await;
            });
        })?;
    Ok(())
}

/// Opens `url` in the desktop's browser; false when there is no desktop to open it on.
pub fn open_browser(url: &str) -> bool {
    use std::process::{Command, Stdio};
    let mut cmd = if cfg!(target_os = "macos") {
        let mut c = Command::new("open");
        c.arg(url);
        c
    } else if cfg!(windows) {
        let mut c = Command::new("rundll32");
        c.args(["url.dll,FileProtocolHandler", url]);
        c
    } else {
        if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
            return false;
        }
        let mut c = Command::new("xdg-open");
        c.arg(url);
        c
    };
    cmd.stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .is_ok()
}
