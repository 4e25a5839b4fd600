/* Waiting without burning a core: a coupled run has 4 to 5 processes on 2 cores, and Open MPI's
 * blocking receive busy-polls. Every wait of the framework tests its requests, then sleeps, with the
 * sleep growing from a few microseconds (quick answers stay quick) to a few milliseconds (a long wait
 * costs almost nothing). The sleep doubles up to -cpl_poll_max_us (default 300 us, at most 10 ms)
 * and beyond that up to 1% of the time waited so far, at most 10 ms (8f204b5): a hand-over adds
 * at most a percent of the wait it ends. Measured on the 1D tube before the 1% rule (100 steps, 691
 * iterations, 2 cores): 1.7 s with a fixed 1000 us cap, 0.76 s with 300 us; a process waiting through a
 * long solve then costs about 2% of a core (test spine-wait_cpu). A timeout catches a peer that hangs; an abort message
 * ends the wait. */
#include "fsiprotocol.h"
#include <time.h>

#define FSI_SLEEP_MIN_NS 2000L

PetscErrorCode FsiPollAll(int n, MPI_Request reqs[], int nwatch, const MPI_Comm watch[], const char what[],
                          PetscBool *aborted, FsiCommandMsg *abort_msg)
{
  long sleep_ns = FSI_SLEEP_MIN_NS, sleep_max_ns;
  double t0     = MPI_Wtime();
  PetscReal timeout;
  int iter = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiGetTimeout(&timeout));
  PetscCall(FsiGetPollMax(&sleep_max_ns));
  if (aborted) *aborted = PETSC_FALSE;
  for (;;) {
    int done = 0;
    PetscCallMPI(MPI_Testall(n, reqs, &done, MPI_STATUSES_IGNORE));
    if (done) break;
    for (int w = 0; w < nwatch && aborted; w++) {
      int flag = 0;
      MPI_Status st;
      if (watch[w] == MPI_COMM_NULL) continue;
      PetscCallMPI(MPI_Iprobe(MPI_ANY_SOURCE, FSI_TAG_ABORT, watch[w], &flag, &st));
      if (flag) {
        PetscCallMPI(MPI_Recv(abort_msg, (int)sizeof(FsiCommandMsg), MPI_BYTE, st.MPI_SOURCE, FSI_TAG_ABORT, watch[w],
                              MPI_STATUS_IGNORE));
        *aborted = PETSC_TRUE;
        /* the pending requests are left behind: the process is about to end */
        PetscFunctionReturn(PETSC_SUCCESS);
      }
    }
    PetscCheck(MPI_Wtime() - t0 < timeout, PETSC_COMM_SELF, PETSC_ERR_LIB,
               "no answer after %.1f s while waiting for %s: a peer hangs (raise -cpl_timeout if it is only slow)",
               (double)timeout, what);
    {
      struct timespec ts = {0, sleep_ns};
      nanosleep(&ts, NULL);
    }
    if (++iter > 4) {
      /* a long wait may sleep longer: at most 1% of the time waited so far (up to 10 ms), so that
         the latency added stays a percent of the wait and the polls cost next to nothing */
      long cap = (long)(1e7 * (MPI_Wtime() - t0)); /* 1% of the elapsed time, in ns */
      cap      = PetscMin(PetscMax(cap, sleep_max_ns), 10000000L);
      sleep_ns = PetscMin(sleep_ns * 2, cap);
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
