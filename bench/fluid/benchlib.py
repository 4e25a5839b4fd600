"""Shared helpers of bench/fluid and bench/meshmotion (Python 3 standard library only).

Meshes are generated with gmsh into a work folder (never into the repository), each run goes
through build/bin/fsirun: its --dry-run mpirun line is run with every executable wrapped by
memwrap.sh, which adds -log_view :<dir>/log-<exe>.txt (one log per executable, so that the fluid's
and meshmotion's logs do not overwrite each other) and records the peak resident set size
(/usr/bin/time %M, i.e. VmHWM, kB) of every rank."""
import json, os, re, shlex, subprocess, time

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

WRAP = """#!/bin/sh
# memwrap.sh DIR EXE ARGS...: peak RSS per rank and a -log_view file per executable
d="$1"; shift; exe="$1"; shift
b=$(basename "$exe")
exec /usr/bin/time -f "%M %e %U %S" -o "$d/mem-$b.${OMPI_COMM_WORLD_RANK:-0}" "$exe" "$@" -log_view ":$d/log-$b.txt"
"""


def cpu_share(rundir, exe):
    """(user + sys) / elapsed of every rank: below 1 means the rank waited or shared its core"""
    out = []
    for fn in sorted(os.listdir(rundir)):
        if fn.startswith(f"mem-{exe}."):
            txt = open(os.path.join(rundir, fn)).read().split()
            if len(txt) >= 4 and float(txt[-3]) > 0:
                out.append((float(txt[-2]) + float(txt[-1])) / float(txt[-3]))
    return out


def loadavg():
    return open("/proc/loadavg").read().split()[:3]


def cpu_model():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "?"


def msh_nodes(path):
    with open(path) as f:
        for line in f:
            if line.startswith("$Nodes"):
                return int(f.readline().split()[1])
    raise RuntimeError(path + ": no $Nodes")


def gmsh(args, log):
    os.makedirs(os.path.dirname(log) or ".", exist_ok=True)
    with open(log, "w") as f:
        subprocess.run(["gmsh"] + args, check=True, stdout=f, stderr=subprocess.STDOUT)


def straight_mesh(work, n, nr, nz, L=12e-3, grading=1.0):
    """cases/poiseuille/pipe.geo, hexahedra (R = 2 mm)."""
    out = os.path.join(work, f"straight-n{n}-nr{nr}-nz{nz}.msh")
    if not os.path.exists(out):
        gmsh(["-3", os.path.join(REPO, "cases/poiseuille/pipe.geo"), "-setnumber", "hex", "1", "-setnumber", "n", str(n),
              "-setnumber", "nr", str(nr), "-setnumber", "nz", str(nz), "-setnumber", "L", repr(L),
              "-setnumber", "grading", repr(grading), "-format", "msh41", "-o", out], out + ".log")
    return out


def curved_mesh(work, n, nrf, dz):
    """cases/ica/ica.geo (tools/geometry/vessel.geo), hexahedra: level 0 is n 5, nrf 3, dz 1e-3; level 1 n 10, nrf 4, dz 0.475e-3."""
    name = f"ica-n{n}-nrf{nrf}-dz{dz:g}"
    out = os.path.join(work, name + "-fluid.msh")
    if not os.path.exists(out):
        gmsh(["-setnumber", "hex", "1", "-setnumber", "n", str(n), "-setnumber", "nrf", str(nrf), "-setnumber", "dz", repr(dz),
              "-setstring", "outdir", work, "-setstring", "name", name, os.path.join(REPO, "cases/ica/ica.geo"), "-parse_and_exit"],
             out + ".log")
    return out


def run(bindir, case, rundir, extra=(), timeout=3600):
    """Runs a case through fsirun's mpirun line with memwrap.sh; returns wall seconds, rc, stdout, stderr."""
    os.makedirs(rundir, exist_ok=True)
    wrap = os.path.join(rundir, "memwrap.sh")
    with open(wrap, "w") as f:
        f.write(WRAP)
    os.chmod(wrap, 0o755)
    for fn in os.listdir(rundir):
        if fn.startswith(("mem-", "log-")):
            os.remove(os.path.join(rundir, fn))
    dry = subprocess.run([os.path.join(bindir, "fsirun"), case, *extra, "--dry-run"], capture_output=True, text=True, check=True)
    line = [l for l in dry.stdout.splitlines() if l.startswith("mpirun")][0]
    argv = shlex.split(line)
    out = []
    for a in argv:
        if a.startswith("/") and os.path.basename(a) in ("fsi-fluid", "fsi-meshmotion", "mm-fluid-standin"):
            out += [wrap, rundir]
        out.append(a)
    t0 = time.time()
    r = subprocess.run(out, capture_output=True, text=True, timeout=timeout)
    wall = time.time() - t0
    with open(os.path.join(rundir, "stdout.txt"), "w") as f:
        f.write(" ".join(shlex.quote(a) for a in out) + "\n" + r.stdout)
    with open(os.path.join(rundir, "stderr.txt"), "w") as f:
        f.write(r.stderr)
    return {"wall": wall, "rc": r.returncode, "cmd": line, "stdout": r.stdout, "stderr": r.stderr}


def peak_rss_mb(rundir, exe):
    vals = []
    for fn in sorted(os.listdir(rundir)):
        if fn.startswith(f"mem-{exe}."):
            txt = open(os.path.join(rundir, fn)).read().split()
            if len(txt) >= 4 and txt[-4].isdigit():
                vals.append(int(txt[-4]) / 1024.0)
    return vals


EVLINE = re.compile(r"^(\S+)\s+(\d+)\s+\S+\s+(\S+)\s+\S+")


def log_events(path):
    """-log_view event table: name -> (count, max time s) of the Main Stage; plus the raw lines."""
    ev, raw = {}, {}
    if not os.path.exists(path):
        return ev, raw
    inside = False
    for line in open(path):
        if line.startswith("--- Event Stage 0"):
            inside = True
            continue
        if inside and line.startswith("-----------------------------------"):
            if ev:
                break
            continue
        if inside:
            m = EVLINE.match(line)
            if m:
                try:
                    ev[m.group(1)] = (int(m.group(2)), float(m.group(3)))
                    raw[m.group(1)] = line.rstrip()
                except ValueError:
                    pass
    return ev, raw


def read_csv(path):
    if not os.path.exists(path):
        return []
    lines = open(path).read().strip().splitlines()
    if not lines:
        return []
    keys = lines[0].split(",")
    return [dict(zip(keys, l.split(","))) for l in lines[1:]]


def fit_exponent(xs, ys):
    """least-squares slope of log y against log x"""
    import math
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx else float("nan")
