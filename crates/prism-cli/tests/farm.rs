//! `prism farm`: the scripts and sbatch commands it writes (against a fake
//! `sbatch` and `squeue` on PATH), the parts it splits a render into, the
//! status it reads from part files, what resume resubmits, its refusals,
//! and `prism farm ray`'s hand-over to Python (a fake PRISM_PYTHON). The
//! real Slurm runs are tests/farm/slurm.sh.

mod common;
use common::TempDir;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const WHITTED: &str = include_str!("../../../scenes/whitted.toml");
/// Small: 4 spp (whitted's own), 32x18.
const SMALL: &[&str] = &["--width", "32", "--height", "18", "--seed", "7", "-q"];

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "prism failed: {}{}", stdout(o), stderr(o));
}

/// A folder with the scene and a `bin/` of fake Slurm commands, which is
/// all of PATH that prism sees (so a real Slurm on this machine is never asked).
struct Farm {
    dir: TempDir,
}

impl Farm {
    fn new(tag: &str) -> Self {
        let dir = TempDir::new(tag);
        dir.write("scene.toml", WHITTED);
        std::fs::create_dir_all(dir.path("bin")).unwrap();
        Farm { dir }
    }

    /// A fake command: `script` is its body (sh).
    fn fake(&self, name: &str, script: &str) {
        let p = self.dir.path(&format!("bin/{name}"));
        std::fs::write(&p, format!("#!/bin/sh\n{script}")).unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
    }

    /// A fake sbatch that logs its arguments, one call a line, and prints job ids 101, 102, ...
    fn fake_sbatch(&self) {
        let log = self.dir.path("sbatch.log");
        self.fake(
            "sbatch",
            &format!(
                "echo \"$*\" >> '{l}'\nn=100\nwhile read -r _; do n=$((n + 1)); done < '{l}'\necho \"$n\"\n",
                l = log.display()
            ),
        );
    }

    fn sbatch_calls(&self) -> Vec<String> {
        std::fs::read_to_string(self.dir.path("sbatch.log")).unwrap_or_default().lines().map(String::from).collect()
    }

    fn prism(&self, args: &[&str]) -> Output {
        Command::new(env!("CARGO_BIN_EXE_prism"))
            .args(args)
            .current_dir(&self.dir.0)
            .env("PATH", self.dir.path("bin"))
            .env_remove("SLURM_CPUS_ON_NODE")
            .output()
            .expect("the prism binary runs")
    }

    fn farm_dir(&self) -> PathBuf {
        std::fs::canonicalize(&self.dir.0).unwrap().join("out.exr.farm")
    }

