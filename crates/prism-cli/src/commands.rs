//! What each subcommand does. Errors come back as `anyhow::Error`; `main`
//! prints them once and picks the exit code.

use crate::args::{CheckArgs, Cli, Command, CompareArgs, ExplainArgs, MergeArgs, OutputArgs, RenderArgs, ShowcaseArgs};
use crate::checkpoint::{self, Checkpoint, Meta};
use crate::explain::{Which, explain_pixel};
use crate::output::{self, Format};
use anyhow::{Context, Result, anyhow, bail, ensure};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use prism::{
    Crop, Film, Finish, Flow, Light, MergeError, Named, Observer, PassReport, Passes, RenderStats, Scene, Session,
    SessionHandle, Settings, Threads,
};
use prism_scene::{Loaded, Overrides};
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::time::{Duration, Instant};

/// The showcase scene `prism` renders without arguments.
pub const SHOWCASE: &str = include_str!("showcase.toml");

/// Runs the command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Render(a)) => render_file(&a),
        Some(Command::Check(a)) => check(&a),
        Some(Command::Explain(a)) => explain(&a),
        Some(Command::Showcase(a)) => showcase(&a),
        Some(Command::Compare(a)) => compare(&a),
        Some(Command::Merge(a)) => merge(&a),
        Some(Command::Bench(a)) => crate::bench::run(&a),
        None => showcase(&ShowcaseArgs { output: OutputArgs::defaults() }),
    }
}

/// Prints an error the way `main` reports it: a scene diagnostic as it is
/// (it already names the file, line and column), anything else as one
/// `error: ...` line with its causes.
pub fn report(err: &anyhow::Error) {
    let text = if let Some(e) = err.downcast_ref::<prism_scene::Error>() {
        e.to_string()
    } else if let Some(i) = err.downcast_ref::<Interrupted>() {
        i.0.clone()
    } else {
        format!("error: {err:#}")
    };
    let mut stderr = std::io::stderr().lock();
    let _ = writeln!(stderr, "{}", text.trim_end());
}

/// The built-in showcase scene with `overrides`.
pub fn load_showcase(overrides: &Overrides) -> Result<Loaded> {
    Ok(prism_scene::load_str(SHOWCASE, "showcase.toml", Path::new("."), overrides)?)
}

fn load(path: &Path, overrides: &Overrides) -> Result<Loaded> {
    // The scene error already names the file; adding context would hide it
    // from `report`'s downcast.
    let loaded = prism_scene::load_file(path, overrides)?;
    // Things skipped safely (zero-area triangles, unused mesh attributes).
    let mut stderr = std::io::stderr().lock();
    for w in &loaded.warnings {
        let _ = writeln!(stderr, "warning: {w}");
    }
    Ok(loaded)
}

/// The exit status of a render stopped by SIGINT or SIGTERM, after it wrote
/// its image and checkpoint.
pub const EXIT_INTERRUPTED: u8 = 3;

/// A render stopped by a signal; the message says how to resume it.
#[derive(Debug)]
pub struct Interrupted(pub String);

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Interrupted {}

/// The exit status for an error `run` returned.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    if err.is::<Interrupted>() { EXIT_INTERRUPTED } else { 1 }
}

/// SIGINT and SIGTERM received.
static SIGNALS: AtomicU32 = AtomicU32::new(0);

/// The first SIGINT or SIGTERM asks the render to stop after its pass; a
/// second one exits at once (every file on disk is whole either way).
fn catch_signals() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if SIGNALS.fetch_add(1, Ordering::SeqCst) > 0 {
                let _ = writeln!(std::io::stderr(), "interrupted again: quitting without writing");
                std::process::exit(130);
            }
        });
    });
}

