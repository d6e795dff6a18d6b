/* mvemss: steady states of the engine model by Newton's method. */
#ifndef MVEMSS_H
#define MVEMSS_H

#include "mvem.h"

/*
 * Steady state at the speed in->n_set_rpm with the fuel fixed
 * (in->mode MVEM_FUEL, fuel in->q_fix_pu) or the fuel controller
 * holding in->p_dem_kw (MVEM_SPEED; the full-load and smoke limits
 * bind as in the time-marched model).  The unknowns are p_im, p_em and
 * omega_tc, the compressor flow W_c where it is a state (a left branch,
 * E2), and in MVEM_SPEED the fuel x_I; the equations are the mass
 * balances of both manifolds (E5, E12), the turbocharger's power
 * balance (E13), W_c on its speed line and, in MVEM_SPEED, the brake
 * power.  x holds the start
 * (x[MVEM_WE] is ignored) and receives the solution, the optional lag
 * states set to their steady values; o receives the algebraic variables.
 * A power-based source (the forest) is read at the demanded power
 * (mvem(7), E8).  Damped Newton steps with a
 * finite-difference Jacobian; when they stall, the model is marched in
 * time to the window criterion of mvem(7), Steady states, and polished
 * again.
 * Returns the number of Newton iterations (>= 0) on success, -1 when no
 * steady state was found (x and o then hold the last iterate).
 * Allocates nothing; safe on several threads with distinct x and o.
 */
int mvem_steady_solve(const struct mvem_par *p, const struct mvem_in *in,
    double *x, struct mvem_out *o);

/* The largest scaled residual of the balances in o: mass flows over
 * the exhaust flow, powers over the compressor power, and the flow
 * state's pressure ratio off its speed line (o->pi_gap). */
double mvem_steady_residual(const struct mvem_out *o);

#endif
