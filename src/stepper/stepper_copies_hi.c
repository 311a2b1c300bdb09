/* stepper_copies_hi.c - the step (stepper_step.h) compiled for 5 to 8 DOFs,
 * units and groups (copy_size in stepper.c); in a file of its own so that
 * a parallel build compiles it alongside stepper.c and the other copies. */
#include "stepper_step.h"

#ifndef MHF_NO_STEP_COPIES
MHF__STEP_COPY(5)
MHF__STEP_COPY(6)
MHF__STEP_COPY(7)
MHF__STEP_COPY(8)
#else
typedef int mhf__no_step_copies_hi; /* (ISO C: a file declares something) */
#endif
