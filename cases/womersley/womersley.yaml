# Womersley flow in a straight rigid pipe (seed 3.2, REFERENCES.md): R = 2 mm, L = 12 mm, rho = 1000
# kg/m^3, nu = 4e-6 m^2/s (mu = 4 mPa s), the ICA waveform (20 modes, T = 0.951 s) scaled to
# Q_mean = 4 mL/s (mean velocity 0.318 m/s, Re 318, alpha_1 = 2.57), Womersley inflow, zero-traction
# outlet. The start-up cycle is replaced by the analytic field at the start time (initial: inflow
# extends the inlet profile along the axis: the exact solution of a straight pipe), so a short run
# reaches peak systole (t = 0.1085 s: 6 slabs of T/200 from 0.08 s); -fluid_start_time 0.9095
# -fluid_verify_start 0.92 runs to end diastole (t = 0.938 s). Ten slabs instead of six change the
# velocity errors by less than 0.05% of the peak and the WSS errors by less than 1%: the start from the
# analytic field leaves no start-up transient to wait for.
# Checks (summary.json, over the steps after verify_start and the nodes more than 2R from the ends):
# velocity_error_rel (L2 norm of the velocity error over that part of the pipe, over the square root of
# its volume and over the centreline velocity), wss_error_rel (max) and
# wss_error_rms_rel of the axial WSS (slab mean, against the analytic WSS at mid-slab),
# pressure_drop_error_rel (axial gradient of the slab-mean pressure, relative to the analytic gradient at
# mid-slab: 4.2% at peak systole, where the gradient is small, 12.5% near end diastole, where it passes
# through zero; the t_{n+1}^- level alone gave 18% and 430%: fluid/README.md, "dG(1) in time"). fluid/README.md has the figures and the
# study against h and dt (bench/fluid/womersley_study.py).
# The start time is the fluid's own key (fluid: start_time, where the analytic field is taken): in this
# rigid scene the fluid is the only clock; a coupled scene sets time: {start} for every component.
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 6 -setnumber nr 3 -setnumber nz 16 -format msh41 -o pipe-womersley.msh
# (tetrahedra, as in the test: layered, -setnumber hex 2 -setnumber n 8 -setnumber nr 4 -setnumber nz 16,
# 3553 nodes, with -fluid_wss_method flux: WSS 1.25% / 2.6% max at peak systole / end diastole;
# unstructured, -setnumber hex 0 -setnumber n 8, 3157 nodes: 12.0% / 20.5%, fluid/README.md).
# With the hexahedra here (2057 nodes): WSS 0.69% / 4.0% max.
scene: rigid
output: out/womersley
time:
  dt: 0.004755
  steps: 6
fluid:
  mesh: pipe-womersley.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: womersley
    flow: 4.0e-6
    waveform_file: ica-flow-fourier.txt
    modes: 20
  outlets: outlet
  initial: inflow
  start_time: 0.08
  verify: pipe
  verify_start: 0.1
  output_interval: 0
