//! `mayaio view PATH...`: fcheck in the browser (the viewer lives in `mayaio-view`).

use std::io::Write;

use clap::Args;

use crate::common::{CmdResult, Ctx, Failure};

/// View pictures, depth maps, sequences, scenes and curves in a browser page served from
/// this machine (127.0.0.1 unless --bind), or write the page as static files.
#[derive(Args, Debug)]
#[command(
    after_help = "The URL printed carries a random access token: requests without it \
are refused (except the page itself). Stop the server with Ctrl-C."
)]
pub struct ViewArgs {
    /// Pictures (IFF, PNG, TIFF, EXR ...), sequences (render.####.iff, render.1-100#.iff,
    /// or a directory), scenes (.ma) and curve files (.anim).
    #[arg(required = true, value_name = "PATH")]
    pub paths: Vec<String>,
    /// Port to listen on (default: a free one).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Do not open a browser; just print the URL.
    #[arg(long)]
    pub no_browser: bool,
    /// Listen on this address or name instead of 127.0.0.1 (other machines can then reach
    /// the viewer: anyone with the URL sees the files).
    #[arg(long, value_name = "ADDR")]
    pub bind: Option<String>,
    /// Write the viewer with everything it shows into this directory instead of serving
    /// it (open OUT/index.html).
    #[arg(long = "static", value_name = "OUT")]
    pub static_out: Option<String>,
    /// Memory for decoded frames, in MiB.
    #[arg(long, default_value_t = 1024, value_name = "MIB")]
    pub cache_mb: usize,
}

pub fn view(_ctx: &Ctx, args: ViewArgs) -> CmdResult {
    let config = mayaio_view::Config {
        paths: args.paths.clone(),
        bind: args.bind.clone(),
        port: args.port,
        cache_bytes: args.cache_mb.max(16) << 20,
        token: None,
    };
    if let Some(out) = &args.static_out {
        let app =
            mayaio_view::App::new(&config.paths, config.cache_bytes).map_err(Failure::Usage)?;
        let report = mayaio_view::static_site::write(&app, std::path::Path::new(out))
            .map_err(|e| mayaio::Error::io(out, e))?;
        for e in &report.errors {
            eprintln!("mayaio view: {e}");
        }
        if report.nodes_left_out > 0 {
            eprintln!(
                "mayaio view: {} scene nodes left out of the static page (at most {} per scene)",
                report.nodes_left_out,
                mayaio_view::static_site::MAX_NODES
            );
        }
        println!("{}", std::path::Path::new(out).join("index.html").display());
        return if report.errors.is_empty() {
            Ok(())
        } else {
            Err(Failure::Reported)
        };
    }
    let running = mayaio_view::start(&config).map_err(|e| match e {
        mayaio_view::Error::Input(m) => Failure::Usage(m),
        other => Failure::Error(mayaio::Error::Invalid(other.to_string())),
    })?;
    mayaio_view::stop_on_signals(running.stopper())?;
    let items = running.app.items().len();
    {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{}", running.url)?;
        out.flush()?;
    }
    eprintln!("mayaio view: {items} item(s) at the URL above (Ctrl-C to stop)");
    if !args.no_browser && !mayaio_view::open_browser(&running.url) {
        eprintln!("mayaio view: no desktop browser to open; open the URL yourself (ssh -L works)");
    }
    running.wait();
    Ok(())
}
