//! `prism serve`'s endpoints over loopback: a server on a free port, asked
//! with plain HTTP/1.0 requests (no client library), its answers checked
//! against `prism::render` of the same scene.

use prism::{Image, Threads};
use prism_cli::serve::{ServeOptions, Server};
use prism_scene::Overrides;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// A sphere of material `red` in front of the camera, one point light.
fn scene_text(color: &str, spp: u32, size: u32) -> String {
    format!(
        "[render]\nwidth = {size}\nheight = {size}\nspp = {spp}\nintegrator = \"whitted\"\n\n\
         [camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n\n\
         [materials.red]\ncolor = {color}\nka = 0.1\nkd = 0.8\n\n\
         [[objects]]\nname = \"ball\"\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"red\"\n\n\
         [[lights]]\ntype = \"point\"\nposition = [3, 4, 5]\ncolor = 1.0\n"
    )
}

struct Running {
    server: Arc<Server>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
    dir: PathBuf,
}

impl Running {
    fn start(scene: &Path, overrides: Overrides, dir: &Path) -> Self {
        let loaded = prism_scene::load_file(scene, &overrides).unwrap();
        let opts = ServeOptions {
            scene: scene.to_path_buf(),
            overrides,
            output: dir.join("out.png"),
            bind: "127.0.0.1".parse().unwrap(),
            port: 0,
            threads: 2,
            tonemap: prism::ToneMap::Clamp,
            exposure: 0.0,
        };
        let server = Arc::new(Server::start(opts, loaded).unwrap());
        let stop = Arc::new(AtomicBool::new(false));
        let (s, f) = (server.clone(), stop.clone());
        let thread = std::thread::spawn(move || s.run(&|| f.load(Ordering::SeqCst)));
        Self { server, stop, thread: Some(thread), dir: dir.to_path_buf() }
    }

    fn request(&self, method: &str, path: &str) -> (u16, Vec<(String, String)>, Vec<u8>) {
        let control = if method == "POST" { "X-Prism: 1\r\n" } else { "" };
        self.raw(&format!("{method} {path} HTTP/1.0\r\nHost: localhost\r\n{control}Content-Length: 0\r\n\r\n"))
    }

