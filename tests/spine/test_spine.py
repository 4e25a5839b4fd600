"""The coupling spine across processes, with the toy components of toy.c (closed-form answer) and
the real fsi-coupler, started by fsirun. Usage: test_spine.py TEST (see TESTS below)."""
import os
import shutil
import signal
import shlex
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import BIN, case, check, fail, fsirun, write_case  # noqa: E402

TOY = case("toy", "toy.yaml")


def toy_iqnils():
    r = fsirun(TOY)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", "toy scene runs, status ok")
    # tolerance 1e-10 on the change of a field of size ~1: the area agrees with the closed form to
    # that level (1e-9 leaves room for the conditioning, 1/(1 - c s) = 1/3)
    check(r.summary["area_error_max"] < 1e-9, f"area equals the closed form ({r.summary['area_error_max']:.2e} < 1e-9)")
    # a linear problem on 10 nodes: the quasi-Newton model is exact after a few columns
    check(r.summary["coupling_iterations_mean"] <= 5, f"IQN-ILS mean {r.summary['coupling_iterations_mean']} <= 5 iterations")
    check(r.summary["steps"] == 10, "10 steps")
    rows = r.csv("coupling.csv")
    check(len(rows) == 10 and all(float(x["area_residual_rel"]) < 1e-10 for x in rows), "coupling.csv has a converged row per step")


def toy_ranks():
    for nf, ns in ((2, 1), (3, 2)):
        r = fsirun(TOY, "-launch_fluid_ranks", str(nf), "-launch_solid_ranks", str(ns), "-fluid_nodes", "17", "-solid_nodes", "17")
        check(r.rc == 0 and r.summary["status"] == "ok", f"fluid on {nf} ranks, solid on {ns}: status ok")
        check(r.summary["area_error_max"] < 1e-9, f"interface split over ranks, area exact ({r.summary['area_error_max']:.2e})")


def toy_accels():
    means = {}
    for acc, w in (("aitken", "0.5"), ("constant", "0.3"), ("iqnils", "0.1"), ("iqnimvj", "0.1")):
        r = fsirun(TOY, "-cpl_accel_type", acc, "-cpl_accel_relaxation", w)
        check(r.rc == 0 and r.summary["status"] == "ok" and r.summary["area_error_max"] < 1e-9, f"{acc} converges to the closed form")
        means[acc] = r.summary["coupling_iterations_mean"]
    print("mean iterations:", means)
    # on this diagonal linear map Aitken's scalar factor is already the exact inverse: both it and
    # IQN-ILS beat constant relaxation; the IQN-ILS < Aitken ordering is asserted on the 1D tube
    check(max(means["iqnils"], means["iqnimvj"], means["aitken"]) < means["constant"], "IQN-ILS, IQN-IMVJ and Aitken need fewer iterations than constant relaxation")


def toy_first_iteration():
    """-cpl_first_iteration residual: a step whose predicted area the solid confirms to rtol ends after
    one iteration, and its answer is as close to the closed form as the tolerance promises."""
    rtol = 1e-2
    runs = {}
    for first in ("all", "residual"):
        r = fsirun(TOY, "-cpl_rtol", str(rtol), "-cpl_first_iteration", first)
        check(r.rc == 0 and r.summary["status"] == "ok", f"first_iteration {first}: status ok")
        runs[first] = (r.summary, [int(x["iterations"]) for x in r.csv("coupling.csv")])
        lines = [l for l in r.out.splitlines() if l.startswith("coupler: step")]
        marked = [l for l in lines if "(the step's load change)" in l]
        one = [l for l in lines if " iterations  1 " in l]
        # a step ended at its first iteration shows its unjudged field's residual as the load change it is
        check(len(lines) == len(runs[first][1]) and marked == one and (first == "residual") == bool(one),
              f"first_iteration {first}: the progress lines mark the {len(one)} one-iteration steps' unjudged residual ({marked[:1]})")
    its_all, its_res = runs["all"][1], runs["residual"][1]
    print("iterations per step: all", its_all, "residual", its_res)
    # all: the pressure's change over the step (its sin(t) term, ~0.1 relative) is measured at the
    # first iteration, so no step can end there
    check(min(its_all) >= 2, "all: every step takes at least two iterations")
    # residual: from the third step on the linear predictor is off by dt^2 a''/2 ~ 1e-3 and the
    # residual (1 - c s) times that, 3e-3 < rtol, so such a step ends at its first iteration; the
    # accepted areas carry up to 2/3 rtol of error into the next predictions, which then miss at times
    check(its_res[0] >= 2 and its_res.count(1) >= 3, "residual: at least 3 steps end at the first iteration")
    check(sum(its_res) < sum(its_all), f"residual: fewer iterations in all ({sum(its_res)} < {sum(its_all)})")
    # the accepted area x~ = S(F(x)) lies c s / (c s - 1) r = 2/3 r from the coupled answer (a linear
    # map with slope c s = -2), with |r| < rtol |x~|_2 and |x~|_2 < sqrt(10) (1 + 0.5/3) on 10 nodes
    bound = 2 / 3 * rtol * 10 ** 0.5 * (1 + 0.5 / 3)
    err = runs["residual"][0]["area_error_max"]
    check(err < bound, f"residual: the last step's area within the tolerance's bound ({err:.2e} < {bound:.2e})")


