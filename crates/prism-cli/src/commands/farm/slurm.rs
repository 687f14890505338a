//! `prism farm slurm`: validate the scene once, split it into parts, write the
//! work folder and its scripts, and submit the job array and the merge job.

use super::manifest::{self, Manifest, Submission};
use super::{absolute_output, find_program, no_sbatch, sbatch, sh_line, sh_quote};
use crate::args::farm::SlurmArgs;
use anyhow::{Context, Result, bail};
use prism_io::Format;
use std::path::{Path, PathBuf};

/// `prism farm slurm`.
pub(super) fn run(a: &SlurmArgs) -> Result<()> {
    let out = a.output.output.as_deref().context("prism farm slurm needs -o OUT: the merged image to write")?;
    Format::from_path(out)?;
    let overrides = a.output.overrides.to_overrides();
    let loaded = super::super::load(&a.scene, &overrides)?;
    let s = &loaded.settings;
    let parts = manifest::split(a.by, a.parts, s.width, s.height, s.spp)?;
    let scene = std::fs::canonicalize(&a.scene).with_context(|| format!("cannot find '{}'", a.scene.display()))?;
    let out = absolute_output(out)?;
    let dir = manifest::folder_for(&out);
    if dir.exists() {
        bail!(
            "'{}' exists: a farm render of '{}' was set up there already (see `prism farm status {}` and \
             `prism farm resume {}`), or remove it to start again",
            dir.display(),
            out.display(),
            dir.display(),
            dir.display()
        );
    }
    let prism = std::env::current_exe().context("cannot tell where this prism binary is")?;
    let m = Manifest::new(
        scene,
        out,
        prism,
        a.by,
        (s.width, s.height, s.spp),
        a.write_every,
        a.pass_spp,
        a.output.to_render_flags(),
        a.sbatch_arg.clone(),
        parts,
    );
    let all: Vec<u32> = m.parts.iter().map(|p| p.index).collect();
    let (part_sh, merge_sh) = (part_script(&m, &dir, &all), merge_script(&m, &dir));
    let array_cmd = array_command(&m, &dir, None);
    if a.dry_run {
        let merge_cmd = merge_command(&m, &dir, &["ARRAYID".to_string()]);
        super::super::print(&format!(
            "# {} (not written: --dry-run)\n{}\n# {}\n{}\n# {}\n{}\n# submit (not run: --dry-run)\n\
             ARRAY=$(sbatch --parsable {})\nsbatch --parsable {}\n",
            dir.join(manifest::MANIFEST).display(),
            m.to_toml(),
            dir.join("part.sh").display(),
            part_sh,
            dir.join("merge.sh").display(),
            merge_sh,
            sh_line(&array_cmd),
            sh_line(&merge_cmd).replace("afterok:ARRAYID", "afterok:$ARRAY"),
        ))?;
        return Ok(());
    }
    if find_program("sbatch").is_none() {
        bail!("{}", no_sbatch());
    }
    for sub in ["parts", "state", "logs"] {
        std::fs::create_dir_all(dir.join(sub)).with_context(|| format!("cannot make '{}'", dir.join(sub).display()))?;
    }
    write_script(&dir.join("part.sh"), &part_sh)?;
    write_script(&dir.join("merge.sh"), &merge_sh)?;
    m.write(&dir)?;
    let summary = submit(m, &dir, &all, &[])?;
    eprintln!("{summary}\nwatch it with: prism farm status {}", sh_quote(&dir.to_string_lossy()));
    Ok(())
}

/// Submits `parts` as an array (all of them: the script's own `--array`) and a
/// merge job after it and after the array tasks `also_after` (`ID_TASK`),
/// recording each job id in the manifest as soon as it is known.
pub(super) fn submit(mut m: Manifest, dir: &Path, parts: &[u32], also_after: &[String]) -> Result<String> {
    let whole = parts.len() == m.parts.len();
    let array = sbatch(&array_command(&m, dir, (!whole).then_some(parts)))?;
    m.submissions.push(Submission { array: array.clone(), parts: parts.to_vec(), merge: None });
    m.write(dir)?;
    let mut after = vec![array.clone()];
    after.extend_from_slice(also_after);
    let merge = sbatch(&merge_command(&m, dir, &after)).with_context(|| {
        format!("the parts were submitted as job {array}, but not the merge: run `prism farm resume` once they end")
    })?;
    m.submissions.last_mut().expect("just pushed").merge = Some(merge.clone());
    m.write(dir)?;
    Ok(format!(
        "submitted {} as job array {array} and the merge into {} as job {merge}",
        parts_list(parts),
        m.output.display()
    ))
}

