//! `prism farm`: one render over many machines. `slurm` writes a work folder
//! ([`manifest`]) and submits a job array of parts and a merge job; each array
//! task runs `prism farm part` ([`part`]); `status` reads what the parts left
//! in the folder; `resume` resubmits what is not done; `ray` hands the render
//! to the Python package's Ray driver.

mod manifest;
mod part;
mod ray;
mod resume;
mod slurm;
mod status;

use crate::args::farm::{FarmArgs, FarmCommand};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// `prism farm`.
pub(super) fn run(a: &FarmArgs) -> Result<()> {
    match &a.command {
        FarmCommand::Slurm(a) => slurm::run(a),
        FarmCommand::Status(a) => status::run(a),
        FarmCommand::Resume(a) => resume::run(a),
        FarmCommand::Ray(a) => ray::run(a),
        FarmCommand::Part(a) => part::run(a),
    }
}

/// The executable `name` on `PATH`, if any.
fn find_program(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| d.join(name)).find(|p| {
        use std::os::unix::fs::PermissionsExt;
        p.metadata().is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    })
}

/// `s` quoted for a POSIX shell.
fn sh_quote(s: &str) -> String {
    if !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b"-_./=:,%+@".contains(&b)) {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// A command line as a shell would read it back.
fn sh_line(argv: &[String]) -> String {
    argv.iter().map(|a| sh_quote(a)).collect::<Vec<_>>().join(" ")
}

/// Runs `sbatch --parsable ARGS...` and returns the job id it printed.
fn sbatch(args: &[String]) -> Result<String> {
    let out = Command::new("sbatch").arg("--parsable").args(args).output();
    let out = match out {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!("{}", no_sbatch()),
        r => r.context("cannot run sbatch")?,
    };
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        bail!("sbatch {} failed ({}): {}", sh_line(args), out.status, stderr.trim());
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    // `--parsable` prints `ID` or `ID;CLUSTER`.
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        bail!("sbatch {} printed '{}', not a job id: {}", sh_line(args), stdout.trim(), stderr.trim());
    }
    Ok(id)
}

/// Why a farm command cannot submit.
fn no_sbatch() -> String {
    "sbatch not found on PATH: prism farm submits with Slurm's sbatch, so run it where sbatch works \
     (a login node of the cluster), or add --dry-run to see the scripts and commands"
        .to_string()
}

/// Slurm's states of the tasks of array job `id` (task id to state, as
/// `squeue -r` names them: PENDING, RUNNING, ...), or `None` when squeue
/// is not installed or cannot answer. A job Slurm has forgotten has no tasks.
fn squeue_tasks(id: &str) -> Option<std::collections::BTreeMap<String, String>> {
    find_program("squeue")?;
    let out = Command::new("squeue").args(["-h", "-r", "-t", "all", "-j", id, "-o", "%i %T"]).output().ok()?;
    let mut tasks = std::collections::BTreeMap::new();
    if !out.status.success() {
        // "Invalid job id specified": finished long enough ago to be purged.
        let err = String::from_utf8_lossy(&out.stderr);
        return err.contains("Invalid job id").then_some(tasks);
    }
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        if let Some((job, state)) = line.trim().split_once(' ') {
            let task = job.rsplit_once('_').map_or(job, |(_, t)| t);
            tasks.insert(task.to_string(), state.trim().to_string());
        }
    }
    Some(tasks)
}

/// Whether a Slurm job state is one that will still run or is running.
fn slurm_active(state: &str) -> bool {
    matches!(
        state,
        "PENDING"
            | "RUNNING"
            | "CONFIGURING"
            | "COMPLETING"
            | "REQUEUED"
            | "REQUEUE_HOLD"
            | "REQUEUE_FED"
            | "RESIZING"
            | "SUSPENDED"
            | "STOPPED"
            | "SIGNALING"
            | "STAGE_OUT"
            | "RESV_DEL_HOLD"
    )
}

/// `path` made absolute without requiring it to exist (its folder must).
fn absolute_output(path: &Path) -> Result<PathBuf> {
    let name = path.file_name().with_context(|| format!("'{}' is not a file name", path.display()))?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let parent = std::fs::canonicalize(parent)
        .with_context(|| format!("cannot find the folder '{}' of the output '{}'", parent.display(), path.display()))?;
    Ok(parent.join(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_quoting_reads_back() {
        assert_eq!(sh_quote("--array=0-7"), "--array=0-7");
        assert_eq!(sh_quote("a b"), "'a b'");
        assert_eq!(sh_quote("it's"), "'it'\\''s'");
        assert_eq!(sh_quote(""), "''");
    }

    #[test]
    fn active_states_are_the_ones_that_still_run() {
        assert!(slurm_active("PENDING") && slurm_active("RUNNING"));
        assert!(!slurm_active("COMPLETED") && !slurm_active("CANCELLED") && !slurm_active("FAILED"));
    }
}