def gauss_seidel_diverges():
    # plain Gauss-Seidel: the iteration map has slope c s = -2, the residual doubles each iteration
    r = fsirun(TOY, "-cpl_accel_type", "constant", "-cpl_accel_relaxation", "1")
    check(r.rc != 0, "the run stops with a non-zero exit")
    check(r.summary is not None and r.summary["status"] == "failed", "summary.json says failed")
    errs = r.error_lines()
    check(len(errs) == 1 and "coupler" in errs[0] and "did not converge" in errs[0], f"one clear error line: {errs}")


def die(mode):
    r = fsirun(TOY, "-fluid_die_at_step", "2", "-fluid_die_mode", mode, "-cpl_timeout", "20", timeout=60)
    check(r.rc != 0, f"a fluid that dies by {mode} ends the job with a non-zero exit")
    check(r.seconds < 10, f"every process ended within 10 s ({r.seconds:.1f} s)")
    errs = r.error_lines()
    check(len(errs) >= 1 and "toy-fluid" in errs[0] and "step 2" in errs[0], f"the message names the component and the step: {errs}")


def die_api():
    """FsiParticipantAbort (the adapter API's way to give up) does not return: the job ends with the
    component's reason as its one line and in summary.json, though the toy would run on."""
    r = fsirun(TOY, "-fluid_die_at_step", "2", "-fluid_die_mode", "api", "-cpl_timeout", "20", timeout=60)
    errs = r.error_lines()
    check(r.rc != 0 and r.seconds < 10, f"the job ends with a non-zero exit ({r.rc}) within 10 s ({r.seconds:.1f} s)")
    check(len(errs) == 1 and "the toy's reason" in errs[0] and "step 2" in errs[0] and ".c:" not in errs[0], f"one line with the reason and the step: {errs}")
    why = (r.summary or {}).get("reason", "")
    check(r.summary and r.summary["status"] == "failed" and "the toy's reason" in why, f"summary.json: failed, with the reason ({why!r})")
    # a component that forgets FsiParticipantDestroy: FsiFinalize sends its summary, the coupler does not wait
    r = fsirun(TOY, "-fluid_die_mode", "no_destroy", "-cpl_timeout", "20", timeout=60)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok" and r.seconds < 10 and not r.error_lines(),
          f"no FsiParticipantDestroy in the fluid: FsiFinalize does it, the run ends ok in {r.seconds:.1f} s ({r.error_lines()})")


def hang():
    r = fsirun(TOY, "-fluid_die_at_step", "2", "-fluid_die_mode", "hang", "-cpl_timeout", "2", timeout=60)
    check(r.rc != 0, "a fluid stuck in a loop ends the job with a non-zero exit")
    check(r.seconds < 10, f"the coupler's timeout ended it within 10 s ({r.seconds:.1f} s)")
    errs = r.error_lines()
    check(len(errs) == 1 and "coupler" in errs[0] and "toy-fluid" in errs[0], f"the coupler names the peer that hangs: {errs}")
    check(r.summary["status"] == "failed" and "reason" in r.summary, "summary.json says failed, with the reason")


