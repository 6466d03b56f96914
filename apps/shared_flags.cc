// Flags that several commands take, defined once (gflags are global); each
// command that takes one names it in its FLIGHTID_REGISTER_COMMAND, so
// `flightid help <command>` lists it there and nowhere else.
#include <gflags/gflags.h>

DEFINE_string(parameters,
              "",
              "A fit's output folder (DIR of 'flightid fit --out=DIR'): its "
              "estimates are the parameter values (predict flies them; modes, "
              "linearize, trim and simulate use the identified model).");
