/* A periodic flow waveform given by a Fourier series, normalised by its mean:
 *
 *   q(t) = 1 + sum_{k=1}^{N} [ a_k cos(2 pi k t / T) + b_k sin(2 pi k t / T) ],   Q(t) = Q_mean q(t).
 *
 * The file format is the one of data/ica-flow-fourier.txt: lines starting with '#' are comments, one
 * of them may declare the period ("# Period T = 0.951 s"; "period: 951 ms" works too), every other
 * non-blank line holds three numbers "k a_k b_k" (k = 1, 2, ... in order; spaces, tabs or commas between;
 * anything after a '#' ignored). A line "0 1 0" is accepted (the mean of a normalised waveform is 1 by
 * definition), any other mode 0 is an error.
 *
 * FsiWaveform is a plain context struct (no allocation, no destroy): copy it, pass it by pointer to the
 * pointwise functions, send it with MPI_BYTE.
 */
#pragma once
#include <petscsys.h>

#if !defined(PETSC_SUCCESS) /* PETSc < 3.19 */
#define PETSC_SUCCESS 0
#endif

#define FSI_WAVEFORM_MAX_MODES 128

typedef struct {
  PetscInt nmodes;                         /* N: modes kept (the file may hold more) */
  PetscReal period;                        /* T in seconds */
  PetscReal a[FSI_WAVEFORM_MAX_MODES + 1]; /* a[k], k = 1..N; a[0] = 1 (the normalised mean) */
  PetscReal b[FSI_WAVEFORM_MAX_MODES + 1]; /* b[k], k = 1..N; b[0] = 0 */
} FsiWaveform;

/* FsiWaveformLoad - read a normalised Fourier waveform file. Collective on comm: rank 0 reads, the
 * others receive; an error is raised on every rank with the same one-line message.
 *
 * Input:
 *   comm             - communicator of the ranks that need the waveform
 *   path             - file name
 *   nmodes_requested - number of modes to keep (0 gives a steady q = 1); PETSC_DETERMINE (or
 *                      PETSC_DEFAULT) keeps every mode of the file. More than the file holds is an error.
 *   period_override  - > 0: the period T in seconds, which takes precedence over the file's;
 *                      0: take T from the file's "Period T = ... s" comment (an error if there is none).
 * Output:
 *   w                - the waveform
 */
PetscErrorCode FsiWaveformLoad(MPI_Comm comm, const char path[], PetscInt nmodes_requested, PetscReal period_override,
                               FsiWaveform *w);

/* What a fit to sampled flows found (FsiWaveformLoadSamples). */
typedef struct {
  PetscInt nsamples;    /* samples fitted (a closing sample at t_first + T, the first again, not counted) */
  PetscInt max_modes;   /* the most modes the samples' spacing supports: the largest K with max gap < T / (2 K) */
  PetscInt header_line; /* the header line skipped (0: none) */
  PetscBool have_unit;  /* the file declares its flow unit (a comment, or the header) */
  PetscReal unit;       /* the file's flow unit in m^3/s (1 unless declared) */
  PetscReal q_mean;    /* the fitted mean flow, m^3/s */
  PetscReal max_dev;   /* max over the samples of |Q_i - Q_fit(t_i)| / |mean| */
  PetscReal rms_dev;   /* the same, root mean square */
  PetscReal t_max_dev; /* the time of the sample where max_dev occurs (s) */
} FsiWaveformFit;

/* FsiWaveformLoadSamples - a waveform fitted to flow samples "t Q" of one cycle (a measured curve,
 * PC-MRI or Doppler, or one digitised from a paper). Collective on comm, like FsiWaveformLoad.
 *
 * The file: lines starting with '#' are comments; one may declare the period ("# Period T = 0.951 s",
 * as in the Fourier format) and one the flow's unit ("# flow unit: mL/s", "# units are mL/s"; m^3/s,
 * m3/s, L/s, mL/s, ml/s, cm^3/s, cm3/s, cc/s, L/min, mL/min). Every other non-blank line holds two
 * numbers "t Q" (time in s; spaces, tabs, commas or semicolons between), with t strictly increasing
 * over at most one period; a last sample at t_first + T (to a thousandth of the smallest gap) closes
 * the cycle: it is the first one again, left out of the fit (its deviation from the series is still
 * reported). One header line without any number may come before the data ("Time (s), Flow (mL/s)"):
 * a unit in it counts as declared. A UTF-8 byte-order mark is skipped. fit->have_unit says whether
 * the unit was declared; without, Q is taken in m^3/s (the fluid requires a declaration when the mean
 * comes from the samples). A period given (period_override > 0) must agree with one the file declares:
 * the samples' times belong to that cycle.
 *
 * The series Q_0 + sum_k [A_k cos(2 pi k t / T) + B_k sin(2 pi k t / T)], k = 1..K, is the weighted
 * least-squares fit to the samples (Householder QR), each sample weighted by its share of the cycle
 * (half the time between its neighbours), which approximates the curve's L2 projection; on uniform
 * samples it is the discrete Fourier transform truncated to K modes, exact for a series of K modes or
 * fewer. w holds a_k = A_k / Q_0, b_k = B_k / Q_0 and fit->q_mean = Q_0 in m^3/s. K is
 * nmodes_requested, or with PETSC_DETERMINE the most the samples' spacing supports: K with the largest
 * gap between samples (around the cycle) below T / (2 K) (for n uniform samples K < n / 2), under which
 * the samples fix a series of K modes stably (the nonuniform sampling theorem of Groechenig, 1992).
 * More modes than that is an error, and so is a zero mean.
 */
PetscErrorCode FsiWaveformLoadSamples(MPI_Comm comm, const char path[], PetscInt nmodes_requested,
                                      PetscReal period_override, FsiWaveform *w, FsiWaveformFit *fit);

/* FsiWaveformSetCoefficients - a waveform from arrays a[0..nmodes-1], b[0..nmodes-1] holding modes
 * k = 1..nmodes (note the shift: a[k-1] is a_k). Not collective. */
PetscErrorCode FsiWaveformSetCoefficients(PetscInt nmodes, const PetscReal a[], const PetscReal b[], PetscReal period,
                                          FsiWaveform *w);

/* FsiWaveformEval - q(t), the normalised flow rate at time t (any real t; the series is periodic).
 * Not collective. */
PetscErrorCode FsiWaveformEval(const FsiWaveform *w, PetscReal t, PetscReal *q);

/* FsiWaveformEvalDerivative - dq/dt at time t, in 1/s. Not collective. */
PetscErrorCode FsiWaveformEvalDerivative(const FsiWaveform *w, PetscReal t, PetscReal *dqdt);

/* FsiWaveformRange - the minimum and maximum of q over a period, sampled at 2000 points, and their
 * times; any output may be NULL. Not collective. */
PetscErrorCode FsiWaveformRange(const FsiWaveform *w, PetscReal *qmin, PetscReal *tmin, PetscReal *qmax, PetscReal *tmax);

/* FsiWaveformView - one line: modes, period, minimum and maximum of q over a period (sampled).
 * viewer NULL means PETSC_VIEWER_STDOUT_SELF. */
PetscErrorCode FsiWaveformView(const FsiWaveform *w, PetscViewer viewer);
