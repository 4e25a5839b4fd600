"""tools/newcase/newcase: a user's own case from meshes and a measured inflow, then the study on it.

The meshes are cases/bifurcation's lumen-fluid.msh / lumen-solid.msh (made from an STL by
tools/geometry/stl2meshes, ctest geometry-stl-bifurcation); the inflow is 40 samples of a 0.8-s cycle in
mL/s, not the ICA's. Asserted:
  1. newcase writes rigid.yaml and elastic.yaml; they differ from the template's (cases/bifurcation)
     only in the keys newcase sets (output, meshes, inflow, outlets, the mesh motion's slip, the
     tissue support: 0.1 E h / R^2 of this wall, and on the ICA's own meshes the 1e7 Pa/m of the ICA study's --wall tissue; cases/ica as the
     template, whose wall is held at its ends only, writes none);
  2. their outlets are tuned: fsi-windkessel on the written rigid.yaml gives 85.00-115.00 mmHg (the
     target) to 0.01 mmHg, with the flow split by Murray's law on the outlets' areas (A^(3/2));
  3. cases/ica/study --case on it runs 3 steps of each wall on the samples' own 0.8-s cycle and its
     checks are met;
  4. --split with shares and --force (written again, tuned to a new target), and cases/ica as the
     template (one outlet, inline comments, no slip line: newcase adds it);
  5. bad input (no inflow, two inflows, a missing mesh, a case folder already written, a target
     fsi-windkessel refuses, no template, the template itself as the output, a flow in mL/s): one
     error line each, no draft and no empty case folder left behind."""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import BIN, SOURCE, case, check  # noqa: E402

NEWCASE = os.path.join(SOURCE, "tools", "newcase", "newcase")
MMHG = 133.322387415


def newcase(*args):
    p = subprocess.run([sys.executable, NEWCASE, *args, "--bin", BIN], capture_output=True, text=True, timeout=120)
    print("$ newcase " + " ".join(args) + f"  -> exit {p.returncode}", flush=True)
    return p


def keys(path):
    """(section, key) -> value of a case file's lines, comments left out."""
    out, sec, sub = {}, None, None
    for l in open(path):
        if l.lstrip().startswith("#") or not l.strip():
            continue
        ind = len(l) - len(l.lstrip())
        k, _, v = l.strip().partition(":")
        if ind == 0:
            sec, sub = k, None
            out[(sec,)] = v.strip()
        elif ind == 2:
            sub = k
            out[(sec, k)] = v.strip()
        else:
            out[(sec, sub, k)] = v.strip()
    return out


def msh41_scaled(src, dst, factor):
    """An ASCII MSH 4.1 file with its node coordinates times factor (the $Nodes blocks: a header, the tags,
    then one line of coordinates per node)."""
    lines = open(src).read().split("\n")
    i = lines.index("$Nodes")
    nblocks = int(lines[i + 1].split()[0])
    k = i + 2
    for _ in range(nblocks):
        _, _, parametric, n = (int(x) for x in lines[k].split())
        check(parametric == 0, f"{src}: parametric nodes")
        for j in range(k + 1 + n, k + 1 + 2 * n):
            lines[j] = " ".join(repr(factor * float(x)) for x in lines[j].split())
        k += 1 + 2 * n
    open(dst, "w").write("\n".join(lines))


