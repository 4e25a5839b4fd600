# Two Windkessel outlets, each with its own R and C (the verification case of tests/fluid, "bifurcation"):
# a steady parabolic inflow Q = 4.0 mL/s (ramped in over 0.01 s from rest) into the Y of
# bifurcation.geo, outlet_1 R1 = 4e9 Pa s/m^3, C1 = 2e-12 m^3/Pa, outlet_2 R2 = 8e9, C2 = 8e-12, both
# from p = 0. The daughters' own resistance is 1.4e8 Pa s/m^3 (from the outlet pressures, which differ
# by 1.7%: Poiseuille's 8 mu Ld / (pi rd^4) = 3.0e7, the rest entrance losses, the daughters being all
# entrance length at Re 280), 1.75-3.5% of R_i, so the two outlets see nearly one pressure p: as two RC
# elements in parallel, (C1 + C2) dp/dt = Q - p (1/R1 + 1/R2), and each outlet takes
# Q_i = p / R_i + C_i dp/dt. Early on the more compliant outlet_2 takes more of the flow, later
# outlet_1 takes R2 / (R1 + R2) = 2/3 of it; R_eq (C1 + C2) = 0.027 s, 20 steps of 0.01 s reach
# the steady state to 0.1%.
# Mesh: gmsh -3 bifurcation.geo -setnumber lc 0.8e-3 -format msh41 -o bifurcation-coarse.msh
scene: rigid
output: out/bifurcation-two-outlets
time:
  dt: 0.01
  steps: 20
fluid:
  mesh: bifurcation-coarse.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: parabolic
    flow: 4.0e-6
    ramp_time: 0.01
  outlets: outlet_1,outlet_2
  outlet_1:
    model: rc
    resistance: 4.0e9
    capacitance: 2.0e-12
  outlet_2:
    model: rc
    resistance: 8.0e9
    capacitance: 8.0e-12
  initial: zero
  output_interval: 0
