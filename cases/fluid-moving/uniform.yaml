# Moving mesh, geometric conservation: a uniform flow U = 0.1 m/s along the axis of the pipe of
# cases/poiseuille (R = 2 mm, L = 12 mm) on a mesh whose interior nodes move arbitrarily. Every
# velocity boundary carries u = U: the inlet a plug of Q / (pi R^2) with Q = U pi R^2 (no flux
# scaling, so the nodal value is U itself), the wall the sliding velocity wall_velocity = U (the
# fixed wall's mesh velocity is 0); the outlet is zero-traction; the initial field is U everywhere.
# motion: interior moves every node off the boundary by A sin(2 pi t / T + 1.7 k) sin(phase(x)) in
# each direction k (the phase varies from node to node like noise, fluidsolver.c), A = 40 um (a tenth
# of the smallest element edge, 0.39 mm), T = 0.02 s: 5 steps of 5 ms move the nodes back and forth
# by up to 2 A sqrt(3) per slab. The space-time form integrates the moving slab exactly for a constant
# field, so u stays U and p stays 0 up to round-off: summary.json carries uniform_flow_deviation_rel
# (max over nodes, steps and both time levels of |u - U| / |U|; the test wants < 1e-10) and
# uniform_flow_pressure_deviation_rel ((max p - min p) / (rho U^2)), and max_mesh_displacement_m.
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 4 -setnumber nr 2 -setnumber nz 12 -format msh41 -o pipe-coarse.msh
scene: rigid
output: out/fluid-moving-uniform
time:
  dt: 0.005
  steps: 5
fluid:
  mesh: pipe-coarse.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: plug
    flow: 1.2566370614359172e-6
    radius: 2.0e-3
    scale_flux: false
  wall_velocity: 0,0,0.1
  outlets: outlet
  initial: inflow
  motion: interior
  motion_amplitude: 4.0e-5
  motion_period: 0.02
  verify: uniform
  output_interval: 0
