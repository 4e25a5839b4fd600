# The pressure-pulse tube of pulse-tube.yaml, short: the first 1 ms (10 steps of 1e-4 s, the pulse
# entering the tube) on the committed hex-coarse meshes. ctest (tests/fsi, fsi-pulse_tube) runs this
# file on a coarser pair made by gmsh at test time (16 around, 2 + 2 radial, 2.5 mm layers):
#   gmsh -setnumber hex 1 -setnumber n 4 -setnumber nrf 2 -setnumber nrw 2 -setnumber dz 2.5e-3 \
#        -setstring outdir DIR -setstring name x pulse-tube.geo -parse_and_exit
#   build/bin/fsirun cases/pulse-tube/pulse-tube-coarse.yaml -fluid_mesh DIR/x-fluid.msh -solid_mesh DIR/x-solid.msh
scene: elastic
output: out/pulse-tube-coarse
time:
  dt: 1.0e-4
  steps: 10
launch:
  fluid: {ranks: 1}
  solid: {ranks: 1}
  meshmotion: {ranks: 1}
cpl:
  accel_type: iqnils
  accel_relaxation: 0.1
  rtol: 1.0e-4
  max_iterations: 60
fluid:
  mesh: hex-coarse-fluid.msh
  density: 1000
  viscosity: 0.003
  inlet:
    type: traction
    pressure: 1333.2
    pressure_duration: 3.0e-3
  outlets: outlet
  # the issue's zero-traction outlet, also where flow enters it: no backflow stabilisation (the
  # fluid's default 0.2 acts only there; on the ctest pair, dt 2e-4 s to 20 ms, 0 and 0.2 give the
  # same probe times, speeds and outlet arrival to 5 digits, the least outlet flow 0.3% apart)
  backflow_beta: 0
  output_interval: 0
  wall_probes: 0.005,0.0125
solid:
  mesh: hex-coarse-solid.msh
  E: 3.0e5
  nu: 0.3
  rho: 1200
  fixed: fixed_inlet,fixed_outlet
  interface: interface
  # as in pulse-tube.yaml: the tangent factorised once and kept, Newton to 1e-6 relative (on the ctest
  # pair the 6 first steps take the same 49 block iterations and 24% less time than with full Newton)
  newton_tangent: frozen
  newton_rtol: 1.0e-6
meshmotion:
  output_interval: 0
