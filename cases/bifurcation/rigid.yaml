# A branching artery with a rigid wall (fsirun starts the fluid alone): the sample lumen.stl (the Y of
# bifurcation.geo, a 4 mm parent into two 3 mm daughters at +-30 degrees, its branch region rounded;
# README.md) through tools/geometry/stl2meshes, the same meshes as elastic.yaml; blood and inflow as in cases/ica (rho = 1000
# kg/m^3, mu = 4 mPa s; the ICA waveform's Womersley profile at Q_mean = 4.0 mL/s, ramped in over
# 0.1 s), and one RC Windkessel per daughter (README.md): outlet_1 R = 5.1e9, outlet_2 R = 10.2e9
# Pa s/m^3 (in parallel the ICA's 3.4e9: the same 102 mmHg mean pressure, two thirds of the flow
# through outlet_1); C in inverse proportion (1.333e-10 and 0.667e-10 m^3/Pa, together the ICA's
# 2.0e-10), so both have the ICA's R C = 0.68 s and start in its periodic state, 11525 Pa.
#   build/bin/fsirun cases/bifurcation/rigid.yaml                  # 10 steps
#   build/bin/fsirun cases/bifurcation/rigid.yaml -time_steps 95   # a cycle
scene: rigid
output: out/bifurcation-rigid
time:
  dt: 0.01
  steps: 10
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
  # the solver settings of cases/ica/rigid.yaml (see there), Newton's absolute tolerance as it was
  # there before 2026-12-24 (3e-8 is measured on the ICA's meshes only)
  snes_rtol: 1.0e-5
  snes_atol: 1.0e-9
  ksp_rtol: 1.0e-4
  slab_jacobian_keep: true
  output_interval: 5
