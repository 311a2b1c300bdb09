/* test_concurrent_plans.c - one linear plan, one modal plan and one response
 * plan shared by several threads at once give, bit for bit, what the same
 * calls give one after the other (mhf/linear.h, mhf/freq_modal.h,
 * mhf/response.h: "Threads").
 *
 * The six-storey frame with its twelve MHF dampers (hysteretic); five
 * synthetic records, four of one length (they share a response plan) and
 * one shorter. Each thread runs, twice: the record's response through
 * mhf_linear_response (auto solver), through the shared response plan
 * (same length only), with the direct solver forced, the frequency
 * response of every DOF with the modal solver, and the modal plan's ground
 * response. Built with -DMHF_SANITIZE=thread this is also the
 * ThreadSanitizer check (tools/check.sh).
 */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../frame6.h"
#include "../harness.h"
#include "mhf/freq_modal.h"
#include "mhf/linear.h"
#include "mhf/record.h"
#include "mhf/response.h"
#include "tool/tool.h"

#define NREC 5
#define NW 64 /* frequencies of the frequency responses */

typedef struct result {
  mhf_history *auto_h, *plan_h, *direct_h;
  double complex Yf[6 * NW], Ym[6 * NW];
  int rc;
} result;

typedef struct job {
  const mhf_linear *L;
  const mhf_response_plan *P;
  const mhf_freq_modal *modal;
  const mhf_record *rec;
  const double *w;
  result *res;
} job;

static void run_job(const job *j, result *r) {
  mhf_error err;
  memset(r, 0, sizeof *r);
  mhf_response_options o = {.pad = -1};
  r->rc |= mhf_linear_response(j->L, j->rec, NULL, NULL, &o, &r->auto_h, NULL, &err);
  if (j->P && mhf_response_plan_npts(j->P) == j->rec->npts)
    r->rc |= mhf_response_execute(j->P, j->rec, NULL, NULL, &r->plan_h, NULL, &err);
  o.solver = MHF_SOLVER_DIRECT;
  r->rc |= mhf_linear_response(j->L, j->rec, NULL, NULL, &o, &r->direct_h, NULL, &err);
  r->rc |= mhf_freq_response(j->L, MHF_SOLVER_MODAL, j->w, NW, r->Yf, NULL, NULL, &err);
  r->rc |= mhf_freq_modal_ground(j->modal, j->L, NULL, 6, j->w, NW, r->Ym, &err);
  if (r->rc)
    printf("  error: %s\n", err.message);
}

static void free_result(result *r) {
  mhf_history_destroy(r->auto_h);
  mhf_history_destroy(r->plan_h);
  mhf_history_destroy(r->direct_h);
}

static void *thread_main(void *arg) {
  job *j = arg;
  for (int rep = 0; rep < 2; rep++) { /* twice: more interleaving */
    result r;
    run_job(j, &r);
    if (rep == 0)
      *j->res = r;
    else
      free_result(&r);
  }
  return NULL;
}

/* bit-for-bit equality of two histories (rows and peaks) */
static int same_history(const mhf_history *a, const mhf_history *b) {
  if (!a || !b)
    return a == b;
  if (a->n != b->n || a->nd != b->nd || a->nt != b->nt || a->dt != b->dt)
    return 0;
  size_t nn = a->nt * a->n, nnd = a->nt * a->nd;
  const mhf_peaks *p = &a->peaks, *q = &b->peaks;
  return memcmp(a->y, b->y, nn * sizeof(double)) == 0 &&
         memcmp(a->a, b->a, nn * sizeof(double)) == 0 &&
         memcmp(a->d, b->d, nnd * sizeof(double)) == 0 &&
         memcmp(a->f, b->f, nnd * sizeof(double)) == 0 &&
         memcmp(p->y, q->y, 2 * a->n * sizeof(double)) == 0 && /* y, a */
         memcmp(p->d, q->d, 2 * a->nd * sizeof(double)) == 0 &&
         memcmp(p->t_y, q->t_y, 2 * a->n * sizeof(double)) == 0 &&
         memcmp(p->t_d, q->t_d, 2 * a->nd * sizeof(double)) == 0 &&
         p->base_shear == q->base_shear && p->t_base_shear == q->t_base_shear &&
         p->continuous == q->continuous;
}

