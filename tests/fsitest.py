"""Helpers for the coupled tests: run a case with the real executables through fsirun, read its
summary.json and CSV files, and fail with a message that says what was expected.

Every test is a small Python script registered with ctest (see tests/*/CMakeLists.txt); it gets the
build's bin folder from the environment variable FSI_BIN and the source tree from FSI_SOURCE."""
import atexit
import csv
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

BIN = os.environ.get("FSI_BIN", os.path.join(os.path.dirname(__file__), "..", "build", "bin"))
SOURCE = os.environ.get("FSI_SOURCE", os.path.join(os.path.dirname(__file__), ".."))

# Every temporary folder of a test (its runs' outputs, its case files: tempfile's) lies in one scratch
# folder of the test's process, removed when the test passes and kept, with its name printed, when it
# fails (or with FSI_KEEP_SCRATCH=1): repeated ctest runs used to leave gigabytes in /tmp. Caches that
# outlive a test (the pulse tube's meshes) go to SYSTEM_TMP. Only this process's tempfile calls are
# redirected: the MPI jobs keep the system's TMPDIR.
# A test counts as passed when it ends normally or by sys.exit(0) or sys.exit(77) (ctest's skip); any other
# exit code, an uncaught exception, a failed check or a signal (atexit does not run then) keeps the folder.
SYSTEM_TMP = tempfile.gettempdir()
SCRATCH = tempfile.mkdtemp(prefix="fsitest-scratch-")
tempfile.tempdir = SCRATCH
_failed = []


def _note_exception(kind, value, tb, _hook=sys.excepthook):
    _failed.append(kind.__name__)
    _hook(kind, value, tb)


def _note_exit(code=0, _exit=sys.exit):  # sys.exit by any module (argparse, the study's fail()) passes here
    if code not in (None, 0, 77):
        _failed.append(f"exit {code!r}")
    _exit(code)


sys.excepthook = _note_exception
sys.exit = _note_exit


class ExitCaught:
    """with ExitCaught() as e: code that may sys.exit (a tool's own fail(), called in this process); e.code is
    the exit code (0 when the code returned). Such an exit is the tool's answer, not this test's failure."""

    def __enter__(self):
        self.code, self._n = 0, len(_failed)
        return self

    def __exit__(self, kind, value, tb):
        if kind is SystemExit:
            self.code = value.code
            del _failed[self._n:]
            return True
        return False


@atexit.register
def _scratch_done():
    if _failed or os.environ.get("FSI_KEEP_SCRATCH"):
        print(f"scratch kept in {SCRATCH}", flush=True)
    else:
        shutil.rmtree(SCRATCH, ignore_errors=True)


def case(*parts):
    return os.path.join(SOURCE, "cases", *parts)


def fail(msg):
    _failed.append(msg)
    print("FAIL: " + msg, flush=True)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)
    print("ok: " + msg, flush=True)


class Run:
    """The outcome of one fsirun: exit code, output, summary (None when not written), seconds."""

    def __init__(self, rc, out, err, outdir, seconds):
        self.rc, self.out, self.err, self.outdir, self.seconds = rc, out, err, outdir, seconds
        path = os.path.join(outdir, "summary.json")
        self.summary = json.load(open(path)) if os.path.exists(path) else None

    def error_lines(self):
        return [l for l in self.err.splitlines() if l.startswith("error:")]

    def csv(self, name):
        with open(os.path.join(self.outdir, name)) as f:
            return list(csv.DictReader(f))


ICA_PERIOD = 0.951  # s, the period of cases/womersley/ica-flow-fourier.txt


def ica_waveform():
    """The ICA waveform's Fourier modes (k, a_k, b_k) of cases/womersley/ica-flow-fourier.txt:
    q(t) = Q / Q_mean = 1 + sum_k a_k cos(k w t) + b_k sin(k w t), w = 2 pi / ICA_PERIOD."""
    rows = [l.split() for l in open(case("womersley", "ica-flow-fourier.txt")) if l.strip() and not l.startswith("#")]
    return [(int(r[0]), float(r[1]), float(r[2])) for r in rows]


def lame_supported(E, nu, a, b, p, k):
    """Inner-surface radial displacement u(a) of Lame's thick cylinder (plane strain, small strain)
    under the inner pressure p with the support traction -k u(b) on its outer surface:
    u = A r + B / r, sigma_rr = 2 (lambda + mu) A - 2 mu B / r^2, sigma_rr(a) = -p, sigma_rr(b) = -k u(b)."""
    lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))
    # [2(l+m), -2m/a^2; 2(l+m) + k b, -2m/b^2 + k/b] [A; B] = [-p; 0]
    m11, m12, m21, m22 = 2 * (lam + mu), -2 * mu / a ** 2, 2 * (lam + mu) + k * b, -2 * mu / b ** 2 + k / b
    det = m11 * m22 - m12 * m21
    A, B = (-p * m22) / det, (p * m21) / det
    return A * a + B / a