    /// `prism farm slurm scene.toml -o out.exr --parts N` with `extra`, submitted to the fake sbatch.
    fn submit(&self, n: &str, extra: &[&str]) -> PathBuf {
        self.fake_sbatch();
        let mut args = vec!["farm", "slurm", "scene.toml", "-o", "out.exr", "--parts", n];
        args.extend_from_slice(SMALL);
        args.extend_from_slice(extra);
        ok(&self.prism(&args));
        self.farm_dir()
    }
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_dry_run_prints_the_scripts_and_commands_and_writes_nothing() {
    let f = Farm::new("farm-dry");
    let o = f.prism(&[
        "farm",
        "slurm",
        "scene.toml",
        "-o",
        "out.exr",
        "--parts",
        "4",
        "--width",
        "32",
        "--height",
        "18",
        "--spp",
        "8",
        "--seed",
        "7",
        "--max-depth",
        "3",
        "--integrator",
        "whitted",
        "--tonemap",
        "filmic",
        "--exposure",
        "-1",
        "--pass-spp",
        "2",
        "--write-every",
        "5",
        "--sbatch-arg=--partition=render",
        "--sbatch-arg",
        "--qos=low",
        "--dry-run",
    ]);
    ok(&o);
    let out = stdout(&o);
    let dir = f.farm_dir();
    assert!(out.contains("#SBATCH --array=0-3\n"), "{out}");
    for line in ["#SBATCH --requeue\n", "#SBATCH --open-mode=append\n"] {
        assert!(out.contains(line), "{line}: {out}");
    }
    assert!(out.contains(&format!("#SBATCH --output={}/logs/part-%a.log\n", dir.display())), "{out}");
    assert!(out.contains(&format!("farm part {} \"$SLURM_ARRAY_TASK_ID\"\n", dir.display())), "{out}");
    assert!(out.contains(&format!("{}/parts/part-003.exr -o ", dir.display())), "the merge names every part: {out}");
    assert!(
        out.contains(&format!("ARRAY=$(sbatch --parsable --partition=render --qos=low {}/part.sh)\n", dir.display())),
        "{out}"
    );
    assert!(
        out.contains(&format!(
            "sbatch --parsable --dependency=afterok:$ARRAY --kill-on-invalid-dep=yes --partition=render --qos=low {}/merge.sh\n",
            dir.display()
        )),
        "{out}"
    );
    // Every render flag reaches the parts, in prism render's spelling.
    assert!(
        out.contains(
            "flags = [\"--width\", \"32\", \"--height\", \"18\", \"--spp\", \"8\", \"--max-depth\", \"3\", \"--integrator\", \
             \"whitted\", \"--seed\", \"7\", \"--tonemap\", \"filmic\", \"--exposure\", \"-1.0\"]"
        ),
        "{out}"
    );
    assert!(out.contains("write_every = 5.0\npass_spp = 2\n"), "{out}");
    assert!(out.contains("samples = [6, 8]\ncrop = [0, 0, 32, 18]"), "{out}");
    assert!(!dir.exists(), "a dry run writes nothing");
    assert!(f.sbatch_calls().is_empty());
}

#[test]
fn submitting_writes_the_folder_and_runs_sbatch_twice() {
    let f = Farm::new("farm-submit");
    let dir = f.submit("3", &["--by", "tiles", "--sbatch-arg=--partition=x"]);
    let calls = f.sbatch_calls();
    let d = dir.display();
    assert_eq!(
        calls,
        [
            format!("--parsable --partition=x {d}/part.sh"),
            format!("--parsable --dependency=afterok:101 --kill-on-invalid-dep=yes --partition=x {d}/merge.sh"),
        ]
    );
    let m = read(&dir.join("manifest.toml"));
    assert!(m.contains("[[submissions]]\narray = \"101\"\nparts = [0, 1, 2]\nmerge = \"102\"\n"), "{m}");
    assert!(
        m.contains(&format!("prism = \"{}\"", std::fs::canonicalize(env!("CARGO_BIN_EXE_prism")).unwrap().display())),
        "{m}"
    );
    // Three bands of the 18 rows, each with every sample.
    for crop in ["[0, 0, 32, 6]", "[0, 6, 32, 12]", "[0, 12, 32, 18]"] {
        assert!(m.contains(&format!("samples = [0, 4]\ncrop = {crop}")), "{crop}: {m}");
    }
    let part = read(&dir.join("part.sh"));
    assert!(part.contains("#SBATCH --array=0-2\n") && part.contains("exec "), "{part}");
    assert!(std::fs::metadata(dir.join("part.sh")).unwrap().permissions().mode() & 0o100 != 0);
    assert!(dir.join("logs").is_dir() && dir.join("parts").is_dir() && dir.join("state").is_dir());
    // Once there, the folder is not overwritten.
    let o = f.prism(&["farm", "slurm", "scene.toml", "-o", "out.exr", "--parts", "3", "-q"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("exists: a farm render of") && stderr(&o).contains("prism farm resume"),
        "{}",
        stderr(&o)
    );
}

/// The parts run by hand (as the array tasks run them), one left partial, one
/// failed, one running, one missing: status says so, resume resubmits only
/// those Slurm no longer has, and the merge script's image is one render's.
#[test]
fn status_and_resume_follow_the_part_files() {
    let f = Farm::new("farm-status");
    let dir = f.submit("5", &["--spp", "10", "--pass-spp", "1", "--write-every", "0"]);
    let d = dir.to_string_lossy().into_owned();
    ok(&f.prism(&["farm", "part", &d, "0"]));
    // Part 1 (samples 2..4) stopped after its first sample: a partial checkpoint.
    let part1 = dir.join("parts/part-001.exr");
    let mut args = vec!["render", "scene.toml", "-o", part1.to_str().unwrap(), "--samples", "2..4", "--spp", "10"];
    args.extend_from_slice(SMALL);
    args.extend_from_slice(&["--pass-spp", "1", "--time-limit", "0"]);
    ok(&f.prism(&args));
    std::fs::write(dir.join("state/part-001.started"), "host a\npid 1\ntime 5\n").unwrap();
    std::fs::write(dir.join("state/part-001.exit"), "code 3\ntime 6\n").unwrap();
    // Part 2 failed before writing anything; part 3 runs; part 4 never started.
    std::fs::write(dir.join("state/part-002.started"), "host b\npid 2\njob 101\ntask 2\ntime 5\n").unwrap();
    std::fs::write(dir.join("state/part-002.exit"), "code 1\ntime 6\n").unwrap();
    std::fs::write(dir.join("state/part-003.started"), "host node7\npid 4242\njob 101\ntask 3\ntime 5\n").unwrap();

    let o = f.prism(&["farm", "status", &d]);
    ok(&o);
    let s = stdout(&o);
    let line =
        |k: u32| s.lines().find(|l| l.starts_with(&format!("part {k} "))).unwrap_or_else(|| panic!("{s}")).to_string();
    assert!(line(0).contains("samples 0..2, crop 0,0,32,18") && line(0).ends_with(" done"), "{s}");
    assert!(line(1).contains("partial, 1 of 2 samples, exit 3"), "{s}");
    assert!(line(2).contains("failed, exit 1 (see ") && line(2).contains("logs/part-2.log"), "{s}");
    assert!(line(3).contains("running on node7 (pid 4242, job 101_3, started ") && line(3).contains(" h ago)"), "{s}");
    assert!(line(4).ends_with(" missing"), "{s}");
    assert!(
        s.contains("5 parts: 1 done, 1 partial, 1 running, 1 failed, 1 missing;") && s.contains("not written yet"),
        "{s}"
    );

    let o = f.prism(&["farm", "status", &d, "--json"]);
    ok(&o);
    let j = stdout(&o);
    assert!(
        j.contains("\"counts\": {\"done\": 1, \"partial\": 1, \"running\": 1, \"failed\": 1, \"missing\": 1}"),
        "{j}"
    );
    assert!(j.contains("{\"index\": 1, \"samples\": [2, 4], \"crop\": [0, 0, 32, 18], \"state\": \"partial\", \"samples_done\": 1, \"exit\": 3"), "{j}");
    assert!(j.contains("\"output_written\": false") && j.contains("\"merge_job\": \"102\""), "{j}");

    // Without squeue every part not done is resubmitted, with a warning.
    let o = f.prism(&["farm", "resume", &d, "--dry-run"]);
    ok(&o);
    assert!(stderr(&o).contains("squeue not found"), "{}", stderr(&o));
    assert!(stdout(&o).contains(&format!("ARRAY=$(sbatch --parsable --array=1,2,3,4 {d}/part.sh)")), "{}", stdout(&o));
    // Slurm still runs part 3 and still has part 4 queued: only 1 and 2 go again,
    // and the new merge waits for those two tasks of the first array as well.
    f.fake("squeue", "case \"$*\" in *'-j 101 '*) printf '101_3 RUNNING\\n101_4 PENDING\\n101_2 FAILED\\n';; esac\n");
    let o = f.prism(&["farm", "resume", &d, "--dry-run"]);
    ok(&o);
    let out = stdout(&o);
    assert!(out.contains("would resubmit parts 1, 2"), "{out}");
    assert!(out.contains(&format!("ARRAY=$(sbatch --parsable --array=1,2 {d}/part.sh)")), "{out}");
    assert!(
        out.contains(&format!("--dependency=afterok:$ARRAY:101_3:101_4 --kill-on-invalid-dep=yes {d}/merge.sh")),
        "{out}"
    );
    let s = stdout(&f.prism(&["farm", "status", &d]));
    assert!(s.contains("Slurm: 101_3 RUNNING") && s.contains("Slurm: 101_2 FAILED"), "{s}");
    assert!(f.sbatch_calls().len() == 2, "a dry run submits nothing");
    // For real: one array of parts 1 and 2, recorded in the manifest.
    let o = f.prism(&["farm", "resume", &d]);
    ok(&o);
    assert!(stderr(&o).contains("resubmitted parts 1, 2 as job array 103 and the merge"), "{}", stderr(&o));
    assert_eq!(f.sbatch_calls()[2], format!("--parsable --array=1,2 {d}/part.sh"));
    assert_eq!(
        f.sbatch_calls()[3],
        format!("--parsable --dependency=afterok:103:101_3:101_4 --kill-on-invalid-dep=yes {d}/merge.sh")
    );
    assert!(read(&dir.join("manifest.toml")).contains("array = \"103\"\nparts = [1, 2]\nmerge = \"104\"\n"));

    // The tasks run: part 1 resumes its checkpoint, the others render afresh.
    let o = f.prism(&["farm", "part", &d, "1"]);
    ok(&o);
    assert!(stderr(&o).contains("part 1: resuming") && stderr(&o).contains("at 3 of samples 2..4"), "{}", stderr(&o));
    for k in ["2", "3", "4"] {
        ok(&f.prism(&["farm", "part", &d, k]));
    }
    let started = read(&dir.join("state/part-004.started"));
    assert!(started.starts_with("host ") && started.contains("\npid ") && started.contains("\ntime "), "{started}");
    assert_eq!(read(&dir.join("state/part-004.exit")).lines().next(), Some("code 0"));
    // A done part's task has nothing to do.
    let o = f.prism(&["farm", "part", &d, "0"]);
    ok(&o);
    assert!(stderr(&o).contains("part 0 is done"), "{}", stderr(&o));
    f.fake("squeue", "exit 0\n");
    let o = f.prism(&["farm", "resume", &d, "--dry-run"]);
    assert!(
        stdout(&o).contains(&format!(
            "every part is done; would submit the merge (not run: --dry-run)\nsbatch --parsable {d}/merge.sh"
        )),
        "{}",
        stdout(&o)
    );
    // The merge script (its #SBATCH lines are comments to sh) gives one render's bytes.
    let m = Command::new("sh").arg(dir.join("merge.sh")).output().unwrap();
    ok(&m);
    let mut args = vec!["render", "scene.toml", "-o", "one.exr", "--spp", "10"];
    args.extend_from_slice(SMALL);
    ok(&f.prism(&args));
    assert!(std::fs::read(f.dir.path("out.exr")).unwrap() == std::fs::read(f.dir.path("one.exr")).unwrap());
    let s = stdout(&f.prism(&["farm", "status", &d]));
    assert!(
        s.contains("5 parts: 5 done, 0 partial, 0 running, 0 failed, 0 missing;") && s.contains("out.exr written"),
        "{s}"
    );
    let o = f.prism(&["farm", "resume", &d]);
    ok(&o);
    assert!(
        stderr(&o).contains("every part is done and") && stderr(&o).contains("nothing to resubmit"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn bad_input_gets_one_clear_error() {
    let f = Farm::new("farm-bad");
    f.fake_sbatch();
    let err = |args: &[&str]| {
        let o = f.prism(args);
        assert!(!o.status.success(), "{args:?} succeeded");
        stderr(&o)
    };
    let slurm = |n: &str, extra: &[&str]| {
        let mut a =
            vec!["farm", "slurm", "scene.toml", "-o", "out.exr", "--parts", n, "--width", "32", "--height", "18"];
        a.extend_from_slice(extra);
        err(&a)
    };
    assert!(slurm("0", &[]).contains("--parts 0: a farm render needs 2 parts or more"));
    let e = slurm("5", &[]);
    assert!(e.contains("--parts 5 is more than the 4 samples per pixel to split"), "{e}");
    let e = slurm("19", &["--by", "tiles"]);
    assert!(e.contains("--parts 19 is more than the 18 rows of the image"), "{e}");
    let e = slurm("4", &["--by", "pixels"]);
    assert!(e.contains("invalid value 'pixels' for '--by <HOW>'") && e.contains("samples, tiles, both"), "{e}");
    let e = err(&["farm", "slurm", "scene.toml", "--parts", "2"]);
    assert!(e.contains("needs -o OUT"), "{e}");
    let e = err(&["farm", "slurm", "missing.toml", "-o", "out.exr", "--parts", "2"]);
    assert!(e.contains("missing.toml"), "{e}");
    let e = err(&["farm", "slurm", "scene.toml", "-o", "no/such/dir/out.exr", "--parts", "2"]);
    assert!(e.contains("cannot find the folder 'no/such/dir'"), "{e}");
    for cmd in ["status", "resume"] {
        let e = err(&["farm", cmd, "bin"]);
        assert!(e.contains("'bin' is not a farm folder: it has no manifest.toml"), "{e}");
        let e = err(&["farm", cmd, "nowhere"]);
        assert!(e.contains("'nowhere' is not a folder"), "{e}");
    }
    std::fs::create_dir_all(f.dir.path("broken.farm")).unwrap();
    f.dir.write("broken.farm/manifest.toml", "version = 1\nscene = 3\n");
    let e = err(&["farm", "status", "broken.farm"]);
    assert!(e.contains("broken.farm/manifest.toml' is damaged"), "{e}");
    assert!(f.sbatch_calls().is_empty());
    // No sbatch: said before anything is written.
    std::fs::remove_file(f.dir.path("bin/sbatch")).unwrap();
    let e = slurm("2", &[]);
    assert!(e.contains("sbatch not found on PATH") && e.contains("--dry-run"), "{e}");
    assert!(!f.dir.path("out.exr.farm").exists());
}

#[test]
fn ray_hands_its_arguments_to_python_and_passes_its_exit_status_on() {
    let f = Farm::new("farm-ray");
    let log = f.dir.path("python.log");
    let python = f.dir.path("fake-python");
    std::fs::write(
        &python,
        format!("#!/bin/sh\nif [ \"$1\" = -c ]; then exit 0; fi\necho \"$*\" > '{}'\nexit 7\n", log.display()),
    )
    .unwrap();
    std::fs::set_permissions(&python, std::fs::Permissions::from_mode(0o755)).unwrap();
    let run = |python: &Path, args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_prism"))
            .args(["farm", "ray"])
            .args(args)
            .current_dir(&f.dir.0)
            .env("PRISM_PYTHON", python)
            .output()
            .unwrap()
    };
    let o = run(
        &python,
        &[
            "scene.toml",
            "-o",
            "out.exr",
            "--parts",
            "8",
            "--address",
            "auto",
            "--by",
            "tiles",
            "--width",
            "64",
            "--height",
            "48",
            "--spp",
            "16",
            "--seed",
            "3",
            "--max-depth",
            "5",
            "--integrator",
            "path",
            "--tonemap",
            "filmic",
            "--exposure",
            "-0.5",
            "-q",
        ],
    );
    assert_eq!(o.status.code(), Some(7), "{}", stderr(&o));
    assert_eq!(
        read(&log).trim(),
        "-m prism.farm ray scene.toml -o out.exr --parts 8 --address auto --by tiles --width 64 --height 48 --spp 16 \
         --seed 3 --max-depth 5 --integrator path --tonemap filmic --exposure -0.5 -q"
    );
    let o = run(&python, &["scene.toml", "-o", "out.exr", "--parts", "2"]);
    assert_eq!(o.status.code(), Some(7));
    assert_eq!(read(&log).trim(), "-m prism.farm ray scene.toml -o out.exr --parts 2");
    // No module: the one line that says what to install.
    std::fs::write(&python, "#!/bin/sh\nexit 1\n").unwrap();
    let o = run(&python, &["scene.toml", "-o", "out.exr", "--parts", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("prism farm ray needs the Python package and Ray: pip install ./crates/prism-py ray"));
    let o = run(&f.dir.path("no-python"), &["scene.toml", "-o", "out.exr", "--parts", "2"]);
    assert!(stderr(&o).contains("prism farm ray needs the Python package and Ray") && stderr(&o).contains("no-python"));
}
