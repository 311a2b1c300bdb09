/* mhf/mhf.h - everything of libmhf in one include.
 *
 * Data flow: case file (case.h) -> model (model.h) -> linearization and the
 * equivalent linear system (linear.h) -> FFT time response (response.h);
 * model -> nonlinear time-stepper (stepper.h). Records (record.h) and
 * histories (history.h) are leaves. Errors: error.h. All matrices are
 * column-major. The library never prints, exits or aborts.
 */
#ifndef MHF_MHF_H
#define MHF_MHF_H

#include "mhf/case.h"
#include "mhf/design.h"
#include "mhf/error.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/modal.h"
#include "mhf/model.h"
#include "mhf/psd.h"
#include "mhf/record.h"
#include "mhf/response.h"
#include "mhf/steady.h"
#include "mhf/stepper.h"
#include "mhf/suite.h"
#include "mhf/stochastic.h"

#endif
