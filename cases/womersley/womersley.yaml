# Womersley flow in a straight rigid pipe (seed 3.2, REFERENCES.md): R = 2 mm, L = 12 mm, rho = 1000
# kg/m^3, nu = 4e-6 m^2/s (mu = 4 mPa s), the ICA waveform (20 modes, T = 0.951 s) scaled to
# Q_mean = 4 mL/s (mean velocity 0.318 m/s, Re 318, alpha_1 = 2.57), Womersley inflow, zero-traction
# outlet. The start-up cycle is replaced by the analytic field at the start time (initial: inflow
# extends the inlet profile along the axis: the exact solution of a straight pipe), so a short run
# reaches peak systole (t = 0.1085 s); -fluid_start_time 0.89 runs to end diastole (t ~ 0.94 s).
# Checks (summary.json, over the steps after verify_start and the nodes more than 2R from the ends):
# velocity_error_rel (RMS nodal velocity error over the centreline velocity), wss_error_rel (max) and
# wss_error_rms_rel of the axial WSS, pressure_drop_error_rel (axial pressure gradient).
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 6 -setnumber nr 3 -setnumber nz 16 -format msh41 -o pipe-womersley.msh
scene: rigid
output: out/womersley
time:
  dt: 0.004755
  steps: 10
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
  start_time: 0.06
  verify: pipe
  verify_start: 0.1
  output_interval: 0
