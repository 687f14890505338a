//! `prism serve`: a live view of a render in the browser (docs/serve.md).
//!
//! A small synchronous HTTP server (`tiny_http`: no async runtime to build,
//! and one thread answers a page's polls easily) serves the page compiled
//! into the binary and the render's own endpoints, nothing from disk. The
//! render runs on a [`prism::Session`] in a background thread ([`live`]);
//! the scene file and the files it includes are watched ([`watch`]).

pub mod live;
pub mod tree;
pub mod watch;

use crate::commands::Interrupted;
use live::{Live, RunState};
use prism::{IntegratorKind, Named, Settings, Threads, ToneMap};
use prism_io::checkpoint::{self, Meta};
use prism_io::{Format, atomic, image_file, json};
use prism_scene::{Loaded, Overrides};
use std::io::{Cursor, Write};
use std::net::{IpAddr, SocketAddr, TcpListener};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tiny_http::{Header, Method, Request, Response};

const INDEX_HTML: &str = include_str!("page/index.html");
const PAGE_JS: &str = include_str!("page/page.js");
const PAGE_CSS: &str = include_str!("page/page.css");

/// How many ports after a taken one are tried.
const PORT_TRIES: u16 = 100;

/// What `prism serve` was asked for.
#[derive(Clone, Debug)]
pub struct ServeOptions {
    /// The scene file.
    pub scene: PathBuf,
    /// The overrides of the command line.
    pub overrides: Overrides,
    /// Where "save image" writes (its checkpoint beside it).
    pub output: PathBuf,
    /// The address to bind.
    pub bind: IpAddr,
    /// The first port tried (0: any free one).
    pub port: u16,
    /// Render threads (0: one per core).
    pub threads: usize,
    /// The tone map and exposure the page starts with and a save uses by default.
    pub tonemap: ToneMap,
    /// Exposure in stops.
    pub exposure: f32,
}

/// A running server: its address, the render, and what it writes.
pub struct Server {
    http: tiny_http::Server,
    addr: SocketAddr,
    live: Arc<Live>,
    opts: ServeOptions,
    /// The overrides of the render: the command line's and the page's restart choices.
    overrides: Arc<Mutex<Overrides>>,
    watcher: watch::Watcher,
}

/// Binds `ip` at `port` or, if taken, the next free port after it.
pub fn bind(ip: IpAddr, port: u16) -> std::io::Result<TcpListener> {
    let mut last = None;
    for p in 0..PORT_TRIES {
        let Some(port) = port.checked_add(p) else { break };
        match TcpListener::bind((ip, port)) {
            Ok(l) => return Ok(l),
            Err(e) if e.kind() == std::io::ErrorKind::AddrInUse && port != 0 => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| std::io::Error::other("no port to try")))
}

impl Server {
    /// Listens, and starts rendering `loaded` (the caller loaded it from
    /// `opts.scene`, so its warnings and errors print as the CLI prints them).
    pub fn start(opts: ServeOptions, loaded: Loaded) -> anyhow::Result<Self> {
        let listener = bind(opts.bind, opts.port).map_err(|e| {
            anyhow::anyhow!("cannot listen on {}:{} (or the {PORT_TRIES} ports after it): {e}", opts.bind, opts.port)
        })?;
        let addr = listener.local_addr()?;
        let http =
            tiny_http::Server::from_listener(listener, None).map_err(|e| anyhow::anyhow!("cannot serve: {e}"))?;
        let threads = Threads::new(opts.threads)?;
        let base = opts.scene.parent().map(Path::to_path_buf).unwrap_or_default();
        let files = watch::paths(&base, &loaded);
        let live = Live::start(loaded, threads);
        let overrides = Arc::new(Mutex::new(opts.overrides.clone()));
        let watcher = watch::Watcher::start(opts.scene.clone(), files, live.clone(), overrides.clone());
        Ok(Self { http, addr, live, opts, overrides, watcher })
    }

    /// The address it listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The render.
    pub fn live(&self) -> &Arc<Live> {
        &self.live
    }

    /// Answers requests until `stop()` says so (checked at least every 100 ms).
    pub fn run(&self, stop: &dyn Fn() -> bool) {
        while !stop() {
            match self.http.recv_timeout(Duration::from_millis(100)) {
                Ok(Some(req)) => self.answer(req),
                Ok(None) => {}
                Err(_) => std::thread::sleep(Duration::from_millis(10)),
            }
        }
    }

