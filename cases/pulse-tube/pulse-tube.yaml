# The pressure pulse in a straight compliant tube (Formaggia et al. 2001; REFERENCES.md): the standard
# 3D FSI test with strong added mass (rho_f / rho_s = 0.83). Tube along +z, L = 5 cm, inner radius
# R = 0.5 cm, wall h = 0.1 cm (meshes and groups: README.md). Wall: St.Venant-Kirchhoff, E = 3e5 Pa,
# nu = 0.3, rho_s = 1200 kg/m^3, both end rings clamped. Blood: rho = 1000 kg/m^3, mu = 0.003 Pa s.
# Inlet: traction -p n with p = 1333.2 Pa (10 mmHg) for t < 3 ms, then 0; outlet: zero traction.
# dt = 1e-4 s to 20 ms (200 steps). The fluid records the wall's mean radial displacement at
# z = 12.5, 25 and 37.5 mm (the mesh displacement it receives) and puts the pulse speed between the
# first and last station into summary.json: wave_speed_m_s from the times of their peaks,
# wave_speed_half_peak_m_s from the times they reach half of it (the front). Thin-wall Moens-Korteweg
# c = sqrt(E h / (2 rho R)) = 5.48 m/s; this wall (h/R = 0.2) has the long-wave speed 5.07 m/s, and
# the peak of the dispersed pulse is slower still: README.md, "Pulse speed". Newmark: the seed's
# 0.3225/0.6 (the solid's default; 0.25/0.5 changes the speed by 0.1 % and costs 15 % more iterations).
#   build/bin/fsirun cases/pulse-tube/pulse-tube.yaml && python3 tests/fsi/pulse_speed.py out/pulse-tube
scene: elastic
output: out/pulse-tube
time:
  dt: 1.0e-4
  steps: 200
launch:
  fluid: {ranks: 1}
  solid: {ranks: 1}
  meshmotion: {ranks: 1}
cpl:
  accel_type: iqnils
  accel_relaxation: 0.1
  rtol: 1.0e-4
  max_iterations: 60
fluid:
  mesh: hex-coarse-fluid.msh
  density: 1000
  viscosity: 0.003
  inlet:
    type: traction
    pressure: 1333.2
    pressure_duration: 3.0e-3
  outlets: outlet
  # the issue's zero-traction outlet, also where flow enters it: no backflow stabilisation (the
  # fluid's default 0.2 acts only there; on the ctest pair, dt 2e-4 s to 20 ms, 0 and 0.2 give the
  # same probe times, speeds and outlet arrival to 5 digits, the least outlet flow 0.3% apart)
  backflow_beta: 0
  output_interval: 0
  wall_probes: 0.0125,0.025,0.0375
solid:
  mesh: hex-coarse-solid.msh
  E: 3.0e5
  nu: 0.3
  rho: 1200
  fixed: fixed_inlet,fixed_outlet
  interface: interface
  # the wall's tangent factorised once (LU: 8,856 unknowns) and kept, Newton to 1e-6 relative: the
  # block iterations solve the same nearly linear step 7-8 times (as in cases/ica/elastic.yaml); with
  # full Newton to the default 1e-9 the wall took half of each step (16-17 s per step against 25-50)
  newton_tangent: frozen
  newton_rtol: 1.0e-6
meshmotion:
  output_interval: 0
