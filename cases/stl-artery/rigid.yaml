# A case on the STL sample's meshes (README.md: lumen.stl -> coarse-fluid.msh, coarse-solid.msh by
# tools/geometry/stl2meshes), rigid wall: fsirun starts fsi-fluid alone. The physics is that of
# cases/ica (the seed's example): blood rho = 1000 kg/m^3, mu = 4 mPa s; Womersley inflow from the ICA
# waveform (20 modes, mean flow 4.0 mL/s, ramped in over 0.1 s from rest); RC Windkessel outlet,
# R = 3.4e9 Pa s/m^3 and C = 2.0e-10 m^3/Pa (periodic 85-115 mmHg: cases/ica/rigid.yaml says how they
# were chosen), started in its periodic state. Your own artery: replace the mesh by yours (made the
# same way from your STL), and the flow, R and C by your patient's.
#   build/bin/fsirun cases/stl-artery/rigid.yaml                     # 10 steps
#   build/bin/fsirun cases/stl-artery/rigid.yaml -time_steps 95      # a cycle
scene: rigid
output: out/stl-artery-rigid
time:
  dt: 0.01
  steps: 10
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
  snes_atol: 1.0e-9
  output_interval: 5