    /// Stops the render after its pass and writes the image and, unless it
    /// is complete, the checkpoint, as `prism render` does when stopped.
    pub fn finish(&self) -> anyhow::Result<()> {
        self.watcher.stop();
        self.live.pause();
        let state = self.live.view().state;
        let (image, ckpt) = self.save(state != RunState::Complete, self.opts.tonemap, self.opts.exposure)?;
        let v = self.live.view();
        let (done, total) = (v.frame.as_ref().map_or(0, |f| f.film.samples.end), v.settings.spp);
        match ckpt {
            None => {
                let _ = writeln!(std::io::stderr(), "wrote {}", image.display());
                Ok(())
            }
            Some(ckpt) => Err(Interrupted(format!(
                "interrupted after {done} of {total} samples per pixel; wrote {} and {}\nresume with: prism render --resume {}",
                image.display(),
                ckpt.display(),
                ckpt.display()
            ))
            .into()),
        }
    }

    /// Writes the image so far (and its checkpoint when asked), returning the paths.
    fn save(&self, with_ckpt: bool, map: ToneMap, exposure: f32) -> anyhow::Result<(PathBuf, Option<PathBuf>)> {
        let out = &self.opts.output;
        let (frame, loaded, settings) = {
            let v = self.live.view();
            (v.frame.clone(), v.loaded.clone(), v.settings.clone())
        };
        let frame = frame.ok_or_else(|| anyhow::anyhow!("no pass has finished yet: nothing to save"))?;
        image_file::write_image_mapped(out, &frame.film.image(), map, exposure)?;
        if !with_ckpt {
            return Ok((out.clone(), None));
        }
        let ckpt = checkpoint::path_for(out);
        let overrides = self.overrides.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let meta = Meta {
            scene: checkpoint::relative_scene(&ckpt, &self.opts.scene),
            files: loaded.files.clone(),
            settings: settings.identity().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            settings_hash: checkpoint::settings_hash(&settings),
            overrides,
            target: settings.samples(),
            pass_spp: 0,
            tonemap: map,
            exposure,
        };
        atomic::write_bytes_atomic(&ckpt, &checkpoint::encode(&meta, &frame.film))?;
        Ok((out.clone(), Some(ckpt)))
    }

    fn answer(&self, req: Request) {
        if let Some(why) = self.refusal(&req) {
            return Reply::error(403, why).send(req);
        }
        let url = req.url().to_string();
        let (path, query) = url.split_once('?').unwrap_or((&url, ""));
        let q = |k: &str| query.split('&').filter_map(|kv| kv.split_once('=')).find(|(a, _)| *a == k).map(|(_, v)| v);
        let get = *req.method() == Method::Get || *req.method() == Method::Head;
        let post = *req.method() == Method::Post;
        let reply = match (path, get, post) {
            ("/", true, _) | ("/index.html", true, _) => Reply::text(INDEX_HTML, "text/html; charset=utf-8"),
            ("/page.js", true, _) => Reply::text(PAGE_JS, "text/javascript; charset=utf-8"),
            ("/page.css", true, _) => Reply::text(PAGE_CSS, "text/css; charset=utf-8"),
            ("/status", true, _) => {
                self.live.watch();
                Reply::json(self.status())
            }
            ("/frame.png", true, _) => {
                self.live.watch();
                self.frame(q("tonemap"), q("exposure"))
            }
            ("/film.exr", true, _) => self.exr(),
            ("/pixel", true, _) => self.pixel(q("x"), q("y")),
            ("/explain", true, _) => self.explain(q("x"), q("y")),
            ("/pause", _, true) => {
                self.live.pause();
                Reply::json(self.status())
            }
            ("/resume", _, true) => {
                self.live.resume();
                Reply::json(self.status())
            }
            ("/restart", _, true) => self.restart(q("spp"), q("max_depth"), q("integrator")),
            ("/save", _, true) | ("/checkpoint", _, true) => {
                let map = q("tonemap").and_then(|t| ToneMap::from_name(t).ok()).unwrap_or(self.opts.tonemap);
                let exposure = q("exposure").and_then(|e| e.parse().ok()).unwrap_or(self.opts.exposure);
                match self.save(path == "/checkpoint", map, exposure) {
                    Ok((img, ckpt)) => {
                        let wrote = ckpt.unwrap_or(img);
                        Reply::json(format!("{{\"wrote\":{}}}", json::string(&wrote.to_string_lossy())))
                    }
                    Err(e) => Reply::error(409, &format!("{e:#}")),
                }
            }
            (
                "/" | "/index.html" | "/page.js" | "/page.css" | "/status" | "/frame.png" | "/film.exr" | "/pixel"
                | "/explain" | "/pause" | "/resume" | "/restart" | "/save" | "/checkpoint",
                _,
                _,
            ) => Reply::error(405, "method not allowed"),
            _ => Reply::error(404, "not found: the page serves only its own endpoints (docs/serve.md)"),
        };
        reply.send(req);
    }

