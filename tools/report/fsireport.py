#!/usr/bin/env python3
"""Turn a rigid and an elastic run (their output folders) into a report folder (issue 6):

    python3 tools/report/fsireport.py --rigid out/ica-rigid --elastic out/ica-elastic --out out/ica-report

writes OUT/report.md (a markdown table of the figures the seed reports: maximum wall displacement,
maximum WSS for each wall and their ratio, outlet pressure range, coupling iterations, time per step
per component) and, when matplotlib is importable, the PNG plots from the CSV files: inlet flow and
outlet pressure against time, maximum WSS against time for both walls, maximum wall displacement
against time, coupling iterations per step, and the wall probes (pulse tube) if the fluid recorded
them. Either run may be left out (--rigid or --elastic alone). Only the standard library is needed
for the table; the plots need python3-matplotlib (Debian package), and are skipped with a note in
report.md without it."""
import argparse
import csv
import json
import os
import sys

MMHG = 133.322


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [{k: float(v) for k, v in row.items() if v not in ("", None)} for row in csv.DictReader(f)]


class RunData:
    def __init__(self, folder, label):
        self.folder, self.label = folder, label
        path = os.path.join(folder, "summary.json")
        if not os.path.exists(path):
            sys.exit(f"error: fsireport: no summary.json in {folder} (run the case first)")
        self.summary = json.load(open(path))
        self.fluid = read_csv(os.path.join(folder, "fluid.csv"))
        self.coupling = read_csv(os.path.join(folder, "coupling.csv"))
        self.solid = read_csv(os.path.join(folder, "solid.csv"))
        self.mesh = read_csv(os.path.join(folder, "meshmotion.csv"))

    def get(self, key, default=None):
        return self.summary.get(key, default)

    def column(self, rows, key):
        return [r[key] for r in rows if key in r]

    def pressure_keys(self):
        return [k for k in (self.fluid[0] if self.fluid else {}) if k.endswith("_pressure")]


def fmt(v, spec=".4g"):
    return "-" if v is None else format(v, spec)


def table(runs):
    rows = [("status", lambda r: r.get("status")),
            ("steps", lambda r: fmt(r.get("steps"), ".0f")),
            ("wall time (s)", lambda r: fmt(r.get("wall_seconds"), ".1f")),
            ("max wall displacement (m)", lambda r: fmt(r.get("max_wall_displacement_m", r.get("max_displacement_m")))),
            ("max wall displacement / lumen diameter", lambda r: fmt(r.get("max_wall_displacement_m") / r.diameter if r.get("max_wall_displacement_m") is not None and r.diameter else None, ".3f")),
            ("max solid displacement (m)", lambda r: fmt(r.get("max_displacement_m"))),
            ("max WSS over the run (Pa)", lambda r: fmt(r.get("max_wss_pa"))),
            ("max WSS at the peak-inflow step (Pa)", lambda r: fmt(r.peak_wss)),
            ("time of that step (s)", lambda r: fmt(r.peak_time, ".4f")),
            ("outlet pressure min .. max (mmHg)", lambda r: r.prange),
            ("coupling iterations mean / max", lambda r: f"{fmt(r.get('coupling_iterations_mean'), '.2f')} / {fmt(r.get('coupling_iterations_max'), '.0f')}" if r.get("coupling_iterations_mean") is not None else "-"),
            ("fluid s per step", lambda r: fmt(r.per_step("fluid"), ".2f")),
            ("solid s per step (CPU)", lambda r: fmt(r.per_step("solid"), ".2f")),
            ("meshmotion s per step (CPU)", lambda r: fmt(r.per_step("meshmotion"), ".2f")),
            ("coupler s per step (CPU)", lambda r: fmt(r.per_step("coupler"), ".3f")),
            ("fluid Newton iterations per step (all block iterations)", lambda r: fmt(r.get("fluid_newton_iterations_mean"), ".2f")),
            ("wave speed, displacement peaks (m/s)", lambda r: fmt(r.get("wave_speed_m_s"), ".3f")),
            ("wave speed, half-peak arrivals (m/s)", lambda r: fmt(r.get("wave_speed_half_peak_m_s"), ".3f"))]
    out = ["| figure | " + " | ".join(r.label for r in runs) + " |", "|---|" + "---:|" * len(runs)]
    for name, f in rows:
        out.append(f"| {name} | " + " | ".join(str(f(r)) for r in runs) + " |")
    return "\n".join(out)