def not_mpi():
    """An executable that is no MPI program in a component's place: one that exits at once (0) leaves
    the others in MPI_Init, where no timeout of the framework runs yet; fsirun's start-up watch stops
    the job (FSI_START_TIMEOUT, here 8 s) with one line. One that fails at once (exit 1) makes mpirun
    stop the job without any component's word: fsirun says so in one line. The mpirun line typed by hand,
    without fsirun, is stopped by the components' own start-up watch (FSI_START_TIMEOUT too)."""
    env = dict(os.environ, FSI_START_TIMEOUT="08")  # eight seconds (bash would read 08 as a wrong octal number)
    out = tempfile.mkdtemp(prefix="fsitest-")
    t0 = time.time()
    p = subprocess.run([os.path.join(BIN, "fsirun"), TOY, "-output", out, "-launch_solid_exe", "/bin/true"], capture_output=True,
                       text=True, timeout=120, env=env, cwd=out)
    dt, errs = time.time() - t0, [l for l in p.stderr.splitlines() if l.startswith("error: ")]
    print(p.stderr[-2000:])
    check(p.returncode != 0 and dt < 30, f"-launch_solid_exe /bin/true: the job is stopped (exit {p.returncode}) in {dt:.1f} s, not left waiting")
    check(len(errs) == 1 and "not all started MPI within 8 s" in errs[0], f"with one line that says why: {errs}")
    time.sleep(2)
    left = subprocess.run(["pgrep", "-f", f"-output {out}"], capture_output=True, text=True).stdout.split()
    check(not left, f"no process of it is left: {left}")
    # the same job typed by hand (fsirun's --dry-run line, no fsirun around it): the components' own
    # watch (common/fsiinit.c) stops it, with one line from world rank 0
    hand = tempfile.mkdtemp(prefix="fsitest-")
    dry = subprocess.run([os.path.join(BIN, "fsirun"), TOY, "-output", hand, "-launch_solid_exe", "/bin/true", "--dry-run"],
                         capture_output=True, text=True, timeout=60)
    line = shlex.split(dry.stdout.strip().splitlines()[-1]) if dry.returncode == 0 and dry.stdout.strip() else []
    check(line[:1] == ["mpirun"], f"--dry-run prints the mpirun line: {dry.stdout[-300:]}{dry.stderr[-300:]}")
    env3 = {k: v for k, v in os.environ.items() if k != "FSI_JOB_DIR"}
    env3["FSI_START_TIMEOUT"] = "3"
    def by_hand(cmd):  # the job in its own session, so that a time-out ends all of it, not only mpirun
        q = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env3, cwd=hand, start_new_session=True)
        try:
            out, err = q.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            os.killpg(q.pid, signal.SIGKILL)
            q.communicate()
            fail(f"the mpirun line typed by hand was still running after 120 s: {' '.join(cmd)[:300]}")
        return subprocess.CompletedProcess(cmd, q.returncode, out, err)
    t0 = time.time()
    p = by_hand(line)
    dt, errs = time.time() - t0, [l for l in p.stderr.splitlines() if l.startswith("error: ")]
    check(p.returncode != 0 and dt < 30, f"the mpirun line typed by hand with /bin/true as the solid: stopped (exit {p.returncode}) in {dt:.1f} s")
    check(len(errs) == 1 and "coupler" in errs[0] and "not all started MPI within 3 s" in errs[0], f"with one line, the coupler's: {errs}")
    time.sleep(1)
    left = subprocess.run(["pgrep", "-f", f"-output {hand}"], capture_output=True, text=True).stdout.split()
    check(not left, f"no process of it is left: {left}")
    # a good job that runs past the watch's 3 s (the toy fluid busy 0.5 s per iteration): the watch ended
    # once MPI had started
    good = subprocess.run([os.path.join(BIN, "fsirun"), TOY, "-output", hand, "-time_steps", "2", "-fluid_work", "0.5", "--dry-run"],
                          capture_output=True, text=True, timeout=60)
    t0 = time.time()
    p = by_hand(shlex.split(good.stdout.strip().splitlines()[-1]))
    dt = time.time() - t0
    check(p.returncode == 0 and dt > 3.5 and not [l for l in p.stderr.splitlines() if l.startswith("error: ")],
          f"a good job typed by hand under the same watch runs past its 3 s ({dt:.1f} s, exit {p.returncode})")
    r = fsirun(TOY, "-launch_solid_exe", "/bin/false", timeout=120)
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "no component said why" in errs[0], f"-launch_solid_exe /bin/false: exit {r.rc}, one line: {errs}")
    r = fsirun(TOY, "-time_steps", "2")
    check(r.rc == 0 and not r.error_lines(), "a good job under the same watch runs as before")