    /// Why a request is refused before it is read: a `Host` other than the
    /// address served (a DNS-rebinding page), or a control without the
    /// page's `X-Prism` header (a cross-site form cannot send one, and a
    /// cross-site script asking to is stopped by the browser's preflight).
    fn refusal(&self, req: &Request) -> Option<&'static str> {
        let header = |name: &'static str| req.headers().iter().find(|h| h.field.equiv(name)).map(|h| h.value.as_str());
        let host = header("Host").unwrap_or("");
        let name = host.rsplit_once(':').map_or(host, |(name, _)| name);
        let ip = self.addr.ip();
        let ours = ip.is_unspecified()
            || ["localhost", "127.0.0.1", "[::1]"].contains(&name)
            || name.trim_matches(['[', ']']).parse::<IpAddr>() == Ok(ip);
        if !ours {
            return Some("this server answers only requests addressed to it (Host: 127.0.0.1 or localhost)");
        }
        if *req.method() == Method::Post && header("X-Prism").is_none() {
            return Some("a control needs the page's X-Prism header");
        }
        None
    }

    fn status(&self) -> String {
        let v = self.live.view();
        let (done, total) = v.progress();
        let s = &v.settings;
        let (elapsed, rays, frame) = v.frame.as_ref().map_or((0.0, 0, 0), |f| (f.elapsed, f.rays, f.id));
        let rays_per_s = if elapsed > 0.0 { rays as f64 / elapsed } else { 0.0 };
        let eta = if done > 0.0 && v.state == RunState::Rendering {
            json::number(elapsed / done * (f64::from(total) - done))
        } else {
            "null".into()
        };
        format!(
            "{{\"state\":\"{}\",\"frame\":{frame},\"generation\":{},\"scene\":{},\"width\":{},\"height\":{},\"done\":{},\"total\":{total},\
             \"spp\":{},\"max_depth\":{},\"integrator\":{},\"integrators\":[{}],\"rays\":{rays},\"rays_per_s\":{},\"elapsed\":{},\"eta\":{eta},\
             \"error\":{},\"reload\":{},\"copy_ms\":{},\"tonemap\":\"{}\",\"exposure\":{}}}",
            v.state.name(),
            v.generation,
            json::string(&self.opts.scene.to_string_lossy()),
            s.width,
            s.height,
            json::number(done),
            s.spp,
            s.max_depth,
            json::string(s.integrator.name()),
            IntegratorKind::names().iter().map(|n| json::string(n)).collect::<Vec<_>>().join(","),
            json::number(rays_per_s),
            json::number(elapsed),
            v.error.as_deref().map_or("null".into(), json::string),
            v.last_reload.map_or("null".into(), json::string),
            v.frame.as_ref().map_or("null".into(), |f| json::number(f.copy * 1e3)),
            self.opts.tonemap.name(),
            json::number(f64::from(self.opts.exposure)),
        )
    }

    fn frame(&self, tonemap: Option<&str>, exposure: Option<&str>) -> Reply {
        let map = match tonemap.map(ToneMap::from_name) {
            None => self.opts.tonemap,
            Some(Ok(m)) => m,
            Some(Err(e)) => return Reply::error(400, &e.to_string()),
        };
        let exposure = match exposure.map(str::parse::<f32>) {
            None => self.opts.exposure,
            Some(Ok(e)) if e.is_finite() && e.abs() <= 64.0 => e,
            _ => return Reply::error(400, "exposure: expected a number of stops in -64..=64"),
        };
        let Some(frame) = self.live.view().frame.clone() else {
            return Reply::error(404, "no pass has finished yet");
        };
        let mut png = Cursor::new(Vec::new());
        match image_file::encode_mapped(Format::Png, &frame.film.image(), map, exposure, &mut png) {
            Ok(()) => Reply::bytes(png.into_inner(), "image/png").header("X-Frame", &frame.id.to_string()),
            Err(e) => Reply::error(500, &e),
        }
    }

    fn exr(&self) -> Reply {
        let Some(frame) = self.live.view().frame.clone() else {
            return Reply::error(404, "no pass has finished yet");
        };
        let mut exr = Cursor::new(Vec::new());
        match image_file::encode(Format::Exr, &frame.film.image(), &mut exr) {
            Ok(()) => Reply::bytes(exr.into_inner(), "image/x-exr")
                .header("Content-Disposition", "attachment; filename=\"film.exr\""),
            Err(e) => Reply::error(500, &e),
        }
    }

    fn pixel(&self, x: Option<&str>, y: Option<&str>) -> Reply {
        let Some((x, y)) = xy(x, y) else { return Reply::error(400, "expected ?x=X&y=Y, two whole numbers") };
        let Some(frame) = self.live.view().frame.clone() else {
            return Reply::error(404, "no pass has finished yet");
        };
        let f = &frame.film;
        if x >= f.width || y >= f.height {
            return Reply::error(400, &format!("pixel {x},{y} is outside the {}x{} image", f.width, f.height));
        }
        let c = f.image().get(x, y);
        let n = |v: f32| json::number(f64::from(v));
        Reply::json(format!(
            "{{\"pixel\":[{x},{y}],\"rgb\":[{},{},{}],\"spp\":{}}}",
            n(c.x),
            n(c.y),
            n(c.z),
            f.samples.end
        ))
    }

    fn explain(&self, x: Option<&str>, y: Option<&str>) -> Reply {
        let Some((x, y)) = xy(x, y) else { return Reply::error(400, "expected ?x=X&y=Y, two whole numbers") };
        let (loaded, settings) = {
            let v = self.live.view();
            (v.loaded.clone(), v.settings.clone())
        };
        match tree::tree_json(&loaded.scene, &settings, x, y) {
            Ok(j) => Reply::json(j),
            Err(e) => Reply::error(400, &e),
        }
    }

    fn restart(&self, spp: Option<&str>, depth: Option<&str>, integrator: Option<&str>) -> Reply {
        let mut settings: Settings = self.live.view().settings.clone();
        let mut overrides = self.overrides.lock().unwrap_or_else(|e| e.into_inner()).clone();
        if let Some(s) = spp {
            match s.parse::<u32>() {
                Ok(n) if (1..=1 << 20).contains(&n) => (settings.spp, overrides.spp) = (n, Some(n)),
                _ => return Reply::error(400, &format!("spp: expected a whole number in 1..=1048576, found '{s}'")),
            }
        }
        if let Some(d) = depth {
            match d.parse::<u32>() {
                Ok(n) if (1..=1024).contains(&n) => (settings.max_depth, overrides.max_depth) = (n, Some(n)),
                _ => return Reply::error(400, &format!("max_depth: expected a whole number in 1..=1024, found '{d}'")),
            }
        }
        if let Some(i) = integrator {
            match IntegratorKind::from_name(i) {
                Ok(k) => (settings.integrator, overrides.integrator) = (k, Some(i.to_string())),
                Err(e) => return Reply::error(400, &e.to_string()),
            }
        }
        // A restart renders the whole image afresh.
        settings.samples = None;
        settings.crop = None;
        match self.live.restart(settings) {
            Ok(()) => {
                *self.overrides.lock().unwrap_or_else(|e| e.into_inner()) = overrides;
                Reply::json(self.status())
            }
            Err(e) => Reply::error(400, &e),
        }
    }
}