def prepare(r, diameter):
    r.diameter = diameter
    r.peak_wss = r.peak_time = None
    if r.fluid:
        q = r.column(r.fluid, "inlet_flow")
        i = max(range(len(q)), key=lambda k: q[k])
        r.peak_wss, r.peak_time = r.fluid[i].get("max_wss_pa"), r.fluid[i].get("time")
    ps = [v for k in r.pressure_keys() for v in r.column(r.fluid, k)]
    r.prange = f"{min(ps) / MMHG:.1f} .. {max(ps) / MMHG:.1f}" if ps else "-"
    steps = r.get("steps") or 0

    def per_step(role):
        if role == "fluid" and r.get("fluid_seconds_per_step") is not None:
            return r.get("fluid_seconds_per_step")  # wall time of the step's solves, all block iterations
        v = r.get(f"cpu_seconds_{role}")
        return v / steps if v is not None and steps else None
    r.per_step = per_step


def plots(runs, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return ["(no plots: matplotlib is not importable by this python; on Debian install python3-matplotlib "
                "and run the script with /usr/bin/python3)"]
    made = []

    def figure(name, title, ylabel, series):
        if not any(len(x) for _, x, _ in series):
            return
        fig, ax = plt.subplots(figsize=(7, 4))
        for label, x, y in series:
            if len(x):
                ax.plot(x, y, label=label)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, name), dpi=120)
        plt.close(fig)
        made.append(name)

    T = lambda r, rows: r.column(rows, "time")  # noqa: E731
    figure("inlet_flow.png", "inlet flow", "Q (m^3/s)", [(r.label, T(r, r.fluid), r.column(r.fluid, "inlet_flow")) for r in runs])
    figure("outlet_pressure.png", "outlet pressure", "p (mmHg)",
           [(f"{r.label} {k}", T(r, r.fluid), [v / MMHG for v in r.column(r.fluid, k)]) for r in runs for k in r.pressure_keys()])
    figure("max_wss.png", "maximum WSS", "WSS (Pa)", [(r.label, T(r, r.fluid), r.column(r.fluid, "max_wss_pa")) for r in runs])
    figure("max_displacement.png", "maximum wall displacement", "|u| (m)",
           [(r.label, T(r, r.fluid), r.column(r.fluid, "max_wall_displacement_m")) for r in runs])
    figure("coupling_iterations.png", "coupling iterations per step", "iterations",
           [(r.label, T(r, r.coupling), r.column(r.coupling, "iterations")) for r in runs if r.coupling])
    figure("wall_probes.png", "mean radial wall displacement at the probes", "u_r (m)",
           [(f"{r.label} {k}", T(r, r.fluid), r.column(r.fluid, k)) for r in runs for k in (r.fluid[0] if r.fluid else {}) if k.startswith("probe_")])
    return [f"![{m}]({m})" for m in made]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rigid")
    ap.add_argument("--elastic")
    ap.add_argument("--out", required=True)
    ap.add_argument("--diameter", type=float, default=4e-3, help="lumen diameter (m) for the displacement ratio; ICA 4 mm")
    a = ap.parse_args()
    runs = [RunData(d, l) for d, l in ((a.rigid, "rigid"), (a.elastic, "elastic")) if d]
    if not runs:
        sys.exit("error: fsireport: give --rigid DIR and/or --elastic DIR")
    os.makedirs(a.out, exist_ok=True)
    for r in runs:
        prepare(r, a.diameter)
    lines = ["# FSI report", "", "Runs: " + ", ".join(f"{r.label} = `{r.folder}`" for r in runs), "", table(runs), ""]
    if len(runs) == 2 and runs[0].get("max_wss_pa") and runs[1].get("max_wss_pa"):
        ratio = runs[1].get("max_wss_pa") / runs[0].get("max_wss_pa")
        lines += [f"Maximum WSS, elastic / rigid: **{ratio:.3f}** (the seed: 13.9 / 18.6 = 0.747 at peak systole).", ""]
    lines += plots(runs, a.out)
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"report: {os.path.join(a.out, 'report.md')}")


if __name__ == "__main__":
    main()
