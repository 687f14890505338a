//! `prism farm resume DIR`: resubmit the parts that are not done and that
//! Slurm no longer has (a new array of just those task ids; each resumes its
//! checkpoint), and a merge job after them; with every part done and no
//! merged image, the merge job alone.

use super::manifest::Manifest;
use super::slurm::{array_command, merge_command, parts_list, submit, submit_merge};
use super::status::{State, collect};
use super::{find_program, no_sbatch, sh_line};
use crate::args::farm::FarmResumeArgs;
use anyhow::{Result, bail};

/// `prism farm resume`.
pub(super) fn run(a: &FarmResumeArgs) -> Result<()> {
    let m = Manifest::read(&a.dir)?;
    let ask_slurm = find_program("squeue").is_some();
    if !ask_slurm {
        eprintln!(
            "warning: squeue not found: cannot tell which parts Slurm still runs; resubmitting every part that is not done"
        );
    }
    let status = collect(&m, &a.dir, ask_slurm);
    // Parts Slurm will still run are left to it; the new merge waits for them too.
    let queued: Vec<&_> = status.iter().filter(|p| p.state != State::Done && p.slurm_active()).collect();
    let todo: Vec<u32> =
        status.iter().filter(|p| p.state != State::Done && !p.slurm_active()).map(|p| p.part.index).collect();
    let dir = &a.dir;
    if todo.is_empty() && !queued.is_empty() {
        let idx: Vec<u32> = queued.iter().map(|p| p.part.index).collect();
        eprintln!("nothing to resubmit: {} still queued or running in Slurm", parts_list(&idx));
        return Ok(());
    }
    if todo.is_empty() {
        if m.output.is_file() {
            eprintln!("every part is done and {} is written: nothing to resubmit", m.output.display());
            return Ok(());
        }
        if a.dry_run {
            super::super::print(&format!(
                "# every part is done; would submit the merge (not run: --dry-run)\nsbatch --parsable {}\n",
                sh_line(&merge_command(&m, dir, &[]))
            ))?;
            return Ok(());
        }
        if find_program("sbatch").is_none() {
            bail!("{}", no_sbatch());
        }
        eprintln!("{}", submit_merge(m, dir)?);
        return Ok(());
    }
    let after: Vec<String> = queued.iter().filter_map(|p| p.slurm.as_ref().map(|(task, _)| task.clone())).collect();
    let whole = todo.len() == m.parts.len();
    if a.dry_run {
        let mut merge_after = vec!["ARRAYID".to_string()];
        merge_after.extend(after.iter().cloned());
        super::super::print(&format!(
            "# would resubmit {} (not run: --dry-run)\nARRAY=$(sbatch --parsable {})\nsbatch --parsable {}\n",
            parts_list(&todo),
            sh_line(&array_command(&m, dir, (!whole).then_some(&todo[..]))),
            sh_line(&merge_command(&m, dir, &merge_after)).replace("afterok:ARRAYID", "afterok:$ARRAY"),
        ))?;
        return Ok(());
    }
    if find_program("sbatch").is_none() {
        bail!("{}", no_sbatch());
    }
    let summary = submit(m, dir, &todo, &after)?;
    eprintln!("{}", summary.replacen("submitted", "resubmitted", 1));
    Ok(())
}
