# Windkessel outlet, steady limit: a steady parabolic inflow Q = 1.2566e-6 m^3/s into the pipe of
# cases/poiseuille (R = 2 mm, L = 12 mm) with an RC outlet (seed equation 18). The outlet pressure must
# tend to p_d + Q R (RC) and, with -fluid_outlet_model rcr, to p_d + Q (R_p + R_d).
# R = 3.3e9 Pa s/m^3 gives 4.2 kPa at this flow (about 100 mmHg at the ICA's mean flow of 4 mL/s);
# C = 1e-12 m^3/Pa makes R C = 3.3 ms, so that 10 steps of 10 ms reach the steady state; backward Euler
# because dt >> R C (the trapezoidal rule is not L-stable, windkessel.h).
# The outlet traction -p n is integrated with the slab: p^{n+1} depends on the outlet flux through
# the Windkessel step, and the Newton Jacobian carries that rank-one term.
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 4 -setnumber nr 2 -setnumber nz 12 -format msh41 -o pipe-coarse.msh
scene: rigid
output: out/windkessel
time:
  dt: 0.01
  steps: 10
fluid:
  mesh: pipe-coarse.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: parabolic
    flow: 1.2566370614359172e-6
  outlets: outlet
  outlet:
    model: rc
    resistance: 3.3e9
    capacitance: 1.0e-12
    scheme: backward_euler
  initial: inflow
  output_interval: 0