def outside_build():
    """A component built outside the tree the way README.md ("Writing a component") says: mpicc with
    pkg-config's fsicommon (build/lib/pkgconfig), then run in the toy case in the solid's place."""
    work = tempfile.mkdtemp(prefix="fsitest-outside-")
    env = dict(os.environ, PKG_CONFIG_PATH=os.path.join(BIN, "..", "lib", "pkgconfig"))
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "fsicommon"], capture_output=True, text=True, env=env)
    check(flags.returncode == 0, f"pkg-config finds fsicommon in the build folder: {flags.stderr.strip()}")
    exe = os.path.join(work, "my-solid")
    cc = subprocess.run(["mpicc", "-O2", os.path.join(os.path.dirname(__file__), "toy.c"), *flags.stdout.split(), "-o", exe],
                        capture_output=True, text=True, env=env, timeout=120)
    check(cc.returncode == 0, f"mpicc toy.c $(pkg-config --cflags --libs fsicommon) builds it: {cc.stderr[-1500:]}")
    r = fsirun(TOY, "-launch_solid_exe", exe)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok" and r.summary["steps"] == 10, "the toy case runs with it in the solid's place")
    # named in a case file by a relative path: from the case file's folder (as its files are), run from elsewhere
    text = open(TOY).read().replace("exe: toy-solid", "exe: ./my-solid")
    check("./my-solid" in text, "the case names the solid by a relative path")
    c = os.path.join(work, "case.yaml")
    open(c, "w").write(text)
    r = fsirun(c)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"exe: ./my-solid in {c}, run from another folder: found beside the case ({r.error_lines()})")


def nan_field():
    r = fsirun(TOY, "-fluid_die_at_step", "2", "-fluid_die_mode", "nan")
    check(r.rc != 0, "a NaN in an exchanged field stops the run")
    errs = r.error_lines()
    check(len(errs) == 1 and "NaN" in errs[0] and "pressure" in errs[0] and "toy-fluid" in errs[0] and "step 2" in errs[0], f"the message names the field, the component and the step: {errs}")
    check(r.summary["status"] == "failed" and r.summary["steps"] == 2, "summary.json: failed after the 2 good steps")


def wait_cpu():
    r = fsirun(TOY, "-fluid_work", "0.2", "-time_steps", "5")
    check(r.rc == 0, "toy with 0.2 s of fluid work per iteration runs")
    for role in ("solid", "coupler"):
        f = r.summary[f"loop_cpu_fraction_{role}"]
        check(f < 0.10, f"a waiting {role} uses {100 * f:.1f}% of a core (< 10%)")


def dry_run():
    r = fsirun(TOY, dry_run=True)
    lines = r.out.strip().splitlines()
    check(r.rc == 0 and len(lines) == 1 and lines[0].startswith("mpirun "), f"--dry-run prints one mpirun line: {lines}")
    check(r.summary is None, "--dry-run runs nothing")
    for exe in ("fsi-coupler", "toy-fluid", "toy-solid"):
        check(exe in lines[0], f"the line starts {exe}")
    # typing the printed line by hand gives the same run
    p = subprocess.run(["bash", "-c", lines[0]], capture_output=True, text=True, cwd=r.outdir, timeout=120)
    import json
    s = json.load(open(os.path.join(r.outdir, "summary.json")))
    ref = fsirun(TOY)
    check(p.returncode == 0 and s["status"] == "ok", "the printed line runs")
    # a PETSc option that prints at exit (here in fsi-case itself) must not leak into the command
    r2 = fsirun(TOY, "-memory_view", dry_run=True)
    l2 = r2.out.strip().splitlines()
    check(r2.rc == 0 and len(l2) == 1 and l2[0].endswith("-memory_view") and "Memory" not in l2[0], f"a printing option last on the line stays an option: {l2}")
    check(s["coupling_iterations_total"] == ref.summary["coupling_iterations_total"] and s["area_error_max"] == ref.summary["area_error_max"], "and gives the same run as fsirun")


