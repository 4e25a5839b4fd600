# The toy scene of the spine tests: two components with a closed-form coupled answer
# (tests/spine/toy.c). Plain Gauss-Seidel diverges on it (coupling factor c s = -2).
scene: elastic
output: out/toy
time:
  dt: 0.1
  steps: 10
launch:
  fluid: {exe: toy-fluid, ranks: 1}
  solid: {exe: toy-solid, ranks: 1}
  meshmotion: {exe: none}
cpl:
  accel_type: iqnils
  accel_relaxation: 0.1
  rtol: 1.0e-10
fluid:
  nodes: 10
  coef: -4
solid:
  coef: 0.5
