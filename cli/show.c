/* cli_show.c - `mhf show`: the model at a glance (MODEL.md 1, 3, E9, E14). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/linear.h"

static const char *show_help =
    "usage: mhf show CASE [--json] [--records DIR]...\n"
    "\n"
    "The model: n, natural periods, inherent modal damping ratios, the equivalent\n"
    "hysteretic matrix S (E9), the equivalent viscous ratio of each mode (modal\n"
    "strain energy, MODEL.md 3) and alpha_l of each mode (E14, D = (pi/4) S).\n"
    "Coulomb dampers are amplitude dependent and are not in S.\n"
    "\n"
    "  --json           print JSON: n, periods, M, K, C, S, zeta_inherent,\n"
    "                   zeta_equivalent, alpha_modal (matrices as lists of rows)\n"
    "  --records DIR    a folder to look for records in (repeatable)\n";

static void print_mat(const char *name, const double *A, size_t n) {
  printf("%s =\n", name);
  for (size_t i = 0; i < n; i++) {
    printf("  ");
    for (size_t j = 0; j < n; j++)
      printf(" %12.6g", A[i + j * n]);
    printf("\n");
  }
}

int cmd_show(int argc, char **argv) {
  cli_common c;
  memset(&c, 0, sizeof c);
  int json = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(show_help, stdout);
      return 0;
    } else if (strcmp(a, "--json") == 0)
      json = 1;
    else if (cli_common_arg(&c, "show", 0, argc, argv, &i))
      return 2;
  }
  if (cli_common_need_case(&c, "show"))
    return 2;
  mhf_case *cs = NULL;
  int code = cli_read_case(&c, &cs);
  if (code) {
    free(c.env_dirs);
    return code;
  }
  mhf_error err;
  const mhf_model *mc = cs->model;
  mhf_linear *L = NULL;
  double *periods = NULL;
  int has_coulomb = 0;
  for (size_t j = 0; j < mc->nd; j++)
    has_coulomb |= mc->dampers[j].law == MHF_LAW_COULOMB;
  /* S and the ratios are reported for the hysteretic model without the
   * coulomb dampers; C is the inherent damping plus viscous dampers */
  L = mhf_linear_create(mc, &(mhf_linear_options){.coulomb_off = 1}, &err);
  if (!L) {
    code = cli_fail(&err);
    goto done;
  }
  size_t n = mc->n;
  periods = malloc(n * sizeof(double));
  if (!periods) {
    code = 1;
    goto done;
  }
  for (size_t r = 0; r < n; r++)
    periods[r] = L->modes->omega[r] > 0 ? 2 * M_PI / L->modes->omega[r] : INFINITY;
  if (json) {
    printf("{\"case\": ");
    cli_json_str(stdout, cs->name);
    printf(", \"n\": %zu, \"periods\": ", n);
    cli_json_vec(stdout, periods, n);
    printf(",\n \"M\": ");
    cli_json_mat(stdout, mc->M, n);
    printf(",\n \"K\": ");
    cli_json_mat(stdout, mc->K, n);
    printf(",\n \"C\": ");
    cli_json_mat(stdout, L->C, n);
    printf(",\n \"S\": ");
    cli_json_mat(stdout, L->S_full, n);
    printf(",\n \"zeta_inherent\": ");
    cli_json_vec(stdout, L->zeta_inherent, n);
    printf(",\n \"zeta_equivalent\": ");
    cli_json_vec(stdout, L->zeta_equivalent, n);
    printf(",\n \"alpha_modal\": ");
    cli_json_vec(stdout, L->alpha_modal, n);
    printf(",\n \"dampers\": [");
    for (size_t j = 0; j < mc->nd; j++) {
      const mhf_damper *d = &cs->model->dampers[j];
      printf("%s{\"name\": ", j ? ", " : "");
      cli_json_str(stdout, d->name);
      printf(", \"law\": ");
      cli_json_str(stdout, mhf_law_name(d->law));
      printf(", \"s\": ");
      cli_json_num(stdout, L->s_damper[j]);
      printf("}");
    }
    printf("],\n \"warnings\": [");
    for (size_t k = 0; k < L->warnings.n; k++) {
      if (k)
        printf(", ");
      cli_json_str(stdout, L->warnings.text[k]);
    }
    if (has_coulomb)
      printf("%s\"coulomb dampers are amplitude dependent and are not in S\"",
             L->warnings.n ? ", " : "");
    printf("]}\n");
  } else {
    printf("%s: n = %zu, %zu dampers (units: force %s, length %s, time %s)\n", cs->name, n, mc->nd,
           cs->unit_force, cs->unit_length, cs->unit_time);
    printf("\n  %-5s %14s %14s %14s %14s %14s\n", "mode", "period", "frequency", "zeta_inherent",
           "zeta_equiv", "alpha");
    for (size_t r = 0; r < n; r++)
      printf("  %-5zu %14.6g %14.6g %14.6g %14.6g %14.6g\n", r + 1, periods[r],
             isfinite(periods[r]) ? 1.0 / periods[r] : 0.0, L->zeta_inherent[r],
             L->zeta_equivalent[r], L->alpha_modal[r]);
    printf("\n");
    print_mat("S (E9)", L->S_full, n);
    for (size_t k = 0; k < L->warnings.n; k++)
      printf("warning: %s\n", L->warnings.text[k]);
    if (has_coulomb)
      printf("note: coulomb dampers are amplitude dependent and are not in S\n");
  }
done:
  free(periods);
  mhf_linear_destroy(L);
  mhf_case_destroy(cs);
  free(c.env_dirs);
  return code;
}
