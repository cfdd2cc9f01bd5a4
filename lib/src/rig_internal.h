/* rig_internal.h (internal) -- what batch.c shares with rig.c. */
#ifndef OPTRI_SRC_RIG_INTERNAL_H
#define OPTRI_SRC_RIG_INTERNAL_H

#include "optri/optri.h"

/* Non-zero when every option is in range. */
int optri_options_valid(const optri_options_t *o);

#endif
