# fsi-solid in an elastic scene with a stand-in fluid (tests/solid/standin_fluid.c): the bar of
# cases/bar-vibration, clamped, static and linear, loaded on its free end by nodal forces
# f = (0.01 N, 0, 0) - k d from the "fluid". Coupled equilibrium, the same on each end
# node u = 0.01 / (E A/(4 L) + k) = 0.01 / (250 + k) m; with k = 250 N/m, u = 2e-5 m.
# The test gives both meshes: -fluid_mesh and -solid_mesh cases/bar-vibration/bar.msh.
scene: elastic
output: out/coupled-bar
time:
  dt: 1.0
  steps: 2
launch:
  fluid: {exe: standin-fluid, ranks: 1}
  meshmotion: {exe: none}
cpl:
  accel_type: iqnils
  accel_relaxation: 0.5
  rtol: 1.0e-10
fluid:
  group: free
  force: 0.01,0,0
  stiffness: 250
solid:
  E: 1.0e6
  nu: 0.0
  model: linear
  static: true
  fixed: clamped
  interface: free
