# The Womersley case (womersley.yaml) with its inflow given as a measured curve would come: 48 samples
# of one cycle, in mL/s (ica-flow-samples.csv, with '# Period' and '# flow unit' comments). The fluid
# fits 20 Fourier modes to them by least squares; their mean is Q_mean (no flow key: with one, the
# samples give the shape only). These samples are of the 20-mode ICA series, so the fit is exact and
# the run equals womersley.yaml's (ctest fluid-womersley). For your own curve leave out `modes` (the
# most the samples determine) or give fewer to smooth a noisy one; the set-up line says how far the
# series is from the samples. fluid/README.md, "Inflow from samples".
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 6 -setnumber nr 3 -setnumber nz 16 -format msh41 -o pipe-womersley.msh
scene: rigid
output: out/womersley-samples
time:
  dt: 0.004755
  steps: 6
fluid:
  mesh: pipe-womersley.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: womersley
    samples_file: ica-flow-samples.csv
    modes: 20
  outlets: outlet
  initial: inflow
  start_time: 0.08
  verify: pipe
  verify_start: 0.1
  output_interval: 0