def scenes():
    expect = {
        "rigid": ["fsi-fluid"],
        "elastic": ["fsi-coupler", "fsi-fluid", "fsi-solid", "fsi-meshmotion"],
        "prescribed": ["fsi-fluid", "fsi-meshmotion"],
        "solid": ["fsi-solid"],
    }
    for scene, exes in expect.items():
        c = write_case(f"scene: {scene}\noutput: out\ntime: {{dt: 0.1, steps: 1}}\n")
        r = fsirun(c, dry_run=True)
        line = r.out.strip()
        started = [w.split("/")[-1] for w in line.split() if "/bin/fsi-" in w]
        check(r.rc == 0 and started == exes, f"scene {scene} starts {exes} (got {started})")
        check(line.count(" -np ") == len(exes), f"scene {scene}: one -np per executable")
    # a file of a component the scene does not start is not looked for (one case file serves both
    # scenes); one that it starts is (the mesh motion reads the fluid's mesh)
    c = write_case("scene: rigid\noutput: out\ntime: {dt: 0.1, steps: 1}\nsolid: {mesh: nothere.msh}\n")
    r = fsirun(c, dry_run=True)
    check(r.rc == 0, f"a rigid scene does not look for the solid's mesh: {r.error_lines()}")
    c = write_case("scene: prescribed\noutput: out\ntime: {dt: 0.1, steps: 1}\nfluid: {mesh: nothere.msh}\n")
    r = fsirun(c, dry_run=True)
    check(r.rc != 0 and "fluid_mesh" in r.err and "no such file" in r.err, f"a prescribed scene looks for the fluid's mesh: {r.error_lines()}")


def override():
    r = fsirun(TOY, "-time_steps", "3")
    check(r.rc == 0 and r.summary["steps"] == 3, "a command-line option overrides the case file (time_steps 3)")


def paths():
    """A file in the case file is relative to the case file's folder; one on the command line is
    relative to the working directory (fsitest's fsirun runs in its output folder)."""
    lame = case("lame", "lame-hex.yaml")
    r = fsirun(lame, "-time_steps", "1")
    check(r.rc == 0 and r.summary["status"] == "ok", "the case's mesh (lame-hex.msh, relative) is found beside the case file from another folder")
    od = tempfile.mkdtemp(prefix="fsitest-")
    shutil.copy(case("lame", "lame-hex.msh"), os.path.join(od, "mine.msh"))
    r = fsirun(lame, "-solid_mesh", "mine.msh", "-time_steps", "1", outdir=od)
    check(r.rc == 0 and r.summary["status"] == "ok", "-solid_mesh mine.msh on the command line is read from the working directory")
    r = fsirun(lame, "-solid_mesh", "lame-hex.msh", "-time_steps", "1")
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "on the command line" in errs[0] and "no such file" in errs[0],
          f"-solid_mesh lame-hex.msh on the command line is not taken from the case's folder: {errs}")
    r = fsirun(TOY, "-cpl_bogus", "1")
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "cpl_bogus on the command line" in errs[0], f"an unknown key typed on the command line is said to be there: {errs}")
    r = fsirun(TOY, "-cpl_accel_typ", "aitken")
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "did you mean cpl_accel_type?" in errs[0] and "did you mean" not in r.err.replace(errs[0], ""),
          f"a misspelt coupler key: the key it is near is named: {errs}")
    text = GOOD + "fluid: {mesh: nothere.msh}\n# Mesh: gmsh -3 pipe.geo -setnumber n 4 -o nothere.msh\n"
    r = fsirun(write_case(text))
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "gmsh -3 pipe.geo -setnumber n 4 -o nothere.msh" in errs[0] and "make-meshes" not in errs[0],
          f"a missing mesh the case file can make: the message gives its '# Mesh:' line: {errs}")
    top = tempfile.mkdtemp(prefix="fsicases-")  # a case beside cases/make-meshes: the message names the tool
    os.makedirs(os.path.join(top, "x"))
    shutil.copy(os.path.join(os.environ["FSI_SOURCE"], "cases", "make-meshes"), top)
    with open(os.path.join(top, "x", "case.yaml"), "w") as f:
        f.write(text)
    r = fsirun(os.path.join(top, "x", "case.yaml"))
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "with cases/make-meshes" in errs[0], f"and under cases/ it names cases/make-meshes: {errs}")
    r = fsirun(lame, "-options_file", os.devnull, "-time_steps", "1")
    check(r.rc == 0 and r.summary["status"] == "ok", "PETSc's own -options_file (a key ending in file) still works")