fn xy(x: Option<&str>, y: Option<&str>) -> Option<(u32, u32)> {
    Some((x?.parse().ok()?, y?.parse().ok()?))
}

/// An answer.
struct Reply {
    status: u16,
    body: Vec<u8>,
    headers: Vec<Header>,
}

impl Reply {
    fn bytes(body: Vec<u8>, content_type: &str) -> Self {
        Self { status: 200, body, headers: Vec::new() }
            .header("Content-Type", content_type)
            .header("Cache-Control", "no-store")
            .header("X-Content-Type-Options", "nosniff")
    }

    fn text(body: &str, content_type: &str) -> Self {
        Self::bytes(body.as_bytes().to_vec(), content_type)
    }

    fn json(body: String) -> Self {
        Self::bytes(body.into_bytes(), "application/json")
    }

    fn error(status: u16, message: &str) -> Self {
        Self { status, ..Self::json(format!("{{\"error\":{}}}", json::string(message))) }
    }

    fn header(mut self, name: &str, value: &str) -> Self {
        if let Ok(h) = Header::from_bytes(name.as_bytes(), value.as_bytes()) {
            self.headers.push(h);
        }
        self
    }

    fn send(self, req: Request) {
        let mut r = Response::from_data(self.body).with_status_code(self.status);
        for h in self.headers {
            r.add_header(h);
        }
        // A viewer gone mid-answer is not the server's problem.
        let _ = req.respond(r);
    }
}