def main():
    work = tempfile.mkdtemp(prefix="fsi-newcase-")
    flow = os.path.join(work, "flow.csv")
    with open(flow, "w") as f:
        f.write("# a 0.8-s cycle\n# Period T = 0.8 s\n# flow unit: mL/s\nTime (s),Flow (mL/s)\n")
        for i in range(40):
            t = i * 0.8 / 40
            f.write(f"{t:.4f},{4 + 3 * math.sin(2 * math.pi * t / 0.8) + math.cos(4 * math.pi * t / 0.8):.5f}\n")
    mine = os.path.join(work, "mycase")
    p = newcase(mine, "--meshes", case("bifurcation", "lumen"), "--samples", flow)
    print(p.stdout[-800:], p.stderr[-800:])
    check(p.returncode == 0 and os.path.exists(os.path.join(mine, "rigid.yaml")) and os.path.exists(os.path.join(mine, "elastic.yaml")),
          "newcase writes rigid.yaml and elastic.yaml")
    # 1. only the keys newcase sets differ from the template's
    allowed = re.compile(r"^\('output',\)$|^\('fluid', 'mesh'\)$|^\('solid', 'mesh'\)$|^\('fluid', 'inlet', |^\('fluid', 'outlet|^\('meshmotion', 'slip'\)$"
                         r"|^\('solid', 'support_stiffness'\)$")
    for scene in ("rigid", "elastic"):
        a, b = keys(os.path.join(mine, scene + ".yaml")), keys(case("bifurcation", scene + ".yaml"))
        diff = sorted(str(k) for k in set(a) | set(b) if a.get(k) != b.get(k))
        other = [k for k in diff if not allowed.match(k)]
        check(not other, f"{scene}.yaml: the template's keys but those newcase sets ({len(diff)} differ: {', '.join(diff)})")
        check(a[("fluid", "outlets")] == "outlet_1,outlet_2" and a[("fluid", "inlet", "samples_file")].endswith("flow.csv"),
              f"{scene}.yaml: the mesh's two outlets and the samples")
    # the tissue support for this wall: 0.1 E h / R^2 at the inlet, R = 2 mm and h = 0.3 mm (cases/bifurcation/README.md)
    k = float(keys(os.path.join(mine, "elastic.yaml"))[("solid", "support_stiffness")])
    check(abs(k / (0.1 * 1.0e6 * 0.3e-3 / 2e-3 ** 2) - 1) < 0.01, f"elastic.yaml: the tissue support {k:.4g} Pa/m = 0.1 E h / R^2 of this wall (7.5e6)")
    # 2. the outlets are tuned
    out = os.path.join(work, "wk.json")
    r = subprocess.run([os.path.join(BIN, "fsi-windkessel"), os.path.join(mine, "rigid.yaml"), "-json", out, "-target", "85,115", "-split", "murray"],
                       capture_output=True, text=True, timeout=60)
    j = json.load(open(out))
    lo, hi = j["case"]["p_min_pa"] / MMHG, j["case"]["p_max_pa"] / MMHG
    check(abs(lo - 85) < 0.01 and abs(hi - 115) < 0.01, f"the written outlets give {lo:.3f} to {hi:.3f} mmHg (target 85-115)")
    a1, a2 = j["area_outlet_1"] ** 1.5, j["area_outlet_2"] ** 1.5
    k = keys(os.path.join(mine, "rigid.yaml"))
    r1, r2 = float(k[("fluid", "outlet_1", "resistance")]), float(k[("fluid", "outlet_2", "resistance")])
    check(abs((r2 / r1) / (a1 / a2) - 1) < 1e-5, f"the split is Murray's law: R2 / R1 = {r2 / r1:.6f} = (A1 / A2)^(3/2) = {a1 / a2:.6f}")
    # the split as given, and --force writing the case again
    p = newcase(mine, "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--split", "0.7,0.3", "--target", "90,110", "--force")
    k = keys(os.path.join(mine, "rigid.yaml"))
    r1, r2 = float(k[("fluid", "outlet_1", "resistance")]), float(k[("fluid", "outlet_2", "resistance")])
    check(p.returncode == 0 and abs(r2 / r1 - 7 / 3) < 1e-5, f"--split 0.7,0.3 --force: written again with R2 / R1 = {r2 / r1:.6f} = 7/3")
    r = subprocess.run([os.path.join(BIN, "fsi-windkessel"), os.path.join(mine, "rigid.yaml"), "-json", out], capture_output=True, text=True, timeout=60)
    j = json.load(open(out))
    check(abs(j["case"]["p_min_pa"] / MMHG - 90) < 0.01 and abs(j["case"]["p_max_pa"] / MMHG - 110) < 0.01, "  ... and tuned to the new target, 90-110 mmHg")
    p = newcase(mine, "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--force")
    check(p.returncode == 0, "and back to the Murray split at 85-115 for the study")
    # a template with one outlet, inline comments and no slip line (cases/ica on its own coarse meshes)
    ica = os.path.join(work, "ica-copy")
    p = newcase(ica, "--template", case("ica"), "--meshes", case("ica", "hex-coarse"), "--waveform", case("womersley", "ica-flow-fourier.txt"), "--flow", "4e-6")
    k = keys(os.path.join(ica, "elastic.yaml"))
    check(p.returncode == 0 and k.get(("fluid", "outlets")) == "outlet" and k.get(("meshmotion", "slip")) == "inlet,outlet"
          and ("fluid", "outlet", "resistance") in k, "cases/ica as the template: one outlet, and the slip line added to its mesh motion")
    check(("solid", "support_stiffness") not in k and ("solid", "support_group") not in k,
          "  ... and its wall as the template's, the seed's: held at its ends only, no tissue support written")
    # the support newcase derives (--support-fraction 0.1 of E h / R^2) on the ICA's own meshes is the ICA
    # study's tissue support (cases/ica/study --wall tissue: 1e7 Pa/m, cases/ica/elastic.yaml says why)
    p = newcase(os.path.join(work, "ica-tissue"), "--meshes", case("ica", "hex-coarse"), "--waveform", case("womersley", "ica-flow-fourier.txt"), "--flow", "4e-6")
    ks = float(keys(os.path.join(work, "ica-tissue", "elastic.yaml"))[("solid", "support_stiffness")])
    check(p.returncode == 0 and abs(ks / 1e7 - 1) < 0.01, f"  ... and on the ICA's own meshes the ICA study's tissue support, {ks:.4g} Pa/m (1e7)")
    p = newcase(os.path.join(work, "soft"), "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--support-fraction", "0.05")
    k2 = float(keys(os.path.join(work, "soft", "elastic.yaml"))[("solid", "support_stiffness")])
    check(p.returncode == 0 and abs(k2 / 3.75e6 - 1) < 0.01, f"--support-fraction 0.05: {k2:.4g} Pa/m")
    # 3. the study on it, on the samples' own cycle
    env = dict(os.environ, FSIRUN=os.path.join(BIN, "fsirun"))
    p = subprocess.run([sys.executable, case("ica", "study"), "--case", mine, "--startup-cycles", "0", "--cycles", "0.0375",
                        "--out", os.path.join(work, "study")], capture_output=True, text=True, env=env, timeout=600)
    print(p.stdout[-1200:], p.stderr[-600:])
    check(p.returncode == 0 and "period 0.8 s (the inflow's)" in p.stdout and "then 3 steps rigid and elastic" in p.stdout,
          "the study runs 3 steps of each wall on the samples' 0.8-s cycle")
    md = open(os.path.join(work, "study", "report", "report.md")).read()
    met = re.findall(r"^\| (.*) \| (yes|\*\*no\*\*) \|$", md.split("## Checks", 1)[-1], re.M)
    check(len(met) == 5 and all(m == "yes" for _, m in met), f"its checks are met ({len(met)} rows)")
    # 4. bad input
    wave = case("womersley", "ica-flow-fourier.txt")
    bad = [((os.path.join(work, "b1"), "--meshes", case("bifurcation", "lumen")), "give the inflow"),
           ((os.path.join(work, "b2"), "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--waveform", wave), "give the inflow"),
           ((os.path.join(work, "b3"), "--meshes", case("bifurcation", "nothere"), "--samples", flow), "nothere-fluid.msh"),
           ((mine, "--meshes", case("bifurcation", "lumen"), "--samples", flow), "--force"),
           ((os.path.join(work, "b4"), "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--target", "100,90"), "could not tune")]
    bad += [((os.path.join(work, "b5"), "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--template", os.path.join(work, "b5")), "no rigid.yaml"),
            ((case("bifurcation"), "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--force"), "template folder"),
            ((os.path.join(work, "b6"), "--meshes", case("bifurcation", "lumen"), "--waveform", wave, "--flow", "4"), "below 1e-3"),
            ((os.path.join(work, "b7"), "--meshes", case("bifurcation", "lumen"), "--samples", flow, "--support-fraction", "0"), "--support-fraction")]
    # meshes in millimetres (an STL in mm meshed without --scale 1e-3): refused, since they would run as a 2-m artery
    mm = os.path.join(work, "mm", "lumen")
    os.makedirs(os.path.dirname(mm))
    for part in ("fluid", "solid"):
        msh41_scaled(case("bifurcation", f"lumen-{part}.msh"), f"{mm}-{part}.msh", 1e3)
    bad += [((os.path.join(work, "b8"), "--meshes", mm, "--samples", flow), "stl2meshes --scale 1e-3")]
    for args, word in bad:
        p = newcase(*args)
        errs = [l for l in p.stderr.splitlines() if l.startswith("error:")]
        check(p.returncode != 0 and len(errs) == 1 and word in errs[0] and "Traceback" not in p.stderr, f"one error line naming {word!r}: {errs[:1]}")
    check(not os.path.exists(os.path.join(work, "b4", ".newcase-draft.yaml")), "no draft left behind by the failed tuning")
    check(not any(os.path.exists(os.path.join(work, b)) for b in ("b1", "b2", "b3", "b4", "b6", "b7")), "no case folder made for bad input")
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
