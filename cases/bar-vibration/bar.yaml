# Clamped-free bar in axial free vibration (issue 4, test 2): L = 0.1 m, E = 1 MPa, rho = 1000 kg/m^3,
# nu = 0 (so the 3D bar is exactly the 1D one): first frequency c/(4L) = 79.057 Hz, c = sqrt(E/rho).
# Released from the first mode shape u_x = A sin(pi x / (2L)); 40 steps per period, 10 periods, the
# seed's Newmark (beta 0.3225, gamma 0.6). For energy conservation run it with
# -solid_newmark_beta 0.25 -solid_newmark_gamma 0.5 (and more steps: -time_steps 4000).
# summary.json: frequency_hz, frequency_error_rel, energy_drift_rel, energy_ratio_per_period.
scene: solid
output: out/bar-vibration
time:
  dt: 3.16227766e-4
  steps: 400
solid:
  mesh: bar.msh
  E: 1.0e6
  nu: 0.0
  rho: 1000
  fixed: clamped
  initial_displacement_sine: 1.0e-5,0.1,0
  verify: bar
  output_every: 10
