/* The periodic pressure of Windkessel outlets under a periodic inflow, and the choice of R and C.
 *
 * The model: the vessel's own resistance is left out, so every outlet sees one pressure p(t), and the
 * outlets are Windkessels in parallel (windkessel.h) with one distal pressure p_d, fed by the inflow
 * Q(t) = Q_mean q(t) of a waveform (waveform.h, q = Re sum_k (a_k - i b_k) e^{i k w t}, a_0 = 1):
 *
 *   p(t) = p_d + Q_mean Re sum_{k=0}^{N} Z_eq(k w) (a_k - i b_k) e^{i k w t},   1 / Z_eq = sum_o 1 / Z_o,
 *
 * the periodic state that a run reaches after a few time constants R C (or at once when it starts
 * from p(t_0)). Outlet o carries the flow Re sum_k (Z_eq / Z_o)(k w) Qhat_k e^{i k w t}: the share
 * R_eq / R_o of the mean. This is the formula the ICA case's R and C were chosen with (cases/ica/rigid.yaml);
 * the coupled and rigid runs follow it within the vessel's own resistance (2-3.5% of R in the
 * bifurcation, fluid/README.md) and the discrete inflow's deficit in early systole (up to 3%).
 *
 * Tuning: Windkessels of one kind, Z = R (beta + (1 - beta) / (1 + i w tau)), with beta = R_p / (R_p + R_d)
 * the proximal fraction (0: RC) and tau = R_d C. If every outlet has the same beta and tau, the network
 * is one such Windkessel with R_eq = 1 / sum 1/R_o, and outlet o takes the share s_o = R_eq / R_o of the
 * flow at every instant. For a target range [p_lo, p_hi] the shape p / R_eq depends on tau alone: tau
 * is found by bisection on the ratio (p_hi - p_d) / (p_lo - p_d) (which falls as tau grows, from the
 * inflow's own q_max / q_min at tau = 0), then R_eq from p_hi. R_o = R_eq / s_o and
 * C_o = tau / ((1 - beta) R_o) = tau s_o / ((1 - beta) R_eq).
 */
#pragma once
#include "waveform.h"
#include "windkessel.h"

/* FsiWindkesselNetworkPressure - p(t) above, for n outlets wk[0..n-1] (all with the p_d of wk[0]). */
PetscErrorCode FsiWindkesselNetworkPressure(PetscInt n, const FsiWindkessel wk[], const FsiWaveform *w, PetscReal q_mean,
                                            PetscReal t, PetscReal *p);

/* FsiWindkesselNetworkOutletFlow - the flow Q_o(t) through outlet o of the network (its share of
 * each harmonic, Z_eq / Z_o), and the initial_pressure that starts that outlet in the periodic state
 * at t: the fluid starts a Windkessel's state at zero flow (its capacitor pressure is the value
 * given), so that is p(t) - R_p Q_o(t); p(t) for an RC outlet. Either output may be NULL. */
PetscErrorCode FsiWindkesselNetworkOutletFlow(PetscInt n, const FsiWindkessel wk[], PetscInt o, const FsiWaveform *w, PetscReal q_mean,
                                              PetscReal t, PetscReal *q, PetscReal *initial_pressure);

/* FsiWindkesselNetworkRange - the minimum and maximum of p(t) over a period and their times (sampled
 * at 4000 points, each extreme refined by the parabola through its neighbours: ~1e-9 relative, far
 * below what a run resolves), and
 * the mean (p_d + Q_mean R_eq). Any output may be NULL. */
PetscErrorCode FsiWindkesselNetworkRange(PetscInt n, const FsiWindkessel wk[], const FsiWaveform *w, PetscReal q_mean,
                                         PetscReal *pmin, PetscReal *tmin, PetscReal *pmax, PetscReal *tmax,
                                         PetscReal *pmean);

/* FsiWindkesselTune - R_eq and tau of the network above whose periodic pressure spans [p_lo, p_hi]
 * (Pa) under the flow Q_mean q(t), for the proximal fraction beta in [0, 1). An error, with the range
 * that can be reached, when no tau gives the target. */
PetscErrorCode FsiWindkesselTune(const FsiWaveform *w, PetscReal q_mean, PetscReal beta, PetscReal p_d, PetscReal p_lo,
                                 PetscReal p_hi, PetscReal *r_eq, PetscReal *tau);
