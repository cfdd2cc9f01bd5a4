/*
 * min.c -- the smallest use of optri on the Cortex-M4: one three-view rig
 * (two-view when OPTRI_MAX_VIEWS = 2 would be), one point.  No printf, no
 * malloc: its size is the flash figure of lib/README.md's budget.
 */
#include "m4_support.h"
#include "optri/optri.h"

/* Three cameras K [R | t] round the origin, f = 600 px (the values matter
 * only in that they make a valid rig). */
static const double P[3][3][4] = {
    {{600, 0, 320, 1600}, {0, 600, 240, 1200}, {0, 0, 1, 5}},
    {{480, -50, 400, 1000}, {30, 600, 230, 1300}, {-0.5, 0, 0.85, 5}},
    {{500, 60, 250, 1900}, {-20, 600, 250, 1150}, {0.5, 0, 0.85, 5}}};
static const double x[3][2] = {{341.2, 230.3}, {388.1, 241.9}, {310.4, 224.6}};

int main(void)
{
    optri_rig_t rig;
    optri_result_t res;
    if (optri_rig_init(&rig, OPTRI_MAX_VIEWS < 3 ? OPTRI_MAX_VIEWS : 3, P, OPTRI_DEFAULT_F0) < 0)
        return 1;
    return optri_rig_triangulate(&rig, NULL, x, &res) < 0;
}