int main(void) {
  mhf__blas_threads(1); /* the callers' threads are the parallelism here */
  mhf_error err;
  mhf_model *m = test_frame6(490.5, 0.005);
  mhf_linear *L = m ? mhf_linear_create(m, NULL, &err) : NULL;
  mhf_freq_modal *modal = L ? mhf_freq_modal_create(L, NULL, NULL, &err) : NULL;
  mhf_record *rec[NREC] = {0};
  for (int i = 0; i < NREC; i++) {
    mhf_synthetic sp;
    mhf_synthetic_defaults(&sp);
    sp.duration = i == NREC - 1 ? 6.0 : 8.0;
    sp.dt = 0.01;
    sp.seed = (uint64_t)(11 + i);
    if (mhf_record_synthetic(&sp, &rec[i], &err))
      rec[i] = NULL;
  }
  int ready = L && modal && rec[0] && rec[NREC - 1];
  if (!check_true("frame, plans and records", ready))
    return mhf_test_summary();
  mhf_response_options po = {.pad = -1};
  mhf_response_plan *P = mhf_response_plan_create(L, rec[0]->npts, rec[0]->dt, &po, &err);
  check_true("response plan for the records of one length", P != NULL);
  double w[NW];
  for (int k = 0; k < NW; k++)
    w[k] = 0.5 + 1.7 * k; /* rad/s, through the modes (7 - 60 rad/s) */

  result serial[NREC], par[NREC];
  job jobs[NREC];
  for (int i = 0; i < NREC; i++) {
    jobs[i] = (job){L, P, modal, rec[i], w, &par[i]};
    run_job(&jobs[i], &serial[i]);
  }
  pthread_t th[NREC];
  int started = 1;
  for (int i = 0; i < NREC; i++)
    if (pthread_create(&th[i], NULL, thread_main, &jobs[i]) != 0)
      started = 0;
  check_true("threads start", started);
  for (int i = 0; i < NREC && started; i++)
    pthread_join(th[i], NULL);

  for (int i = 0; i < NREC && started; i++) {
    char what[160];
    snprintf(what, sizeof what, "record %d: every call succeeds, serial and in threads", i + 1);
    check_true(what, serial[i].rc == 0 && par[i].rc == 0);
    snprintf(what, sizeof what, "record %d: response (auto solver), threads = serial bit for bit",
             i + 1);
    check_true(what, same_history(serial[i].auto_h, par[i].auto_h));
    snprintf(what, sizeof what, "record %d: the shared response plan = mhf_linear_response", i + 1);
    check_true(what, i == NREC - 1 ? par[i].plan_h == NULL
                                   : same_history(par[i].plan_h, serial[i].auto_h));
    snprintf(what, sizeof what, "record %d: direct solver, threads = serial bit for bit", i + 1);
    check_true(what, same_history(serial[i].direct_h, par[i].direct_h));
    snprintf(what, sizeof what, "record %d: frequency responses, threads = serial bit for bit",
             i + 1);
    check_true(what, memcmp(serial[i].Yf, par[i].Yf, sizeof serial[i].Yf) == 0 &&
                         memcmp(serial[i].Ym, par[i].Ym, sizeof serial[i].Ym) == 0);
  }
  /* the plans themselves were not changed: a warning count of the plan */
  check_true("the linear plan holds no response warnings", L->warnings.n == 0);
  mhf_history *other = NULL;
  check_true(
      "a record of another length is refused by the plan",
      P && mhf_response_execute(P, rec[NREC - 1], NULL, NULL, &other, NULL, &err) == MHF_EINPUT &&
          other == NULL);
  for (int i = 0; i < NREC; i++) {
    free_result(&serial[i]);
    if (started)
      free_result(&par[i]);
    mhf_record_destroy(rec[i]);
  }
  mhf_response_plan_destroy(P);
  mhf_freq_modal_destroy(modal);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
  return mhf_test_summary();
}