    fn raw(&self, request: &str) -> (u16, Vec<(String, String)>, Vec<u8>) {
        let mut s = TcpStream::connect(self.server.addr()).unwrap();
        s.write_all(request.as_bytes()).unwrap();
        let mut raw = Vec::new();
        s.read_to_end(&mut raw).unwrap();
        let split = raw.windows(4).position(|w| w == b"\r\n\r\n").expect("a header");
        let head = String::from_utf8_lossy(&raw[..split]).to_string();
        let mut lines = head.lines();
        let status = lines.next().unwrap().split(' ').nth(1).unwrap().parse().unwrap();
        let headers = lines
            .filter_map(|l| l.split_once(':'))
            .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.trim().to_string()))
            .collect();
        (status, headers, raw[split + 4..].to_vec())
    }

    fn get(&self, path: &str) -> (u16, String) {
        let (status, _, body) = self.request("GET", path);
        (status, String::from_utf8_lossy(&body).into_owned())
    }

    fn post(&self, path: &str) -> (u16, String) {
        let (status, _, body) = self.request("POST", path);
        (status, String::from_utf8_lossy(&body).into_owned())
    }

    /// Polls `/status` until `ok` holds (the test fails after a minute:
    /// a hang, not a timing).
    fn wait_status(&self, ok: impl Fn(&str) -> bool) -> String {
        for _ in 0..1200 {
            let (_, s) = self.get("/status");
            if ok(&s) {
                return s;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        panic!("the status never became what was waited for: {}", self.get("/status").1);
    }

    fn frame(&self) -> image::RgbImage {
        let (status, _, body) = self.request("GET", "/frame.png");
        assert_eq!(status, 200);
        image::load_from_memory(&body).unwrap().to_rgb8()
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        self.server.live().pause();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-serve-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn field<'a>(status: &'a str, key: &str) -> &'a str {
    let at = status.find(&format!("\"{key}\":")).unwrap_or_else(|| panic!("no {key} in {status}")) + key.len() + 3;
    let rest = &status[at..];
    let end = rest.find([',', '}']).unwrap();
    rest[..end].trim_matches('"')
}

/// The 8-bit image `prism render` writes of `scene` (clamp, no exposure).
fn cli_image(scene: &Path, overrides: &Overrides) -> (Image, Vec<u8>) {
    let l = prism_scene::load_file(scene, overrides).unwrap();
    let (image, _) = prism::render(&l.scene, &l.settings, &Threads::new(1).unwrap()).unwrap();
    let bytes = image.to_srgb8();
    (image, bytes)
}

#[test]
fn the_page_and_nothing_else_is_served() {
    let dir = temp_dir("page");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, scene_text("[0.8, 0.2, 0.1]", 2, 8)).unwrap();
    let r = Running::start(&scene, Overrides::default(), &dir);
    let (status, page) = r.get("/");
    assert_eq!(status, 200);
    assert!(page.contains("<canvas id=\"frame\"") && page.contains("page.js"), "{page}");
    let (status, js) = r.get("/page.js");
    assert_eq!(status, 200);
    assert!(js.contains("fetch(\"status\")"));
    assert_eq!(r.get("/page.css").0, 200);
    for path in ["/scene.toml", "/../scene.toml", "/etc/passwd", "/frame.png/../scene.toml"] {
        assert_eq!(r.get(path).0, 404, "{path}");
    }
    assert_eq!(r.get("/pause").0, 405, "a control is a POST");
    let (status, _, body) = r.raw("POST /pause HTTP/1.0\r\nHost: localhost\r\nContent-Length: 0\r\n\r\n");
    assert_eq!(status, 403, "a control without the page's header: {}", String::from_utf8_lossy(&body));
    let (status, _, _) = r.raw("GET /status HTTP/1.0\r\nHost: evil.example:8421\r\n\r\n");
    assert_eq!(status, 403, "a rebound name is refused");
    let addr = r.server.addr();
    assert_eq!(r.raw(&format!("GET /status HTTP/1.0\r\nHost: {addr}\r\n\r\n")).0, 200);
    assert!(r.server.addr().ip().is_loopback());
}

#[test]
fn frames_end_as_the_cli_image_and_the_film_downloads_as_exr() {
    let dir = temp_dir("frames");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, scene_text("[0.8, 0.2, 0.1]", 16, 24)).unwrap();
    let r = Running::start(&scene, Overrides::default(), &dir);
    let status = r.wait_status(|s| s.contains("\"state\":\"complete\""));
    assert_eq!(field(&status, "total"), "16");
    assert!(field(&status, "rays").parse::<u64>().unwrap() > 0, "{status}");
    let (_, want) = cli_image(&scene, &Overrides::default());
    assert_eq!(r.frame().into_raw(), want, "the last frame is the CLI's image");
    let (status, headers, exr) = r.request("GET", "/film.exr");
    assert_eq!(status, 200);
    assert!(headers.iter().any(|(k, v)| k == "content-type" && v == "image/x-exr"));
    let film = image::load_from_memory(&exr).unwrap().to_rgb32f();
    assert_eq!(film.dimensions(), (24, 24));
    // A tone map and exposure of the page's choosing.
    let (status, _, bright) = r.request("GET", "/frame.png?tonemap=reinhard&exposure=2");
    assert_eq!(status, 200);
    assert_ne!(image::load_from_memory(&bright).unwrap().to_rgb8().into_raw(), want);
    assert_eq!(r.get("/frame.png?tonemap=sepia").0, 400);
    // The hovered pixel's linear RGB is the film's.
    let (status, px) = r.get("/pixel?x=12&y=12");
    assert_eq!(status, 200);
    let red: f32 = px.split("\"rgb\":[").nth(1).unwrap().split(',').next().unwrap().parse().unwrap();
    assert_eq!(red, film.get_pixel(12, 12)[0], "{px}");
    // Save image and checkpoint write where -o says.
    assert_eq!(r.post("/save").0, 200);
    assert!(r.dir.join("out.png").is_file());
    let (status, body) = r.post("/checkpoint");
    assert_eq!(status, 200, "{body}");
    let ck = prism_io::checkpoint::read(&r.dir.join("out.png.ckpt")).unwrap();
    assert_eq!(ck.film.samples.end, 16);
}

