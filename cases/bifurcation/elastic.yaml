# The branching artery of rigid.yaml with an elastic wall: fsirun starts fsi-coupler, fsi-fluid,
# fsi-solid and fsi-meshmotion. The same fluid, inflow and two RC outlets as rigid.yaml; the wall as in
# cases/ica/elastic.yaml (Total-Lagrangian St.Venant-Kirchhoff, E = 1.0 MPa, Poisson 0.49, rho = 1000
# kg/m^3, Newmark 0.3225/0.6, the first load as a prestress) with the tissue support of the ICA
# study's --wall tissue (1e7 Pa/m on the outer surface; the ICA's own wall is held at its ends only), 0.3 mm thick (two layers), its three end rings fixed (stl2meshes' fixed_inlet and
# fixed_outlet, the latter both daughters' rings). The mesh motion moves the fluid's mesh with the
# wall; the inlet's and each outlet's nodes slide in their own planes (slip: the default, inlet and
# outlet, would take the two daughters' ends as one group, which is not planar).
#   build/bin/fsirun cases/bifurcation/elastic.yaml                  # 3 coupled steps
#   build/bin/fsirun cases/bifurcation/elastic.yaml -time_steps 95   # a cycle
scene: elastic
output: out/bifurcation-elastic
cpl:
  accel_type: iqnils
  accel_relaxation: 0.1
  # 1e-4, not the ICA's 1e-3: that one is measured against 1e-6 on the ICA's cycle only
  # (bench/ica/tolerance.py); this file is newcase's template for arteries nobody has measured yet
  rtol: 1.0e-4
  first_iteration: residual
  max_iterations: 60
time:
  dt: 0.01
  steps: 3
fluid:
  mesh: lumen-fluid.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: womersley
    flow: 4.0e-6
    waveform_file: ../womersley/ica-flow-fourier.txt
    modes: 20
    ramp_time: 0.1
  outlets: outlet_1,outlet_2
  outlet_1:
    model: rc
    resistance: 5.1e9
    capacitance: 1.3333e-10
    initial_pressure: 11525
  outlet_2:
    model: rc
    resistance: 10.2e9
    capacitance: 0.6667e-10
    initial_pressure: 11525
  initial: zero
  # the solver settings of cases/ica/elastic.yaml (see there for what each buys; Newton's absolute
  # tolerance as it was there before 2026-12-24: 3e-8 is measured on the ICA's meshes only)
  snes_rtol: 1.0e-5
  snes_linesearch_type: basic
  snes_atol: 1.0e-9
  ksp_rtol: 1.0e-4
  slab_jacobian_keep: true
  output_interval: 5
solid:
  mesh: lumen-solid.msh
  E: 1.0e6
  nu: 0.49
  rho: 1000
  newmark_beta: 0.3225
  newmark_gamma: 0.6
  fixed: fixed_inlet,fixed_outlet
  interface: interface
  interface_prestress: true
  support_group: outer
  support_stiffness: 1.0e7
  newton_rtol: 1.0e-6
  lu_max_size: 100000000
  newton_tangent: frozen
meshmotion:
  chi: 1
  ksp_rtol: 1.0e-6
  matrix_lag: 10
  slip: inlet,outlet_1,outlet_2
  output_interval: 5