def make_meshes():
    """cases/make-meshes makes a case's mesh from its '# Mesh: gmsh' line (here womersley's, on a copy
    of the two case folders), after which the case runs; a second call makes nothing."""
    src = os.path.join(os.environ["FSI_SOURCE"], "cases")
    top = tempfile.mkdtemp(prefix="fsicases-")
    shutil.copy(os.path.join(src, "make-meshes"), top)
    for d, files in (("womersley", ("womersley.yaml", "ica-flow-fourier.txt")), ("poiseuille", ("pipe.geo",))):
        os.makedirs(os.path.join(top, d))
        for f in files:
            shutil.copy(os.path.join(src, d, f), os.path.join(top, d))
    tool = [sys.executable, os.path.join(top, "make-meshes")]
    p = subprocess.run(tool, capture_output=True, text=True, timeout=120)
    mesh = os.path.join(top, "womersley", "pipe-womersley.msh")
    check(p.returncode == 0 and os.path.exists(mesh) and "1 made" in p.stdout, f"make-meshes made womersley's mesh: {p.stdout.strip()} {p.stderr.strip()[-300:]}")
    p = subprocess.run(tool, capture_output=True, text=True, timeout=60)
    check(p.returncode == 0 and "0 made, 1 already there" in p.stdout, f"a second call makes nothing: {p.stdout.strip()}")
    r = fsirun(os.path.join(top, "womersley", "womersley.yaml"), "-time_steps", "1")
    check(r.rc == 0 and r.summary["status"] == "ok", "the case runs on it")
    p = subprocess.run(tool + ["--force"], capture_output=True, text=True, timeout=60, env=dict(os.environ, GMSH="/nonexistent/gmsh"))
    check(p.returncode != 0 and p.stderr.startswith("error: make-meshes:") and "Traceback" not in p.stderr, f"without gmsh: one error line, {p.stderr.strip()[:160]}")


def bad(name, text, expect_words, before_start=True, options=()):
    c = write_case(text)
    r = fsirun(c, *options, timeout=60)
    errs = r.error_lines()
    check(r.rc != 0, f"{name}: non-zero exit")
    check(len(errs) == 1, f"{name}: one error line: {errs}")
    for w in expect_words:
        check(w in errs[0], f"{name}: the error names '{w}'")
    check(".c:" not in errs[0], f"{name}: and no place in PETSc's or the framework's source: {errs[0]}")
    if before_start:
        check(r.summary is None and "coupler:" not in r.out, f"{name}: reported before any solver starts")
    return r


GOOD = """scene: elastic
output: out
time: {dt: 0.1, steps: 2}
launch:
  fluid: {exe: toy-fluid}
  solid: {exe: toy-solid}
  meshmotion: {exe: none}
"""


