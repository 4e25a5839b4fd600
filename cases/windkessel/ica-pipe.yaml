# Windkessel outlet with the ICA waveform: the RC outlet of cases/ica/rigid.yaml on a short straight
# pipe (that of cases/poiseuille, R = 2 mm, L = 12 mm, coarse hexahedra), so that a whole cardiac
# cycle runs in about a minute. Inflow: Womersley profile (seed eq. 16) from the ICA waveform
# (../womersley/ica-flow-fourier.txt, T = 0.951 s, 20 modes) scaled to Q_mean = 4.0 mL/s, as in
# cases/ica. The outlet pressure must stay within 80 to 120 mmHg.
# How R and C were chosen (the same values as cases/ica/rigid.yaml):
# - R = 3.4e9 Pa s/m^3: the mean pressure is Q_mean R = 13600 Pa = 102.0 mmHg, mid-range;
# - C = 2.0e-10 m^3/Pa: the RC model's periodic response to the waveform's 20 harmonics q_k,
#   p(t) = Q_mean R + sum_k Re(Q_mean q_k R / (1 + i k w R C) e^{i k w t}), w = 2 pi / T, swings from
#   85.1 to 114.8 mmHg (R C = 0.68 s), 5 mmHg inside each limit because the discrete inflow lies up
#   to 3% under the waveform in early systole (C = 1.5e-10, the value until be1f697, swings 80.3 to
#   119.5 mmHg and left no margin); a smaller C lets the pressure follow the flow's own swing (0.40
#   to 2.19 Q_mean: 41 to 223 mmHg), a larger one flattens it further.
# The pipe adds about 30 Pa (0.2 mmHg) of Poiseuille drop and little inertia, so the outlet pressure
# is that of the RC model driven by the inflow.
# Start-up: the run starts in the periodic state, with the fluid at the analytic Womersley field
# (initial: inflow) and the Windkessel at its periodic pressure at t = 0, 11525 Pa (86.4 mmHg; the
# same formula), so "after start-up" is from the first step on; the test checks from t = 0.2 s.
# Steps: T / 40 = 23.775 ms, 40 steps = one cycle; trapezoidal Windkessel (R C >> dt).
# Mesh: gmsh -3 ../poiseuille/pipe.geo -setnumber hex 1 -setnumber n 4 -setnumber nr 2 -setnumber nz 12 -format msh41 -o pipe-coarse.msh
scene: rigid
output: out/windkessel-ica
time:
  dt: 0.023775
  steps: 40
fluid:
  mesh: pipe-coarse.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: womersley
    flow: 4.0e-6
    waveform_file: ../womersley/ica-flow-fourier.txt
    modes: 20
  outlets: outlet
  outlet:
    model: rc
    resistance: 3.4e9
    capacitance: 2.0e-10
    initial_pressure: 11525
  initial: inflow
  output_interval: 0