fn render_file(a: &RenderArgs) -> Result<()> {
    if let Some(ckpt) = &a.resume {
        return resume(a, ckpt);
    }
    let scene_path = a.scene.as_deref().context("no scene file given")?;
    let out = match &a.output.output {
        Some(p) => p.clone(),
        None => default_output(scene_path)?,
    };
    Format::from_path(&out)?;
    let overrides = a.output.overrides.to_overrides();
    let loaded = load(scene_path, &overrides)?;
    let bytes = std::fs::read(scene_path).with_context(|| format!("cannot read '{}'", scene_path.display()))?;
    let s = &loaded.settings;
    let target = a.samples.clone().unwrap_or(0..s.spp);
    ensure!(
        target.end <= s.spp,
        "--samples {}..{} goes past the {} samples per pixel of the render (set --spp to the total)",
        target.start,
        target.end,
        s.spp
    );
    let crop = a.crop.unwrap_or(Crop::full(s.width, s.height));
    ensure!(
        crop.is_valid_in(s.width, s.height),
        "--crop {},{},{},{} does not fit the {}x{} image",
        crop.x0,
        crop.y0,
        crop.x1,
        crop.y1,
        s.width,
        s.height
    );
    let meta = Meta {
        scene: std::fs::canonicalize(scene_path).unwrap_or_else(|_| scene_path.to_path_buf()),
        scene_hash: checkpoint::fnv1a(&bytes),
        settings: s.identity().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
        settings_hash: checkpoint::settings_hash(s),
        overrides,
        target: target.clone(),
        pass_spp: a.pass_spp.unwrap_or(0),
        tonemap: a.output.tonemap,
        exposure: a.output.exposure,
    };
    let settings = Settings { crop: Some(crop), samples: Some(target), ..s.clone() };
    render_film(&loaded.scene, settings, meta, None, &out, a)
}

fn resume(a: &RenderArgs, ckpt_path: &Path) -> Result<()> {
    let o = &a.output.overrides;
    let any_override = o.width.is_some()
        || o.height.is_some()
        || o.spp.is_some()
        || o.max_depth.is_some()
        || o.integrator.is_some()
        || o.seed.is_some();
    ensure!(
        !any_override,
        "--resume takes every setting from the checkpoint: leave out --width, --spp, --seed and the like"
    );
    let ck = checkpoint::read(ckpt_path)?;
    let out = match &a.output.output {
        Some(p) => p.clone(),
        None => {
            let name = ckpt_path.to_string_lossy();
            let stem = name.strip_suffix(".ckpt").with_context(|| {
                format!("checkpoint '{}' does not end in .ckpt: name the output with -o", ckpt_path.display())
            })?;
            PathBuf::from(stem)
        }
    };
    Format::from_path(&out)?;
    let scene = &ck.meta.scene;
    let bytes = std::fs::read(scene).with_context(|| {
        format!(
            "cannot read the scene file '{}' that checkpoint '{}' was made from",
            scene.display(),
            ckpt_path.display()
        )
    })?;
    let now = checkpoint::fnv1a(&bytes);
    ensure!(
        now == ck.meta.scene_hash,
        "the scene file '{}' has changed since checkpoint '{}' was written (hash {now:016x}, the checkpoint has \
         {:016x}): resuming would mix two scenes; render it afresh",
        scene.display(),
        ckpt_path.display(),
        ck.meta.scene_hash
    );
    let loaded = load(scene, &ck.meta.overrides)?;
    ensure!(
        checkpoint::settings_hash(&loaded.settings) == ck.meta.settings_hash,
        "the settings of '{}' are not those checkpoint '{}' was made with",
        scene.display(),
        ckpt_path.display()
    );
    let Checkpoint { mut meta, film } = ck;
    meta.pass_spp = a.pass_spp.unwrap_or(meta.pass_spp);
    let settings = Settings { crop: Some(film.crop), samples: Some(meta.target.clone()), ..loaded.settings.clone() };
    render_film(&loaded.scene, settings, meta, Some(film), &out, a)
}

/// What `prism render` does between passes: watch for signals, and write the
/// image and checkpoint when a periodic save is due.
struct RenderPasses<'a> {
    save: &'a dyn Fn(&Film) -> Result<()>,
    wrote_ckpt: bool,
    write_error: Option<anyhow::Error>,
    interrupted: bool,
}

impl Observer for RenderPasses<'_> {
    fn pass(&mut self, _: &PassReport) -> Flow {
        if SIGNALS.load(Ordering::SeqCst) > 0 {
            self.interrupted = true;
            return Flow::Stop;
        }
        Flow::Continue
    }

    fn save(&mut self, film: &Film) -> Flow {
        match (self.save)(film) {
            Ok(()) => {
                self.wrote_ckpt = true;
                Flow::Continue
            }
            Err(e) => {
                self.write_error = Some(e);
                Flow::Stop
            }
        }
    }
}

