/* stepper_law.h - the damper laws, shared by the time-stepper (stepper.c)
 * and the element driver (element.c), so the two cannot disagree.
 *
 * One implementation each of: the commanded contact force of every law
 * (E3 MHF, Reid, Coulomb, with the n_min floor), its average over a
 * linear deformation path, the actuator lag (E6, exact for a command that
 * is constant or linear in time over an interval), the location of a local
 * peak of the deformation inside an interval (cubic Hermite, E4) and the
 * connector return map (E7). Internal: not part of the public API.
 *
 * Forces returned here are per device unless the name says "total"; the
 * callers multiply by mhf_damper.count.
 */
#ifndef MHF_STEPPER_LAW_H
#define MHF_STEPPER_LAW_H

#include "mhf/model.h"

/* 1 for the laws whose force is a set-valued friction law (E2). */
int mhf__law_is_friction(mhf_law law);

/* Commanded contact force of one device, u = max(law's N, n_min):
 * MHF g |P|, Reid e |delta|, Coulomb the gain; 0 for viscous and off. */
double mhf__law_command(const mhf_damper *d, double P, double delta);

/* Average of the commanded force over a deformation path that is linear
 * from delta0 to delta1 (exact: the integral of max(e|x|, n_min) dx over
 * the path divided by its length). Equal to mhf__law_command for the
 * laws that do not depend on delta. */
double mhf__law_command_avg(const mhf_damper *d, double P, double delta0, double delta1);

/* Contact force over an interval of length h during which the prior peak
 * P is constant and the deformation goes (linearly) from delta0 to delta1.
 * N0 is the contact force at the start. Without lag (tau == 0) N follows
 * the command; with lag it obeys tau N' = -N + u(t) (E6) integrated
 * exactly with u(t) linear in time between u(delta0) and u(delta1) (exact
 * for MHF and Coulomb, whose command is constant between peaks).
 * Returns N at the end; *navg gets the time average of N over the interval. */
double mhf__law_interval(const mhf_damper *d, double P, double N0, double delta0, double delta1,
                         double h, double *navg);

/* Locate the first local peak of the cubic Hermite interpolant of the
 * deformation on an interval (E4). p0, p1 are the deformations at both
 * ends, m0, m1 the rates times the interval length, dir (+1 or -1) the
 * direction of motion at the start. A peak is where the rate changes sign
 * from dir to -dir (or reaches zero at the end). Returns 1 and fills
 * *theta in (0, 1] (fraction of the interval) and *value (the deformation
 * there) when there is one, 0 otherwise. */
int mhf__hermite_peak(double p0, double m0, double p1, double m1, int dir, double *theta,
                      double *value);

/* Value of the cubic Hermite interpolant at theta in [0, 1]. */
double mhf__hermite_value(double p0, double m0, double p1, double m1, double theta);

/* Connector return map (E7, elastic-perfectly-plastic with yield fy):
 * trial force k (delta - z); if it exceeds fy in magnitude the device
 * slips, z moves so that |f| = fy. k and fy are totals (count devices).
 * Updates *z, returns the force; *dissipated (may be NULL) gets the
 * frictional work of the slip, fy |dz|. Exact for any deformation path
 * that is monotone over the interval at constant yield. */
double mhf__brace_return(double k, double fy, double delta, double *z, double *dissipated);

/* Apply an instantaneous drop of the yield to fy (the contact force
 * jumped at a peak): clips the force k (delta - z), moves z, and returns
 * the force; *released gets the elastic energy given up by the brace (it
 * is dissipated by the slip). */
double mhf__brace_clip(double k, double fy, double delta, double *z, double *released);

#endif
