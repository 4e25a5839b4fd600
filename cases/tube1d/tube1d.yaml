# The quasi-1D elastic tube (Degroote et al. 2008; the preCICE elastic-tube-1d tutorial): the proof of
# the coupler across processes. Components in tests/tube1d/; see README.md beside this file.
scene: elastic
output: out/tube1d
time:
  dt: 0.01
  steps: 100
launch:
  fluid: {exe: tube1d-fluid, ranks: 1}
  solid: {exe: tube1d-solid, ranks: 1}   # or tube1d-solid-newton: the same law, another executable
  meshmotion: {exe: none}
cpl:
  # the tutorial's preCICE set-up: IQN-ILS with initial relaxation 0.01, 50 columns, 8 reused time
  # windows, QR filter 1e-3 (those three are the coupler's defaults, left out so that
  # -cpl_accel_type aitken or constant runs this file too), relative convergence 1e-5 on both fields
  accel_type: iqnils
  accel_relaxation: 0.01
  rtol: 1.0e-5
  max_iterations: 100
fluid:
  cells: 100                # N: the interface nodes are the cell centres, z = (i + 1/2) L/N
  length: 10                # L
  density: 1                # rho
  u0: 10                    # inlet velocity u0 + A sin(2 pi f t), and the initial velocity
  u_amplitude: 3            # A
  frequency: 5              # f: sin(10 pi t)
  stabilization: 0          # pressure stabilisation alpha; the tutorial runs 0 (Degroote: a0/(u0 + dz/dt) = 0.05)
solid:
  E: 10000                  # c^2 = E / (2 r0)
  a0: 1                     # tube law a = a0 ((p0 - 2c^2) / (p - 2c^2))^2
  p0: 0
  r0: 0.56418958354775628   # 1/sqrt(pi)
