/* Task 3 `target`: the launch angles that pass through a point (X, Y).
 *
 * With Y' = Y - h: u_min = sqrt(g (Y' + sqrt(X^2 + Y'^2))) is the least
 * speed that reaches it, at tan(theta_min) = u_min^2 / (g X); for u >= u_min
 * tan(theta) = (u^2 -/+ sqrt(u^4 - g (g X^2 + 2 Y' u^2))) / (g X) gives the
 * low (-) and high (+) balls, reaching the target after X / (u cos theta).
 */
#ifndef AP_TARGET_H
#define AP_TARGET_H

/* Inputs: target X (m, > 0), Y (m), launch speed u (m/s), g, launch height h. */
struct target_params {
    double X, Y, u, g, h;
};

/* Angles in degrees; times in s (to the target). The low and high balls
 * (and their times) are NaN when the target is out of reach. */
struct target_result {
    double u_min, theta_min_deg, T_min;
    double theta_low_deg, theta_high_deg, T_low, T_high;
    int reachable; /* u >= u_min */
};

/* Solve for the angles through (X, Y). */
void target_solve(const struct target_params *p, struct target_result *r);

#endif
