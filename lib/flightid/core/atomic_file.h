// WriteFilesAtomically moved to output_set.h (output sets as transactions);
// this header remains for the commands that include it.
#pragma once

#include "flightid/core/output_set.h"
