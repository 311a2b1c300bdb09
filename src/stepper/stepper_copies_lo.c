/* stepper_copies_lo.c - the step (stepper_step.h) compiled for 1 to 4 DOFs,
 * units and groups (copy_size in stepper.c); in a file of its own so that
 * a parallel build compiles it alongside stepper.c and the other copies. */
#include "stepper_step.h"

#ifndef MHF_NO_STEP_COPIES
MHF__STEP_COPY(1)
MHF__STEP_COPY(2)
MHF__STEP_COPY(3)
MHF__STEP_COPY(4)
#else
typedef int mhf__no_step_copies_lo; /* (ISO C: a file declares something) */
#endif