def fsirun(case_file, *options, timeout=600, outdir=None, dry_run=False):
    """Runs fsirun CASE [options] with -output in a fresh temporary folder (unless given)."""
    if outdir is None:
        outdir = tempfile.mkdtemp(prefix="fsitest-")
    cmd = [os.path.join(BIN, "fsirun"), case_file, "-output", outdir, *options]
    if dry_run:
        cmd.append("--dry-run")
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=outdir)
    r = Run(p.returncode, p.stdout, p.stderr, outdir, time.time() - t0)
    print("$ " + " ".join(cmd) + f"  -> exit {r.rc} in {r.seconds:.1f} s", flush=True)
    if r.rc != 0:
        sys.stdout.write("stderr:\n" + r.err[-3000:] + "\n")
    return r


def write_case(text, name="case.yaml"):
    d = tempfile.mkdtemp(prefix="fsicase-")
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def converged(r, steps, rtol=1e-4, max_it=60, first_iteration="all"):
    """A coupled run that ended ok with steps rows in coupling.csv, every one converged: both
    interface residuals below rtol and fewer than max_it block iterations. With the coupler's
    first_iteration: residual a step may end at its first iteration on the displacement residual
    alone (the force's change then is the step's change of load, coupler options). Returns the rows."""
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"the coupled run ends ok ({r.summary and r.summary.get('reason', '')})")
    rows = r.csv("coupling.csv")
    check(len(rows) == steps, f"{steps} steps in coupling.csv")
    its = [int(x["iterations"]) for x in rows]
    bad = [(x["step"], x["iterations"]) for x in rows if int(x["iterations"]) >= max_it
           or (float(x["force_residual_rel"]) > rtol and not (first_iteration == "residual" and int(x["iterations"]) == 1))
           or float(x["displacement_residual_rel"]) > rtol]
    check(not bad, f"every step converged below rtol {rtol}: iterations {its} (mean {sum(its) / len(its):.2f}, max {max(its)})")
    return rows


def check_outflow_volume(rows, volume, dt, tol=0.01):
    """With no inflow, the outlet flow of each step in fluid.csv must be what the volume change
    demands: Q_out = -(V(t_{n+1}) - V(t_n)) / dt, within the relative tolerance."""
    check(len(rows) > 0, f"{len(rows)} steps in fluid.csv")
    for row in rows:
        n = int(float(row["step"]))
        want = -(volume((n + 1) * dt) - volume(n * dt)) / dt
        got = float(row["outlet_flow"])
        check(abs(got - want) < tol * abs(want), f"step {n}: outlet flow {got:.4e} m^3/s = -dV/dt {want:.4e} within {100 * tol:g}% ({100 * (got / want - 1):+.2f}%)")


def pulse_tube_pair(folder, name, dz):
    """The coarse hexahedral fluid/wall pair of cases/pulse-tube (4 elements per quarter, 2 + 2 radial,
    layers of dz metres), made by gmsh once into folder as <name>-<digest>-fluid.msh and -solid.msh
    (written under a temporary folder and moved, so a test running beside never sees half a file).
    The digest is of the gmsh settings and of the two scripts (pulse-tube.geo and the vessel.geo it
    includes), so that an edited script or another dz is meshed anew rather than read from the cache.
    Returns the options that give them to a run: -fluid_mesh F -solid_mesh S."""
    geo = case("pulse-tube", "pulse-tube.geo")
    settings = ["-setnumber", "hex", "1", "-setnumber", "n", "4", "-setnumber", "nrf", "2", "-setnumber", "nrw", "2",
                "-setnumber", "dz", repr(dz)]
    h = hashlib.sha1(" ".join(settings).encode())
    for script in (geo, os.path.join(SOURCE, "tools", "geometry", "vessel.geo")):
        with open(script, "rb") as fh:
            h.update(fh.read())
    tag = f"{name}-{h.hexdigest()[:10]}"
    f, s = os.path.join(folder, f"{tag}-fluid.msh"), os.path.join(folder, f"{tag}-solid.msh")
    if not (os.path.exists(f) and os.path.exists(s)):
        os.makedirs(folder, exist_ok=True)
        tmp = tempfile.mkdtemp(dir=folder)
        cmd = [os.environ.get("GMSH", "gmsh"), *settings, "-setstring", "outdir", tmp, "-setstring", "name", tag, geo, "-parse_and_exit"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        if p.returncode != 0:
            fail("gmsh failed: " + p.stderr[-500:])
        os.replace(os.path.join(tmp, f"{tag}-solid.msh"), s)
        os.replace(os.path.join(tmp, f"{tag}-fluid.msh"), f)
        os.rmdir(tmp)
    return ["-fluid_mesh", f, "-solid_mesh", s]