#[test]
fn pause_and_resume_give_the_bits_of_an_uninterrupted_render() {
    let dir = temp_dir("pause");
    let scene = dir.join("scene.toml");
    // Enough samples that a pause right after the start finds work left
    // (even one that comes before the render thread has made its session:
    // it is not lost).
    std::fs::write(&scene, scene_text("[0.8, 0.2, 0.1]", 65536, 8)).unwrap();
    let r = Running::start(&scene, Overrides::default(), &dir);
    let (status, body) = r.post("/pause");
    assert_eq!(status, 200);
    assert!(body.contains("\"state\":\"paused\""), "{body}");
    let done: f64 = field(&body, "done").parse().unwrap();
    assert!(done < 65536.0, "{body}");
    // Paused stays paused.
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(field(&r.get("/status").1, "done").parse::<f64>().unwrap(), done);
    assert!(r.post("/resume").1.contains("\"state\":\"rendering\""));
    r.wait_status(|s| s.contains("\"state\":\"complete\""));
    let frame = r.server.live().view().frame.clone().unwrap();
    let (want, _) = cli_image(&scene, &Overrides::default());
    assert!(frame.film.image().pixels == want.pixels, "a paused and resumed film is the uninterrupted one");
}

#[test]
fn a_restart_renders_other_settings_and_refuses_bad_ones() {
    let dir = temp_dir("restart");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, scene_text("[0.8, 0.2, 0.1]", 4, 16)).unwrap();
    let r = Running::start(&scene, Overrides::default(), &dir);
    r.wait_status(|s| s.contains("\"state\":\"complete\""));
    let (status, body) = r.post("/restart?spp=8&max_depth=2&integrator=debug-normal");
    assert_eq!(status, 200, "{body}");
    let s = r.wait_status(|s| s.contains("\"state\":\"complete\"") && s.contains("debug-normal"));
    assert_eq!(field(&s, "spp"), "8");
    let o =
        Overrides { spp: Some(8), max_depth: Some(2), integrator: Some("debug-normal".into()), ..Overrides::default() };
    assert_eq!(r.frame().into_raw(), cli_image(&scene, &o).1);
    let (status, body) = r.post("/restart?integrator=nope");
    assert_eq!(status, 400);
    assert!(body.contains("nope"), "{body}");
    assert_eq!(r.post("/restart?spp=0").0, 400);
}

#[test]
fn the_ray_tree_of_a_mirror_pixel_has_its_reflection() {
    let dir = temp_dir("explain");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/whitted.toml");
    let o = Overrides { width: Some(160), height: Some(90), spp: Some(1), ..Overrides::default() };
    let r = Running::start(&scene, o, &dir);
    let (status, tree) = r.get("/explain?x=60&y=50");
    assert_eq!(status, 200, "{tree}");
    assert!(tree.starts_with("{\"pixel\":[60,50]"), "{tree}");
    assert!(tree.contains("\"name\":\"mirror sphere\""), "{tree}");
    let child = &tree[tree.find("\"children\":[{").expect("a child ray")..];
    assert!(child.contains("\"kind\":\"reflected\""), "{tree}");
    assert!(tree.contains("\"shadows\":[{\"light\":0"), "{tree}");
    // The mirror's hit point projects back to the clicked pixel.
    let px = tree.split("\"px\":[").nth(1).unwrap();
    let xy: Vec<f32> = px.split(']').next().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!((xy[0] - 60.5).abs() < 0.05 && (xy[1] - 50.5).abs() < 0.05, "{xy:?}");
    assert_eq!(r.get("/explain?x=160&y=0").0, 400);
    assert_eq!(r.get("/explain?x=a").0, 400);
}

