# Prescribed wall motion on a straight pipe (R = 2 mm, L = 20 mm): the wall expands by 20% of R and
# the axis bends so that the mid-section moves by 20% of the diameter, both with the sine profile
# (peak at t = 0.25 s). First make the mesh beside this file (cases/make-meshes runs this line):
# Mesh: gmsh -3 -format msh41 pipe.geo -o pipe.msh
# then: build/bin/fsirun cases/meshmotion-pipe/pipe.yaml
# The fluid role here is mm-fluid-standin (tests/meshmotion), which receives the mesh displacement over
# the mesh link and prints the moved volume; fluid-radial.yaml beside this file runs the real
# fsi-fluid on a moving pipe.
scene: prescribed
output: out/meshmotion-pipe
time:
  dt: 0.025
  steps: 10
launch:
  fluid: {exe: mm-fluid-standin, ranks: 1}
  meshmotion: {ranks: 1}
fluid:
  mesh: pipe.msh
meshmotion:
  chi: 1
  slip: inlet,outlet
  motion_type: sine
  motion_period: 1
  motion_radial: 0.4e-3
  motion_bend: 0.8e-3
  ksp_rtol: 1.0e-10
