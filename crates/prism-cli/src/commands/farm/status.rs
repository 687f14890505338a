//! `prism farm status DIR`: each part's state, from what its runs left in the
//! folder (its checkpoint, `state/part-K.started` and `.exit`) and, when
//! `squeue` answers, whether Slurm still has its task.

use super::manifest::{self, Manifest, Part};
use super::{slurm_active, squeue_tasks};
use crate::args::farm::FarmStatusArgs;
use anyhow::Result;
use prism_io::checkpoint;
use prism_io::json::string as js;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// What a part is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum State {
    /// Its checkpoint holds every sample of the part.
    Done,
    /// A run started and has not recorded its exit.
    Running,
    /// Its checkpoint holds some of the samples, and no run is going on.
    Partial,
    /// A run ended (exit code recorded) and left no checkpoint.
    Failed,
    /// Nothing: no run started it.
    Missing,
}

impl State {
    fn name(self) -> &'static str {
        match self {
            State::Done => "done",
            State::Running => "running",
            State::Partial => "partial",
            State::Failed => "failed",
            State::Missing => "missing",
        }
    }
    const ALL: [State; 5] = [State::Done, State::Partial, State::Running, State::Failed, State::Missing];
}

/// A part's state and what it was found from.
#[derive(Clone, Debug)]
pub(super) struct PartStatus {
    /// The part.
    pub part: Part,
    /// Its state.
    pub state: State,
    /// The samples per pixel its checkpoint holds, of how many.
    pub samples: Option<(u32, u32)>,
    /// `key value` lines of the last run's start record.
    pub started: BTreeMap<String, String>,
    /// The last run's exit status, when it recorded one.
    pub exit: Option<i32>,
    /// The Slurm task that runs or ran it (`ARRAY_TASK`) and its state in
    /// `squeue` (`None` when squeue is not available; `gone` when Slurm no
    /// longer lists it).
    pub slurm: Option<(String, String)>,
    /// Why the checkpoint did not count, if it did not.
    pub note: Option<String>,
}

impl PartStatus {
    /// Whether Slurm says it will still run or runs now.
    pub fn slurm_active(&self) -> bool {
        self.slurm.as_ref().is_some_and(|(_, s)| slurm_active(s))
    }
}

fn read_record(path: &Path) -> Option<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(path).ok()?;
    Some(text.lines().filter_map(|l| l.split_once(' ')).map(|(k, v)| (k.to_string(), v.trim().to_string())).collect())
}

/// Every part's state (`ask_slurm`: also ask squeue about the parts' tasks).
pub(super) fn collect(m: &Manifest, dir: &Path, ask_slurm: bool) -> Vec<PartStatus> {
    let mut queues: BTreeMap<String, Option<BTreeMap<String, String>>> = BTreeMap::new();
    m.parts
        .iter()
        .map(|p| {
            let ckpt = checkpoint::path_for(&manifest::part_image(dir, p.index));
            let (mut samples, mut complete, mut note) = (None, false, None);
            if ckpt.is_file() {
                match checkpoint::read(&ckpt) {
                    Ok(c) if c.meta.target != (p.samples[0]..p.samples[1]) || c.film.crop != p.crop() => {
                        note = Some(format!("'{}' is a checkpoint of another part", ckpt.display()));
                    }
                    Ok(c) => {
                        samples = Some((c.film.samples.end - c.meta.target.start, c.meta.target.len() as u32));
                        complete = c.is_complete();
                    }
                    Err(e) => note = Some(e.to_string()),
                }
            }
            let started = read_record(&manifest::state_file(dir, p.index, "started"));
            let exit = read_record(&manifest::state_file(dir, p.index, "exit"))
                .and_then(|r| r.get("code").and_then(|c| c.parse().ok()));
            let state = if complete {
                State::Done
            } else if started.is_some() && exit.is_none() {
                State::Running
            } else if samples.is_some() {
                State::Partial
            } else if exit.is_some() {
                State::Failed
            } else {
                State::Missing
            };
            let slurm = m.last_submission_of(p.index).filter(|_| ask_slurm).and_then(|s| {
                let tasks = queues.entry(s.array.clone()).or_insert_with(|| squeue_tasks(&s.array)).as_ref()?;
                let state = tasks.get(&p.index.to_string()).cloned().unwrap_or_else(|| "gone".to_string());
                Some((format!("{}_{}", s.array, p.index), state))
            });
            PartStatus { part: p.clone(), state, samples, started: started.unwrap_or_default(), exit, slurm, note }
        })
        .collect()
}

/// `prism farm status`.
pub(super) fn run(a: &FarmStatusArgs) -> Result<()> {
    let m = Manifest::read(&a.dir)?;
    let parts = collect(&m, &a.dir, true);
    let merge = m.submissions.iter().rev().find_map(|s| s.merge.clone()).map(|id| {
        let state = squeue_tasks(&id).map(|t| t.values().next().cloned().unwrap_or_else(|| "gone".to_string()));
        (id, state)
    });
    let text = if a.json { json(&m, &a.dir, &parts, &merge) } else { text(&m, &a.dir, &parts, &merge) };
    super::super::print(&text)
}