/// Submits the merge job alone (every part is done).
pub(super) fn submit_merge(mut m: Manifest, dir: &Path) -> Result<String> {
    let merge = sbatch(&merge_command(&m, dir, &[]))?;
    if let Some(last) = m.submissions.last_mut() {
        last.merge = Some(merge.clone());
    }
    m.write(dir)?;
    Ok(format!("every part is done: submitted the merge into {} as job {merge}", m.output.display()))
}

/// `parts 0-7` or `parts 3, 5`.
pub(super) fn parts_list(parts: &[u32]) -> String {
    let v: Vec<String> = parts.iter().map(u32::to_string).collect();
    format!("part{} {}", if parts.len() == 1 { "" } else { "s" }, v.join(", "))
}

/// The sbatch arguments (after `--parsable`) that submit the parts: the
/// script's whole array, or only `parts`.
pub(super) fn array_command(m: &Manifest, dir: &Path, parts: Option<&[u32]>) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(p) = parts {
        v.push(format!("--array={}", p.iter().map(u32::to_string).collect::<Vec<_>>().join(",")));
    }
    v.extend(m.sbatch_args.iter().cloned());
    v.push(dir.join("part.sh").to_string_lossy().into_owned());
    v
}

/// The sbatch arguments (after `--parsable`) of the merge job, to run after
/// every job of `after` succeeded.
pub(super) fn merge_command(m: &Manifest, dir: &Path, after: &[String]) -> Vec<String> {
    let mut v = Vec::new();
    if !after.is_empty() {
        v.push(format!("--dependency=afterok:{}", after.join(":")));
        // A failed part makes the merge impossible: drop it rather than leave it pending forever.
        v.push("--kill-on-invalid-dep=yes".into());
    }
    v.extend(m.sbatch_args.iter().cloned());
    v.push(dir.join("merge.sh").to_string_lossy().into_owned());
    v
}

/// An `#SBATCH` option with a path (quoted if it has blanks: sbatch reads
/// these lines as a shell reads words).
fn sbatch_path(option: &str, path: &Path) -> String {
    let p = path.to_string_lossy();
    if p.contains(char::is_whitespace) { format!("#SBATCH {option}=\"{p}\"") } else { format!("#SBATCH {option}={p}") }
}

/// `part.sh`: the job array script.
pub(super) fn part_script(m: &Manifest, dir: &Path, all: &[u32]) -> String {
    let last = all.last().copied().unwrap_or(0);
    format!(
        "#!/bin/sh\n\
         # prism farm part (docs/farm.md): array task K renders part K of {manifest}.\n\
         # --requeue: a preempted or requeued task starts again and resumes the part's\n\
         # checkpoint. exec: Slurm's SIGTERM reaches prism itself, which finishes its pass,\n\
         # writes the image and checkpoint and exits 3.\n\
         #SBATCH --job-name=prism-part\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --requeue\n\
         #SBATCH --open-mode=append\n\
         {output}\n\
         exec {prism} farm part {dir} \"$SLURM_ARRAY_TASK_ID\"\n",
        manifest = dir.join(manifest::MANIFEST).display(),
        output = sbatch_path("--output", &dir.join("logs").join("part-%a.log")),
        prism = sh_quote(&m.prism.to_string_lossy()),
        dir = sh_quote(&dir.to_string_lossy()),
    )
}

/// `merge.sh`: the merge job's script.
pub(super) fn merge_script(m: &Manifest, dir: &Path) -> String {
    let mut argv = vec![m.prism.to_string_lossy().into_owned(), "merge".to_string()];
    argv.extend(m.parts.iter().map(|p| manifest::part_image(dir, p.index).to_string_lossy().into_owned()));
    argv.extend(["-o".to_string(), m.output.to_string_lossy().into_owned()]);
    format!(
        "#!/bin/sh\n\
         # prism farm merge (docs/farm.md): every part of {manifest} into the image\n\
         # one render gives; prism merge refuses parts of another scene or settings.\n\
         #SBATCH --job-name=prism-merge\n\
         #SBATCH --open-mode=append\n\
         {output}\n\
         exec {argv}\n",
        manifest = dir.join(manifest::MANIFEST).display(),
        output = sbatch_path("--output", &dir.join("logs").join("merge-%j.log")),
        argv = sh_line(&argv),
    )
}

fn write_script(path: &PathBuf, text: &str) -> Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::write(path, text).with_context(|| format!("cannot write '{}'", path.display()))?;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
        .with_context(|| format!("cannot make '{}' executable", path.display()))
}
