# Moving mesh, prescribed: the pipe of cases/poiseuille (R = 2 mm, L = 12 mm) with no inflow
# (inlet velocity 0), its wall moving radially by A sin(2 pi t / T) sin(pi z / L) (A = 0.1 mm,
# T = 0.1 s; every node scales radially with its r / R, the inlet and outlet planes stay planar).
# The outlet flow must be what the volume change demands, Q_out = -dV/dt; on the 16-sided polygonal
# section of the mesh V_h = f V with f = (16 / 2 pi) sin(2 pi / 16) (the test compares within 1%).
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 4 -setnumber nr 2 -setnumber nz 12 -format msh41 -o pipe-coarse.msh
scene: rigid
output: out/fluid-moving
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
  motion: radial
  motion_amplitude: 1.0e-4
  motion_period: 0.1
  output_interval: 0
