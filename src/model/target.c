/* Task 3: the angles through a target.
 *
 * The two roots of the angle quadratic are computed without cancellation:
 * the high ball from the "+" form, the low ball from the product of the
 * roots, (2 u^2 Y' + g X^2) / (g X^2), which keeps it accurate for targets
 * very close to the launch point, where u^2 and the root nearly cancel.
 */
#include "model/target.h"

#include <math.h>

#include "model/ballistic.h"

void target_solve(const struct target_params *p, struct target_result *r)
{
    double X = p->X, Yp = p->Y - p->h, g = p->g, u = p->u;
    /* Y' + sqrt(X^2 + Y'^2) cancels when the target is far below and close:
     * there it equals X^2 / (sqrt(X^2 + Y'^2) - Y'). */
    double hyp = hypot(X, Yp);
    r->u_min = sqrt(g * (Yp >= 0 ? Yp + hyp : X * X / (hyp - Yp)));
    double tmin = atan(r->u_min * r->u_min / (g * X));
    r->theta_min_deg = ballistic_rad2deg(tmin);
    r->T_min = X / (r->u_min * cos(tmin));

    double u2 = u * u;
    double disc = u2 * u2 - g * (g * X * X + 2 * Yp * u2);
    r->reachable = u >= r->u_min || disc >= 0;
    if (!r->reachable) {
        r->theta_low_deg = r->theta_high_deg = r->T_low = r->T_high = NAN;
        return;
    }
    double root = sqrt(fmax(disc, 0));
    double tan_high = (u2 + root) / (g * X);
    double tan_low = (2 * u2 * Yp + g * X * X) / (g * X * X * tan_high);
    double th = atan(tan_high), tl = atan(tan_low);
    r->theta_high_deg = ballistic_rad2deg(th);
    r->theta_low_deg = ballistic_rad2deg(tl);
    r->T_high = X / (u * cos(th));
    r->T_low = X / (u * cos(tl));
}