fn counts(parts: &[PartStatus]) -> Vec<(State, usize)> {
    State::ALL.iter().map(|s| (*s, parts.iter().filter(|p| p.state == *s).count())).collect()
}

fn text(m: &Manifest, dir: &Path, parts: &[PartStatus], merge: &Option<(String, Option<String>)>) -> String {
    let mut t = format!(
        "{}: {} parts by {} of {} ({}x{}, {} spp) into {}\n",
        dir.display(),
        m.parts.len(),
        m.by,
        m.scene.display(),
        m.width,
        m.height,
        m.spp,
        m.output.display()
    );
    for p in parts {
        let _ = write!(t, "part {:<3} {:<34} {}", p.part.index, p.part.describe(), p.state.name());
        if let (State::Partial | State::Running, Some((done, of))) = (p.state, p.samples) {
            let _ = write!(t, ", {done} of {of} samples");
        }
        if p.state == State::Running {
            let get = |k: &str| p.started.get(k).map_or("?", String::as_str);
            let _ = write!(t, " on {} (pid {}", get("host"), get("pid"));
            if let Some(j) = p.started.get("job") {
                let _ = write!(t, ", job {j}_{}", get("task"));
            }
            let _ =
                write!(t, ", started {})", p.started.get("time").and_then(|s| s.parse().ok()).map_or("?".into(), ago));
        }
        if let Some(code) = p.exit.filter(|_| p.state != State::Done) {
            let _ = write!(t, ", exit {code}");
        }
        if p.state == State::Failed {
            let _ = write!(t, " (see {})", dir.join("logs").join(format!("part-{}.log", p.part.index)).display());
        }
        if let Some((task, state)) = &p.slurm {
            let _ = write!(t, "; Slurm: {task} {}", if state == "gone" { "no longer queued" } else { state });
        }
        if let Some(n) = &p.note {
            let _ = write!(t, " ({n})");
        }
        t.push('\n');
    }
    let c: Vec<String> = counts(parts).iter().map(|(s, n)| format!("{n} {}", s.name())).collect();
    let _ = write!(
        t,
        "{} parts: {}; {} {}",
        parts.len(),
        c.join(", "),
        m.output.display(),
        if m.output.is_file() { "written" } else { "not written yet" }
    );
    if let Some((id, state)) = merge {
        let _ = write!(t, "; merge job {id}");
        if let Some(s) = state {
            let _ = write!(t, " {}", if s == "gone" { "no longer queued" } else { s });
        }
    }
    t.push('\n');
    t
}

/// How long ago the Unix time `t` was: `42 s ago`, `7 min ago`, `3 h ago`.
fn ago(t: u64) -> String {
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    match now.saturating_sub(t) {
        s @ 0..120 => format!("{s} s ago"),
        s @ 120..7200 => format!("{} min ago", s / 60),
        s => format!("{} h ago", s / 3600),
    }
}

fn json(m: &Manifest, dir: &Path, parts: &[PartStatus], merge: &Option<(String, Option<String>)>) -> String {
    let opt = |v: Option<String>| v.unwrap_or_else(|| "null".to_string());
    let items: Vec<String> = parts
        .iter()
        .map(|p| {
            let started: Vec<String> = p.started.iter().map(|(k, v)| format!("{}: {}", js(k), js(v))).collect();
            format!(
                "{{\"index\": {}, \"samples\": [{}, {}], \"crop\": [{}, {}, {}, {}], \"state\": {}, \"samples_done\": {}, \
                 \"exit\": {}, \"started\": {}, \"slurm_task\": {}, \"slurm_state\": {}, \"note\": {}}}",
                p.part.index,
                p.part.samples[0],
                p.part.samples[1],
                p.part.crop[0],
                p.part.crop[1],
                p.part.crop[2],
                p.part.crop[3],
                js(p.state.name()),
                opt(p.samples.map(|(d, _)| d.to_string())),
                opt(p.exit.map(|c| c.to_string())),
                if p.started.is_empty() { "null".to_string() } else { format!("{{{}}}", started.join(", ")) },
                opt(p.slurm.as_ref().map(|(t, _)| js(t))),
                opt(p.slurm.as_ref().map(|(_, s)| js(s))),
                opt(p.note.as_deref().map(js)),
            )
        })
        .collect();
    let c: Vec<String> = counts(parts).iter().map(|(s, n)| format!("{}: {n}", js(s.name()))).collect();
    format!(
        "{{\"folder\": {}, \"scene\": {}, \"output\": {}, \"output_written\": {}, \"by\": {}, \"parts\": [\n  {}\n], \
         \"counts\": {{{}}}, \"merge_job\": {}, \"merge_state\": {}}}\n",
        js(&dir.to_string_lossy()),
        js(&m.scene.to_string_lossy()),
        js(&m.output.to_string_lossy()),
        m.output.is_file(),
        js(&m.by),
        items.join(",\n  "),
        c.join(", "),
        opt(merge.as_ref().map(|(id, _)| js(id))),
        opt(merge.as_ref().and_then(|(_, s)| s.as_deref().map(js))),
    )
}