/// Runs `session` with `observer`, showing a progress bar on a terminal
/// (unless `quiet`) that follows the session's handle.
fn run_session(session: &mut Session, observer: &mut dyn Observer, quiet: bool) -> Result<prism::Outcome> {
    let bar = (!quiet && std::io::stderr().is_terminal()).then(progress_bar);
    let handle = session.handle();
    let done = AtomicBool::new(false);
    let result = std::thread::scope(|s| {
        if let Some(bar) = &bar {
            s.spawn(|| follow(bar, &handle, &done));
        }
        let r = session.run(observer);
        done.store(true, Ordering::SeqCst);
        r
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    result.context("render failed")
}

/// Moves `bar` with the session's progress until `done`.
fn follow(bar: &ProgressBar, handle: &SessionHandle, done: &AtomicBool) {
    while !done.load(Ordering::SeqCst) {
        let p = handle.progress();
        bar.set_length(p.total);
        bar.set_position(p.done);
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Renders the rest of `settings`' samples (into `film` when resuming) and
/// writes the results.
fn render_film(
    scene: &Scene,
    settings: Settings,
    meta: Meta,
    film: Option<Film>,
    out: &Path,
    a: &RenderArgs,
) -> Result<()> {
    output::check_writable(out)?;
    let ckpt = checkpoint::path_for(out);
    output::remove_stale_temps(out);
    output::remove_stale_temps(&ckpt);
    catch_signals();
    let quiet = a.output.quiet;
    let (map, exposure) = (meta.tonemap.into(), meta.exposure);
    let save = |film: &Film| -> Result<()> {
        output::write_image_mapped(out, &film.image(), map, exposure)?;
        output::write_bytes_atomic(&ckpt, &checkpoint::encode(&meta, film))
    };
    let threads = Threads::new(a.output.threads as usize)?;
    let resumed = film.is_some();
    let session = match film {
        Some(f) => Session::resume(scene, settings, f, &threads),
        None => Session::new(scene, settings, &threads),
    };
    let passes = match meta.pass_spp {
        0 => Passes::Timed(Duration::from_secs(1)),
        n => Passes::Fixed(n),
    };
    let mut session = session
        .context("cannot render")?
        .passes(passes)
        .time_limit(a.time_limit.map(Duration::from_secs_f64))
        .save_every(a.write_every.map(Duration::from_secs_f64));
    let first = session.film().samples.end;
    let mut observer = RenderPasses { save: &save, wrote_ckpt: false, write_error: None, interrupted: false };
    let outcome = run_session(&mut session, &mut observer, quiet)?;
    if let Some(e) = observer.write_error {
        return Err(e);
    }
    let stats = outcome.stats;
    let film = session.film();
    let part = session.settings().is_part();
    let (done, total) = (film.samples.end - meta.target.start, meta.target.len());
    if outcome.finish != Finish::Complete {
        save(film)?;
        if !quiet {
            let mut err = std::io::stderr().lock();
            let (w, h) = (film.crop.width(), film.crop.height());
            let _ = writeln!(err, "{}", stats_line(w, h, film.samples.end - first, &stats));
            note_nonfinite(&mut err, film.nonfinite);
        }
        let how = format!(
            "after {done} of {total} samples per pixel; wrote {} and {}\nresume with: prism render --resume {}",
            out.display(),
            ckpt.display(),
            ckpt.display()
        );
        if outcome.finish != Finish::TimeLimit || observer.interrupted || SIGNALS.load(Ordering::SeqCst) > 0 {
            return Err(Interrupted(format!("interrupted {how}")).into());
        }
        if !quiet {
            let _ = writeln!(std::io::stderr(), "time limit reached {how}");
        }
        return Ok(());
    }
    output::write_image_mapped(out, &film.image(), map, exposure)?;
    if part {
        // The record `prism merge` reads.
        output::write_bytes_atomic(&ckpt, &checkpoint::encode(&meta, film))?;
    } else if resumed || observer.wrote_ckpt {
        // Nothing left to resume.
        let _ = std::fs::remove_file(&ckpt);
    }
    if !quiet {
        let mut err = std::io::stderr().lock();
        let _ =
            writeln!(err, "{}", stats_line(film.crop.width(), film.crop.height(), film.samples.end - first, &stats));
        note_nonfinite(&mut err, film.nonfinite);
        if part {
            let _ = writeln!(err, "wrote {} and {}", out.display(), ckpt.display());
        } else {
            let _ = writeln!(err, "wrote {}", out.display());
        }
    }
    Ok(())
}

/// The render's samples per pixel, as its checkpoint records them.
fn checkpoint_spp(meta: &Meta) -> u32 {
    meta.settings.iter().find(|(k, _)| k == "spp").and_then(|(_, v)| v.parse().ok()).unwrap_or(meta.target.end)
}

fn note_nonfinite(err: &mut impl Write, nonfinite: u64) {
    if nonfinite > 0 {
        let _ = writeln!(
            err,
            "note: {} non-finite sample{} (NaN or infinity) left out of the image",
            nonfinite,
            if nonfinite == 1 { " was" } else { "s were" }
        );
    }
}

fn merge(a: &MergeArgs) -> Result<()> {
    Format::from_path(&a.output)?;
    let mut parts = Vec::new();
    for p in &a.parts {
        let path = if p.extension().is_some_and(|e| e == "ckpt") { p.clone() } else { checkpoint::path_for(p) };
        parts.push((path.clone(), checkpoint::read(&path)?));
    }
    let (p0, c0) = &parts[0];
    for (p, c) in &parts[1..] {
        ensure!(
            c.meta.scene_hash == c0.meta.scene_hash,
            "cannot merge '{}' with '{}': they are renders of different scene files ('{}', hash {:016x}, and '{}', hash {:016x})",
            p.display(),
            p0.display(),
            c.meta.scene.display(),
            c.meta.scene_hash,
            c0.meta.scene.display(),
            c0.meta.scene_hash
        );
        if c.meta.settings_hash != c0.meta.settings_hash {
            let diffs: Vec<String> = c
                .meta
                .settings
                .iter()
                .zip(&c0.meta.settings)
                .filter(|(x, y)| x != y)
                .map(|((k, v), (_, v0))| format!("{k} {v} vs {v0}"))
                .collect();
            bail!(
                "cannot merge '{}' with '{}': they were rendered with different settings ({})",
                p.display(),
                p0.display(),
                if diffs.is_empty() { "the settings differ".to_string() } else { diffs.join(", ") }
            );
        }
    }
    let films: Vec<&Film> = parts.iter().map(|(_, c)| &c.film).collect();
    let describe = |i: usize| {
        let (p, c) = &parts[i];
        let (r, k) = (&c.film.samples, c.film.crop);
        format!("'{}' (samples {}..{}, crop {},{},{},{})", p.display(), r.start, r.end, k.x0, k.y0, k.x1, k.y1)
    };
    let unfinished: Vec<String> = parts
        .iter()
        .filter(|(_, c)| !c.is_complete())
        .map(|(p, c)| {
            format!(
                "'{}' holds samples {}..{} of its {}..{}: resume it first (prism render --resume {})",
                p.display(),
                c.film.samples.start,
                c.film.samples.end,
                c.meta.target.start,
                c.meta.target.end,
                p.display()
            )
        })
        .collect();
    let hint = if unfinished.is_empty() { String::new() } else { format!("; {}", unfinished.join("; ")) };
    let merged = Film::merge(&films).map_err(|e| match e {
        MergeError::Overlap(i, j) => {
            anyhow!("cannot merge {} and {}: both hold the same samples of the same pixels", describe(i), describe(j))
        }
        e => anyhow!("cannot merge: {e}{hint}"),
    })?;
    let spp = checkpoint_spp(&c0.meta);
    let (w, h) = (merged.width, merged.height);
    ensure!(
        merged.crop == Crop::full(w, h) && merged.samples == (0..spp),
        "cannot merge: the parts hold samples {}..{} of pixels {},{},{},{}, not all {spp} samples of the whole {w}x{h} \
         image; parts: {}{hint}",
        merged.samples.start,
        merged.samples.end,
        merged.crop.x0,
        merged.crop.y0,
        merged.crop.x1,
        merged.crop.y1,
        (0..parts.len()).map(describe).collect::<Vec<_>>().join(", ")
    );
    output::write_image_mapped(&a.output, &merged.image(), c0.meta.tonemap.into(), c0.meta.exposure)?;
    if !a.quiet {
        let mut err = std::io::stderr().lock();
        note_nonfinite(&mut err, merged.nonfinite);
        let _ = writeln!(err, "merged {} parts ({w}x{h}, {spp} spp) into {}", parts.len(), a.output.display());
    }
    Ok(())
}

fn showcase(a: &ShowcaseArgs) -> Result<()> {
    let out = a.output.output.clone().unwrap_or_else(|| PathBuf::from("prism.png"));
    Format::from_path(&out)?;
    let loaded = load_showcase(&a.output.overrides.to_overrides())?;
    render_to(&loaded.scene, &loaded.settings, &out, &a.output)
}

/// The scene file's stem with `.png`, in the current directory.
fn default_output(scene: &Path) -> Result<PathBuf> {
    let stem = scene.file_stem().with_context(|| format!("'{}' is not a scene file name", scene.display()))?;
    let mut name = stem.to_os_string();
    name.push(".png");
    Ok(PathBuf::from(name))
}

fn render_to(scene: &Scene, settings: &Settings, out: &Path, a: &OutputArgs) -> Result<()> {
    output::check_writable(out)?;
    let threads = Threads::new(a.threads as usize)?;
    let mut session = Session::new(scene, settings.clone(), &threads).context("cannot render")?.passes(Passes::Whole);
    let stats = run_session(&mut session, &mut (), a.quiet)?.stats;
    output::write_image_mapped(out, &session.film().image(), a.tonemap.into(), a.exposure)?;
    if !a.quiet {
        let s = settings;
        let mut err = std::io::stderr().lock();
        let _ = writeln!(err, "{}", stats_line(s.width, s.height, s.spp, &stats));
        note_nonfinite(&mut err, stats.nonfinite);
        let _ = writeln!(err, "wrote {}", out.display());
    }
    Ok(())
}

fn progress_bar() -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template("rendering [{bar:40}] {percent:>3}%  {elapsed} elapsed, {eta} left")
        .expect("a valid progress template")
        .progress_chars("=> ");
    bar.set_style(style);
    bar
}

/// `rendered 1280x720, 4 spp in 0.84 s: 12.3 M rays (primary 3.7 M, ...), 14.6 Mrays/s, 2 threads`
pub fn stats_line(width: u32, height: u32, spp: u32, s: &RenderStats) -> String {
    let secs = s.time.as_secs_f64();
    let time = if secs < 0.1 {
        format!("{:.1} ms", secs * 1e3)
    } else if secs < 10.0 {
        format!("{secs:.2} s")
    } else {
        format!("{secs:.1} s")
    };
    format!(
        "rendered {width}x{height}, {spp} spp in {time}: {} rays (primary {}, secondary {}, shadow {}), {:.1} Mrays/s, {} thread{}",
        count(s.rays.total()),
        count(s.rays.primary),
        count(s.rays.secondary),
        count(s.rays.shadow),
        s.mrays_per_s(),
        s.threads,
        if s.threads == 1 { "" } else { "s" },
    )
}

/// A count for people: `950`, `12.3 k`, `4.1 M`, `2.0 G`.
pub fn count(n: u64) -> String {
    let n_f = n as f64;
    match n {
        0..1_000 => n.to_string(),
        1_000..1_000_000 => format!("{:.1} k", n_f / 1e3),
        1_000_000..1_000_000_000 => format!("{:.1} M", n_f / 1e6),
        _ => format!("{:.1} G", n_f / 1e9),
    }
}

fn check(a: &CheckArgs) -> Result<()> {
    let start = Instant::now();
    let loaded = load(&a.scene, &a.overrides.to_overrides())?;
    let time = start.elapsed();
    let mut text = format!("{}: ok\n{}\n", a.scene.display(), loaded.summary);
    if a.stats {
        text += &scene_stats(&loaded.scene, &loaded.settings);
        text += &format!("load:     {:.1} ms\n", time.as_secs_f64() * 1e3);
    }
    print(&text)
}

/// What `check --stats` adds to the summary: shapes and lights by kind and
/// the settings the summary leaves out, aligned with its lines.
pub fn scene_stats(scene: &Scene, s: &Settings) -> String {
    let mut shapes = BTreeMap::new();
    for o in scene.objects() {
        *shapes.entry(o.shape.kind()).or_insert(0usize) += 1;
    }
    let mut lights = BTreeMap::new();
    for l in scene.lights() {
        let kind = match l {
            Light::Point { .. } => "point",
            Light::Directional { .. } => "directional",
            Light::Spot { .. } => "spot",
            Light::Environment(_) => "environment",
        };
        *lights.entry(kind).or_insert(0usize) += 1;
    }
    let list = |m: &BTreeMap<&str, usize>, nouns: bool| {
        if m.is_empty() {
            return "none".to_string();
        }
        let each = m.iter().map(|(k, &n)| if nouns { format!("{n} {}", plural(k, n)) } else { format!("{n} {k}") });
        each.collect::<Vec<_>>().join(", ")
    };
    let (sampling, filter) = (s.pattern.name(), s.filter.to_string());
    let c = |c: prism::Color| format!("[{}, {}, {}]", c.x, c.y, c.z);
    let mut text = format!(
        "shapes:   {}\nlights:   {}\nsampling: {sampling}, {filter} filter, seed {}\n\
         shading:  background {}, ambient {}, threshold {}\n",
        list(&shapes, true),
        list(&lights, false),
        s.seed,
        c(scene.background()),
        c(scene.ambient()),
        s.threshold
    );
    for (i, m) in scene.meshes().iter().enumerate() {
        let b = m.bvh().stats();
        let tris = m.triangle_count().max(1) as f64;
        text += &format!(
            "bvh:      mesh {i}: {} triangles, {} nodes, {} leaves, depth {}, SAH cost {:.1}, \
             {:.1} bytes/triangle ({:.1} with the mesh), built in {:.1} ms\n",
            m.triangle_count(),
            b.nodes,
            b.leaves,
            b.depth,
            b.sah_cost,
            b.bytes as f64 / tris,
            m.memory_bytes() as f64 / tris,
            b.build_time.as_secs_f64() * 1e3,
        );
    }
    let top = scene.object_bvh().stats();
    if top.prims > 0 {
        text += &format!(
            "bvh:      objects: {} instances, {} nodes, depth {}, SAH cost {:.1}, built in {:.1} ms\n",
            top.prims,
            top.nodes,
            top.depth,
            top.sah_cost,
            top.build_time.as_secs_f64() * 1e3
        );
    }
    text
}

/// `n` of a shape or light kind: "sphere" → "spheres", "box" → "boxes".
fn plural(kind: &str, n: usize) -> String {
    match (n, kind.as_bytes().last()) {
        (1, _) => kind.to_string(),
        (_, Some(b'x' | b'h' | b's')) => format!("{kind}es"),
        _ => format!("{kind}s"),
    }
}

fn compare(a: &CompareArgs) -> Result<()> {
    let m = crate::compare::compare_files(&a.reference, &a.test, a.diff.as_deref(), a.hdr)?;
    let text = if a.json { m.to_json(&a.reference, &a.test) } else { m.to_text(&a.reference, &a.test) };
    print(&text)?;
    if let Some(d) = &a.diff {
        // On stderr, so that stdout stays one JSON object with --json.
        let mut err = std::io::stderr().lock();
        let _ = writeln!(err, "wrote {}", d.display());
    }
    Ok(())
}

fn explain(a: &ExplainArgs) -> Result<()> {
    let loaded = load(&a.scene, &a.overrides.to_overrides())?;
    let which = a.sample.map_or(Which::Centre, Which::Sample);
    let (x, y) = a.pixel;
    print(&explain_pixel(&loaded.scene, &loaded.settings, x, y, which)?)
}

/// Writes to stdout; a closed pipe (`prism explain ... | head`) is not an error.
fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e).context("cannot write to standard output"),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use prism::integrator::RayCounts;
    use std::time::Duration;

    #[test]
    fn counts_read_like_numbers() {
        assert_eq!(count(0), "0");
        assert_eq!(count(999), "999");
        assert_eq!(count(12_345), "12.3 k");
        assert_eq!(count(3_700_000), "3.7 M");
        assert_eq!(count(2_000_000_000), "2.0 G");
    }

    #[test]
    fn the_stats_line_names_every_ray_kind() {
        let s = RenderStats {
            time: Duration::from_millis(840),
            rays: RayCounts { primary: 3_700_000, secondary: 4_100_000, shadow: 4_500_000 },
            nonfinite: 0,
            threads: 2,
        };
        assert_eq!(
            stats_line(1280, 720, 4, &s),
            "rendered 1280x720, 4 spp in 0.84 s: 12.3 M rays (primary 3.7 M, \
             secondary 4.1 M, shadow 4.5 M), 14.6 Mrays/s, 2 threads"
        );
    }

    #[test]
    fn default_output_is_the_stem_in_the_current_directory() {
        assert_eq!(default_output(Path::new("scenes/a.b.toml")).unwrap(), PathBuf::from("a.b.png"));
        assert!(default_output(Path::new("..")).is_err());
    }
}
