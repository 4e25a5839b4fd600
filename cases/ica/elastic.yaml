# The seed's example (Torii et al. 2006, section 3) on the siphon-like ICA of this folder (README.md),
# elastic wall: fsirun starts fsi-coupler, fsi-fluid, fsi-solid and fsi-meshmotion. Wall (seed 2.2,
# 3.3): Total-Lagrangian St.Venant-Kirchhoff, E = 1.0 MPa, Poisson 0.49, rho = 1000 kg/m^3, Newmark
# beta = 0.3225, gamma = 0.6, both end rings fixed and nothing else (the seed's), the prestress below; mesh
# motion chi = 1 (seed 2.3). Alone this file starts from rest (Windkessel initial_pressure 0: the
# pressure builds up over R C = 0.68 s); cases/ica/study starts it, as the seed does, from the rigid
# wall's developed flow (-fluid_initial file). Blood: rho = 1000 kg/m^3, nu = 4.0e-6 m^2/s (mu = 4 mPa s).
# Inflow: Womersley profile (seed eq. 16) from the ICA waveform (../womersley/ica-flow-fourier.txt,
# T = 0.951 s, 20 modes) scaled to the mean flow Q_mean = 4.0 mL/s (mean velocity 0.318 m/s in the
# 4 mm lumen, Re 318, alpha_1 = 2.57), ramped in over the first 0.1 s from rest.
# Outlet: RC Windkessel (seed eq. 18). R = 3.4e9 Pa s/m^3 gives the mean pressure Q_mean R = 102 mmHg;
# C = 2.0e-10 m^3/Pa is chosen from the periodic RC response to the 20 harmonics of the waveform,
# p_k = Q_k R / (1 + i k w R C): it swings from 85.1 to 114.8 mmHg (R C = 0.68 s), 5 mmHg inside each
# limit of 80-120 mmHg because the discrete inflow lies up to 3% under the waveform in early systole
# (C = 1.5e-10 swings 80.3-119.5 in the model and gave 79.2 mmHg at the cycle's start in the run);
# the periodic state is 11525 Pa at t = 0, the initial pressure. Steps of 0.01 s (the benchmark's step).
#   build/bin/fsirun cases/ica/elastic.yaml                     # 3 steps
#   build/bin/fsirun cases/ica/elastic.yaml -time_steps 95      # a cycle
scene: elastic
output: out/ica-elastic
launch:
  fluid: {ranks: 1}
  solid: {ranks: 1}
  meshmotion: {ranks: 1}
cpl:
  accel_type: iqnils
  accel_relaxation: 0.1
  # Block iterations to 1e-3 relative change of the interface displacement and force (47 nm at the
  # tissue-supported wall's largest displacement, 0.15 um at the wall held at its ends). The figures
  # below, as most in this file, were measured with the tissue support, the case file's wall until
  # 2026-12-24. What the tolerance costs and buys, the coarse mesh's elastic cycle
  # (95 steps) of cases/ica/study against rtol 1e-6 (bench/ica/tolerance.py):
  #   rtol 1e-6: 3.36 block iterations per step, the reference
  #   rtol 1e-4: 2.39 per step; max WSS and max displacement within 1.2e-4 and 6.6e-5 of their peaks
  #   rtol 1e-3: 2.17 per step; within 1.5e-4 and 3.3e-4; max WSS over the cycle 3e-5 off
  # far below the discretisation's own error (the max WSS doubles from the coarse to the demo mesh)
  rtol: 1.0e-3
  # A step ends at its first block iteration when the wall confirms the predicted displacement to
  # rtol (|x~ - x| / |x~|, the interface's residual); the force's change is counted from the second
  # iteration on, since at the first it is the step's change of load (README.md, coupler options).
  # The same coarse cycle: 1.79 block iterations per step instead of 2.17 (one iteration in 28 of the
  # 95 steps: the first, where the prestressed wall stands still, and 27 in diastole), max WSS and max displacement within 4.2e-4 and 8.9e-4 of their peaks
  # (1.5e-4 and 3.3e-4 with `all`), the cycle's max WSS and max displacement 7e-5 and 8e-5 off; the
  # elastic run 219 instead of 242 s
  first_iteration: residual
  max_iterations: 60