def bad_cases():
    bad("unknown top-level key", GOOD.replace("time:", "tme:"), ["tme_dt", "case.yaml"])
    r = bad("unknown component key", GOOD + "fluid: {nodez: 10}\n", ["fluid_nodez", "case.yaml", "toy-fluid"], before_start=False)
    # the fluid failed in its set-up, before it could tell the coupler: summary.json has its line all the same
    why = (r.summary or {}).get("reason", "")
    check(r.summary and r.summary["status"] == "failed" and r.error_lines()[0] in why, f"summary.json: failed, with the fluid's line as the reason: {why!r}")
    bad("wrong type", GOOD.replace("dt: 0.1", "dt: abc"), ["time_dt = abc in", "case.yaml", "not a number"])
    bad("a value two keys have", GOOD.replace("steps: 2", "steps: 0.1"), ["time_dt or time_steps = 0.1 in", "not an integer"])  # PETSc names the value only
    bad("not YAML", GOOD + "fluid:\n  a: 1\n   b: 2\n", ["case.yaml", "not valid YAML", "line 10"])
    # given on the command line: the messages say so, not "in case.yaml"
    bad("wrong type on the command line", GOOD, ["time_steps = ten on the command line", "not an integer"], options=("-time_steps", "ten"))
    bad("a key without its value", GOOD, ["time_steps on the command line has no value"], options=("-time_steps",))
    bad("unknown option with two dashes", GOOD, ["-dryrun on the command line"], options=("--dryrun",))
    # a word without its dash, or a second case file, would pass on to the components, which ignore it
    bad("a word without its dash", GOOD, ['stray word "time_steps"', "options start with '-'"], options=("time_steps", "3"))
    bad("a second case file", GOOD, ["a second case file", "other.yaml", "fsirun runs one case"], options=("other.yaml",))
    bad("a coupler value on the command line", GOOD, ["cpl_rtol = -1", "on the command line", "at least one must be positive"], before_start=False,
        options=("-cpl_rtol", "-1", "-cpl_atol", "0"))
    # a field whose tolerances are both zero could never converge: the set-up says which field and keys
    bad("a field that cannot converge", GOOD, ["field 'pressure'", "cpl_pressure_rtol", "at least one must be positive"], before_start=False,
        options=("-cpl_pressure_rtol", "0"))
    # a bad waiting option: one line, the coupler's (the components take the default quietly), not "a peer hangs"
    bad("a timeout that is no time", GOOD, ["cpl_timeout = 0", "(on the command line) must be positive"], before_start=False,
        options=("-cpl_timeout", "0"))
    bad("a node-matching tolerance out of range", GOOD, ["cpl_match_tol = -1", "(on the command line)", "in (0, 1)"], before_start=False,
        options=("-cpl_match_tol", "-1"))
    bad("an unknown acceleration on the command line", GOOD, ["cpl_accel_type = iqn on the command line", "aitken"], before_start=False,
        options=("-cpl_accel_type", "iqn"))
    afile = write_case("not a folder\n", name="afile")
    bad("output is a file", GOOD, ["output " + afile, "is a file, not a folder"], options=("-output", afile))  # once, not once per process
    bad("output under a file", GOOD, ["output folder " + afile + "/sub", "cannot be made: Not a directory"], options=("-output", afile + "/sub"))
    bad("continue_from a folder that is not there", GOOD, ["continue_from", "nothere", "No such file or directory"], options=("-continue_from", "nothere"))
    bad("missing mesh file", GOOD + "fluid: {mesh: nothere.msh}\n", ["fluid_mesh", "nothere.msh"])
    bad("missing data file", GOOD + "fluid: {waveform_file: nowave.txt}\n", ["fluid_waveform_file", "nowave.txt"])
    bad("elastic scene without a solid", GOOD.replace("solid: {exe: toy-solid}", "solid: {exe: none}"), ["solid", "elastic"])
    bad("unknown scene", GOOD.replace("scene: elastic", "scene: elastik"), ["scene = elastik in", "case.yaml", "rigid elastic prescribed solid"])
    bad("missing executable", GOOD.replace("toy-solid", "no-such-solid"), ["no-such-solid"])
    # typed by hand, without fsirun: the coupler refuses a coupled scene without a solid
    c = write_case(GOOD)
    run = [os.path.join(os.path.dirname(__file__), "..", "run-mpi"), "-q", "-np", "1", os.path.join(BIN, "fsi-coupler"), c, ":", "-np", "1", os.path.join(BIN, "toy-fluid"), c]
    t0 = time.time()
    p = subprocess.run(run, capture_output=True, text=True, timeout=60, cwd=os.path.dirname(c))
    errs = [l for l in p.stderr.splitlines() if l.startswith("error:")]
    check(p.returncode != 0 and len(errs) == 1 and "needs a fluid and a solid" in errs[0], f"coupler without a solid: {errs}")
    check(time.time() - t0 < 10, "and every process ends")


TESTS = {
    "toy_iqnils": toy_iqnils,
    "toy_ranks": toy_ranks,
    "toy_accels": toy_accels,
    "toy_first_iteration": toy_first_iteration,
    "gauss_seidel_diverges": gauss_seidel_diverges,
    "die_exit": lambda: die("exit"),
    "die_abort": lambda: die("abort"),
    "die_segv": lambda: die("segv"),
    "die_api": die_api,
    "hang": hang,
    "not_mpi": not_mpi,
    "outside_build": outside_build,
    "nan_field": nan_field,
    "wait_cpu": wait_cpu,
    "dry_run": dry_run,
    "scenes": scenes,
    "override": override,
    "bad_cases": bad_cases,
    "paths": paths,
    "make_meshes": make_meshes,
}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_spine.py " + "|".join(TESTS))
    TESTS[sys.argv[1]]()
