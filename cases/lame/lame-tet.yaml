# Lame thick-walled cylinder (issue 4, test 1): a quarter of the ring, plane strain (axial
# displacement held), internal pressure 133.32 Pa (1 mmHg). Analytic (REFERENCES.md):
# u_r(a) = (1+nu)/E p a^2/(b^2-a^2) ((1-2nu) a + b^2/a) = 1.118e-6 m. The mesh (4 tetrahedra (stabilised P1/P1 mixed form) through
# the wall) comes from lame.geo: gmsh -3 -setnumber hex 0 -setnumber nr 4 -format msh41 lame.geo.
# summary.json: ur_inner_m, ur_exact_m, displacement_error_rel (mean u_r on the inner surface),
# displacement_error_rel_max (worst node), max_displacement_m.
scene: solid
output: out/lame-tet
time:
  dt: 1.0
  steps: 1
solid:
  mesh: lame-tet.msh
  E: 1.0e6
  nu: 0.49
  static: true
  fixed_x: xsym
  fixed_y: ysym
  fixed_z: bottom,top
  pressure: 133.32
  pressure_group: inner
  verify: lame
  lame_radii: 2.0e-3,2.5e-3