#[test]
fn an_edited_scene_renders_again_and_a_broken_one_shows_its_error() {
    let dir = temp_dir("edit");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, scene_text("[0.8, 0.2, 0.1]", 2, 16)).unwrap();
    let r = Running::start(&scene, Overrides::default(), &dir);
    let first = r.wait_status(|s| s.contains("\"state\":\"complete\""));
    let generation: u64 = field(&first, "generation").parse().unwrap();
    let before = r.frame().into_raw();
    std::fs::write(&scene, scene_text("[0.1, 0.3, 0.9]", 2, 16)).unwrap();
    let s = r.wait_status(|s| {
        field(s, "generation").parse::<u64>().unwrap() > generation && s.contains("\"state\":\"complete\"")
    });
    assert_eq!(field(&s, "error"), "null", "{s}");
    assert_eq!(field(&s, "reload"), "params", "a colour is set on the built scene: {s}");
    let after = r.frame().into_raw();
    assert_ne!(after, before);
    assert_eq!(after, cli_image(&scene, &Overrides::default()).1, "the edited file's image");
    // A broken file: the CLI's file:line:col message, and the last image stays.
    let mut broken = scene_text("[0.1, 0.3, 0.9]", 2, 16);
    broken.push_str("\n[[objects]]\ntype = \"sphere\"\nradius = -1\n");
    std::fs::write(&scene, &broken).unwrap();
    let s = r.wait_status(|s| !s.contains("\"error\":null"));
    let want = prism_scene::load_file(&scene, &Overrides::default()).unwrap_err().to_string();
    assert!(want.contains("scene.toml:"), "{want}");
    assert!(s.contains(&prism_io::json::string(&want)), "{s}\nwanted {want}");
    assert_eq!(r.frame().into_raw(), after);
    // A value the build refuses is reported at its line as the CLI reports it.
    std::fs::write(&scene, scene_text("[0.1, 0.3, 0.9]", 2, 16).replace("kd = 0.8", "kd = -0.8")).unwrap();
    let want = prism_scene::load_file(&scene, &Overrides::default()).unwrap_err().to_string();
    r.wait_status(|s| s.contains(&prism_io::json::string(&want)));
    // Another object is more than a value: the file is loaded afresh.
    let mut more = scene_text("[0.1, 0.3, 0.9]", 2, 16);
    more.push_str("\n[[objects]]\ntype = \"sphere\"\ncenter = [0.5, 0.5, 1]\nradius = 0.3\nmaterial = \"red\"\n");
    std::fs::write(&scene, &more).unwrap();
    let s = r.wait_status(|s| s.contains("\"error\":null") && s.contains("\"state\":\"complete\""));
    assert_eq!(field(&s, "reload"), "load", "{s}");
    assert_eq!(r.frame().into_raw(), cli_image(&scene, &Overrides::default()).1);
}

/// `prism render --view` serves the live page while it renders and ends
/// when the render is complete, with the image `prism render` writes.
#[test]
fn render_view_serves_until_complete_and_writes_the_render() {
    let dir = temp_dir("view");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, scene_text("[0.8, 0.2, 0.1]", 4, 48)).unwrap();
    let run = |extra: &[&str], out: &str| {
        let mut args = vec!["render", scene.to_str().unwrap(), "-o", out, "--quiet"];
        args.extend_from_slice(extra);
        std::process::Command::new(env!("CARGO_BIN_EXE_prism")).args(&args).current_dir(&dir).output().unwrap()
    };
    let viewed = run(&["--view", "--port", "0"], "viewed.png");
    let stderr = String::from_utf8_lossy(&viewed.stderr);
    assert!(viewed.status.success(), "{stderr}");
    assert!(stderr.contains("watch at http://127.0.0.1:"), "{stderr}");
    let plain = run(&[], "plain.png");
    assert!(plain.status.success());
    assert_eq!(std::fs::read(dir.join("viewed.png")).unwrap(), std::fs::read(dir.join("plain.png")).unwrap());
    // --view renders the whole image: not a part, not a resume.
    let e = run(&["--view", "--samples", "0..2"], "x.png");
    assert!(!e.status.success() && String::from_utf8_lossy(&e.stderr).contains("--samples"));
}
