# The prescribed-wall-motion scene with the real fluid (issue 5, test 2; the fluid issue's test 3):
# fsirun starts fsi-fluid and fsi-meshmotion only. The wall of the pipe of cases/poiseuille (R = 2 mm,
# L = 12 mm) expands radially by a(t) = A sin(2 pi t / T) (A = 0.1 mm, T = 0.1 s), moved by
# fsi-meshmotion (inlet and outlet planes slide in their planes); the fluid gets the moved mesh over
# the mesh link. No inflow (inlet velocity 0), zero-traction outlet: the outlet flow must be what the
# volume change demands, Q_out = -dV/dt, with V = f pi (R + a)^2 L on the 16-sided section
# (f = (16 / 2 pi) sin(2 pi / 16)). ctest meshmotion-fluid checks it within 1% (measured 0.12-0.76%).
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 4 -setnumber nr 2 -setnumber nz 12 -format msh41 -o pipe-coarse.msh
scene: prescribed
output: out/meshmotion-fluid-radial
time:
  dt: 0.005
  steps: 5
fluid:
  mesh: pipe-coarse.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: parabolic
    flow: 0
  outlets: outlet
  initial: zero
  output_interval: 0
  snes_atol: 1.0e-10     # the slab residual of a flow at rest stalls near 1e-12 (newtons)
meshmotion:
  chi: 1
  slip: inlet,outlet
  motion_type: sine
  motion_period: 0.1
  motion_radial: 1.0e-4
  ksp_rtol: 1.0e-12
