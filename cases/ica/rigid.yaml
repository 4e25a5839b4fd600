# The seed's example (Torii et al. 2006, section 3) on the siphon-like ICA of this folder (README.md),
# rigid wall: fsirun starts fsi-fluid alone. Blood: rho = 1000 kg/m^3, nu = 4.0e-6 m^2/s (mu = 4 mPa s).
# Inflow: Womersley profile (seed eq. 16) from the ICA waveform (../womersley/ica-flow-fourier.txt,
# T = 0.951 s, 20 modes) scaled to the mean flow Q_mean = 4.0 mL/s (mean velocity 0.318 m/s in the
# 4 mm lumen, Re 318, alpha_1 = 2.57), ramped in over the first 0.1 s from rest.
# Outlet: RC Windkessel (seed eq. 18). R = 3.4e9 Pa s/m^3 gives the mean pressure Q_mean R = 102 mmHg;
# C = 2.0e-10 m^3/Pa is chosen from the periodic RC response to the 20 harmonics of the waveform,
# p_k = Q_k R / (1 + i k w R C): it swings from 85.1 to 114.8 mmHg (R C = 0.68 s), 5 mmHg inside each
# limit of 80-120 mmHg because the discrete inflow lies up to 3% under the waveform in early systole
# (C = 1.5e-10 swings 80.3-119.5 in the model and gave 79.2 mmHg at the cycle's start in the run);
# the periodic state is 11525 Pa at t = 0, the initial pressure. Steps of 0.01 s (the benchmark's step).
#   build/bin/fsirun cases/ica/rigid.yaml                       # 10 steps
#   build/bin/fsirun cases/ica/rigid.yaml -time_steps 190       # two cycles (0.951 s = 95 steps)
scene: rigid
output: out/ica-rigid
time:
  dt: 0.01
  steps: 10
fluid:
  mesh: hex-coarse-fluid.msh
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: womersley
    flow: 4.0e-6
    waveform_file: ../womersley/ica-flow-fourier.txt
    modes: 20
    ramp_time: 0.1
  outlets: outlet
  outlet:
    model: rc
    resistance: 3.4e9
    capacitance: 2.0e-10
    initial_pressure: 11525
  initial: zero
  # Newton to 1e-5 relative or 3e-8 absolute (newtons: the norm of the slab's residual). In this case's
  # runs the absolute test is the one that ends a solve: from the extrapolated guess a slab starts at
  # 3e-8 to 8e-7, and from rest the first steps' residuals are small, which GMRES/ILU cannot reduce by
  # 1e-5 more (breakdown near round-off). 3e-8 instead of 1e-9 spares the third Newton step that a
  # slab's first solve took in systole (seed size: 7.6e-7 -> 1.9e-7 -> 1.6e-8 -> 1.8e-10, Newton's
  # quadratic convergence from a guess far from its answer). The seed-size elastic cycle, ends only
  # (bench/ica/README.md, back to back): 2.29 instead of 2.44 Newton steps per step, fluid busy 6.49
  # instead of 7.57 s per step, the same block iterations (2.21 / 2.20); the cycle's max WSS 5e-5 and
  # max displacement 8e-4 apart, at any step within 1.2e-3 and 8e-4 of their peaks (the block
  # iterations' rtol 1e-3 gives 4.2e-4 and 8.9e-4). The coarse cycle: 2.26 instead of 2.52, the max
  # WSS 3e-4 and the max displacement 6e-4 apart
  snes_rtol: 1.0e-5
  # Exact Newton Jacobian (freeze_tau: false, the default). The former workaround freeze_tau: true is
  # no longer needed: the stall it avoided came from h_RGN's direction r = grad|u|/|grad|u||, which made
  # the residual non-smooth on the curved vessel; r now comes from the previous slab (fluid/stkernel.h),
  # and Newton with an exact LU solve goes 9.5e-5 -> 7.9e-11 -> 9.2e-16 in the first slab from rest.
  snes_atol: 3.0e-8
  # GMRES to 1e-4 of each Newton step's initial residual (the fluid's default 1e-6 is for its
  # verification cases). One Newton step from the extrapolated guess leaves ~1e-2 of its initial
  # residual (3.5e-8 -> 2.8e-10 on the coarse mesh), so the last two digits of 1e-6 bought nothing, and
  # a block iteration's later solve still resolves the interface's change to 1e-4 of itself. Coarse
  # mesh, 30 rigid steps from rest: 924 instead of 1368 GMRES iterations, 66 instead of 63 Newton
  # steps, 87 instead of 102 s, max WSS the same to 5e-7; 8 elastic steps after them: the same
  # coupling iterations (3.12), 17.0 instead of 24.8 GMRES iterations per Newton step, 4.1 instead of
  # 5.0 s per step. At 1e-3 the block iterations rose to 3.5 per step.
  ksp_rtol: 1.0e-4
  # a slab's first Newton step may take the Jacobian of the slab before, as in elastic.yaml (see there)
  slab_jacobian_keep: true
  output_interval: 5
