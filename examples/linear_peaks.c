/* linear_peaks.c - run a case through the library, without the CLI:
 * read the case, plan the equivalent linear system (E9, E10), compute the
 * FFT time response and print the peak displacement of each DOF.
 *
 *   cc linear_peaks.c $(pkg-config --cflags --libs mhf) -o linear_peaks
 *   ./linear_peaks cases/frame6/demo.yaml
 */
#include <stdio.h>
#include <stdlib.h>

#include "mhf/mhf.h"

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s CASE\n", argv[0]);
    return 2;
  }
  mhf_error err;
  mhf_case *cs = NULL;
  if (mhf_case_read(argv[1], NULL, &cs, &err) != MHF_OK) {
    char buf[2200];
    fprintf(stderr, "%s\n", mhf_error_format(&err, buf, sizeof buf));
    return 2;
  }
  /* the case's linearization; the other options (NULL = all zero) are defaults */
  mhf_linear_options lo = {.kind = cs->linearization};
  mhf_linear *lin = mhf_linear_create(cs->model, &lo, &err);
  mhf_history *h = NULL;
  mhf_response_options opt = {.duration = cs->duration, .pad = cs->pad, .dt = cs->output_dt};
  mhf_response_info info;
  int rc =
      lin ? mhf_linear_response(lin, cs->record, cs->y0, cs->v0, &opt, &h, &info, &err) : err.code;
  if (rc == MHF_OK) {
    /* the maxima of the continuous response (they may exceed every sample) */
    double *peak = malloc(cs->model->n * sizeof(double));
    mhf_history_peaks(h, peak, NULL, NULL, NULL);
    for (size_t i = 0; i < cs->model->n; i++)
      printf("y%zu peak %.6g %s at t = %.4f %s\n", i + 1, peak[i], cs->unit_length, h->peaks.t_y[i],
             cs->unit_time);
    printf("padding %.3g s, energy in the padding %.3g\n", info.pad_s,
           info.padding_energy_fraction);
    free(peak);
  } else
    fprintf(stderr, "%s\n", err.message);
  mhf_history_destroy(h);
  mhf_linear_destroy(lin);
  mhf_case_destroy(cs);
  return rc == MHF_OK ? 0 : 1;
}
