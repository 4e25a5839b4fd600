# A case on the STL sample's meshes (README.md), elastic wall: fsirun starts fsi-coupler, fsi-fluid,
# fsi-solid and fsi-meshmotion. Fluid as in rigid.yaml; wall as in cases/ica/elastic.yaml (the seed's
# E = 1.0 MPa, Poisson 0.49, rho = 1000 kg/m^3, Newmark 0.3225/0.6, both end rings fixed), carrying its
# first load as a prestress (the segmented lumen is the loaded wall) and held by the surrounding
# tissue (traction -k u on the outer surface, k = 1e7 Pa/m: cases/ica/elastic.yaml says why).
#   build/bin/fsirun cases/stl-artery/elastic.yaml                   # 3 steps
#   build/bin/fsirun cases/stl-artery/elastic.yaml -time_steps 95    # a cycle
scene: elastic
output: out/stl-artery-elastic
cpl:
  accel_type: iqnils
  accel_relaxation: 0.1
  rtol: 1.0e-4
  max_iterations: 60
time:
  dt: 0.01
  steps: 3
fluid:
  mesh: coarse-fluid.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: womersley
    flow: 4.0e-6
    waveform_file: ../womersley/ica-flow-fourier.txt
    modes: 20
    ramp_time: 0.1
  outlets: outlet
  outlet:
    model: rc
    resistance: 3.4e9
    capacitance: 2.0e-10
    initial_pressure: 11525
  initial: zero
  snes_rtol: 1.0e-5
  snes_linesearch_type: basic
  snes_atol: 1.0e-9
  output_interval: 5
solid:
  mesh: coarse-solid.msh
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
meshmotion:
  chi: 1
  output_interval: 5