time:
  dt: 0.01
  steps: 3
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
    initial_pressure: 0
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
  snes_linesearch_type: basic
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
  # A slab's first Newton step takes the Jacobian (and preconditioner) of the slab before when that
  # one assembled it and took one Newton step (none fell short in the 4 slabs before): a chord step
  # in the smooth parts of the cycle (fluid/README.md). Coarse elastic cycle: 29 of 95 slabs kept,
  # 2.16 instead of 2.10 Newton steps per step, the same block iterations (1.80 and 1.79), fluid CPU
  # 17% less against the wall's (the machine's yardstick), max WSS and displacement the same to 5e-5
  slab_jacobian_keep: true
  output_interval: 5
solid:
  mesh: hex-coarse-solid.msh
  E: 1.0e6
  nu: 0.49
  rho: 1000
  newmark_beta: 0.3225
  newmark_gamma: 0.6
  fixed: fixed_inlet,fixed_outlet
  interface: interface
  # The wall of the mesh is the wall under the developed flow's pressure: it carries the first load it
  # gets as a prestress and moves with the change of load since then (the pulse pressure). Without it,
  # starting the elastic wall under ~80 mmHg is a step load of the whole pressure: 0.3 mm in the first
  # step, then the block iterations fail (cases/ica/README.md). The prestress is a stress field, the
  # wall's tension under that load, with its geometric stiffness (solid/README.md,
  # interface_prestress_stiffness): as a constant nodal force only (the model before 2a481d7) the wall
  # held at its ends turned an element inside out in the fourth step (demo mesh).
  interface_prestress: true
  # Held at its two fixed end rings only, as the seed's wall (issue 6: "both wall ends fixed"): the
  # vessel swings as a beam, its axis moving more than its radius (0.18 mm at most on the demo mesh,
  # max WSS at peak systole 0.85 of the rigid wall's; cases/ica/README.md, "Against the seed"). It is
  # stable with the prestress's geometric stiffness above; with the prestress as a constant nodal force
  # only, an element turned inside out in the fourth step. Surrounding tissue, for a tethered artery:
  # `cases/ica/study --wall tissue`, or -solid_support_group outer -solid_support_stiffness 1e7, a
  # traction -k u on the outer surface with k = 1e7 Pa/m, 10% of the wall's own radial stiffness
  # E h / R^2 = 1e8 Pa/m; it moves little but its radius (0.040 mm on the demo mesh, max WSS at peak
  # systole 0.96 of the rigid wall's). This file had the support until 2026-12-24, when it was what
  # kept the wall stable.
  # Newton to 1e-6 relative (the solid's default 1e-9 is for its verification cases): the coupling
  # converges to 1e-3 (cpl: rtol above; 1e-4 when this was measured), and on the demo's 19 steps
  # through the inflow peak the wall takes 2 solves per block iteration instead of 3 with the same
  # coupling iterations (2.89 per step) and the same maximum displacement to 9 digits (2.3102216e-05 m)
  newton_rtol: 1.0e-6
  # The tangent factorised once by MUMPS LU and kept (modified Newton, refreshed when the residual stops
  # falling 2x per iteration or dt changes) at every size: the wall moves microns, its tangent hardly
  # changes, so 4-5 triangular solves per block iteration replace 2-3 AMG set-ups and GMRES solves.
  # Seed-size wall (38,160 unknowns, bench/ica): 3.4 CPU s per coupled step against 17.0 with the
  # solid's default above 10,000 unknowns (GMRES + ML, full Newton), the same coupling iterations and
  # the displacement to 7 digits; 337 MB against 210 MB. Demo (the report-ica_study window, 19 steps):
  # 3.2 against 9.5 CPU s, the elastic run 25.5 against 32.7 s, displacement the same to 9 digits
  lu_max_size: 100000000
  newton_tangent: frozen
meshmotion:
  chi: 1
  # CG to 1e-6 of the warm start's residual (the mesh motion's default 1e-10 is for its tests): the
  # interior nodes then sit within ~1e-6 of their increment, picometres here. Coarse mesh, 8 elastic
  # steps: 7.9 instead of 17.0 CG iterations per solve, the same coupling iterations and wall
  # displacement to 1e-10
  ksp_rtol: 1.0e-6
  # The matrix and its preconditioner assembled every 10 steps, kept in between (the supported wall
  # moves at most ~5 um in 10 steps, 0.25% of the radius, so the stiffening hardly changes; the wall
  # held at its ends swings up to 0.15 mm, mostly whole sections moving, and its coarse cycle takes 10.2
  # CG iterations per solve with the lag). The coarse cycle:
  # mesh-motion CPU 10.4 instead of 18.0 s, the same CG iterations (9.6 per solve) and block
  # iterations, max WSS 70.1829 against 70.1836 Pa, max displacement the same to 2e-6
  matrix_lag: 10
  output_interval: 5
