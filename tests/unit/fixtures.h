/* fixtures.h: test data shared by the unit tests of several modules. */
#ifndef RATTLE_FIXTURES_H
#define RATTLE_FIXTURES_H

#include "attr.h"

/* The attractors at the paper's parameters (model_paper_params) with
 * attr_default_config, found once per process (call it from one thread,
 * before any thread that reads it is started); NULL if attr_find failed. */
const struct attr_set *fixture_paper_set(void);

#endif
