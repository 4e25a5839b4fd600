# Steady Poiseuille flow in a straight rigid pipe: R = 2 mm, L = 12 mm, blood (rho = 1000 kg/m^3,
# mu = 4 mPa s, nu = 4e-6 m^2/s), parabolic inflow with mean velocity 0.1 m/s (Q = 1.2566e-6 m^3/s,
# Re = 100), zero-traction outlet, from rest; three slabs of 0.4 s (R^2/nu = 1 s) reach the steady state.
# Checks in summary.json, over the nodes more than 2R from the ends (REFERENCES.md, Poiseuille):
#   wss_error_rel            max relative error of the axial WSS against 4 mu Q/(pi R^3) = 0.80 Pa
#   pressure_drop_error_rel  least-squares slope of p along the axis against -8 mu Q/(pi R^4) = -800 Pa/m
#   velocity_error_rel       L2 norm of the velocity error there over sqrt(volume), over the centreline velocity
# The mesh (hexahedra, 5945 nodes) comes from pipe.geo (cases/make-meshes runs this line):
# Mesh: gmsh -3 pipe.geo -setnumber hex 1 -setnumber n 6 -setnumber nr 4 -setnumber nz 40 -format msh41 -o pipe-hex.msh
# (tetrahedra: -setnumber hex 0 -setnumber n 6, 1498 nodes: WSS 6.4% max, 2.6% RMS, fluid/README.md;
# layered tetrahedra on the nodes of the hexahedra, -setnumber hex 2 and the same n, nr, nz: WSS 0.69%
# max with the recovered gradient (the default on tetrahedra), 1.99% with -fluid_wss_method flux,
# pressure drop 1.38%; hexahedra 0.68%, tetrahedra 0.45%: the slab-mean pressure).
# Use Gmsh format 4.1: PETSc 3.18 reads the physical groups of some
# 2.2 files wrongly (faces of one group also land in others).
scene: rigid
output: out/poiseuille
time:
  dt: 0.4
  steps: 3
fluid:
  mesh: pipe-hex.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: parabolic
    flow: 1.2566370614359172e-6
  outlets: outlet
  initial: zero
  verify: pipe
  verify_start: 1.0
  output_interval: 0
